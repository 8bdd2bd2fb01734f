// The JSON of a transit boundary, the same keys in every dimension (boundary_json.hpp).

#include "escape/cli/boundary_json.hpp"

#include <utility>

#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"

namespace escape::cli {
namespace {

// The method's own numbers: the 2-DOF stable-manifold method's start, trace, refinement
// and parameterization (stable_manifold_boundary.hpp).
Json json_manifold(const ManifoldBoundarySummary& s) {
  return Json{
      {"shots", s.integrations},
      {"newton_iterations", s.newton_iterations},
      {"closed", s.closed},
      {"forward_time", s.forward_time},
      {"start", Json{{"azimuth", s.start_azimuth},
                     {"scale", s.start_scale},
                     {"linear_azimuth", s.linear_azimuth},
                     {"shots", s.start_iterations},
                     {"azimuths_tried", s.start_attempts}}},
      {"trace",
       Json{{"steps", s.trace_steps}, {"rejected", s.trace_rejected}, {"stop", s.trace_message}}},
      {"refinement", Json{{"refined", s.refined},
                          {"forward_flights", s.refinement_integrations},
                          {"max_correction", s.max_refinement}}},
      {"parameterization", s.parameterization_order == 0 && s.parameterization_message.empty()
                               ? Json(nullptr)
                               : Json{{"order", s.parameterization_order},
                                      {"build_time", s.parameterization_seconds},
                                      {"points_on_it", s.chart_points},
                                      {"newton_iterations", s.chart_newton_iterations},
                                      {"error_estimate", s.chart_error},
                                      {"flights_start_on_it", s.start_on_parameterization},
                                      {"message", s.parameterization_message}}},
  };
}

// The N-DOF stable-manifold method's continuation over the directions
// (stable_manifold_shooting.hpp).
Json json_manifold(const ManifoldShootingDetails& d) {
  const ManifoldShootingSummary& m = d.summary;
  return Json{{"shots", m.shots},
              {"newton_iterations", m.newton_iterations},
              {"midpoints", m.halvings},
              {"forward_time", m.forward_time},
              {"time_limit", d.time_limit},
              {"min_flight_time", m.min_flight_time},
              {"start", Json{{"rho", m.start_scale},
                             {"shots", m.start_shots},
                             {"flight_time", m.start_flight_time}}},
              {"refinement", Json{{"refined_rays", m.refined_rays},
                                  {"forward_flights", m.refinement_integrations},
                                  {"max_correction", m.max_refinement}}},
              {"pieces", m.chunks}};
}

}  // namespace

// The linear trace's ellipsoid, with `empty` (and `reason` when empty; then the ellipsoid's
// fields are null), the same keys in every dimension.
Json json_ellipsoid(const HyperEllipsoid& ellipsoid) {
  Json axes = Json::array();
  for (Eigen::Index k = 0; k < ellipsoid.axes.cols(); ++k) {
    axes.push_back(json_matrix(Eigen::VectorXd(ellipsoid.axes.col(k))));
  }
  return Json{{"center", json_matrix(ellipsoid.center)},
              {"semi_axes", json_matrix(ellipsoid.semi_axes)},
              {"axes", std::move(axes)},
              {"volume", ellipsoid.volume()}};
}

Json json_linear_trace(const ReferenceTrace& trace) {
  Json out = Json{{"empty", trace.empty}};
  if (trace.empty) {
    out["reason"] = trace.reason;
    for (const char* key : {"center", "semi_axes", "axes", "volume", "toward_saddle_fraction"}) {
      out[key] = nullptr;
    }
    return out;
  }
  out.update(json_ellipsoid(trace.ellipsoid));
  out["toward_saddle_fraction"] = trace.toward_saddle_fraction;
  return out;
}

// The summary: the same keys for every method and dimension (the method's own numbers are in
// its object: neck, manifold or ellipsoid). `rays` as asked for.
Json json_boundary_summary(const TransitBoundary& b) {
  const BoundarySummary& s = b.summary;
  const bool linear = b.method == BoundaryMethod::kLinear;
  const bool tolerance =
      b.method == BoundaryMethod::kBisection || b.method == BoundaryMethod::kManifold;
  return Json{
      {"rays", s.rays},
      {"rays_ok", b.points_ok()},
      {"rays_failed", linear ? 0 : s.rays_failed},
      {"integrations", s.integrations},
      {"undecided", s.undecided},
      {"retries", s.retries},
      {"wall_time", s.wall_seconds},
      {"cpu_time", s.cpu_seconds},
      {"threads", s.threads},
      {"tolerance", tolerance ? Json(s.tolerance) : Json(nullptr)},
      {"stop", to_string(b.stop)},
  };
}

// A point found: the same object in every dimension.
Json json_boundary_point(const BoundaryPoint& p) {
  return Json{{"direction", json_matrix(p.direction)},
              {"radius", p.radius},
              {"point", json_matrix(p.point)},
              {"state", json_matrix(p.state)}};
}

// The points found (the ellipsoid's by their angle: its meridians are not rays), the summary,
// the method's object (neck, manifold or ellipsoid) and the failed rays, each with its
// direction and reason: the same keys in every dimension.
void add_boundary_points(const TransitBoundary& b, Json* out) {
  Json& o = *out;
  if (b.bisection) {
    o["neck"] =
        Json{{"half_width", b.bisection->neck_half_width}, {"time_limit", b.bisection->time_limit}};
  }
  Json points = Json::array(), failed = Json::array();
  if (b.method == BoundaryMethod::kEllipsoid) {
    for (const BoundaryPoint* p : b.ordered_points()) points.push_back(json_boundary_point(*p));
  } else {
    for (const BoundaryPoint& p : b.points) {
      if (p.ok) points.push_back(json_boundary_point(p));
    }
  }
  for (const BoundaryPoint& p : b.points) {
    if (!p.ok) {
      failed.push_back(Json{{"direction", json_matrix(p.direction)}, {"reason", p.failure}});
    }
  }
  o["points"] = std::move(points);
  o["summary"] = json_boundary_summary(b);
  if (b.manifold) o["manifold"] = json_manifold(b.manifold->summary);
  if (b.manifold_shooting) o["manifold"] = json_manifold(*b.manifold_shooting);
  if (b.ellipsoid) {
    const EllipsoidTraceSummary& s = b.ellipsoid->summary;
    o["ellipsoid"] = Json{{"closed", s.closed},
                          {"max_section_residual", s.max_section_residual},
                          {"max_energy_residual", s.max_energy_residual},
                          {"toward_saddle_fraction", s.toward_saddle_fraction}};
  }
  o["failed_rays"] = std::move(failed);
}

}  // namespace escape::cli
