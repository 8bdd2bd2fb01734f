#include "escape/core/linear_geometry_inputs.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "escape/core/format.hpp"

namespace escape {

void require_energy_above_saddle(double energy, std::string_view name) {
  if (!std::isfinite(energy) || !(energy > 0.0)) {
    throw std::invalid_argument(std::string(name) +
                                " must be a finite number > 0 (the energy above the saddle), got " +
                                format_number(energy));
  }
}

void require_sample_count(int count, std::string_view name) {
  if (count < 3) {
    throw std::invalid_argument(std::string(name) + " must be >= 3, got " + format_number(count));
  }
  if (count > kMaxSamplePoints) {
    throw std::invalid_argument(std::string(name) + " must be <= " +
                                format_number(kMaxSamplePoints) + ", got " + format_number(count));
  }
}

void require_energy_resolved(double energy, double least, double roundoff,
                             std::string_view section) {
  if (energy > roundoff || least > energy + roundoff) return;
  throw std::invalid_argument(
      "energy " + format_number(energy) + " is below the round-off of H2 on section " +
      std::string(section) + " (about " + format_number(roundoff) +
      "): the trace there is not resolved in double precision; raise the energy or move the "
      "section closer to the saddle");
}

void require_finite_at_energy(double value, std::string_view what, double energy) {
  if (std::isfinite(value)) return;
  throw std::invalid_argument("energy " + format_number(energy) + ": " + std::string(what) +
                              " is not a finite number (the energy is too large or too small "
                              "for the model's scale)");
}

namespace detail {

void throw_not_finite_at_energy(std::string_view what, Eigen::Index row, Eigen::Index column,
                                bool matrix, double energy) {
  std::string where(what);
  where += "[" + format_number(row) + "]";
  if (matrix) where += "[" + format_number(column) + "]";
  require_finite_at_energy(std::numeric_limits<double>::quiet_NaN(), where, energy);
  throw std::logic_error("throw_not_finite_at_energy: a NaN passed the check");
}

}  // namespace detail

}  // namespace escape
