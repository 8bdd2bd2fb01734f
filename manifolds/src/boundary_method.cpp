#include "escape/manifolds/boundary_method.hpp"

#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/linear_geometry_inputs.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"
#include "planar_transit.hpp"

namespace escape {

bool BoundaryMethodOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(time_limit >= 0.0) || !std::isfinite(time_limit)) {
    return fail("time_limit must be a finite number >= 0 (0: the method's default), got " +
                format_number(time_limit));
  }
  if (!(neck_half_width >= 0.0) || !std::isfinite(neck_half_width)) {
    return fail("neck_half_width must be a finite number >= 0 (0: the problem's default), got " +
                format_number(neck_half_width));
  }
  return true;
}

namespace {

TransitBoundary bisection(const TransitProblem& problem, const BoundaryMethodOptions& o) {
  BisectionOptions options;
  options.rays = o.rays;
  options.tolerance = o.tolerance;
  options.threads = o.threads;
  options.neck.time_limit = o.time_limit;
  options.neck.half_width = o.neck_half_width;
  options.progress = o.progress;
  return bisection_boundary(problem, options);
}

TransitBoundary manifold(const TransitProblem& problem, const BoundaryMethodOptions& o) {
  if (detail::planar_form(problem)) {
    ManifoldBoundaryOptions options;
    options.points = o.rays;
    options.tolerance = o.tolerance;
    options.time_limit = o.time_limit;
    options.threads = o.threads;
    if (o.start_surface) options.start_surface = *o.start_surface;
    options.progress = o.progress;
    return stable_manifold_boundary(problem, options);
  }
  if (o.start_surface == StartSurface::kParameterization) {
    throw std::invalid_argument(
        "compute_boundary: the parameterization start surface needs a 2-DOF problem on a "
        "section plane; this one has " +
        format_number(problem.degrees_of_freedom()) +
        " degrees of freedom (the N-DOF manifold method flies from the refined quadratic "
        "graph: StartSurface::kQuadraticGraph)");
  }
  ManifoldShootingOptions options;
  options.rays = o.rays;
  options.tolerance = o.tolerance;
  options.threads = o.threads;
  options.time_limit = o.time_limit;
  options.progress = o.progress;
  return stable_manifold_boundary(problem, options);
}

TransitBoundary ellipsoid(const TransitProblem& problem, const BoundaryMethodOptions& o) {
  if (detail::planar_form(problem)) {  // its meridians report no progress
    TwoDofNonlinearEllipsoidOptions options;
    options.time_limit = o.time_limit;
    options.threads = o.threads;
    return nonlinear_ellipsoid_boundary(problem, o.rays, options);
  }
  NonlinearEllipsoidOptions options;
  options.threads = o.threads;
  options.time_limit = o.time_limit;
  options.progress = o.progress;
  return nonlinear_ellipsoid_boundary(problem, o.rays, options);
}

}  // namespace

TransitBoundary compute_boundary(const TransitProblem& problem, BoundaryMethod method,
                                 const BoundaryMethodOptions& options) {
  if (std::string error; !options.IsValid(&error)) {
    throw std::invalid_argument("compute_boundary: " + error);
  }
  if (method == BoundaryMethod::kLinear) return linear_boundary(problem, options.rays);
  if (!problem.reaches_section()) {
    throw std::invalid_argument(to_string(method) +
                                " needs a transit start point, but the linear trace is empty (" +
                                reference_trace(problem).reason + ")");
  }
  TransitBoundary b;
  switch (method) {
    case BoundaryMethod::kBisection:
      b = bisection(problem, options);
      break;
    case BoundaryMethod::kManifold:
      b = manifold(problem, options);
      break;
    case BoundaryMethod::kEllipsoid:
      b = ellipsoid(problem, options);
      break;
    case BoundaryMethod::kLinear:
      break;
  }
  // A curve (2 free coordinates) needs 3 points for its polygons.
  require_found_points(b, problem.degrees_of_freedom() == 2 ? 3 : 1);
  return b;
}

ReferenceTrace reference_trace(const TransitProblem& problem, int samples) {
  require_sample_count(samples, "reference_trace: samples");
  ReferenceTrace out;
  if (const PlanarTransit* planar = detail::planar_form(problem)) {
    const TwoDofSectionTrace trace = planar->linear_trace(samples);
    out.empty = trace.empty;
    out.reason = trace.reason;
    out.toward_saddle_fraction = trace.toward_saddle_fraction;
    if (trace.empty) return out;
    out.ellipsoid = hyper_ellipsoid_of(trace.ellipse);
    out.points.assign(trace.points.begin(), trace.points.end());
    return out;
  }
  const SectionTrace& trace = problem.linear_trace();
  out.empty = trace.empty;
  out.reason = trace.reason;
  out.ellipsoid = trace.ellipsoid;
  out.toward_saddle_fraction = trace.toward_saddle_fraction;
  out.points = trace_points(trace, samples);
  return out;
}

Ellipse2 reference_ellipse(const TransitProblem& problem) {
  if (const PlanarTransit* planar = detail::planar_form(problem)) return planar->reference();
  const SectionTrace& trace = problem.linear_trace();
  if (trace.empty) {
    throw std::invalid_argument("the linear trace on the section is empty (" + trace.reason + ")");
  }
  return ellipse_of(trace.ellipsoid);
}

DirectionFrame direction_frame(const TransitProblem& problem) {
  return detail::planar_form(problem) ? DirectionFrame::kSymmetric : DirectionFrame::kPrincipal;
}

}  // namespace escape
