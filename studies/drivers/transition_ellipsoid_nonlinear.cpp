// Study: the nonlinear transition ellipsoid beside the linear one, for the damped ball on the
// rotating surface (Zhong & Ross, figure "R: transition ellipsoid", section 4.1.4, and the
// closing remark: the boundary of transit orbits is the stable manifold of the saddle "as
// foliated by energy").
//
// Problem. The initial conditions of energy h asymptotic to the saddle are W^s(z*) cut by
// {E = h}, E = H - H(z*): a 2-sphere. Linearized it is the transition ellipsoid
// E^s ∩ {H2 = h} (transition_tube.cpp); here it is computed for the nonlinear ball with
// TwoDofNonlinearTransitionEllipsoid (manifolds/nonlinear_transition_ellipsoid.hpp): the linear
// ellipsoid carried towards the saddle by exp(A tau), each point integrated backward with
// the full nonlinear flow until E = h. Both are drawn in (qbar1, qbar2, pbar2) =
// (x, y, p_y / I) on the same (a, b) grid, so a grid point of the linear surface and the
// same grid point of the nonlinear one start on the same orbit near the saddle. Their cuts
// by the section Sigma: x = section_x are the linear trace (an ellipse) and the nonlinear
// trace (a meridian-by-meridian root of x(P) = section_x). The nonlinear trace is checked
// against the bisection boundary of bisection_boundary.hpp (orbits of energy h on Sigma
// classified by the neck) ray by ray: the bisection point of each ray against the
// trigonometrically interpolated nonlinear trace on the same ray, in the linear trace's
// normalized coordinates (relative to the trace's size).
//
// Output (directory = first argument, default out/transition_ellipsoid_nonlinear_rotating):
//   linear_surface.csv     i, j, side (q1 - p1 < 0: left part), state columns: L(h)
//   nonlinear_surface.csv  i, j, side, flight_time, dir1..3 (sphere_direction, for a
//                          triangulation), state columns: W^s ∩ {E = h}, a scattered
//                          sample (each pole once)
//   traces.csv             curve, state columns: the linear trace (0), the nonlinear trace
//                          (1), the bisection boundary points (2)
//   nonlinear_slices.csv   slice, x_level, state columns: W^s ∩ {E = h} cut by planes
//                          x = x_level (traces), slices 0 and last the extreme points
//   meta.json              parameters, summaries of the three methods, the comparison
//                          (ray-by-ray and polyline Hausdorff, areas), timings
//
// Usage: study_transition_ellipsoid_nonlinear_rotating [OUTPUT_DIR] [NAME=VALUE ...]

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

const std::string kStudy = "transition_ellipsoid_nonlinear_rotating";

std::vector<double> grid_row(int i, int j, double side, const BallCase& ball, const State& dz) {
  std::vector<double> row = {static_cast<double>(i), static_cast<double>(j), side};
  for (double v : state_values(ball, dz)) row.push_back(v);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const std::map<std::string, double> defaults = {{"h", 0.01},
                                                  {"c_d", 2.0},
                                                  {"I", 1.4},
                                                  {"omega", 1.0},
                                                  {"section_x", -0.02},
                                                  {"surface_rows", 13},
                                                  {"surface_columns", 24},
                                                  {"trace_points", 64},
                                                  {"bisection_rays", 48},
                                                  {"bisection_tolerance", 1e-10},
                                                  {"bracket_check", 1e-9},
                                                  {"slices", 12},
                                                  {"slice_points", 32}};
  return run_driver(
      argc, argv, kStudy,
      "The nonlinear transition ellipsoid W^s ∩ {E = h} beside the linear one, with their "
      "traces on the\nsection x = section_x and the bisection boundary there.",
      defaults, [](const StudyArgs& args) {
        StudyOutput out(kStudy, args.directory);
        const double h = args["h"];
        const BallCase ball =
            make_ball_case("dissipative", args["omega"], args["c_d"], h, args["I"]);
        const std::shared_ptr<const DynamicalSystem> general =
            make_system(BallOnSurface(ball.parameters));
        const SectionPlane plane = make_section(0, args["section_x"], {"x", "y", "px", "py"});
        const TransitProblem problem(
            general, analyze_saddle(*general, Eigen::VectorXd::Zero(kStateDimension)), plane, h,
            EnergyMode::kFull);
        const State saddle_state(problem.saddle().state());
        const TwoDofSaddle fixed = two_dof_saddle(problem.saddle());
        const LinearTransitionBoundary linear(fixed.linearization, fixed.normal_form, h);
        const int trace_points = static_cast<int>(args["trace_points"]);
        const TwoDofSectionTrace linear_trace = linear.trace(plane, trace_points);
        if (linear_trace.empty) {
          throw std::runtime_error("the linear trace is empty: " + linear_trace.reason);
        }

        // The nonlinear ellipsoid: surface and trace.
        const TwoDofNonlinearTransitionEllipsoid ellipsoid(problem.system(), problem.saddle(), h);
        const int rows = static_cast<int>(args["surface_rows"]);
        const int columns = static_cast<int>(args["surface_columns"]);
        const TwoDofEllipsoidSurface surface = ellipsoid.surface(rows, columns);
        if (surface.summary.points_ok != surface.summary.points) {
          throw std::runtime_error(surface.summary.BriefReport());
        }
        TransitBoundary trace = ellipsoid.trace(plane, trace_points);
        if (!trace.closed()) throw std::runtime_error(trace.message);
        const Ellipse2 reference = reference_ellipse(problem);
        place_on_rays(&trace, reference);
        std::cout << surface.summary.BriefReport() << "\n" << trace.message << "\n";

        // Bisection on the same section, neck wide enough to contain it.
        BisectionOptions bisection_options;
        bisection_options.rays = static_cast<int>(args["bisection_rays"]);
        bisection_options.tolerance = args["bisection_tolerance"];
        const TransitBoundary bisection = bisection_boundary(problem, bisection_options);
        std::cout << bisection.message << "\n";
        if (!bisection.closed()) {
          throw std::runtime_error("bisection failed on some rays: " + bisection.message);
        }

        // Each trace point bracketed by classified orbits along its ray from the linear
        // trace's centre: inside (1 - d) transits, outside (1 + d) does not.
        const EnergySection& section = problem.energy_section();
        const NeckClassifier neck(problem.system(), problem.saddle(), problem.neck());
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
        const double d = args["bracket_check"];
        int bracketed = 0;
        for (const BoundaryPoint& p : trace.points) {
          const Eigen::Vector2d w =
              eig.operatorSqrt() * (Eigen::Vector2d(p.point[0], p.point[1]) - reference.center);
          auto at = [&](double factor) {
            const Eigen::Vector2d uv = reference.center + eig.operatorInverseSqrt() * (factor * w);
            const auto z = section.state(uv[0], uv[1]);
            return z ? neck.classify(*z).outcome : NeckOutcome::kNonTransit;
          };
          if (at(1.0 - d / w.norm()) == NeckOutcome::kTransitRight &&
              at(1.0 + d / w.norm()) == NeckOutcome::kNonTransit) {
            ++bracketed;
          }
        }
        const Curve ordered = trace.ordered_curve();
        const std::vector<double> ray_radii = bisection.radii();
        const double radial = radial_deviation(trace.curve(), ray_radii, reference);
        const BoundaryComparison polyline =
            compare_boundaries(ordered, bisection.curve(), reference);
        const BoundaryComparison against_linear =
            compare_boundaries(linear_trace.points, bisection.curve(), reference);
        double sum_r2 = 0.0;
        for (double r : ray_radii) sum_r2 += r * r;
        // Trapezoidal (1/2) r^2 over the equally spaced rays, times the normalization's
        // Jacobian: spectrally accurate, unlike the polygon of the unevenly spread trace.
        const double bisection_area = std::numbers::pi * sum_r2 /
                                      static_cast<double>(ray_radii.size()) /
                                      std::sqrt(reference.shape.determinant());
        std::cout << "nonlinear trace: " << bracketed << "/" << trace.points.size()
                  << " points bracketed by classified orbits at +-" << d
                  << " (relative); distance to the bisection curve along the rays " << radial
                  << " (relative), polyline " << polyline.relative_hausdorff << "\n";

        // Output: both surfaces on the same grid, coloured by side of {q1 = p1}.
        std::vector<std::string> header = {"i", "j", "side"};
        for (auto& c : state_columns()) header.push_back(c);
        auto linear_csv = out.csv("linear_surface.csv", header);
        std::vector<std::string> nl_header = {"i",    "j",    "side", "flight_time",
                                              "dir1", "dir2", "dir3"};
        for (auto& c : state_columns()) nl_header.push_back(c);
        auto nonlinear_csv = out.csv("nonlinear_surface.csv", nl_header);
        for (int i = 0; i < rows; ++i) {
          for (int jj = 0; jj <= columns; ++jj) {  // the first column repeated: a closed grid
            const State dl = surface.at(i, jj % columns).linear - saddle_state;
            linear_csv.row(grid_row(i, jj, linear.critical_side(dl), ball, dl));
          }
          // The nonlinear points: a scattered sample (see the library header), each pole once.
          const bool pole = i == 0 || i == rows - 1;
          for (int j = 0; j < (pole ? 1 : columns); ++j) {
            const TwoDofEllipsoidPoint& p = surface.at(i, j);
            const State dn = p.state - saddle_state;
            const Eigen::Vector3d dir = ellipsoid.sphere_direction(p.state);
            std::vector<double> row = {static_cast<double>(i),
                                       static_cast<double>(j),
                                       linear.critical_side(dn),
                                       p.flight_time,
                                       dir[0],
                                       dir[1],
                                       dir[2]};
            for (double v : state_values(ball, dn)) row.push_back(v);
            nonlinear_csv.row(row);
          }
        }
        // The nonlinear surface sliced by planes x = const between its extremes in x (each
        // slice a trace, looser chord tolerance: for the picture).
        const EllipsoidReach x_min = ellipsoid.reach(0, -1), x_max = ellipsoid.reach(0, 1);
        if (!x_min.converged || !x_max.converged) {
          throw std::runtime_error("reach: " + x_min.failure + " " + x_max.failure);
        }
        TwoDofNonlinearEllipsoidOptions slice_options;
        slice_options.chord_tolerance = 1e-4;
        slice_options.angle_tolerance = 1e-8;
        const TwoDofNonlinearTransitionEllipsoid slicer(problem.system(), problem.saddle(), h,
                                                        slice_options);
        const int slices = static_cast<int>(args["slices"]);
        const int slice_points = static_cast<int>(args["slice_points"]);
        auto slices_csv = out.csv("nonlinear_slices.csv", [&] {
          std::vector<std::string> hd = {"slice", "x_level"};
          for (auto& c : state_columns()) hd.push_back(c);
          return hd;
        }());
        long slice_flights = 0;
        for (int k = 0; k <= slices + 1; ++k) {
          const double t = 0.5 * (1.0 - std::cos(std::numbers::pi * k / (slices + 1)));
          const double level = x_min.value + t * (x_max.value - x_min.value);
          if (k == 0 || k == slices + 1) {  // the extreme points: the caps
            const State dz = (k == 0 ? x_min.state : x_max.state) - saddle_state;
            std::vector<double> row = {static_cast<double>(k), level};
            for (double v : state_values(ball, dz)) row.push_back(v);
            slices_csv.row(row);
            continue;
          }
          const TransitBoundary slice =
              slicer.trace(make_section(0, level, {"x", "y", "px", "py"}), slice_points);
          slice_flights += slice.summary.integrations;
          for (const auto& p : slice.points) {
            if (!p.ok) continue;
            std::vector<double> row = {static_cast<double>(k), level};
            for (double v : state_values(ball, p.state - saddle_state)) row.push_back(v);
            slices_csv.row(row);
          }
        }
        std::vector<State> nonlinear_states, bisection_states;
        {
          // In the order of ordered_curve: by angle around the linear trace's centre.
          std::vector<std::pair<double, State>> keyed;
          for (const auto& p : trace.points) {
            if (p.ok) keyed.emplace_back(p.angle, p.state - saddle_state);
          }
          std::stable_sort(keyed.begin(), keyed.end(),
                           [](const auto& l, const auto& r) { return l.first < r.first; });
          for (const auto& k : keyed) nonlinear_states.push_back(k.second);
        }
        for (const auto& r : bisection.points) {
          if (r.ok) bisection_states.push_back(r.state - saddle_state);
        }
        const nlohmann::json trace_names =
            write_named_curves(out, "traces.csv", ball,
                               {{"linear_trace", linear_trace.states},
                                {"nonlinear_trace", nonlinear_states},
                                {"bisection", bisection_states}});

        auto& meta = out.meta();
        meta["description"] =
            "nonlinear transition ellipsoid W^s ∩ {E = h} beside the linear one, rotating ball";
        meta["arguments"] = args.values;
        meta["case"] = describe(ball);
        meta["section"] = {{"spec", plane.spec},
                           {"x", plane.displacement},
                           {"free_coordinates", {"y", "py"}},
                           {"closed", "px, towards the saddle"}};
        meta["energy_mode"] = "full";
        meta["traces"] = trace_names;
        meta["slices"] = {{"count", slices},
                          {"points_per_slice", slice_points},
                          {"x_min", x_min.value},
                          {"x_max", x_max.value},
                          {"x_min_linear", x_min.linear_value},
                          {"x_max_linear", x_max.linear_value},
                          {"flights", slice_flights + x_min.integrations + x_max.integrations},
                          {"chord_tolerance", slice_options.chord_tolerance},
                          {"note", "slice 0 and count + 1 are the extreme points in x"}};
        meta["surface_grid"] = {{"rows", rows},
                                {"columns", columns + 1},
                                {"parameter_a", "polar angle in [0, pi], pole normal to x"},
                                {"parameter_b", "azimuth in [0, 2 pi], first column repeated"}};
        const EllipsoidSurfaceSummary& ss = surface.summary;
        meta["nonlinear_surface"] = {
            {"points", ss.points},
            {"points_ok", ss.points_ok},
            {"integrations", ss.integrations},
            {"forward_time_tau", ss.forward_time},
            {"flight_time_range", {ss.min_flight_time, ss.max_flight_time}},
            {"max_energy_residual", ss.max_energy_residual},
            {"threads", ss.threads},
            {"wall_seconds", ss.wall_seconds}};
        const EllipsoidTraceSummary& ts = trace.ellipsoid->summary;
        meta["nonlinear_trace"] = {{"points", ts.points},
                                   {"points_ok", ts.points_ok},
                                   {"integrations", ts.integrations},
                                   {"closed", ts.closed},
                                   {"max_section_residual", ts.max_section_residual},
                                   {"max_energy_residual", ts.max_energy_residual},
                                   {"toward_saddle_fraction", ts.toward_saddle_fraction},
                                   {"threads", ts.threads},
                                   {"wall_seconds", ts.wall_seconds}};
        const BoundarySummary& bs = bisection.summary;
        meta["bisection"] = {{"rays", bs.rays},
                             {"rays_ok", bs.rays_ok},
                             {"integrations", bs.integrations},
                             {"undecided", bs.undecided},
                             {"tolerance", bs.tolerance},
                             {"neck_half_width", neck.half_width()},
                             {"threads", bs.threads},
                             {"wall_seconds", bs.wall_seconds}};
        meta["comparison"] = {
            {"trace_points_bracketed_by_classification", bracketed},
            {"nonlinear_vs_bisection_radial", radial},
            {"bracket_check_relative", d},
            {"nonlinear_vs_bisection_polyline_hausdorff", polyline.relative_hausdorff},
            {"note",
             "relative to the linear trace's size (its normalized coordinates); a trace point is "
             "bracketed when, along its ray from the linear trace's centre, the orbit of energy "
             "h at (1 - d) r transits and the one at (1 + d) r does not (the bisection "
             "criterion); the radial distance is measured along each trace point's ray to the "
             "bisection curve "
             "(its ray radii interpolated trigonometrically); the polyline distance includes "
             "the chord error of both samplings (the trace points are unevenly spread)"},
            {"linear_vs_bisection_hausdorff", against_linear.relative_hausdorff},
            {"area_linear_trace", reference.area()},
            {"area_bisection", bisection_area},
            {"area_ratio_nonlinear_to_linear", bisection_area / reference.area()}};
        out.write_meta();
        std::cout << kStudy << ": wrote " << args.directory.string() << " in "
                  << out.elapsed_seconds() << " s\n";
      });
}
