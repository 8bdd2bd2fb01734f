// Study: the flow in the equilibrium region projected onto position space (Zhong & Ross,
// figures "B: conserfative confguration flow" and "B: dissipative comfiguration flow"
// (section 3.1), "R: conserfative confguration flow" and "R: dissipative position space"
// (section 4.1)).
//
// Problem. In position space (qbar1, qbar2) = (x, y) near the saddle, at energy h:
//   - the zero-velocity curve x^T V x / 2 = h (V: Hessian of the amended potential) bounds
//     the motion;
//   - the boundary of transit orbits projects onto a strip S (conservative; S1 of the stable
//     and S2 of the unstable tube with rotation) or onto the ellipse of transition
//     (dissipative): transit orbits of energy h start inside it;
//   - the periodic orbit (conservative) / the focus-type asymptotic initial conditions
//     (dissipative) project onto a segment (stationary) or an ellipse (rotating);
//   - at a position on the bounding lines n1: x = -d and n2: x = +d inside the strip /
//     ellipse, the velocities of transit orbits form a wedge bounded by two stable
//     asymptotic orbits (escape::velocity_wedges; of the two wedges at such a position, the
//     one entering the neck, bounded by two stable asymptotic orbits, is drawn). The
//     dissipative cases also carry the conservative wedges at the same positions.
// Example orbits (transit T, non-transit NT, asymptotic A / SA, focus-type asymptotic FA)
// are exact linear orbits exp(A t) dz0 started on n1 / n2 with energy h, clipped to the
// picture's box, each checked with escape::LinearClassifier.
//
//   study_position_flow_stationary: omega = 0; study_position_flow_rotating: omega = 1;
//   both with the cases conservative (c_d = 0) and dissipative (c_d).
//
// Output (directory = first argument, default out/<study>), per case <case>:
//   <case>_orbits.csv  orbit, t, x, y, px, py, pbar1, pbar2, q1, q2, p1, p2, energy
//   <case>_lines.csv   curve, x, y: zero-velocity branches, strip edges, ellipse of
//                      transition, periodic-orbit projection, n1, n2 (names in meta.json)
//   <case>_wedges.csv  wedge, reference (0: this case, 1: conservative), x, y, vx, vy:
//                      the velocities along each wedge's arc, from one boundary to the other
//   meta.json          parameters, h, d, box, wedges (angles, half-angles), orbit legend
//
// Usage: study_position_flow_{stationary,rotating} [OUTPUT_DIR] [NAME=VALUE ...]

#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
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
const std::string kStudy = kRotating ? "position_flow_rotating" : "position_flow_stationary";
constexpr int kWedgeSamples = 41;
constexpr int kCurvePoints = 161;    // per zero-velocity branch
constexpr int kEllipsePoints = 361;  // ellipse of transition

struct Line {
  std::string name;
  std::vector<Eigen::Vector2d> points;
};

// The y-interval of {x^T W x <= 1} on the vertical line x = x0 (empty if it misses).
std::optional<std::pair<double, double>> interval_on_line(const ConfigurationRegion& region,
                                                          double x0) {
  const Eigen::Matrix2d& W = region.W;
  const double a = W(1, 1), b = 2.0 * W(0, 1) * x0, c = W(0, 0) * x0 * x0 - 1.0;
  const double disc = b * b - 4 * a * c;
  if (!(a > 0.0) || disc <= 0.0) return std::nullopt;
  return std::make_pair((-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a));
}

std::vector<Line> strip_edges(const ConfigurationRegion& region, const std::string& name,
                              double extent) {
  std::vector<Line> lines;
  for (double sign : {1.0, -1.0}) {
    Line line{name + (sign > 0 ? "_plus" : "_minus"), {}};
    for (int k = 0; k <= 1; ++k) {
      const double t = -extent + 2.0 * extent * k;
      line.points.push_back(sign * region.strip_half_width * region.strip_normal +
                            t * region.strip_direction);
    }
    lines.push_back(line);
  }
  return lines;
}

// The entering wedge at x: bounded by two stable asymptotic orbits, transit towards the
// saddle (to the right on n1, x < 0; to the left on n2).
const VelocityWedge* entering_wedge(const VelocityWedges& wedges, double x) {
  const LinearOutcome towards = x < 0 ? LinearOutcome::kTransitRight : LinearOutcome::kTransitLeft;
  for (const auto& w : wedges.wedges) {
    if (w.transit == towards && w.boundary_kinds[0] == WedgeBoundary::kStable &&
        w.boundary_kinds[1] == WedgeBoundary::kStable) {
      return &w;
    }
  }
  return nullptr;
}

struct Wedge {
  VelocityWedges wedges;
  VelocityWedge wedge;
  int reference = 0;
};

std::optional<Wedge> wedge_at(const LinearTransitionBoundary& boundary, const Eigen::Vector2d& x,
                              int reference) {
  VelocityWedges all = velocity_wedges(boundary, x);
  const VelocityWedge* w = entering_wedge(all, x[0]);
  if (w == nullptr) return std::nullopt;
  return Wedge{all, *w, reference};
}

nlohmann::json run_case(StudyOutput& out, const BallCase& ball, const BallCase& conservative,
                        const StudyArgs& args) {
  const double h = ball.energy;
  const double d = args["d"];
  const double X = args["box_x"], Y = args["box_y"];
  const LinearTransitionBoundary boundary = ball.boundary();
  const ConfigurationRegion region = configuration_region(boundary);
  const LinearTransitionBoundary tube = conservative.boundary();
  const ConfigurationRegion strip = configuration_region(tube);

  // Lines of the picture.
  std::vector<Line> lines;
  const ZeroVelocityCurve zvc = zero_velocity_curve(ball.linearization, h);
  const auto branches = zvc.branches(X, kCurvePoints);
  lines.push_back({"zero_velocity_upper", branches[0]});
  lines.push_back({"zero_velocity_lower", branches[1]});
  const double extent = 2.0 * std::hypot(X, Y);
  if (region.shape == RegionShape::kStrip) {
    for (auto& l : strip_edges(region, kRotating ? "strip_S1" : "strip_S", extent)) {
      lines.push_back(l);
    }
    if (kRotating) {
      const ConfigurationRegion s2 = configuration_region(ball.boundary(TubeBranch::kUnstable));
      for (auto& l : strip_edges(s2, "strip_S2", extent)) lines.push_back(l);
    }
  } else {
    lines.push_back({"ellipse_of_transition", region.ellipse.sample(kEllipsePoints)});
    for (auto& l : strip_edges(strip, kRotating ? "conservative_S1" : "conservative_S", extent)) {
      lines.push_back(l);
    }
  }
  {
    Line po{ball.conservative() ? "periodic_orbit" : "focus_asymptotic", {}};
    for (const State& z : focus_asymptotic_circle(ball, 360)) po.points.push_back(z.head<2>());
    lines.push_back(po);
  }
  lines.push_back({"n1", {Eigen::Vector2d(-d, -Y), Eigen::Vector2d(-d, Y)}});
  lines.push_back({"n2", {Eigen::Vector2d(d, -Y), Eigen::Vector2d(d, Y)}});

  // Wedges at three positions on each bounding line, inside this case's region.
  std::vector<Wedge> wedges;
  nlohmann::json wedge_meta = nlohmann::json::array();
  for (double x0 : {-d, d}) {
    const auto range = interval_on_line(region, x0);
    if (!range) continue;
    const double mid = 0.5 * (range->first + range->second);
    const double half = 0.5 * (range->second - range->first);
    for (double f : {-0.6, 0.0, 0.6}) {
      const Eigen::Vector2d x(x0, mid + f * half);
      for (int reference : {0, 1}) {
        if (reference == 1 && ball.conservative()) continue;
        const auto w = wedge_at(reference == 0 ? boundary : tube, x, reference);
        if (!w) continue;
        wedges.push_back(*w);
        wedge_meta.push_back(
            {{"wedge", wedges.size() - 1},
             {"reference", reference == 1 ? "conservative" : ball.name},
             {"position", {x[0], x[1]}},
             {"transit", to_string(w->wedge.transit)},
             {"boundary_angles", {w->wedge.boundary_angles[0], w->wedge.boundary_angles[1]}},
             {"arc_length", w->wedge.arc_length},
             {"wedges_at_position", w->wedges.wedges.size()}});
      }
    }
  }

  // Example orbits.
  const RegionFunction box = position_box(X, Y);
  const int steps = 2000;
  std::vector<Orbit> orbits;
  auto add = [&](Orbit o, LinearOutcome expected) {
    require_outcome(o, expected);
    orbits.push_back(std::move(o));
  };
  auto own_wedge = [&](double x0, double f) {
    const auto range = interval_on_line(region, x0);
    if (!range) throw std::logic_error("no transit region on the bounding line");
    const double y =
        0.5 * (range->first + range->second) + f * 0.5 * (range->second - range->first);
    auto w = wedge_at(boundary, Eigen::Vector2d(x0, y), 0);
    if (!w) throw std::logic_error("no entering wedge for the example orbits");
    return *w;
  };
  // Transit: the middle of the wedge at a position on n1 and on n2.
  {
    const Wedge w1 = own_wedge(-d, 0.35);
    add(sample_orbit(ball, "T", w1.wedges.state_at(w1.wedge.arc_start + 0.5 * w1.wedge.arc_length),
                     2.0, steps, box, "from n1, velocity inside the wedge"),
        LinearOutcome::kTransitRight);
    const Wedge w2 = own_wedge(d, -0.35);
    add(sample_orbit(ball, "T", w2.wedges.state_at(w2.wedge.arc_start + 0.5 * w2.wedge.arc_length),
                     2.0, steps, box, "from n2, velocity inside the wedge"),
        LinearOutcome::kTransitLeft);
  }
  // Asymptotic: on a boundary of a wedge on n1 (winds onto the periodic orbit / falls into
  // the saddle).
  {
    const Wedge w = own_wedge(-d, -0.3);
    add(sample_orbit(ball, ball.conservative() ? "A" : "SA", w.wedges.state_at(w.wedge.arc_start),
                     ball.conservative() ? 2.6 : 2.0, steps, box,
                     "from n1, velocity on the wedge boundary (stable asymptotic)"),
        LinearOutcome::kAsymptotic);
  }
  // Non-transit: inside the region with a velocity outside the wedge, and outside it.
  {
    const Wedge w = own_wedge(-d, -0.6);
    add(sample_orbit(ball, "NT", w.wedges.state_at(w.wedge.arc_start + w.wedge.arc_length + 0.35),
                     2.0, steps, box, "from n1 inside the region, velocity outside the wedge"),
        LinearOutcome::kNonTransit);
    const auto range = interval_on_line(region, d);
    // Between the region and the zero-velocity curve on n2.
    const Eigen::Matrix2d& V = zvc.V;
    const double zv_a = V(1, 1), zv_b = 2.0 * V(0, 1) * d, zv_c = V(0, 0) * d * d - 2.0 * h;
    const double y_zvc = (-zv_b + std::sqrt(zv_b * zv_b - 4 * zv_a * zv_c)) / (2 * zv_a);
    const double y_out = range->second + 0.4 * (y_zvc - range->second);
    const VelocityWedges all = velocity_wedges(boundary, Eigen::Vector2d(d, y_out));
    // Velocity pointing to the saddle, tilted down.
    double best = 0.0;
    double best_score = -1e300;
    for (int k = 0; k < 360; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 360;
      const Eigen::Vector2d v = (ball.linearization.A * all.state_at(phi)).head<2>();
      const double score = -v[0] - 0.5 * v[1];
      if (score > best_score) best_score = score, best = phi;
    }
    add(sample_orbit(ball, "NT", all.state_at(best), 2.0, steps, box,
                     "from n2 outside the region, velocity towards the saddle"),
        LinearOutcome::kNonTransit);
    if (kRotating && !ball.conservative()) {
      // A third non-transit orbit, from n1 inside the conservative strip but outside the
      // ellipse of transition.
      const auto srange = interval_on_line(strip, -d);
      const double y_gap = 0.5 * (interval_on_line(region, -d)->first + srange->first);
      const VelocityWedges gap = velocity_wedges(boundary, Eigen::Vector2d(-d, y_gap));
      double phi_gap = 0.0;
      double top = -1e300;
      for (int k = 0; k < 360; ++k) {
        const double phi = 2.0 * std::numbers::pi * k / 360;
        const double vx = (ball.linearization.A * gap.state_at(phi))[0];
        if (vx > top) top = vx, phi_gap = phi;
      }
      add(sample_orbit(ball, "NT", gap.state_at(phi_gap), 2.0, steps, box,
                       "from n1 inside the conservative strip, outside the ellipse, "
                       "straight towards the saddle"),
          LinearOutcome::kNonTransit);
    }
  }
  // The periodic orbit / a focus-type asymptotic orbit.
  {
    const State z = focus_asymptotic_circle(ball, 8)[1];
    add(sample_orbit(ball, ball.conservative() ? "PO" : "FA", z,
                     ball.conservative() ? 2.0 * std::numbers::pi / ball.normal_form.omega_p : 3.0,
                     steps, box,
                     ball.conservative() ? "periodic orbit" : "focus-type asymptotic orbit"),
        LinearOutcome::kAsymptotic);
  }

  // Write.
  write_orbits(out, ball.name + "_orbits.csv", ball, orbits);
  auto csv = out.csv(ball.name + "_lines.csv", {"curve", "x", "y"});
  nlohmann::json line_names = nlohmann::json::array();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    line_names.push_back(lines[i].name);
    for (const auto& p : lines[i].points) csv.row({static_cast<double>(i), p[0], p[1]});
  }
  auto wcsv = out.csv(ball.name + "_wedges.csv", {"wedge", "reference", "x", "y", "vx", "vy"});
  for (std::size_t i = 0; i < wedges.size(); ++i) {
    const Wedge& w = wedges[i];
    const Matrix4& A = (w.reference == 1 ? conservative : ball).linearization.A;
    for (int k = 0; k < kWedgeSamples; ++k) {
      const double phi = w.wedge.arc_start + w.wedge.arc_length * k / (kWedgeSamples - 1);
      const Eigen::Vector2d v = (A * w.wedges.state_at(phi)).head<2>();
      wcsv.row({static_cast<double>(i), static_cast<double>(w.reference), w.wedges.position[0],
                w.wedges.position[1], v[0], v[1]});
    }
  }

  nlohmann::json meta = describe(ball);
  meta["d"] = d;
  meta["box"] = {{"x", X}, {"y", Y}};
  meta["region"] = region.shape == RegionShape::kStrip ? "strip" : "ellipse of transition";
  if (region.shape == RegionShape::kStrip) {
    meta["strip_half_width"] = region.strip_half_width;
    meta["strip_normal"] = {region.strip_normal[0], region.strip_normal[1]};
  } else {
    const Eigen::Vector2d axes = region.ellipse.semi_axes();
    meta["ellipse_semi_axes"] = {axes[0], axes[1]};
    meta["ellipse_angle"] = region.ellipse.angle();
  }
  meta["lines"] = line_names;
  meta["wedges"] = wedge_meta;
  meta["wedge_samples"] = kWedgeSamples;
  meta["zero_velocity_points"] = kCurvePoints;
  meta["ellipse_points"] = kEllipsePoints;
  meta["orbits"] = orbits_json(ball, orbits);
  meta["orbit_steps"] = steps;
  return meta;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, double> defaults = {{"h", 0.01}, {"c_d", 2.0},     {"I", 1.4},
                                            {"d", 0.02}, {"box_x", 0.045}, {"box_y", 0.04}};
  if (kRotating) defaults["omega"] = 1.0;
  return run_driver(
      argc, argv, kStudy,
      "Position-space flow near the saddle at energy h: zero-velocity curve, strip(s) / ellipse "
      "of transition,\nwedges of velocity on the bounding lines x = -d, +d and example orbits.",
      defaults, [](const StudyArgs& args) {
        StudyOutput out(kStudy, args.directory);
        const auto [conservative, dissipative] = make_ball_cases(args);
        auto& meta = out.meta();
        meta["description"] = "flow in the equilibrium region projected onto position space";
        meta["arguments"] = args.values;
        meta["cases"]["conservative"] = run_case(out, conservative, conservative, args);
        meta["cases"]["dissipative"] = run_case(out, dissipative, conservative, args);
        out.write_meta();
        std::cout << kStudy << ": wrote " << args.directory.string() << " in "
                  << out.elapsed_seconds() << " s\n";
      });
}
