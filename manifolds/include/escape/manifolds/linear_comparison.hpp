#pragma once
// How far a nonlinear boundary (any method, any N) is from the linear trace, over the points
// that were found (the linear point of each is the trace's point of its direction):
//   radial error: |x_nonlinear - x_linear| along each ray = |r - 1| |E u| (free coordinates),
//     and relative |r - 1| (the linear trace is r = 1): max and rms;
//   Hausdorff distance between the two point sets (the nonlinear points, and the linear
//     trace's points in the same directions), by all pairs;
//   volumes: the nonlinear solid from its radial function. In the normalized coordinates
//     w = E^-1 (x - c) its volume is (1/n) int_{S^(n-1)} r(u)^n dsigma = |B^n| mean_u r(u)^n
//     (the mean over the quasi-uniform directions estimating the sphere average) and E
//     multiplies volumes by det E, so V = V_linear mean_u r(u)^n, against the linear
//     ellipsoid's V_linear (r = 1). E maps the boundary's normalized coordinates to the free
//     ones (its frame; det E is the same for both). The mean assumes quasi-uniform directions, as
//     the rays have; the 2-DOF ellipsoid method's meridians are not, so its volume_nonlinear is
//     rougher (the 2-DOF polygon areas of boundary_comparison.hpp are exact for any spacing).

#include <nlohmann/json.hpp>

#include "escape/manifolds/transit_boundary.hpp"

namespace escape {

struct LinearComparison {
  int points = 0;  // rays compared (ok)
  double max_radial_error = 0.0;
  double rms_radial_error = 0.0;
  double max_relative_error = 0.0;
  double rms_relative_error = 0.0;
  double hausdorff = 0.0;
  double volume_nonlinear = 0.0;
  double volume_linear = 0.0;
  double volume_ratio = 0.0;  // volume_nonlinear / volume_linear
};

// Throws std::invalid_argument when no ray succeeded.
LinearComparison compare_with_linear(const TransitBoundary& boundary);

// The fields above under their own names, in this order (the command-line tool's JSON and
// the studies' meta.json).
nlohmann::ordered_json comparison_to_json(const LinearComparison& comparison);

}  // namespace escape
