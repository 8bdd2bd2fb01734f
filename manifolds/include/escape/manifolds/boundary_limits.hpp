#pragma once
// The limits every transit-boundary method shares (bisection, the stable manifold, the
// nonlinear ellipsoid; 2 and N degrees of freedom), so that the library, the CLI and Python
// refuse the same inputs by one rule, each front end naming its own option:
//   - the tolerance is relative to the linear trace's size: it must be small against it
//     (below kMaxBoundaryTolerance, where a point may already be off by a per cent of the
//     trace) and above the round-off of the states (kMinBoundaryTolerance);
//   - one call computes at most kMaxBoundaryPoints points (rays, meridians, directions), so
//     that a mistyped count is refused before memory is allocated for it.

#include <string>
#include <string_view>

#include "escape/core/linear_geometry_inputs.hpp"  // kMaxSamplePoints

namespace escape {

inline constexpr double kMinBoundaryTolerance = 1e-14;
inline constexpr double kMaxBoundaryTolerance = 1e-2;
inline constexpr int kMaxBoundaryPoints = kMaxSamplePoints;  // as many as a sampled trace

// Empty when kMinBoundaryTolerance <= tolerance < kMaxBoundaryTolerance; otherwise why not,
// naming `name` (the option as the caller knows it: "--tol", "tolerance") and the value.
std::string boundary_tolerance_error(double tolerance, std::string_view name);

// Empty when minimum <= points <= kMaxBoundaryPoints; otherwise why not, naming `name`.
std::string boundary_points_error(long long points, int minimum, std::string_view name);

}  // namespace escape
