#pragma once
// A boundary method chosen at run time, on a transit problem of any number of degrees of
// freedom: what the front ends (the `escape boundary` command, the Python module) call, so
// that none of them picks a kernel by the dimension. The problem decides the kernel: the
// paper's 2-DOF methods on a planar problem (rays in the reference ellipse's symmetric frame,
// the stable manifold continued as a closed curve from its parameterization), the N-DOF ones
// on any other (directions in the trace's principal frame, shooting).
//
//   BoundaryMethodOptions options;
//   options.rays = 64;
//   const TransitBoundary b = compute_boundary(problem, BoundaryMethod::kManifold, options);
//   const ReferenceTrace linear = reference_trace(problem);  // what b's radii are relative to

#include <optional>
#include <string>
#include <vector>

#include "escape/core/ellipse.hpp"
#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/progress.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {

// The options every method shares; each method reads those it has (BisectionOptions,
// ManifoldBoundaryOptions, ManifoldShootingOptions, the nonlinear ellipsoid's options) and
// keeps its own defaults for the rest.
struct BoundaryMethodOptions {
  // Rays (bisection, manifold), meridians (ellipsoid) or trace samples (linear); on a section
  // with more than 2 free coordinates the number of directions on the sphere.
  int rays = 128;
  double tolerance = 1e-10;  // bisection and manifold, in each method's units
  int threads = 0;           // 0: all hardware threads
  // Bisection: the time after which an orbit still in the neck is undecided; manifold and
  // ellipsoid: the limit of each backward flight. 0: each method's default.
  double time_limit = 0.0;
  // Bisection: the half width of the neck; 0: TransitProblem::neck's default.
  double neck_half_width = 0.0;
  // Manifold: where the flights start. Unset: the parameterization on a planar problem, the
  // refined quadratic graph (flights) on any other; the parameterization is planar-only.
  std::optional<StartSurface> start_surface;
  ProgressCallback progress;  // after each ray, direction or meridian

  bool IsValid(std::string* error) const;
};

// One boundary of `problem` by `method`. The linear method reports an empty trace as its
// result; the nonlinear ones throw std::invalid_argument when the trace is empty (no start
// point), for invalid options, for the parameterization start surface on a problem without
// a planar form, and as each method throws; std::runtime_error unless enough points were
// found for the result to be one (3 for a curve's polygons on a section with 2 free
// coordinates, 1 otherwise; require_found_points).
TransitBoundary compute_boundary(const TransitProblem& problem, BoundaryMethod method,
                                 const BoundaryMethodOptions& options = {});

// The linear trace the methods' directions and radii refer to, in every dimension, with
// `samples` points on it: a planar problem's trace ellipse (as an ellipsoid of its 2 free
// coordinates; the points and the fraction moving towards the saddle those of
// LinearTransitionBoundary::trace with `samples` points), any other problem's
// (2N-3)-ellipsoid (the points trace_points; the fraction over 256 points). Throws
// std::invalid_argument unless 3 <= samples <= kMaxSamplePoints.
struct ReferenceTrace {
  bool empty = true;
  std::string reason;        // why, when empty
  HyperEllipsoid ellipsoid;  // valid when !empty
  double toward_saddle_fraction = 0.0;
  std::vector<Eigen::VectorXd> points;  // in the free coordinates; none when empty
};

ReferenceTrace reference_trace(const TransitProblem& problem, int samples = 256);

// The same trace as an ellipse, for a section with 2 free coordinates (a 2-DOF problem): the
// reference of the rays. Throws std::invalid_argument with the trace's reason when it is
// empty, and for another number of free coordinates.
Ellipse2 reference_ellipse(const TransitProblem& problem);

// The frame of the methods' directions on `problem`: kSymmetric (rays at angles, u = (cos,
// sin)) on a planar problem, kPrincipal (sphere_directions in the trace's principal axes) on
// any other.
DirectionFrame direction_frame(const TransitProblem& problem);

}  // namespace escape
