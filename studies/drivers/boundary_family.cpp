// Study: the boundary of transit orbits on a fixed section as a family, in the energy h and
// in the damping c_d (c_h = c_d / I), for the ball on the rotating surface (Zhong & Ross,
// section 4.1.4 and the discussion of figure "R: dissipative position space": "An increase
// of energy gives more transit orbits, while an increase in damping reduces the proportion
// of transit orbits").
//
// Problem. On the section Sigma: x = section_x (free coordinates (y, p_y), p_x closed by
// the full energy E = H - H(z*) = h towards the saddle) the transit orbits of energy h fill
// a disc bounded by W^s ∩ {E = h} ∩ Sigma. For each member of the two families
//   energy:  h in energies (c_d fixed),       damping: c_d in dampings (h fixed),
// the boundary is computed by bisection along rays (bisection_boundary.hpp, the reference
// method) and, for c_d > 0, as the trace of the nonlinear transition ellipsoid
// (nonlinear_transition_ellipsoid.hpp), compared along the rays (radial_deviation); the
// linear trace (an ellipse) is the ray origin and normalization. Areas: the bisection area is the
// trapezoidal rule of (1/2) r(theta)^2 over the equally spaced rays in the linear trace's
// normalized coordinates (spectrally accurate for a smooth star-shaped curve), times the
// normalization's Jacobian.
//
// The same members by the stable-manifold machinery continued in the parameter
// (continue_manifold_boundary: each member warm-started from the previous ones), compared ray
// by ray with bisection; both families are continued past the members until the manifold
// boundary stops existing (bracketed).
//
// Where the region vanishes. The region on Sigma is empty exactly when the transition
// ellipsoid does not reach the plane x = section_x. Linear: bisection on the damping (or
// energy) on the emptiness of the linear trace (exact). Nonlinear, two estimates: (1)
// bisection in the parameter on whether the bisection boundary exists (its rays start at the
// linear trace's centre, which must be a transit orbit), then its area 100 and 200
// resolutions inside extrapolated linearly to zero (the area of a plane's cut through a
// convex surface vanishes linearly at tangency); (2) the area of the manifold family's last
// three members (a parabola) extrapolated to zero.
//
// Output (directory = first argument, default out/boundary_family):
//   members.csv   family (0 energy, 1 damping), member, h, c_d, c_h, linear_area,
//                 bisection_area, polygon_area, nonlinear_area, relative_area (bisection /
//                 linear), linear_vs_bisection (relative Hausdorff), nonlinear_vs_bisection
//                 (ray by ray, relative; -1 without damping), bisection_integrations,
//                 nonlinear_integrations, manifold_area, manifold_vs_bisection (ray by ray,
//                 relative; -1 without damping)
//   manifold_members.csv  family, parameter, requested, area, linear_area, shots,
//                 start_shots, started_from_guess: every member of the continued families
//   curves.csv    curve, family, member, method (0 linear trace, 1 bisection, 2 nonlinear
//                 trace, 3 stable manifold), y, py, pbar2 (section coordinates, displacements)
//   meta.json     parameters, the members, the thresholds with their checks, timings
//
// Usage: study_boundary_family [OUTPUT_DIR] [NAME=VALUE ...]

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/manifold_boundary_family.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

const std::string kStudy = "boundary_family";
const std::vector<std::string> kNames = {"x", "y", "px", "py"};

BallParameters ball_parameters(const StudyArgs& args, double c_d) {
  BallParameters p;
  p.omega = args["omega"];
  p.c_d = c_d;
  p.I = args["I"];
  validate_parameters<BallOnSurface>(p);
  return p;
}

// The transit problem of one member: the ball at (h, c_d) on the section x = section_x.
TransitProblem ball_problem(const StudyArgs& args, double h, double c_d) {
  const std::shared_ptr<const DynamicalSystem> system =
      make_system(BallOnSurface(ball_parameters(args, c_d)));
  return TransitProblem(system, analyze_saddle(*system, Eigen::VectorXd::Zero(kStateDimension)),
                        make_section(0, args["section_x"], kNames), h, EnergyMode::kFull);
}

// The bisection boundary of one member (the neck 5x the linear trace's reach in xi).
TransitBoundary bisect(const TransitProblem& problem, const StudyArgs& args) {
  BisectionOptions options;
  options.rays = static_cast<int>(args["rays"]);
  options.tolerance = args["bisection_tolerance"];
  return bisection_boundary(problem, options);
}

// The area of the bisection region at (h, c_d), or nothing where there is none to bisect
// (no linear trace, or its centre is not a transit orbit: the region has left it).
std::optional<double> bisection_area(const StudyArgs& args, double h, double c_d) {
  const TransitProblem problem = ball_problem(args, h, c_d);
  if (!problem.reaches_section()) return std::nullopt;
  try {
    const TransitBoundary bisection = bisect(problem, args);
    if (!bisection.closed()) return std::nullopt;
    return std::abs(polygon_area(bisection.curve()));
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

// Where the nonlinear region vanishes, from bisection: the parameter up to which the
// bisection boundary exists (bisected between `inside` and `outside` to `resolution`), then
// the areas at 100 and 200 resolutions inside it extrapolated linearly to zero (the area of a
// plane's cut through a convex surface vanishes linearly at tangency).
// Bisection on a monotone predicate empty(x), false at `full` and true at `empty` (either
// may be the larger): the bracket [last full, first empty] narrowed to `tolerance`.
std::pair<double, double> bisect_emptiness(const std::function<bool(double)>& empty, double full,
                                           double empty_end, double tolerance) {
  while (std::abs(empty_end - full) > tolerance) {
    const double mid = 0.5 * (full + empty_end);
    (empty(mid) ? empty_end : full) = mid;
  }
  return {full, empty_end};
}

double bracket_middle(const std::pair<double, double>& bracket) {
  return 0.5 * (bracket.first + bracket.second);
}

struct NonlinearThreshold {
  double exists_up_to = 0.0;
  double estimate = 0.0;
  double offset = 0.0;
  double area_near = 0.0, area_far = 0.0;
};

NonlinearThreshold nonlinear_threshold(const std::function<std::optional<double>(double)>& area,
                                       double inside, double outside, double resolution) {
  std::tie(inside, outside) =
      bisect_emptiness([&](double x) { return !area(x); }, inside, outside, resolution);
  NonlinearThreshold t;
  t.exists_up_to = inside;
  const double step = inside - 100.0 * resolution * (outside > inside ? 1.0 : -1.0);
  const auto a1 = area(step);
  const auto a2 = area(2.0 * step - inside);
  if (!a1 || !a2) throw std::runtime_error("nonlinear threshold: no area just inside");
  t.area_near = *a1;
  t.area_far = *a2;
  t.offset = std::abs(inside - step);
  t.estimate = step + (inside - step) * (*a1) / (*a2 - *a1);
  return t;
}

struct Member {
  int family = 0, index = 0;
  double h = 0.0, c_d = 0.0;
  nlohmann::json json;
  std::vector<double> row;
};

// One member: linear trace, bisection boundary and (damped) nonlinear trace; curves go to
// `curves` as rows.
Member run_member(int family, int index, const StudyArgs& args, double h, double c_d,
                  const ManifoldFamilyMember* manifold, CsvWriter& curves, int* curve_index) {
  const auto start = std::chrono::steady_clock::now();
  Member m;
  m.family = family;
  m.index = index;
  m.h = h;
  m.c_d = c_d;
  const double I = args["I"];
  const TransitProblem problem = ball_problem(args, h, c_d);
  const int rays = static_cast<int>(args["rays"]);
  const ReferenceTrace linear = reference_trace(problem, rays);
  m.json = {
      {"family", family == 0 ? "energy" : "damping"}, {"h", h}, {"c_d", c_d}, {"c_h", c_d / I}};
  if (linear.empty) {
    throw std::runtime_error("member h = " + format_number(h) + ", c_d = " + format_number(c_d) +
                             ": the linear trace is empty (" + linear.reason +
                             "); choose members inside the thresholds");
  }
  auto write_curve = [&](int method, const std::vector<Eigen::Vector2d>& points) {
    for (const auto& p : points) {
      curves.row({static_cast<double>(*curve_index), static_cast<double>(family),
                  static_cast<double>(index), static_cast<double>(method), p[0], p[1], p[1] / I});
    }
    ++*curve_index;
  };
  const Curve linear_points(linear.points.begin(), linear.points.end());
  write_curve(0, linear_points);

  const TransitBoundary bisection = bisect(problem, args);
  if (!bisection.closed()) {
    throw std::runtime_error("bisection failed on some rays: " + bisection.message);
  }
  const Curve bisection_points = bisection.curve();
  write_curve(1, bisection_points);
  const Ellipse2 ref = reference_ellipse(problem);
  const std::vector<double> radii = bisection.radii();
  const double bisection_area = ray_area(radii, ref);
  const double polygon = polygon_area(bisection_points);
  const BoundaryComparison vs_linear = compare_boundaries(linear_points, bisection_points, ref);

  // The nonlinear ellipsoid's trace, ray by ray against bisection.
  double nonlinear_area = -1.0, ray_deviation = -1.0;
  long nonlinear_integrations = 0;
  if (c_d > 0.0) {
    const TransitBoundary trace =
        nonlinear_ellipsoid_boundary(problem, static_cast<int>(args["trace_points"]));
    // Meridians where the scrambled parametrization jumps are skipped (reported); the
    // points found are exact. With too few, the comparison is not available (-1).
    m.json["nonlinear_trace_points"] = {trace.points_ok(), trace.points.size()};
    if (trace.points_ok() >= 3) {
      nonlinear_integrations = trace.summary.integrations;
      write_curve(2, trace.ordered_curve());
      ray_deviation = radial_deviation(trace.curve(), radii, ref);
      nonlinear_area = polygon_area(trace.ordered_curve());
    } else {
      m.json["nonlinear_trace_failure"] = trace.message;
    }
  }
  // The manifold family's member at this parameter (continued, see main), ray by ray.
  double manifold_area = -1.0, manifold_distance = -1.0;
  if (manifold != nullptr) {
    write_curve(3, manifold->boundary.curve());
    manifold_area = manifold->area;
    const Curve a = normalize(manifold->boundary.curve(), ref);
    const Curve r = normalize(bisection_points, ref);
    if (a.size() != r.size()) throw std::runtime_error("manifold member with missing rays");
    manifold_distance = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      manifold_distance = std::max(manifold_distance, (a[i] - r[i]).norm());
    }
    m.json["manifold"] = manifold->boundary.message;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.json["manifold_area"] = manifold_area;
  m.json["manifold_vs_bisection_ray_by_ray"] = manifold_distance;
  m.json["linear_area"] = ref.area();
  m.json["bisection_area"] = bisection_area;
  m.json["polygon_area"] = polygon;
  m.json["nonlinear_trace_polygon_area"] = nonlinear_area;
  m.json["relative_area"] = bisection_area / ref.area();
  m.json["linear_vs_bisection_hausdorff"] = vs_linear.relative_hausdorff;
  m.json["nonlinear_vs_bisection_ray_by_ray"] = ray_deviation;
  m.json["bisection"] = bisection.message;
  m.json["bisection_integrations"] = bisection.summary.integrations;
  m.json["nonlinear_integrations"] = nonlinear_integrations;
  m.json["neck_half_width"] = bisection.bisection->neck_half_width;
  m.json["wall_seconds"] = wall;
  m.row = {static_cast<double>(family),
           static_cast<double>(index),
           h,
           c_d,
           c_d / I,
           ref.area(),
           bisection_area,
           polygon,
           nonlinear_area,
           bisection_area / ref.area(),
           vs_linear.relative_hausdorff,
           ray_deviation,
           static_cast<double>(bisection.summary.integrations),
           static_cast<double>(nonlinear_integrations),
           manifold_area,
           manifold_distance};
  std::cout << "  h " << h << ", c_d " << c_d << ": area " << bisection_area << " (linear "
            << ref.area() << "), nonlinear trace vs bisection " << ray_deviation
            << ", manifold vs bisection " << manifold_distance << ", " << wall << " s\n";
  return m;
}

// The manifold family (continue_manifold_boundary) over `parameters`, continued towards
// `beyond` until its boundary stops existing. family 0: in h (c_d = c_d_fixed), 1: in c_d.
ManifoldFamily manifold_family(int family, const StudyArgs& args,
                               const std::vector<double>& parameters, double beyond) {
  ManifoldFamilyOptions options;
  options.boundary.points = static_cast<int>(args["rays"]);
  options.boundary.tolerance = args["bisection_tolerance"];
  options.parameters = parameters;
  options.beyond = beyond;
  options.min_step = family == 0 ? 1e-5 : 1e-3;
  const double c_fixed = args["c_d_fixed"], h_fixed = args["h_fixed"];
  return continue_manifold_boundary(
      [=, &args](double p) {
        return family == 0 ? ball_problem(args, p, c_fixed) : ball_problem(args, h_fixed, p);
      },
      options);
}

const ManifoldFamilyMember* requested_member(const ManifoldFamily& family, double parameter) {
  for (const auto& m : family.members) {
    if (m.requested && m.parameter == parameter) return &m;
  }
  return nullptr;
}

// Where the area of the family's last three members extrapolates to zero (a parabola
// through them in the parameter; the area of a plane's cut through a convex surface
// vanishes linearly near tangency, so this is a local estimate).
double area_root(const ManifoldFamily& family) {
  const auto& ms = family.members;
  if (ms.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = ms.size();
  Eigen::Matrix3d v;
  Eigen::Vector3d a;
  for (int i = 0; i < 3; ++i) {
    const double x = ms[n - 3 + i].parameter - ms[n - 1].parameter;
    v.row(i) << 1.0, x, x * x;
    a[i] = ms[n - 3 + i].area;
  }
  const Eigen::Vector3d c = v.fullPivLu().solve(a);
  // The root of c0 + c1 x + c2 x^2 nearest to the last member, on the side away from the others.
  const double direction = ms[n - 1].parameter > ms[n - 2].parameter ? 1.0 : -1.0;
  double best = std::numeric_limits<double>::quiet_NaN();
  const double disc = c[1] * c[1] - 4.0 * c[2] * c[0];
  std::vector<double> roots;
  if (std::abs(c[2]) < 1e-14 * std::abs(c[1])) {
    roots.push_back(-c[0] / c[1]);
  } else if (disc >= 0.0) {
    roots.push_back((-c[1] + std::sqrt(disc)) / (2.0 * c[2]));
    roots.push_back((-c[1] - std::sqrt(disc)) / (2.0 * c[2]));
  }
  for (double r : roots) {
    if (direction * r >= 0.0 && (std::isnan(best) || std::abs(r) < std::abs(best))) best = r;
  }
  return ms[n - 1].parameter + best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::map<std::string, double> defaults = {
      {"omega", 1.0},    {"I", 1.4},      {"section_x", -0.02}, {"c_d_fixed", 2.0},
      {"h_fixed", 0.01}, {"rays", 24},    {"trace_points", 16}, {"bisection_tolerance", 1e-8},
      {"h_min", 0.006},  {"h_max", 0.04}, {"energies", 6},      {"c_d_max", 5.0},
      {"dampings", 6}};
  return run_driver(
      argc, argv, kStudy,
      "The transit boundary on the section x = section_x as h varies (c_d = c_d_fixed) and as "
      "c_d varies\n(h = h_fixed): energies h geometrically from h_min to h_max, dampings c_d "
      "evenly from 0 to c_d_max;\nthe thresholds where the transit region vanishes.",
      defaults, [](const StudyArgs& args) {
        StudyOutput out(kStudy, args.directory);
        const double I = args["I"];
        const double section_x = args["section_x"];
        const SectionPlane plane = make_section(0, section_x, kNames);
        const int n_h = static_cast<int>(args["energies"]);
        const int n_c = static_cast<int>(args["dampings"]);
        if (n_h < 2 || n_c < 2) throw std::invalid_argument("energies and dampings must be >= 2");
        std::vector<double> energies, dampings;
        for (int k = 0; k < n_h; ++k) {
          energies.push_back(args["h_min"] *
                             std::pow(args["h_max"] / args["h_min"], k / (n_h - 1.0)));
        }
        for (int k = 0; k < n_c; ++k) dampings.push_back(args["c_d_max"] * k / (n_c - 1.0));

        auto members_csv =
            out.csv("members.csv",
                    {"family", "member", "h", "c_d", "c_h", "linear_area", "bisection_area",
                     "polygon_area", "nonlinear_area", "relative_area", "linear_vs_bisection",
                     "nonlinear_vs_bisection", "bisection_integrations", "nonlinear_integrations",
                     "manifold_area", "manifold_vs_bisection"});
        auto curves_csv =
            out.csv("curves.csv", {"curve", "family", "member", "method", "y", "py", "pbar2"});
        int curve_index = 0;
        nlohmann::json members = nlohmann::json::array();

        // The same machinery continued: the stable-manifold boundary followed in h (down
        // from h_max, on towards 0) and in c_d (up from the first damped member, on to
        // 2 c_d_max), each until it stops existing.
        const std::vector<double> descending(energies.rbegin(), energies.rend());
        const ManifoldFamily energy_manifold =
            manifold_family(0, args, descending, 0.05 * args["h_min"]);
        const std::vector<double> damped(dampings.begin() + 1, dampings.end());
        const ManifoldFamily damping_manifold =
            manifold_family(1, args, damped, 2.0 * args["c_d_max"]);
        std::cout << "energy family, stable manifold: " << energy_manifold.summary.BriefReport()
                  << "\ndamping family, stable manifold: " << damping_manifold.summary.BriefReport()
                  << "\n";
        auto manifold_csv = out.csv("manifold_members.csv",
                                    {"family", "parameter", "requested", "area", "linear_area",
                                     "shots", "start_shots", "started_from_guess"});
        for (int f = 0; f < 2; ++f) {
          for (const auto& m : (f == 0 ? energy_manifold : damping_manifold).members) {
            const ManifoldBoundarySummary& b = m.boundary.manifold->summary;
            manifold_csv.row({static_cast<double>(f), m.parameter, m.requested ? 1.0 : 0.0, m.area,
                              m.linear_area, static_cast<double>(b.integrations),
                              static_cast<double>(b.start_iterations),
                              b.started_from_guess ? 1.0 : 0.0});
          }
        }
        std::cout << "energy family (c_d = " << args["c_d_fixed"] << "):\n";
        for (int k = 0; k < n_h; ++k) {
          const Member m =
              run_member(0, k, args, energies[k], args["c_d_fixed"],
                         requested_member(energy_manifold, energies[k]), curves_csv, &curve_index);
          members_csv.row(m.row);
          members.push_back(m.json);
        }
        std::cout << "damping family (h = " << args["h_fixed"] << "):\n";
        for (int k = 0; k < n_c; ++k) {
          const Member m =
              run_member(1, k, args, args["h_fixed"], dampings[k],
                         requested_member(damping_manifold, dampings[k]), curves_csv, &curve_index);
          members_csv.row(m.row);
          members.push_back(m.json);
        }

        // Thresholds. Linear: emptiness of the linear trace.
        const double h_fixed = args["h_fixed"], c_fixed = args["c_d_fixed"];
        auto linear_empty = [&](double c_d, double h) {
          return !ball_problem(args, h, c_d).reaches_section();
        };
        double c_hi = std::max(args["c_d_max"], 1.0);
        while (!linear_empty(c_hi, h_fixed)) {
          c_hi *= 1.5;
          if (c_hi > 1e3)
            throw std::runtime_error("the linear trace does not vanish for c_d <= 1e3");
        }
        const double c_linear = bracket_middle(
            bisect_emptiness([&](double c) { return linear_empty(c, h_fixed); }, 0.0, c_hi, 1e-10));
        const double h_linear = bracket_middle(bisect_emptiness(
            [&](double h) { return !linear_empty(c_fixed, h); }, 1e-8, args["h_max"], 1e-14));
        // Nonlinear: where the bisection boundary stops existing, between the last member and
        // the linear threshold's far side, and the area extrapolated to zero just inside it.
        const NonlinearThreshold c_threshold =
            nonlinear_threshold([&](double c) { return bisection_area(args, h_fixed, c); },
                                dampings.back(), c_linear + 0.1, 1e-5);
        const NonlinearThreshold h_threshold =
            nonlinear_threshold([&](double h) { return bisection_area(args, h, c_fixed); },
                                energies.front(), 0.9 * h_linear, 1e-8);
        std::cout << "bisection boundary exists up to c_d = " << c_threshold.exists_up_to
                  << " (areas " << c_threshold.area_near << ", " << c_threshold.area_far << " at "
                  << c_threshold.offset
                  << " and twice inside), up to h = " << h_threshold.exists_up_to << " (areas "
                  << h_threshold.area_near << ", " << h_threshold.area_far << ")\n";
        const double c_nonlinear = c_threshold.estimate;
        const double h_nonlinear = h_threshold.estimate;
        std::cout << "transit region vanishes at c_d = " << c_linear << " (linear trace), ~"
                  << c_nonlinear << " (nonlinear, extrapolated) for h = " << h_fixed
                  << "; at h = " << h_linear << " (linear), ~" << h_nonlinear
                  << " (nonlinear, extrapolated) for c_d = " << c_fixed << "\n"
                  << "manifold families: damping ends after c_d = "
                  << damping_manifold.summary.last_ok << " (area root "
                  << area_root(damping_manifold)
                  << "), energy ends after h = " << energy_manifold.summary.last_ok
                  << " (area root " << area_root(energy_manifold) << ")\n";

        auto& meta = out.meta();
        meta["description"] =
            "transit boundary on a section as a family in the energy and in the damping";
        meta["arguments"] = args.values;
        meta["model"] = {{"name", "ball on a rotating saddle surface"},
                         {"parameters", to_json(ball_parameters(args, c_fixed))},
                         {"damping", "internal, c_h = c_d / I"}};
        meta["section"] = {{"spec", plane.spec},
                           {"x", section_x},
                           {"free_coordinates", {"y", "py"}},
                           {"closed", "px, towards the saddle"}};
        meta["energy_mode"] = "full";
        meta["energies"] = energies;
        meta["dampings"] = dampings;
        meta["members"] = members;
        meta["curve_methods"] = {"linear trace", "bisection", "nonlinear ellipsoid trace",
                                 "stable manifold (continued family)"};
        auto family_json = [](const ManifoldFamily& f) {
          return nlohmann::json{{"summary", f.summary.BriefReport()},
                                {"members", f.summary.members},
                                {"failed_attempts", f.summary.failed_attempts},
                                {"warm_starts", f.summary.warm_starts},
                                {"variational_shots", f.summary.integrations},
                                {"last_ok", f.summary.last_ok},
                                {"first_failed", f.summary.first_failed},
                                {"failure", f.summary.failure},
                                {"area_root_estimate", area_root(f)},
                                {"wall_seconds", f.summary.wall_seconds}};
        };
        meta["manifold_families"] = {{"energy", family_json(energy_manifold)},
                                     {"damping", family_json(damping_manifold)}};
        meta["thresholds"] = {
            {"damping",
             {{"h", h_fixed},
              {"linear_c_d", c_linear},
              {"linear_c_h", c_linear / I},
              {"nonlinear_estimate", c_nonlinear},
              {"exists_up_to", c_threshold.exists_up_to},
              {"manifold_family_ends_after", damping_manifold.summary.last_ok},
              {"manifold_area_root", area_root(damping_manifold)},
              {"nonlinear_c_h_estimate", c_nonlinear / I}}},
            {"energy",
             {{"c_d", c_fixed},
              {"linear_h", h_linear},
              {"nonlinear_estimate", h_nonlinear},
              {"exists_up_to", h_threshold.exists_up_to},
              {"manifold_family_ends_after", energy_manifold.summary.last_ok},
              {"manifold_area_root", area_root(energy_manifold)}}},
            {"method",
             "linear: bisection on the emptiness of the linear trace (exact); nonlinear "
             "(nonlinear_estimate): bisection in the parameter on the existence of the "
             "bisection boundary (exists_up_to), then its area 100 and 200 resolutions inside "
             "extrapolated linearly to zero; manifold_area_root: the area of the continued "
             "manifold family's last three members extrapolated to zero (a parabola)"}};
        out.write_meta();
        std::cout << kStudy << ": wrote " << args.directory.string() << " in "
                  << out.elapsed_seconds() << " s\n";
      });
}
