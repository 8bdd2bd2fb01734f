#include "escape/manifolds/boundary_limits.hpp"

#include "escape/core/format.hpp"

namespace escape {

std::string boundary_tolerance_error(double tolerance, std::string_view name) {
  if (tolerance >= kMinBoundaryTolerance && tolerance < kMaxBoundaryTolerance) return {};
  return std::string(name) + " " + format_number(tolerance) +
         " is not a usable boundary tolerance: it is relative to the linear trace's size and "
         "must be in [" +
         format_number(kMinBoundaryTolerance) + ", " + format_number(kMaxBoundaryTolerance) +
         ") (small against the trace, above the round-off of the states)";
}

std::string boundary_points_error(long long points, int minimum, std::string_view name) {
  if (points >= minimum && points <= kMaxBoundaryPoints) return {};
  if (points < minimum) {
    return std::string(name) + " must be >= " + format_number(minimum) + ", got " +
           format_number(points);
  }
  return std::string(name) + " " + format_number(points) + " is above the maximum " +
         format_number(kMaxBoundaryPoints) + " points of one boundary";
}

}  // namespace escape
