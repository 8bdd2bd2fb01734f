// Study: the McGehee representation of the equilibrium region (Zhong & Ross, figures
// "conservative McGehee" (section 2.2), "B: McGehee representation" (section 3.1.3) and
// "R: McGehee" (section 4.1.3)).
//
// Problem. The neck region R = {H2 = h, |p1 - q1| <= c} is bounded by two 2-spheres,
// n1 (p1 - q1 = +c) and n2 (p1 - q1 = -c); in the coordinates
// (x1, q2, p2), x1 = sqrt(lambda / (2 omega_p)) (q1 + p1), each is a sphere of radius
// r^2 = 2 (h + lambda c^2 / 4) / omega_p. On each sphere the circles
//   a+ (k1 = 0: asymptotic forward in time; q1 = 0 without damping),
//   a- (k2 = 0; p1 = 0 without damping: the unstable tube),
//   b  (tangency, d/dt (p1 - q1) = 0)
// bound the caps d+ (transit, entering R), d- (transit, leaving) and the zones r+ / r-
// (non-transit, entering / leaving). Without damping a+-, b are latitude circles; damping
// shifts a+- (the caps d+ shrink, d- grow; b does not move); with rotation and damping the
// planes of the normal form are coupled and the circles tilt. The zones of a
// latitude-longitude grid of each sphere come from classifying its points
// (escape::mcgehee_spheres); a dissipative case also carries the conservative circles of
// the same energy for comparison.
//
//   study_mcgehee_stationary: omega = 0, conservative and dissipative cases.
//   study_mcgehee_rotating:   omega = 1, the dissipative case (conservative circles beside).
//
// Output (directory = first argument, default out/<study>), per case <case>:
//   <case>_circles.csv  sphere (1, 2), circle (0 a+, 1 a-, 2 b, 3..5 the same without
//                       damping), x1, q2, p2, q1, p1
//   <case>_samples.csv  sphere, lat, lon (grid indices), x1, q2, p2, q1, p1, zone
//                       (0 d+, 1 d-, 2 r+, 3 r-)
//   <case>_orbits.csv / <case>_curves.csv  example orbits and hyperbolas of the saddle
//                       projection (columns as in linear_ball.hpp)
//   meta.json           parameters, h, c, radius, grid, zone areas per sphere, wall time
//
// Usage: study_mcgehee_{stationary,rotating} [OUTPUT_DIR] [NAME=VALUE ...]

#include "escape/core/mcgehee.hpp"

#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "linear_ball.hpp"

#ifndef ESCAPE_STUDY_ROTATING
#error "compile with ESCAPE_STUDY_ROTATING=0 (stationary) or 1 (rotating)"
#endif

namespace {

using namespace escape;
using namespace escape::studies;

constexpr bool kRotating = ESCAPE_STUDY_ROTATING != 0;
const std::string kStudy = kRotating ? "mcgehee_rotating" : "mcgehee_stationary";

nlohmann::json run_case(StudyOutput& out, const BallCase& ball, const BallCase& reference,
                        const StudyArgs& args) {
  const SaddleNormalForm& nf = ball.normal_form;
  const double s = std::sqrt(ball.energy / nf.lambda);
  const double c = args["c_factor"] * s;
  McGeheeOptions options;
  options.c = c;
  options.circle_points = 240;
  options.latitudes = static_cast<int>(args["latitudes"]);
  options.longitudes = static_cast<int>(args["longitudes"]);
  const auto spheres = mcgehee_spheres(ball.boundary(), options);
  const auto reference_spheres = mcgehee_spheres(reference.boundary(), options);
  const bool with_reference = !ball.conservative();

  auto circles =
      out.csv(ball.name + "_circles.csv", {"sphere", "circle", "x1", "q2", "p2", "q1", "p1"});
  auto write_circle = [&](const McGeheeSphere& sphere, const SaddleNormalForm& form, int code,
                          const std::vector<Eigen::Vector3d>& points) {
    for (const auto& p : points) {
      const State z = form.to_normal(sphere.state_of(p, form));
      circles.row({static_cast<double>(sphere.index), static_cast<double>(code), p[0], p[1], p[2],
                   z[0], z[2]});
    }
  };
  auto samples = out.csv(ball.name + "_samples.csv",
                         {"sphere", "lat", "lon", "x1", "q2", "p2", "q1", "p1", "zone"});
  nlohmann::json sphere_meta = nlohmann::json::array();
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const McGeheeSphere& sphere = spheres[k];
    write_circle(sphere, nf, 0, sphere.a_plus);
    write_circle(sphere, nf, 1, sphere.a_minus);
    write_circle(sphere, nf, 2, sphere.b);
    if (with_reference) {
      const McGeheeSphere& ref = reference_spheres[k];
      write_circle(ref, reference.normal_form, 3, ref.a_plus);
      write_circle(ref, reference.normal_form, 4, ref.a_minus);
      write_circle(ref, reference.normal_form, 5, ref.b);
    }
    // Zone areas: each sample stands for a cell of area ~ sin(theta).
    std::array<double, 4> area{};
    double total = 0.0;
    for (std::size_t i = 0; i < sphere.samples.size(); ++i) {
      const int lat = static_cast<int>(i) / options.longitudes;
      const int lon = static_cast<int>(i) % options.longitudes;
      const Eigen::Vector3d& p = sphere.samples[i];
      const State z = nf.to_normal(sphere.sample_states[i]);
      const int zone = static_cast<int>(sphere.zones[i]);
      samples.row({static_cast<double>(sphere.index), static_cast<double>(lat),
                   static_cast<double>(lon), p[0], p[1], p[2], z[0], z[2],
                   static_cast<double>(zone)});
      const double w = std::sin(std::numbers::pi * (lat + 0.5) / options.latitudes);
      area[static_cast<std::size_t>(zone)] += w;
      total += w;
    }
    auto x1_range = [&](const std::vector<Eigen::Vector3d>& points) {
      double lo = 1e300, hi = -1e300;
      for (const auto& p : points) {
        lo = std::min(lo, p[0] / sphere.radius);
        hi = std::max(hi, p[0] / sphere.radius);
      }
      return nlohmann::json{lo, hi};
    };
    // A cap beyond a plane at distance d from the centre covers (1 - d / r) / 2 of the
    // sphere, tilted or not; the circle's mean point is the foot of that distance.
    auto cap_fraction = [&](const std::vector<Eigen::Vector3d>& points) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : points) mean += p / static_cast<double>(points.size());
      return 0.5 * (1.0 - mean.norm() / sphere.radius);
    };
    sphere_meta.push_back({{"index", sphere.index},
                           {"c", sphere.c},
                           {"radius", sphere.radius},
                           {"cap_area_fraction",
                            {{"d+ (beyond a+)", cap_fraction(sphere.a_plus)},
                             {"d- (beyond a-)", cap_fraction(sphere.a_minus)}}},
                           {"zone_area_fraction_of_grid",
                            {{"d+", area[0] / total},
                             {"d-", area[1] / total},
                             {"r+", area[2] / total},
                             {"r-", area[3] / total}}},
                           {"x1_over_r_range",
                            {{"a+", x1_range(sphere.a_plus)},
                             {"a-", x1_range(sphere.a_minus)},
                             {"b", x1_range(sphere.b)}}}});
  }

  // The saddle projection of panel (a): example orbits and the hyperbolas.
  const std::vector<Orbit> orbits = neck_orbits(ball, c);
  write_orbits(out, ball.name + "_orbits.csv", ball, orbits);
  const nlohmann::json curve_names =
      write_named_curves(out, ball.name + "_curves.csv", ball,
                         {{"hyperbola_upper", neck_hyperbola(ball, s * s, c, 1.0)},
                          {"hyperbola_lower", neck_hyperbola(ball, s * s, c, -1.0)}});

  nlohmann::json meta = describe(ball);
  meta["c"] = c;
  meta["c_factor_of_sqrt_h_over_lambda"] = args["c_factor"];
  meta["scale_x1"] = std::sqrt(nf.lambda / (2.0 * nf.omega_p));
  meta["spheres"] = sphere_meta;
  meta["latitudes"] = options.latitudes;
  meta["longitudes"] = options.longitudes;
  meta["circle_points"] = options.circle_points;
  meta["circle_codes"] = {"a+", "a-", "b", "a+ (c_d = 0)", "a- (c_d = 0)", "b (c_d = 0)"};
  meta["zone_codes"] = {"d+", "d-", "r+", "r-"};
  meta["sample_grid"] =
      "theta = pi (lat + 0.5) / latitudes from the +x1 axis, phi = 2 pi lon / longitudes; "
      "point r (cos theta, sin theta cos phi, sin theta sin phi) in (x1, q2, p2)";
  meta["orbits"] = orbits_json(ball, orbits);
  meta["curves"] = curve_names;
  return meta;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, double> defaults = {{"h", 0.01},       {"c_d", 2.0},
                                            {"I", 1.4},        {"c_factor", 1.5},
                                            {"latitudes", 72}, {"longitudes", 144}};
  if (kRotating) defaults["omega"] = 1.0;
  return run_driver(
      argc, argv, kStudy,
      "The McGehee representation: circles a+, a-, b and zones d+-, r+- on the bounding "
      "spheres n1, n2\nof R = {H2 = h, |p1 - q1| <= c}, c = c_factor sqrt(h / lambda).",
      defaults, [](const StudyArgs& args) {
        StudyOutput out(kStudy, args.directory);
        const auto [conservative, dissipative] = make_ball_cases(args);
        auto& meta = out.meta();
        meta["description"] = "McGehee representation of the neck region R";
        meta["arguments"] = args.values;
        if (!kRotating) {
          meta["cases"]["conservative"] = run_case(out, conservative, conservative, args);
        }
        meta["cases"]["dissipative"] = run_case(out, dissipative, conservative, args);
        out.write_meta();
        std::cout << kStudy << ": wrote " << args.directory.string() << " in "
                  << out.elapsed_seconds() << " s\n";
      });
}
