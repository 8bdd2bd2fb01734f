#pragma once
// The inputs of the linear transition geometry (transition_boundary.hpp in 2 DOF,
// linear_section_trace.hpp in N DOF) and what they allow, checked where the geometry is
// computed so that every front end (the CLI, the Python module, a study) gets the same
// answer:
//   - the energy h above the saddle: a finite number > 0;
//   - a count of points sampled on a curve or surface: 3 .. kMaxSamplePoints;
//   - what follows from h: lengths scale like sqrt(h), areas and volumes like h^(n/2),
//     shapes like 1 / h, so an h far from the model's scale overflows a double (1e308) or
//     turns a shape infinite (1e-320). A result with a number that is not finite is refused,
//     naming h, instead of returned with inf or NaN in it.
// Each check names the value as the caller's user typed it (`name`: "--energy" for the CLI,
// "energy" by default, which is also the Python keyword).

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string_view>

namespace escape {

// The most points a sampled curve or surface may have (points, not rays of a nonlinear
// method): enough for any picture, small enough to fit in memory as states and text.
inline constexpr int kMaxSamplePoints = 1'000'000;

// Throws std::invalid_argument "NAME must be a finite number > 0 (the energy above the
// saddle), got X" unless h is finite and > 0.
void require_energy_above_saddle(double energy, std::string_view name = "energy");

// Throws std::invalid_argument "NAME must be >= 3, got N" or "NAME must be <= 1000000, got N"
// unless 3 <= count <= kMaxSamplePoints.
void require_sample_count(int count, std::string_view name = "points");

// The round-off of H2(d) = d^T S d / 2 at a displacement d: a multiple of eps |d|^T |S| |d|
// (the absolute values entrywise), the size below which an energy cannot be told from zero
// at the section d lies on.
template <class Matrix, class Vector>
double quadratic_energy_roundoff(const Matrix& hessian, const Vector& d) {
  return 1e2 * std::numeric_limits<double>::epsilon() *
         d.cwiseAbs().dot(hessian.cwiseAbs() * d.cwiseAbs());
}

// Throws std::invalid_argument "energy X is below the round-off of H2 on section SPEC ..."
// when the answer on the section would be the round-off's, not h's: h is not above the
// round-off, and the section is not clearly missed (`least`, the least H2 on the section's
// part of the boundary's hyperplane, is not above h by more than the round-off). A tube's
// trace at such an h would come out empty or of the wrong size.
void require_energy_resolved(double energy, double least, double roundoff,
                             std::string_view section);

// Throws std::invalid_argument "energy X: WHAT is not a finite number (the energy is too
// large or too small for the model's scale)" when `value` is inf or NaN; `what` names the
// quantity of the result, e.g. "the trace's area".
void require_finite_at_energy(double value, std::string_view what, double energy);

// The same for every coefficient of a vector or matrix; `what` is followed by the index of
// the first one that is not finite, e.g. "the trace's semi_axes[0]" ("[row][column]" for a
// matrix).
namespace detail {
// Throws require_finite_at_energy's message for the coefficient (row, column) of `what`.
[[noreturn]] void throw_not_finite_at_energy(std::string_view what, Eigen::Index row,
                                             Eigen::Index column, bool matrix, double energy);
}  // namespace detail

template <class Derived>
void require_finite_at_energy(const Eigen::DenseBase<Derived>& values, std::string_view what,
                              double energy) {
  for (Eigen::Index c = 0; c < values.cols(); ++c) {
    for (Eigen::Index r = 0; r < values.rows(); ++r) {
      if (!std::isfinite(values.derived().coeff(r, c))) {
        detail::throw_not_finite_at_energy(what, r, c, values.cols() != 1, energy);
      }
    }
  }
}

}  // namespace escape
