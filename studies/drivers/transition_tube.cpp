// Study: the transition tube (conservative) and the transition ellipsoid (dissipative) with
// their traces on a Poincare section (Zhong & Ross, figures "B: tube figure" and "B:
// ellipsoid figure" (section 3.1.4), "R: transition tube" and "R: transition ellipsoid"
// (section 4.1.4)).
//
// Problem. The initial conditions of energy h that are asymptotic to the saddle form the
// boundary of the transit orbits,
//   {l . dz = 0} cap {H2 = h},  l = q1 (tube, conservative) or l = n (ellipsoid, damped),
// drawn in the projection (qbar1, qbar2, pbar2) = (x, y, p_y / I). The critical surface
// {q1 = p1} cuts it along a closed curve (the periodic orbit S^1_h for the tube and the
// stationary ellipsoid); the part on the left (q1 < p1) holds the initial conditions of
// orbits transiting to the right. On the section Sigma: x = x_s (free coordinates
// (y, p_y), p_x closed by the energy, towards the saddle) the boundary traces an ellipse:
// inside transit, outside non-transit, on it asymptotic. Example orbits start on Sigma
// (dots of the left panel): in the conservative case a transit (T) orbit whose initial
// condition lies between the conservative and the dissipative traces, a non-transit (NT)
// orbit outside and an asymptotic (A) one on the trace; in the dissipative case a transit
// orbit at the centre of the damped trace, the conservative figure's transit initial
// condition, which with damping does not transit (NT), and a saddle-type asymptotic (SA)
// one on the damped trace, plus a focus-type asymptotic orbit (FA, k1 = k2 = 0, not on
// Sigma). Every label is checked with escape::LinearClassifier; the shared initial
// condition is checked in both systems and recorded in meta.json.
//
//   study_transition_tube_stationary (omega = 0) and study_transition_tube_rotating
//   (omega = 1), each with the cases conservative (tube) and dissipative (ellipsoid).
//
// Output (directory = first argument, default out/<study>), per case <case>:
//   <case>_orbits.csv   orbit, t, x, y, px, py, pbar1, pbar2, q1, q2, p1, p2, energy
//   <case>_traces.csv   curve, state columns: this case's trace on Sigma (0) and, for the
//                       dissipative case, the conservative trace (1)
//   <case>_surface.csv  i, j, side (q1 - p1: < 0 left part), state columns: the tube /
//                       ellipsoid on a grid
//   <case>_critical.csv curve, state columns: {q1 = p1} cut with the boundary
//   meta.json           parameters, h, section, traces (centre, axes, area), dots, checks
//
// Usage: study_transition_tube_{stationary,rotating} [OUTPUT_DIR] [NAME=VALUE ...]

#include <Eigen/SVD>
#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/section.hpp"
#include "linear_ball.hpp"

#ifndef ESCAPE_STUDY_ROTATING
#error "compile with ESCAPE_STUDY_ROTATING=0 (stationary) or 1 (rotating)"
#endif

namespace {

using namespace escape;
using namespace escape::studies;

constexpr bool kRotating = ESCAPE_STUDY_ROTATING != 0;
constexpr double kPi = std::numbers::pi;
const std::string kStudy = kRotating ? "transition_tube_rotating" : "transition_tube_stationary";
constexpr int kTracePoints = 361;  // per trace on the section
constexpr int kCurvePoints = 240;  // per critical / focus-type curve

// {l . dz = 0, (q1 - p1)(dz) = 0, H2 = h}: the boundary's cut by the critical surface.
std::vector<State> critical_curve(const BallCase& ball, const State& l, int points) {
  Eigen::Matrix<double, 2, 4> F;
  F.row(0) = l.transpose();
  const State e(1.0, 0.0, -1.0, 0.0);
  F.row(1) = (ball.normal_form.C_inverse.transpose() * e).transpose();
  Eigen::JacobiSVD<Eigen::Matrix<double, 2, 4>> svd(F, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 4, 2> basis = svd.matrixV().rightCols<2>();
  std::vector<State> curve;
  for (int k = 0; k <= points; ++k) {
    const double t = 2.0 * kPi * k / points;
    const State d = basis * Eigen::Vector2d(std::cos(t), std::sin(t));
    curve.push_back(std::sqrt(ball.energy / ball.quadratic_energy(d)) * d);
  }
  return curve;
}

// The point of the section with free coordinates w, closed by the energy towards the
// saddle.
State on_section(const BallCase& ball, const SectionPlane& section, const Eigen::Vector2d& w) {
  const auto dz = close_linear_energy(ball.linearization, section, w[0], w[1], ball.energy);
  if (!dz) throw std::logic_error("no state of energy h towards the saddle on the section");
  return *dz;
}

nlohmann::json ellipse_json(const Ellipse2& e, double inertia) {
  const Eigen::Vector2d axes = e.semi_axes();
  return {{"center_y_py", {e.center[0], e.center[1]}},
          {"center_y_pbar2", {e.center[0], e.center[1] / inertia}},
          {"semi_axes", {axes[0], axes[1]}},
          {"angle", e.angle()},
          {"area_y_py", e.area()}};
}

struct Dot {
  std::string label;
  std::string note;
  State state;
  LinearOutcome expected;
};

nlohmann::json run_case(StudyOutput& out, const BallCase& ball, const BallCase& conservative,
                        const BallCase& dissipative, const StudyArgs& args) {
  const double I = ball.parameters.I;
  const SectionPlane section = make_section(0, args["section_x"], {"x", "y", "px", "py"});
  const LinearTransitionBoundary boundary = ball.boundary();
  const TwoDofSectionTrace cons_trace = conservative.boundary().trace(section, kTracePoints);
  const TwoDofSectionTrace diss_trace = dissipative.boundary().trace(section, kTracePoints);
  if (cons_trace.empty || diss_trace.empty) {
    throw std::runtime_error("empty trace on the section: " + cons_trace.reason + " " +
                             diss_trace.reason);
  }
  const TwoDofSectionTrace& trace = ball.conservative() ? cons_trace : diss_trace;

  // The shared initial condition: along the ray from the centre of the conservative trace
  // at parameter angle `ray_angle`, halfway between the two traces.
  const Ellipse2& ce = cons_trace.ellipse;
  const double ray = args["ray_angle_deg"] * kPi / 180.0;
  const Eigen::Vector2d e_ray = ce.point(ray) - ce.center;
  double t_in = 0.0, t_out = 1.0;  // the damped trace crosses the ray at t < 1
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (t_in + t_out);
    (diss_trace.ellipse.level(ce.center + mid * e_ray) < 1.0 ? t_in : t_out) = mid;
  }
  const Eigen::Vector2d shared_w = ce.center + 0.5 * (1.0 + t_in) * e_ray;
  const State shared = on_section(conservative, section, shared_w);

  std::vector<Dot> dots;
  const int n = static_cast<int>(trace.states.size());
  if (ball.conservative()) {
    dots.push_back({"T", "between the damped and the conservative trace", shared,
                    LinearOutcome::kTransitRight});
    dots.push_back(
        {"NT", "outside the trace",
         on_section(ball, section, ce.center + 1.3 * (ce.point(ray + 0.9 * kPi) - ce.center)),
         LinearOutcome::kNonTransit});
    dots.push_back(
        {"A", "on the trace (the tube)", trace.states[(n * 3) / 4], LinearOutcome::kAsymptotic});
  } else {
    dots.push_back({"T", "centre of the damped trace",
                    on_section(ball, section, diss_trace.ellipse.center),
                    LinearOutcome::kTransitRight});
    dots.push_back({"NT", "the conservative figure's transit initial condition", shared,
                    LinearOutcome::kNonTransit});
    dots.push_back({"SA", "on the trace (the ellipsoid)", trace.states[(n * 3) / 4],
                    LinearOutcome::kAsymptotic});
  }
  // Orbits from the dots, clipped to the picture's box in x.
  const double X = args["box_x"];
  const RegionFunction box = position_box(X, 1.0);
  const int steps = 2000;
  std::vector<Orbit> orbits;
  for (const Dot& dot : dots) {
    Orbit o = sample_orbit(ball, dot.label, dot.state,
                           dot.label == "A" || dot.label == "SA" ? 2.5 : 2.0, steps, box, dot.note);
    require_outcome(o, dot.expected);
    orbits.push_back(std::move(o));
  }
  {
    const State z = focus_asymptotic_circle(ball, 8)[1];
    Orbit o =
        sample_orbit(ball, ball.conservative() ? "PO" : "FA", z,
                     ball.conservative() ? 2 * kPi / ball.normal_form.omega_p : 3.0, steps, box,
                     ball.conservative() ? "periodic orbit (not on the section)"
                                         : "focus-type asymptotic, k1 = k2 = 0 (not on "
                                           "the section)");
    require_outcome(o, LinearOutcome::kAsymptotic);
    orbits.push_back(std::move(o));
  }
  // The shared initial condition, classified in both systems.
  const LinearOutcome shared_cons = conservative.classify(shared);
  const LinearOutcome shared_diss = dissipative.classify(shared);
  if (shared_cons != LinearOutcome::kTransitRight || shared_diss != LinearOutcome::kNonTransit) {
    throw std::logic_error("the shared initial condition is " + to_string(shared_cons) +
                           " without and " + to_string(shared_diss) + " with damping");
  }

  // The boundary surface on a grid.
  const int na = static_cast<int>(args["surface_rows"]);
  const int nb = static_cast<int>(args["surface_columns"]);
  std::vector<std::string> header = {"i", "j", "side"};
  for (auto& c : state_columns()) header.push_back(c);
  auto surface = out.csv(ball.name + "_surface.csv", header);
  // Tube: a = p1 with x = C(0,2) p1 over [-X, X] (q1 = 0); ellipsoid: polar angle.
  const double p1_max = X / std::abs(ball.normal_form.C(0, 2));
  for (int i = 0; i < na; ++i) {
    const double a =
        ball.conservative() ? -p1_max + 2.0 * p1_max * i / (na - 1) : kPi * i / (na - 1);
    for (int j = 0; j < nb; ++j) {
      const double b = 2.0 * kPi * j / (nb - 1);
      const State dz = boundary.surface_point(a, b);
      std::vector<double> row = {static_cast<double>(i), static_cast<double>(j),
                                 boundary.critical_side(dz)};
      for (double v : state_values(ball, dz)) row.push_back(v);
      surface.row(row);
    }
  }

  // Traces and the critical curve.
  std::vector<NamedCurve> traces = {{"trace", trace.states}};
  if (!ball.conservative()) traces.push_back({"conservative_trace", cons_trace.states});
  const nlohmann::json trace_names =
      write_named_curves(out, ball.name + "_traces.csv", ball, traces);
  const nlohmann::json critical_names = write_named_curves(
      out, ball.name + "_critical.csv", ball,
      {{"critical_curve", critical_curve(ball, boundary.functional(), kCurvePoints)},
       {ball.conservative() ? "periodic_orbit" : "focus_asymptotic",
        focus_asymptotic_circle(ball, kCurvePoints)}});
  write_orbits(out, ball.name + "_orbits.csv", ball, orbits);

  nlohmann::json meta = describe(ball);
  meta["boundary"] = to_string(boundary.kind());
  meta["section"] = {{"spec", section.spec},
                     {"x", section.displacement},
                     {"free_coordinates", {"y", "py"}},
                     {"closed", "px, towards the saddle"}};
  meta["trace"] = ellipse_json(trace.ellipse, I);
  meta["trace_toward_saddle_fraction"] = trace.toward_saddle_fraction;
  if (!ball.conservative()) {
    meta["conservative_trace"] = ellipse_json(cons_trace.ellipse, I);
    meta["trace_area_ratio"] = trace.ellipse.area() / cons_trace.ellipse.area();
  }
  meta["traces"] = trace_names;
  meta["trace_points"] = kTracePoints;
  meta["critical_curve_points"] = kCurvePoints;
  meta["critical_curves"] = critical_names;
  meta["box_x"] = X;
  meta["surface_grid"] = {
      {"rows", na},
      {"columns", nb},
      {"parameter_a", ball.conservative() ? "p1 in [-X, X] / |C(0,2)|" : "polar angle in [0, pi]"},
      {"parameter_b", "angle in [0, 2 pi]"}};
  meta["shared_initial_condition"] = {
      {"state", to_json(shared)},
      {"section_coordinates_y_py", {shared_w[0], shared_w[1]}},
      {"energy", ball.quadratic_energy(shared)},
      {"ray_angle_deg", args["ray_angle_deg"]},
      {"outcome_conservative", to_string(shared_cons)},
      {"outcome_dissipative", to_string(shared_diss)},
      {"statement",
       "transit in the conservative figure (T), non-transit with damping (NT): same state"}};
  meta["orbits"] = orbits_json(ball, orbits);
  meta["orbit_steps"] = steps;
  return meta;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, double> defaults = {
      {"h", 0.01},           {"c_d", 2.0},    {"I", 1.4},           {"section_x", -0.02},
      {"ray_angle_deg", 60}, {"box_x", 0.03}, {"surface_rows", 41}, {"surface_columns", 61}};
  if (kRotating) defaults["omega"] = 1.0;
  return run_driver(
      argc, argv, kStudy,
      "The transition tube (conservative) and ellipsoid (dissipative) in (x, y, p_y / I) with "
      "their traces\non the section x = section_x and example orbits started there.",
      defaults, [](const StudyArgs& args) {
        StudyOutput out(kStudy, args.directory);
        const auto [conservative, dissipative] = make_ball_cases(args);
        auto& meta = out.meta();
        meta["description"] = "transition tube and transition ellipsoid with section traces";
        meta["arguments"] = args.values;
        meta["cases"]["conservative"] =
            run_case(out, conservative, conservative, dissipative, args);
        meta["cases"]["dissipative"] = run_case(out, dissipative, conservative, dissipative, args);
        out.write_meta();
        std::cout << kStudy << ": wrote " << args.directory.string() << " in "
                  << out.elapsed_seconds() << " s\n";
      });
}
