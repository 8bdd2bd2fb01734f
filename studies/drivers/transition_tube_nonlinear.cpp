// Study: the nonlinear transition tube of the ball on a rotating surface, beside the linear
// one (Zhong & Ross, figure "R: transition tube" (section 4.1.4), and the paper's closing
// remark that the nonlinear boundary is the stable manifold of the periodic orbit).
//
// Problem. Without damping the transit orbits of energy h through the neck of the saddle are
// bounded by the stable tube W^s of the Lyapunov periodic orbit of energy h; in the linear
// system this is the cylinder {q1 = 0, H2 = h} of the figure "R: transition tube". The
// Lyapunov orbit is found by differential correction from the linear periodic orbit and
// continued in energy (escape/manifolds/lyapunov_orbit.hpp); its stable tube is the stable
// eigenvector of the monodromy, globalized along the orbit and integrated backward to the
// section Sigma: x = section_x (escape/manifolds/stable_tube.hpp). The study checks the
// tube's trace against bisection (transit / non-transit) on rays of the same section at the
// same energy (full H), and records the Hausdorff distances in meta.json.
//
// Parameters (same as study_transition_tube_rotating): omega = 1, I = 1.4, h = 0.01,
// section_x = -0.02, box_x = 0.03; the family runs from family_h_min to family_h_max.
//
// Output (directory = first argument, default out/transition_tube_nonlinear_rotating):
//   family.csv          energy, period, stability_index, lambda_u, periodicity_residual
//   orbits.csv          curve, state columns: the Lyapunov orbit (0) and the linear
//                       periodic orbit S^1_h (1)
//   traces.csv          curve, state columns: the stable tube's trace on Sigma (0), the
//                       linear trace (1), bisection points (2)
//   trace_deviation.csv angle, radius_minus_one: the tube's trace in the linear trace's
//                       normalized coordinates (where the linear trace is the unit circle)
//   tube_lines.csv      line, state columns: tube orbits from Sigma to the Lyapunov orbit
//   linear_surface.csv  i, j, state columns: the linear tube on a grid
//   meta.json           parameters, orbit, comparison, timings
//
// Usage: study_transition_tube_nonlinear_rotating [OUTPUT_DIR] [NAME=VALUE ...]

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/centre_mode_family.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/lyapunov_orbit.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/stable_tube.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

const std::string kStudy = "transition_tube_nonlinear_rotating";
constexpr double kPi = std::numbers::pi;

std::vector<double> state_row(const BallCase& ball, const State& z, double index) {
  std::vector<double> row = {index};
  for (double v : state_values(ball, z)) row.push_back(v);
  return row;
}

std::vector<std::string> header(const std::string& first) {
  std::vector<std::string> h = {first};
  for (auto& c : state_columns()) h.push_back(c);
  return h;
}

// The orbit z(t), t in [0, T], sampled at `count` times.
std::vector<State> sample_periodic(const DynamicalSystem& system, const LyapunovOrbit& orbit,
                                   int count) {
  FlowOptions options;
  for (int k = 1; k <= count; ++k) options.output_times.push_back(orbit.period * k / count);
  const FlowResult r = integrate(system, orbit.initial_state, 0.0, orbit.period, {}, options);
  if (!r.ok()) throw std::runtime_error("sampling the Lyapunov orbit failed: " + r.message);
  std::vector<State> out = {State(orbit.initial_state)};
  for (const auto& s : r.samples) out.push_back(State(s.z));
  return out;
}

// The tube's crossings in the plane of the section's two free coordinates.
Curve planar_curve(const StableTubeTrace& trace) {
  Curve out;
  for (const Eigen::VectorXd& point : trace.curve()) out.emplace_back(point);
  return out;
}

nlohmann::json orbit_json(const LyapunovOrbit& o) {
  nlohmann::json m = nlohmann::json::array();
  for (const auto& z : o.multipliers) m.push_back({z.real(), z.imag()});
  return {{"energy", o.energy},
          {"period", o.period},
          {"multipliers", m},
          {"stability_index", o.stability_index},
          {"initial_state", to_json(State(o.initial_state))},
          {"periodicity_residual", o.periodicity_residual},
          {"summary", o.summary.BriefReport()}};
}

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  const double h = args["h"];
  const BallCase ball = make_ball_case("conservative", args["omega"], 0.0, h, args["I"]);
  // The ball's fixed-size system (make_system builds it for a 2-DOF model) and its saddle.
  const std::shared_ptr<const DynamicalSystem> system = make_system(BallOnSurface(ball.parameters));
  const Saddle saddle = analyze_saddle(*system, Eigen::VectorXd::Zero(kStateDimension));
  const SectionPlane plane = make_section(0, args["section_x"], {"x", "y", "px", "py"});
  auto& meta = out.meta();
  meta["description"] =
      "nonlinear transition tube (stable tube of the Lyapunov orbit) beside the linear tube";
  meta["arguments"] = args.values;
  meta["case"] = describe(ball);
  meta["section"] = {{"spec", plane.spec}, {"x", plane.displacement}};

  // The Lyapunov family (the family of the saddle's one centre mode, on the N-DOF stack) and
  // the orbit of energy h.
  const auto t_family = std::chrono::steady_clock::now();
  const double h_min = args["family_h_min"], h_max = args["family_h_max"];
  const int family_orbits = static_cast<int>(args["family_orbits"]);
  CentreModeFamilyOptions family_options;
  for (int k = 0; k < family_orbits; ++k) {
    family_options.continuation.report_parameters.push_back(
        k + 1 == family_orbits ? h_max : h_min + (h_max - h_min) * k / (family_orbits - 1));
  }
  const CentreModeFamily family =
      centre_mode_family(*system, saddle, 1, h_min, h_max, family_options);
  if (!family.complete || static_cast<int>(family.family.reported.size()) != family_orbits) {
    throw std::runtime_error("Lyapunov family incomplete: " + family.message);
  }
  auto family_csv = out.csv(
      "family.csv", {"energy", "period", "stability_index", "lambda_u", "periodicity_residual"});
  for (std::size_t i = 0; i < family.family.reported.size(); ++i) {
    const FloquetMultipliers& m = family.reported_multipliers[i];
    family_csv.row({family.family.reported[i].parameter, family.family.reported[i].period,
                    0.5 * m.traces.front(), m.pairs.front().first.real(),
                    family.reported_periodicity[i].residual});
  }
  meta["family"] = {
      {"orbits", family.family.reported.size()},
      {"message", family.message},
      {"continuation_steps", family.family.summary.steps},
      {"linear_period", 2 * kPi / saddle.normal_form.omegas.front()},
      {"seconds",
       std::chrono::duration<double>(std::chrono::steady_clock::now() - t_family).count()}};
  const LyapunovOrbit orbit = lyapunov_orbit(*system, saddle, h);
  if (!orbit.summary.converged()) {
    throw std::runtime_error("Lyapunov orbit: " + orbit.summary.BriefReport());
  }
  meta["orbit"] = orbit_json(orbit);
  const State z_star(saddle.state());
  {
    auto csv = out.csv("orbits.csv", header("curve"));
    for (const State& z : sample_periodic(*system, orbit, 360))
      csv.row(state_row(ball, z - z_star, 0));
    for (const State& dz : focus_asymptotic_circle(ball, 360)) csv.row(state_row(ball, dz, 1));
  }

  // The stable tube: its trace on Sigma, and tube orbits for the 3-D picture.
  const auto t_tube = std::chrono::steady_clock::now();
  StableTubeOptions tube_options;
  tube_options.orbit_points = static_cast<int>(args["tube_points"]);
  const StableTube tube(*system, saddle, orbit, tube_options);
  const SectionChoice section{plane.coordinate, plane.displacement};
  const StableTubeTrace trace = tube.trace(section);
  if (trace.summary.points_ok != trace.summary.points) {
    throw std::runtime_error("stable tube: " + trace.summary.BriefReport());
  }
  const double tube_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_tube).count();
  const TwoDofSectionTrace linear = ball.boundary().trace(plane, 361);

  // Bisection on rays of the same section (full H = h): the check of the tube.
  const int rays = static_cast<int>(args["check_rays"]);
  BisectionOptions bisection_options;
  bisection_options.rays = rays;
  bisection_options.tolerance = 1e-10;
  bisection_options.neck.half_width = 0.2;
  const TransitBoundary bisection = bisection_boundary(
      TransitProblem(system, saddle, plane, h, EnergyMode::kFull), bisection_options);
  const StableTubeTrace on_rays = tube.trace_on_rays(section, linear.ellipse, rays);
  const Curve tube_on_rays = planar_curve(on_rays), tube_trace = planar_curve(trace);
  double pointwise = 0.0;
  {
    const Curve a = normalize(tube_on_rays, linear.ellipse);
    const Curve b = normalize(bisection.curve(), linear.ellipse);
    if (a.size() != b.size()) throw std::runtime_error("tube and bisection: ray counts differ");
    for (std::size_t i = 0; i < a.size(); ++i)
      pointwise = std::max(pointwise, (a[i] - b[i]).norm());
  }
  const BoundaryComparison tube_vs_bisection =
      compare_boundaries(tube_on_rays, bisection.curve(), linear.ellipse);
  const BoundaryComparison tube_vs_linear =
      compare_boundaries(tube_trace, linear.points, linear.ellipse);
  meta["comparison"] = {
      {"rays", rays},
      {"tube_vs_bisection_relative_hausdorff", tube_vs_bisection.relative_hausdorff},
      {"tube_vs_bisection_max_pointwise", pointwise},
      {"tube_vs_linear_relative_hausdorff", tube_vs_linear.relative_hausdorff},
      {"tube_area_over_linear", tube_vs_linear.area_first / tube_vs_linear.area_second},
      {"bisection", bisection.message},
      {"tube_on_rays", on_rays.summary.BriefReport()}};
  meta["tube"] = {{"displacement", tube_options.displacement},
                  {"orbit_points", tube_options.orbit_points},
                  {"stable_multiplier", tube.stable_multiplier()},
                  {"trace", trace.summary.BriefReport()},
                  {"seconds", tube_seconds}};
  {
    auto csv = out.csv("traces.csv", header("curve"));
    for (const auto& p : trace.points) csv.row(state_row(ball, p.crossing - z_star, 0));
    for (const State& dz : linear.states) csv.row(state_row(ball, dz, 1));
    for (const auto& r : bisection.points) csv.row(state_row(ball, r.state - z_star, 2));
  }
  meta["traces"] = {"stable_tube", "linear", "bisection"};
  {
    // The tube's trace in the linear trace's normalized coordinates (the unit circle there).
    auto csv = out.csv("trace_deviation.csv", {"angle", "radius_minus_one"});
    for (const auto& w : normalize(tube_trace, linear.ellipse)) {
      csv.row({std::atan2(w[1], w[0]), w.norm() - 1.0});
    }
  }
  meta["curves"] = {"lyapunov_orbit", "linear_periodic_orbit"};

  // Tube orbits: from the crossing of Sigma forward until they come within `near` of the
  // Lyapunov orbit (after that they wind onto it).
  const std::vector<State> po = sample_periodic(*system, orbit, 720);
  const double near = args["near_orbit"];
  auto lines = out.csv("tube_lines.csv", header("line"));
  const int line_count = static_cast<int>(args["tube_lines"]);
  const int stride = std::max(1, tube_options.orbit_points / line_count);
  int line = 0;
  for (int k = 0; k < tube_options.orbit_points; k += stride, ++line) {
    const TubePoint& p = trace.points[static_cast<std::size_t>(k)];
    FlowOptions flow;
    const int samples = 300;
    for (int s = 1; s < samples; ++s) flow.output_times.push_back(p.flight_time * s / samples);
    const FlowResult r = integrate(*system, p.crossing, 0.0, p.flight_time, {}, flow);
    if (!r.ok()) throw std::runtime_error("tube orbit: " + r.message);
    std::vector<State> path = {State(p.crossing)};
    for (const auto& sample : r.samples) path.push_back(State(sample.z));
    path.push_back(State(r.z_final));
    for (const State& zs : path) {
      double d = INFINITY;
      for (const State& z : po) d = std::min(d, (zs - z).head<2>().norm());
      lines.row(state_row(ball, zs - z_star, line));
      if (d < near) break;
    }
  }
  meta["tube_lines"] = {{"lines", line}, {"stop_within_m", near}};

  // The linear tube on a grid (as study_transition_tube_rotating).
  const LinearTransitionBoundary boundary = ball.boundary();
  const int na = 31, nb = 61;
  std::vector<std::string> grid_header = {"i", "j"};
  for (auto& c : state_columns()) grid_header.push_back(c);
  auto surface = out.csv("linear_surface.csv", grid_header);
  const double X = args["box_x"];
  const double p1_max = X / std::abs(ball.normal_form.C(0, 2));
  for (int i = 0; i < na; ++i) {
    const double a = -p1_max + 2.0 * p1_max * i / (na - 1);
    for (int j = 0; j < nb; ++j) {
      const double b = 2.0 * kPi * j / (nb - 1);
      std::vector<double> row = {static_cast<double>(i), static_cast<double>(j)};
      for (double v : state_values(ball, boundary.surface_point(a, b))) row.push_back(v);
      surface.row(row);
    }
  }
  meta["box_x"] = X;
  out.write_meta();
  std::cout << kStudy << ": tube vs bisection relative Hausdorff "
            << tube_vs_bisection.relative_hausdorff << " (" << rays << " rays), tube vs linear "
            << tube_vs_linear.relative_hausdorff << "; wrote " << args.directory.string() << " in "
            << out.elapsed_seconds() << " s\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::map<std::string, double> defaults = {{"h", 0.01},
                                                  {"omega", 1.0},
                                                  {"I", 1.4},
                                                  {"section_x", -0.02},
                                                  {"box_x", 0.03},
                                                  {"family_h_min", 1e-4},
                                                  {"family_h_max", 0.03},
                                                  {"family_orbits", 30},
                                                  {"tube_points", 128},
                                                  {"tube_lines", 32},
                                                  {"check_rays", 16},
                                                  {"near_orbit", 2e-4}};
  return run_driver(argc, argv, kStudy,
                    "The nonlinear transition tube (stable tube of the Lyapunov orbit of energy "
                    "h) of the ball\non the rotating surface beside the linear tube, with the "
                    "Lyapunov family (period vs h).",
                    defaults, run);
}
