// Study: the flow in the equilibrium region R in the (symplectic) normal-form coordinates
// (Zhong & Ross, figures "conservative eigen flow" (section 2), "B: dissipative eigen flow"
// (section 3.1.3) and "R: dissipative eigenspace" (section 4.1.3)).
//
// Problem. Near the saddle of the ball on the saddle surface, the normal form
// z = (q1, q2, p1, p2) = C^-1 dz splits the linear flow into a saddle projection (q1, p1)
// and a center projection (q2, p2). The equilibrium region is
//   R = {H2 = h, |p1 - q1| <= c},
// bounded by the spheres n1 (p1 - q1 = +c, left) and n2 (p1 - q1 = -c, right). The figures
// show, in both projections, example orbits of the exact linear flow exp(A t) started on
// n1 / n2 with energy h: transit (T), non-transit (NT), asymptotic (A) orbits, the periodic
// orbit / focus-type asymptotic orbit (at q1 = p1 = 0), and the region swept by orbits that
// enter R with energy h (bounded by the "fastest" orbits, started at the corners where n1,
// n2 meet the hyperbolas q1 p1 = h / lambda).
//
//   study_eigen_flow_stationary: omega = 0, the conservative saddle x center (figure 1) and
//     the damped saddle x focus (figure 2; uncoupled: the asymptotic lines tilt, the center
//     becomes a focus).
//   study_eigen_flow_rotating: omega = 1 with damping (figure 3; coupled: the stable
//     asymptotic initial conditions on n1 / n2 form a band in the saddle projection and a
//     closed curve in the focus projection; the unstable asymptotic orbit is a line).
//
// Every labelled orbit is checked with escape::LinearClassifier before it is written.
//
// Output (directory = first argument, default out/<study>), per case <case> in
// {conservative, dissipative}:
//   <case>_orbits.csv  orbit, t, x, y, px, py, pbar1, pbar2, q1, q2, p1, p2, energy
//   <case>_curves.csv  curve, x, ..., energy: hyperbolas, the circles a+, a- of n1 and n2
//                      (from the McGehee spheres), the critical / focus-type circle
//   meta.json          parameters, h, c, normal form, orbit and curve legends, wall time
//
// Usage: study_eigen_flow_{stationary,rotating} [OUTPUT_DIR] [NAME=VALUE ...]

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/mcgehee.hpp"
#include "linear_ball.hpp"

#ifndef ESCAPE_STUDY_ROTATING
#error "compile with ESCAPE_STUDY_ROTATING=0 (stationary) or 1 (rotating)"
#endif

namespace {

using namespace escape;
using namespace escape::studies;

constexpr bool kRotating = ESCAPE_STUDY_ROTATING != 0;
const std::string kStudy = kRotating ? "eigen_flow_rotating" : "eigen_flow_stationary";

std::vector<State> sphere_states(const McGeheeSphere& sphere, const SaddleNormalForm& nf,
                                 const std::vector<Eigen::Vector3d>& points) {
  std::vector<State> out;
  for (const auto& p : points) out.push_back(sphere.state_of(p, nf));
  return out;
}

nlohmann::json run_case(StudyOutput& out, const BallCase& ball, double c_factor) {
  const SaddleNormalForm& nf = ball.normal_form;
  const double h = ball.energy;
  const double s = std::sqrt(h / nf.lambda);
  const double c = c_factor * s;
  const LinearTransitionBoundary boundary = ball.boundary();
  McGeheeOptions options;
  options.c = c;
  options.circle_points = 240;
  const std::vector<McGeheeSphere> spheres = mcgehee_spheres(boundary, options);
  const int steps = 1500;

  const std::vector<Orbit> orbits = neck_orbits(ball, c, steps);

  // Curves.
  std::vector<NamedCurve> curves;
  curves.push_back({"hyperbola_upper", neck_hyperbola(ball, s * s, c, 1.0, 200)});
  curves.push_back({"hyperbola_lower", neck_hyperbola(ball, s * s, c, -1.0, 200)});
  if (ball.conservative()) {
    for (double kappa : {0.2, 0.45, 0.7}) {
      curves.push_back({"flow_line", neck_hyperbola(ball, kappa * s * s, c, 1.0, 120)});
      curves.push_back({"flow_line", neck_hyperbola(ball, kappa * s * s, c, -1.0, 120)});
    }
    for (double kappa : {-0.3, -0.9, -1.6}) {
      curves.push_back({"flow_line", neck_hyperbola(ball, kappa * s * s, c, -1.0, 120)});
      curves.push_back({"flow_line", neck_hyperbola(ball, kappa * s * s, c, 1.0, 120)});
    }
  }
  for (const McGeheeSphere& sphere : spheres) {
    const std::string n = "_n" + format_number(sphere.index);
    curves.push_back({"a_plus" + n, sphere_states(sphere, nf, sphere.a_plus)});
    curves.push_back({"a_minus" + n, sphere_states(sphere, nf, sphere.a_minus)});
  }
  curves.push_back({ball.conservative() ? "periodic_orbit" : "focus_asymptotic",
                    focus_asymptotic_circle(ball, 240)});

  write_orbits(out, ball.name + "_orbits.csv", ball, orbits);
  const nlohmann::json curve_names =
      write_named_curves(out, ball.name + "_curves.csv", ball, curves);

  nlohmann::json meta = describe(ball);
  meta["c"] = c;
  meta["c_factor_of_sqrt_h_over_lambda"] = c_factor;
  meta["hyperbola_q1p1"] = s * s;
  meta["center_radius"] = std::sqrt(2 * h / nf.omega_p);
  meta["orbits"] = orbits_json(ball, orbits);
  meta["curves"] = curve_names;
  meta["orbit_steps"] = steps;
  meta["orbit_t_exit_cap"] = 3.0;
  meta["mcgehee_circle_points"] = options.circle_points;
  // The captions' numbers: the q1-range of the stable asymptotic initial conditions a+ on n1
  // in units of c (a band when the planes are coupled) and, for uncoupled planes, the slope
  // k_p of the stable line q1 = k_p p1 through them.
  for (const McGeheeSphere& sphere : spheres) {
    if (sphere.index != 1 || sphere.a_plus.empty()) continue;
    double lo = INFINITY, hi = -INFINITY;
    for (const State& dz : sphere_states(sphere, nf, sphere.a_plus)) {
      const State z = nf.to_normal(dz);
      lo = std::min(lo, z[0] / c);
      hi = std::max(hi, z[0] / c);
    }
    meta["a_plus_n1_q1_over_c_range"] = {lo, hi};
    if (!nf.coupled) {
      const State z = nf.to_normal(sphere.state_of(sphere.a_plus.front(), nf));
      meta["stable_line_k_p"] = z[0] / z[2];
    }
  }
  return meta;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, double> defaults = {
      {"h", 0.01}, {"c_d", 2.0}, {"I", 1.4}, {"c_factor", 2.5}};
  if (kRotating) defaults["omega"] = 1.0;
  return run_driver(
      argc, argv, kStudy,
      "Orbits of the linear flow in the normal-form saddle (q1, p1) and center/focus (q2, p2) "
      "projections\nof the equilibrium region R = {H2 = h, |p1 - q1| <= c}, "
      "c = c_factor sqrt(h / lambda).",
      defaults, [](const StudyArgs& args) {
        StudyOutput out(kStudy, args.directory);
        const double omega = kRotating ? args["omega"] : 0.0;
        std::vector<BallCase> cases;
        if (!kRotating)
          cases.push_back(make_ball_case("conservative", omega, 0.0, args["h"], args["I"]));
        cases.push_back(make_ball_case("dissipative", omega, args["c_d"], args["h"], args["I"]));
        auto& meta = out.meta();
        meta["description"] =
            "normal-form saddle and center/focus projections of the linear flow in R";
        meta["arguments"] = args.values;
        for (const BallCase& ball : cases) {
          meta["cases"][ball.name] = run_case(out, ball, args["c_factor"]);
        }
        out.write_meta();
        std::cout << kStudy << ": wrote " << cases.size() << " case(s) to "
                  << args.directory.string() << " in " << out.elapsed_seconds() << " s\n";
      });
}
