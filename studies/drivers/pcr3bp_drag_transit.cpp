// Study: the PCR3BP with external drag near the shifted L1, in position space (Zhong & Ross,
// section 5.3, left panel of figure "T: dissipative position space").
//
// Problem. Sun-Jupiter PCR3BP (mu = 9.537e-4) with external (inertial) drag c_h = 0.05; L1
// moves to (x_e, y_e) with y_e < 0. Positions (x, y) are displacements from it. Initial
// conditions have a fixed quadratic energy H2eff = h (the paper's choice: equilibrium +
// linear state), and are integrated with the full nonlinear flow. Shown:
//   - the linear ellipse of transition (configuration_region of the transition ellipsoid):
//     positions from which linear transit orbits of initial energy h start;
//   - the nonlinear region (configuration_transit_region.hpp): positions at which some
//     momentum of energy h leaves the neck to the right and another to the left, i.e. over
//     which the stable manifold of the saddle at energy h passes; on the left of L1 the
//     right-going ones are the transit orbits. Its boundary is found along rays by
//     bisection in the radius and a maximization over the momentum direction;
//   - their overlap (both regions are star-shaped from L1: along each ray the overlap ends
//     at min(R_nonlinear, R_linear));
//   - the periodic-orbit ellipse and the strips S1 (stable tube) and S2 (unstable tube) of
//     the effective conservative system (the linearization without its damping part D);
//   - the zero-velocity curve of H2eff = h (the boundary of initial positions);
//   - example orbits from the bounding lines n1: x = -d and n2: x = +d: two transit (T), a
//     saddle-type asymptotic (A) and a non-transit (NT) orbit, integrated with the nonlinear
//     flow and classified by the neck classifier (the driver stops if a label disagrees);
//   - at the T positions the wedges of velocity of the nonlinear system (the arc of momenta
//     that transit, edges by bisection) and of the linear system (velocity_wedges).
//
// Output (directory = first argument, default out/pcr3bp_drag_transit):
//   region.csv   ray, angle, nonlinear (x, y), linear (x, y), overlap (x, y), radius,
//                minority exit, tip velocity (vx, vy)
//   lines.csv    curve, x, y: linear ellipse (dense), periodic orbit, strip edges S1, S2,
//                zero-velocity branches, n1, n2 (names in meta.json)
//   orbits.csv   orbit, t, x, y (displacements), H2eff
//   wedges.csv   wedge, kind (0 nonlinear, 1 linear), x, y, vx, vy along the wedge's arc
//   meta.json    parameters, equilibrium, spectrum, h, d, areas (linear / nonlinear /
//                overlap), region summary (integrations, wall / CPU time), orbit legend
//
// Usage: study_pcr3bp_drag_transit [OUTPUT_DIR] [NAME=VALUE ...]

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "escape/core/configuration_region.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/normal_form.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/configuration_transit_region.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/neck_coordinate.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

const std::string kStudy = "pcr3bp_drag_transit";
constexpr double kPi = std::numbers::pi;
constexpr int kEllipsePoints = 361;
constexpr int kWedgeScan = 72;     // momentum directions scanned for a nonlinear wedge
constexpr int kWedgeSamples = 41;  // velocities drawn per wedge
constexpr double kAngleTolerance = 1e-10;

Eigen::Vector2d unit(double a) {
  return Eigen::Vector2d(std::cos(a), std::sin(a));
}

// The y-interval of the region {r(theta) <= R} (polygon of the rays) on the line x = x0.
std::optional<std::pair<double, double>> chord(const Curve& polygon, double x0) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d a = polygon[k], b = polygon[(k + 1) % polygon.size()];
    if ((a[0] - x0) * (b[0] - x0) > 0.0 || a[0] == b[0]) continue;
    const double y = a[1] + (x0 - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  if (!(hi > lo)) return std::nullopt;
  return std::make_pair(lo, hi);
}

// The arc of momentum angles psi at a position whose orbits leave through `exit`: edges by
// bisection between a scan's samples.
struct NonlinearWedge {
  Eigen::Vector2d position;
  double start = 0.0;  // psi of the first edge (the arc runs counter-clockwise to `end`)
  double end = 0.0;
  int integrations = 0;
};

class Classifier {
 public:
  Classifier(const NeckClassifier& neck, const PositionEnergy& energy)
      : neck_(neck), energy_(energy) {}

  State state(const Eigen::Vector2d& dx, double psi) const {
    const auto m = energy_.momenta(dx);
    if (!m) throw std::logic_error("no momentum of energy h at the position");
    return energy_.state(dx, m->momentum(psi));
  }
  NeckResult classify(const Eigen::Vector2d& dx, double psi) {
    ++integrations;
    const NeckResult r = neck_.classify(state(dx, psi));
    if (r.outcome == NeckOutcome::kUndecided) {
      throw std::runtime_error("undecided orbit while drawing: " + r.message);
    }
    return r;
  }
  int exit(const Eigen::Vector2d& dx, double psi) { return classify(dx, psi).exit_side; }

  NonlinearWedge wedge(const Eigen::Vector2d& dx, int side) {
    const int before = integrations;
    std::vector<int> exits;
    for (int k = 0; k < kWedgeScan; ++k) exits.push_back(exit(dx, 2.0 * kPi * k / kWedgeScan));
    int first = -1;
    for (int k = 0; k < kWedgeScan; ++k) {
      if (exits[k] == side && exits[(k + kWedgeScan - 1) % kWedgeScan] != side) first = k;
    }
    if (first < 0) throw std::logic_error("no wedge of the minority exit at the position");
    int last = first;
    while (exits[(last + 1) % kWedgeScan] == side) last = (last + 1) % kWedgeScan;
    auto edge = [&](double in, double out) {
      while (std::abs(out - in) > kAngleTolerance) {
        const double mid = 0.5 * (in + out);
        (exit(dx, mid) == side ? in : out) = mid;
      }
      return in;
    };
    const double step = 2.0 * kPi / kWedgeScan;
    NonlinearWedge w;
    w.position = dx;
    w.start = edge(first * step, (first - 1) * step);
    w.end = edge(last * step, (last + 1) * step);
    if (w.end < w.start) w.end += 2.0 * kPi;
    w.integrations = integrations - before;
    return w;
  }

  int integrations = 0;

 private:
  const NeckClassifier& neck_;
  const PositionEnergy& energy_;
};

struct Orbit {
  std::string label, note;
  State initial;
  NeckResult outcome;
  std::vector<double> t;
  std::vector<State> z;
};

// The nonlinear orbit from z0 sampled every dt until it leaves the box |dx| <= X, |dy| <= Y
// or reaches t_end.
Orbit sample(const DynamicalSystem& system, const State& eq, const State& z0, double t_end,
             double dt, double X, double Y) {
  FlowOptions options;
  for (double t = dt; t < t_end; t += dt) options.output_times.push_back(t);
  std::vector<FlowEvent> events;
  for (int i = 0; i < 2; ++i) {
    const double L = i == 0 ? X : Y;
    events.push_back(
        {"box", [i, L, eq](double, const Eigen::VectorXd& z) { return std::abs(z[i] - eq[i]) - L; },
         EventDirection::kIncreasing, true});
  }
  const FlowResult r = integrate(system, Eigen::VectorXd(z0), 0.0, t_end, events, options);
  if (!r.ok()) throw std::runtime_error("orbit integration failed: " + r.message);
  Orbit o;
  o.initial = z0;
  o.t.push_back(0.0);
  o.z.push_back(z0);
  for (const FlowSample& s : r.samples) {
    o.t.push_back(s.t);
    o.z.push_back(State(s.z));
  }
  o.t.push_back(r.t_final);
  o.z.push_back(State(r.z_final));
  return o;
}

void require(const Orbit& o, NeckOutcome expected) {
  if (o.outcome.outcome != expected) {
    throw std::logic_error("orbit " + o.label + " (" + o.note + ") is labelled " +
                           to_string(expected) + " but the neck classifier says " +
                           to_string(o.outcome.outcome));
  }
}

nlohmann::json state_json(const State& z) {
  return {z[0], z[1], z[2], z[3]};
}

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  const double h = args["h"];

  // The model and the shifted L1.
  const ModelEntry& entry = find_model("pcr3bp");
  const ParameterValues values = resolve_parameters(entry.name, entry.parameters,
                                                    {{"mu", format_number(args["mu"])},
                                                     {"drag", "external"},
                                                     {"c_h", format_number(args["c_h"])}});
  const std::unique_ptr<DynamicalSystem> system = entry.make_system(values);
  const Saddle general = analyze_saddle(*system, find_equilibrium(entry, values, "L1").guess);
  const TwoDofSaddle saddle = two_dof_saddle(general);  // for the paper's 2-D linear geometry
  const State& eq = saddle.state();

  // Linear: the ellipse of transition; effective conservative system: strips, periodic orbit.
  const LinearTransitionBoundary linear(saddle.linearization, saddle.normal_form, h);
  const ConfigurationRegion region = configuration_region(linear);
  if (region.shape != RegionShape::kEllipse) {
    throw std::logic_error("the linear region is not an ellipse: is there damping?");
  }
  const Ellipse2& ellipse = region.ellipse;
  TwoDofLinearization effective = saddle.linearization;
  effective.D.setZero();
  effective.A = effective.M;
  const SaddleNormalForm effective_nf = compute_normal_form(effective);
  const LinearTransitionBoundary tube(effective, effective_nf, h, TubeBranch::kStable);
  const LinearTransitionBoundary unstable_tube(effective, effective_nf, h, TubeBranch::kUnstable);
  const ConfigurationRegion s1 = configuration_region(tube);
  const ConfigurationRegion s2 = configuration_region(unstable_tube);

  // The neck: the bounding sections beyond every state of energy h over the linear ellipse.
  const PositionEnergy energy(*system, general, h, EnergyMode::kQuadratic);
  double reach = 0.0;
  {
    const NeckCoordinate xi(general);
    for (const Eigen::Vector2d& x : ellipse.sample(72)) {
      const auto m = energy.momenta(x);
      if (!m) continue;
      for (int k = 0; k < 16; ++k) {
        reach = std::max(reach, std::abs(xi(energy.state(x, m->momentum(2.0 * kPi * k / 16)))));
      }
    }
  }
  NeckOptions neck_options;
  neck_options.half_width = args["neck_factor"] * reach;
  const NeckClassifier neck(*system, general, neck_options);

  // The nonlinear region.
  TransitRegionOptions options;
  options.rays = static_cast<int>(args["rays"]);
  options.tolerance = args["tolerance"];
  options.threads = static_cast<int>(args["threads"]);
  const double cpu0 = process_cpu_seconds();
  const TransitRegion transit = configuration_transit_region(
      *system, general, neck, h, EnergyMode::kQuadratic, ellipse, options);
  const double region_cpu = process_cpu_seconds() - cpu0;
  std::cout << transit.summary.BriefReport() << ", CPU " << region_cpu << " s\n";
  if (transit.summary.rays_failed > 0) {
    for (const auto& ray : transit.rays) {
      if (!ray.ok) {
        throw std::runtime_error(format_number(transit.summary.rays_failed) +
                                 " rays of the nonlinear region failed; first (angle " +
                                 format_number(ray.angle) + "): " + ray.failure);
      }
    }
  }

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(ellipse.shape);
  const Eigen::Matrix2d map = eig.operatorInverseSqrt();
  Curve nonlinear_curve, linear_curve, overlap_curve;
  auto region_csv =
      out.csv("region.csv", {"ray", "angle", "x", "y", "x_linear", "y_linear", "x_overlap",
                             "y_overlap", "radius", "minority_exit", "vx", "vy"});
  for (std::size_t k = 0; k < transit.rays.size(); ++k) {
    const TransitRegionRay& ray = transit.rays[k];
    const Eigen::Vector2d lp = ellipse.center + map * unit(ray.angle);
    const Eigen::Vector2d op = ellipse.center + std::min(ray.radius, 1.0) * map * unit(ray.angle);
    nonlinear_curve.push_back(ray.point);
    linear_curve.push_back(lp);
    overlap_curve.push_back(op);
    region_csv.row({static_cast<double>(k), ray.angle, ray.point[0], ray.point[1], lp[0], lp[1],
                    op[0], op[1], ray.radius, static_cast<double>(ray.minority_exit),
                    ray.velocity[0], ray.velocity[1]});
  }
  const BoundaryComparison comparison = compare_boundaries(nonlinear_curve, linear_curve, ellipse);

  // Lines of the picture.
  const double X = args["box"] * std::sqrt(ellipse.shape.inverse()(0, 0));
  const double Y = args["box"] * std::sqrt(ellipse.shape.inverse()(1, 1));
  struct Line {
    std::string name;
    std::vector<Eigen::Vector2d> points;
  };
  std::vector<Line> lines;
  lines.push_back({"ellipse_of_transition", ellipse.sample(kEllipsePoints)});
  lines.push_back({"periodic_orbit", periodic_orbit_projection(tube, kEllipsePoints)});
  const double extent = 3.0 * std::hypot(X, Y);
  for (const auto& [name, strip] :
       {std::pair{std::string("S1"), s1}, std::pair{std::string("S2"), s2}}) {
    for (double sign : {1.0, -1.0}) {
      lines.push_back(
          {name + (sign > 0 ? "_plus" : "_minus"),
           {sign * strip.strip_half_width * strip.strip_normal - extent * strip.strip_direction,
            sign * strip.strip_half_width * strip.strip_normal + extent * strip.strip_direction}});
    }
  }
  const ZeroVelocityCurve zvc = zero_velocity_curve(saddle.linearization, h);
  const auto branches = zvc.branches(2.0 * X, 201);
  lines.push_back({"zero_velocity_upper", branches.at(0)});
  lines.push_back({"zero_velocity_lower", branches.at(1)});
  const double d = args["bound"] * std::sqrt(ellipse.shape.inverse()(0, 0));
  lines.push_back({"n1", {Eigen::Vector2d(-d, -Y), Eigen::Vector2d(-d, Y)}});
  lines.push_back({"n2", {Eigen::Vector2d(d, -Y), Eigen::Vector2d(d, Y)}});

  // Example orbits from n1 and n2, positions inside the nonlinear region's chord.
  Classifier classifier(neck, energy);
  const auto chord1 = chord(nonlinear_curve, -d);
  const auto chord2 = chord(nonlinear_curve, d);
  if (!chord1 || !chord2) throw std::logic_error("the bounding lines miss the nonlinear region");
  auto on_line = [](const std::pair<double, double>& c, double x0, double f) {
    return Eigen::Vector2d(x0, 0.5 * (c.first + c.second) + 0.5 * f * (c.second - c.first));
  };
  const double T_end = args["t_end"];
  const double dt = 0.005;
  std::vector<Orbit> orbits;
  std::vector<NonlinearWedge> wedges;
  auto add = [&](Orbit o, NeckOutcome expected) {
    require(o, expected);
    orbits.push_back(std::move(o));
  };
  auto make = [&](const std::string& label, const std::string& note, const State& z0) {
    Orbit o = sample(*system, eq, z0, T_end, dt, X, Y);
    o.label = label;
    o.note = note;
    o.outcome = neck.classify(z0);
    ++classifier.integrations;
    return o;
  };
  {
    const NonlinearWedge w1 = classifier.wedge(on_line(*chord1, -d, 0.3), 1);
    wedges.push_back(w1);
    add(make("T", "from n1, momentum in the middle of the nonlinear wedge",
             classifier.state(w1.position, 0.5 * (w1.start + w1.end))),
        NeckOutcome::kTransitRight);
    const NonlinearWedge w2 = classifier.wedge(on_line(*chord2, d, -0.3), -1);
    wedges.push_back(w2);
    add(make("T", "from n2, momentum in the middle of the nonlinear wedge",
             classifier.state(w2.position, 0.5 * (w2.start + w2.end))),
        NeckOutcome::kTransitLeft);
  }
  nlohmann::json asymptotic;
  {
    // A: the edge of the wedge at another position on n1 (transit side, 1e-10 from the
    // non-transit side), shown until its two bracketing orbits separate.
    const NonlinearWedge w = classifier.wedge(on_line(*chord1, -d, -0.4), 1);
    const State in = classifier.state(w.position, w.start);
    const State outside = classifier.state(w.position, w.start - 2.0 * kAngleTolerance);
    Orbit a = make("A", "from n1, momentum on the edge of the nonlinear wedge", in);
    require(a, NeckOutcome::kTransitRight);  // the transit side of the bracket
    const NeckResult partner = neck.classify(outside);
    ++classifier.integrations;
    if (partner.outcome != NeckOutcome::kNonTransit) {
      throw std::logic_error("the A orbit's bracket partner is not a non-transit orbit: " +
                             to_string(partner.outcome));
    }
    const Orbit b = sample(*system, eq, outside, T_end, dt, X, Y);
    const double separate = 0.01 * ellipse.semi_axes()[1];
    std::size_t keep = std::min(a.z.size(), b.z.size());
    for (std::size_t k = 0; k + 1 < std::min(a.z.size(), b.z.size()); ++k) {
      if ((a.z[k].head<2>() - b.z[k].head<2>()).norm() > separate) {
        keep = k;
        break;
      }
    }
    asymptotic = {{"bracket_psi", 2.0 * kAngleTolerance},
                  {"transit_exit_time", a.outcome.exit_time},
                  {"non_transit_exit_time", partner.exit_time},
                  {"shown_until", a.t[keep > 0 ? keep - 1 : 0]},
                  {"separation_criterion", separate}};
    a.t.resize(keep);
    a.z.resize(keep);
    add(std::move(a), NeckOutcome::kTransitRight);
  }
  {
    // NT: from n1 inside the region, the momentum outside the wedge whose velocity points
    // most towards the saddle.
    const NonlinearWedge& w = wedges.front();
    double best = 0.0, best_vx = -INFINITY;
    for (int k = 1; k < 36; ++k) {
      const double psi = w.end + (2.0 * kPi - (w.end - w.start)) * k / 36.0;
      const double vx = system->vector_field(classifier.state(w.position, psi))[0];
      if (vx > best_vx) best_vx = vx, best = psi;
    }
    add(make("NT", "from n1 inside the region, momentum outside the nonlinear wedge",
             classifier.state(w.position, best)),
        NeckOutcome::kNonTransit);
  }

  // Orbits and wedges as CSV.
  auto orbits_csv = out.csv("orbits.csv", {"orbit", "t", "x", "y", "px", "py", "energy"});
  nlohmann::json legend = nlohmann::json::array();
  for (std::size_t k = 0; k < orbits.size(); ++k) {
    const Orbit& o = orbits[k];
    for (std::size_t i = 0; i < o.z.size(); ++i) {
      const State dz = o.z[i] - eq;
      orbits_csv.row({static_cast<double>(k), o.t[i], dz[0], dz[1], dz[2], dz[3],
                      saddle.linearization.quadratic_energy(dz)});
    }
    legend.push_back({{"label", o.label},
                      {"note", o.note},
                      {"initial_state", state_json(o.initial)},
                      {"initial_displacement", state_json(o.initial - eq)},
                      {"neck_outcome", to_string(o.outcome.outcome)},
                      {"exit_time", o.outcome.exit_time}});
  }
  auto wedges_csv = out.csv("wedges.csv", {"wedge", "kind", "x", "y", "vx", "vy"});
  nlohmann::json wedge_meta = nlohmann::json::array();
  int index = 0;
  for (const NonlinearWedge& w : wedges) {
    for (int k = 0; k < kWedgeSamples; ++k) {
      const double psi = w.start + (w.end - w.start) * k / (kWedgeSamples - 1);
      const Eigen::Vector2d v = system->vector_field(classifier.state(w.position, psi)).head<2>();
      wedges_csv.row({static_cast<double>(index), 0.0, w.position[0], w.position[1], v[0], v[1]});
    }
    nlohmann::json entry_meta = {{"wedge", index},
                                 {"kind", "nonlinear"},
                                 {"position", {w.position[0], w.position[1]}},
                                 {"psi", {w.start, w.end}},
                                 {"integrations", w.integrations}};
    wedge_meta.push_back(entry_meta);
    ++index;
    // The linear wedge at the same position: the arc whose transit matches.
    const VelocityWedges lw = velocity_wedges(linear, w.position);
    const LinearOutcome towards =
        w.position[0] < 0 ? LinearOutcome::kTransitRight : LinearOutcome::kTransitLeft;
    for (const VelocityWedge& arc : lw.wedges) {
      if (arc.transit != towards) continue;
      for (int k = 0; k < kWedgeSamples; ++k) {
        const double phi = arc.arc_start + arc.arc_length * k / (kWedgeSamples - 1);
        const Eigen::Vector2d v = (saddle.linearization.A * lw.state_at(phi)).head<2>();
        wedges_csv.row({static_cast<double>(index), 1.0, w.position[0], w.position[1], v[0], v[1]});
      }
      wedge_meta.push_back({{"wedge", index},
                            {"kind", "linear"},
                            {"position", {w.position[0], w.position[1]}},
                            {"transit", to_string(arc.transit)}});
      ++index;
    }
  }
  auto lines_csv = out.csv("lines.csv", {"curve", "x", "y"});
  nlohmann::json names = nlohmann::json::array();
  for (std::size_t k = 0; k < lines.size(); ++k) {
    for (const Eigen::Vector2d& p : lines[k].points) {
      lines_csv.row({static_cast<double>(k), p[0], p[1]});
    }
    names.push_back(lines[k].name);
  }

  // meta.json.
  auto& meta = out.meta();
  meta["description"] =
      "PCR3BP with external drag at the shifted L1 in position space: linear ellipse of "
      "transition, nonlinear region (positions over which the stable manifold at energy h "
      "passes), overlap, effective conservative strips and periodic orbit, example orbits";
  meta["parameters"] = nlohmann::json(args.values);
  meta["model"] = {{"name", "pcr3bp"}, {"parameters", to_json(values)}};
  meta["equilibrium"] = {{"name", "L1 (shifted)"}, {"state", state_json(eq)}};
  const TwoDofDampedSpectrum& sp = saddle.normal_form.damped;
  meta["spectrum"] = {{"lambda", saddle.normal_form.lambda},
                      {"omega_p", saddle.normal_form.omega_p},
                      {"beta1", sp.beta1},
                      {"beta2", sp.beta2},
                      {"delta", sp.delta},
                      {"omega_d", sp.omega_d},
                      {"coupled", saddle.normal_form.coupled}};
  meta["energy"] = {{"h", h}, {"mode", "quadratic (H2eff of the displacement)"}};
  meta["bounding_lines"] = {{"d", d}, {"box", {X, Y}}};
  meta["neck"] = {{"half_width", neck.half_width()}, {"time_limit", neck.time_limit()}};
  meta["linear_ellipse"] = {{"semi_axes", {ellipse.semi_axes()[0], ellipse.semi_axes()[1]}},
                            {"angle", ellipse.angle()},
                            {"area", ellipse.area()}};
  meta["strips"] = {{"S1_half_width", s1.strip_half_width},
                    {"S2_half_width", s2.strip_half_width},
                    {"S1_direction", {s1.strip_direction[0], s1.strip_direction[1]}},
                    {"S2_direction", {s2.strip_direction[0], s2.strip_direction[1]}}};
  meta["areas"] = {{"linear_ellipse", ellipse.area()},
                   {"linear_polygon", comparison.area_second},
                   {"nonlinear", comparison.area_first},
                   {"overlap", comparison.area_overlap},
                   {"nonlinear_over_linear", comparison.area_first / comparison.area_second},
                   {"overlap_over_linear", comparison.area_overlap / comparison.area_second},
                   {"overlap_over_nonlinear", comparison.area_overlap / comparison.area_first},
                   {"note", "polygons on the same rays; linear_ellipse is the exact area pi a b"}};
  meta["relative_hausdorff"] = comparison.relative_hausdorff;
  const TransitRegionSummary& s = transit.summary;
  meta["region"] = {
      {"rays", s.rays},
      {"rays_ok", s.rays_ok},
      {"rays_redone", s.rays_redone},
      {"integrations", s.integrations},
      {"integrations_per_ray", static_cast<double>(s.integrations) / s.rays},
      {"undecided", s.undecided},
      {"tolerance", s.tolerance},
      {"threads", s.threads},
      {"wall_seconds", s.wall_seconds},
      {"cpu_seconds", region_cpu},
      {"radius_range",
       {std::min_element(transit.rays.begin(), transit.rays.end(),
                         [](const auto& a, const auto& b) { return a.radius < b.radius; })
            ->radius,
        std::max_element(transit.rays.begin(), transit.rays.end(),
                         [](const auto& a, const auto& b) { return a.radius < b.radius; })
            ->radius}}};
  meta["orbits"] = legend;
  meta["asymptotic_orbit"] = asymptotic;
  meta["wedges"] = wedge_meta;
  meta["drawing_integrations"] = classifier.integrations;
  meta["lines"] = names;
  meta["cpu_seconds"] = process_cpu_seconds();
  meta["timing_note"] =
      "shared 2-core machine under load: wall times are inflated, CPU times (all threads) are "
      "the better guide";
  std::cout << "areas: linear " << comparison.area_second << ", nonlinear " << comparison.area_first
            << ", overlap " << comparison.area_overlap << "; relative Hausdorff "
            << comparison.relative_hausdorff << "\n";
  out.write_meta();
}

}  // namespace

int main(int argc, char** argv) {
  return run_driver(argc, argv, kStudy,
                    "PCR3BP with external drag at the shifted L1: linear and nonlinear regions of "
                    "transition in position space",
                    {{"mu", 9.537e-4},
                     {"c_h", 0.05},
                     {"h", 3e-8},
                     {"rays", 64},
                     {"tolerance", 1e-7},
                     {"threads", 0},
                     {"neck_factor", 1.5},
                     {"bound", 0.5},
                     {"box", 1.35},
                     {"t_end", 12.0}},
                    run);
}
