// Study: convergence of the nonlinear transit boundary to the linear trace as h -> 0
// (a validation; Zhong & Ross, sections 3.1.4, 4.1.4 and 5.3).
//
// Problem. For a saddle and an energy h above it, the boundary of transit orbits on a
// Poincare section at fixed initial energy is computed twice: by bisection along rays on
// the full nonlinear flow (escape::bisection_boundary with the neck classifier) and as the
// trace of the linear transition ellipsoid (escape::LinearTransitionBoundary). With the
// section's offset from the saddle scaled like sqrt(h), the linear picture is the same up
// to scale at every h, so the relative distance between the two (in the linear trace's
// normalized coordinates, where it is the unit circle) measures the nonlinear terms only:
//   d_rel = Hausdorff(bisection, linear) / trace size ~ size^p,  size ~ sqrt(h),
// p = 1 when the vector field has quadratic terms (the PCR3BP: cubic terms of the
// potential), p = 2 when its lowest nonlinear terms are cubic (the ball: H is even in z).
// Also compared: the areas of the two regions and of their overlap, and the worst case of
// the linear picture located between the rays (escape::locate_linear_error: the largest
// |r(theta) - 1| by bisection rays and NLopt in the angle, seeded by the 64 rays), which
// the rays' relative Hausdorff distance only bounds from below.
//
// Systems (damped saddles, as bisection on the transition ellipsoid's trace needs):
//   ball_stationary  ball on the stationary surface, internal damping c_d (default 2, as in
//                    the figures), full energy H - H(z*) = h, section x = d;
//   ball_rotating    the same on the surface rotating with omega = 1 (coupled);
//   pcr3bp           Sun-Jupiter PCR3BP (mu = 9.537e-4) with external drag c_h = 0.05 at
//                    the shifted L1, quadratic energy H2eff = h (the paper's section 5.3
//                    choice: initial conditions = equilibrium + linear state), section
//                    dx = d.
// Energies: `energies` values h0 10^(-decades k / (energies - 1)), offsets d0 sqrt(h / h0).
//
// Output (directory = first argument, default out/boundary_convergence):
//   convergence.csv  one row per system and energy: system (index), h, offset, trace
//                    semi-axes, size, rays_ok, integrations, undecided, relative Hausdorff,
//                    relative areas (linear polygon, bisection, overlap), area error,
//                    symmetric difference, neck half width, wall and CPU seconds
//   boundaries.csv   system, energy index, ray angle, bisection (u, v), linear (u, v) at the
//                    same angle, radius of the bisection point in trace units
//   meta.json        parameters, systems, fitted orders (least squares in log-log), per
//                    energy integrations and wall / CPU times and the located worst case
//                    (worst_case: max_distance_linear, its angle and signed r - 1, the
//                    rays' largest |r - 1|, ray solves, stop), fitted too
//
// Usage: study_boundary_convergence [OUTPUT_DIR] [NAME=VALUE ...]

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/linear_error.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/power_law_fit.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

const std::string kStudy = "boundary_convergence";

struct SystemCase {
  std::string name;
  std::string description;
  std::string model;
  std::map<std::string, std::string> overrides;
  std::string equilibrium;
  EnergyMode mode = EnergyMode::kFull;
  double h0 = 0.0;  // largest energy
  double d0 = 0.0;  // section offset at h0
  double expected_order = 0.0;
};

// The linear trace's point in the direction `angle` of its normalized coordinates (the
// rays' parametrization, bisection_boundary.hpp).
Eigen::Vector2d trace_point(const Ellipse2& trace, double angle) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(trace.shape);
  return trace.center +
         eig.operatorInverseSqrt() * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

struct Row {
  double h = 0.0, offset = 0.0, major = 0.0, minor = 0.0;
  BoundarySummary summary;
  BoundaryComparison comparison;
  double area_error = 0.0, symmetric_difference = 0.0, half_width = 0.0;
  double wall = 0.0, cpu = 0.0;
  LinearErrorSummary worst;
};

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  const int energies = static_cast<int>(args["energies"]);
  const double decades = args["decades"];
  if (energies < 3) throw std::invalid_argument("energies must be >= 3");
  if (!(decades > 0.0)) throw std::invalid_argument("decades must be > 0");

  const std::vector<SystemCase> systems = {
      {"ball_stationary",
       "ball rolling on the stationary saddle surface, internal damping c_d, full energy",
       "ball",
       {{"omega", "0"}, {"c_d", format_number(args["c_d"])}},
       "saddle",
       EnergyMode::kFull,
       args["ball_h0"],
       args["ball_d0"],
       2.0},
      {"ball_rotating",
       "ball rolling on the surface rotating with omega, internal damping c_d, full energy",
       "ball",
       {{"omega", format_number(args["omega"])}, {"c_d", format_number(args["c_d"])}},
       "saddle",
       EnergyMode::kFull,
       args["ball_h0"],
       args["ball_d0"],
       2.0},
      {"pcr3bp",
       "Sun-Jupiter PCR3BP with external drag c_h at the shifted L1, quadratic energy H2eff",
       "pcr3bp",
       {{"mu", format_number(args["mu"])},
        {"drag", "external"},
        {"c_h", format_number(args["c_h"])}},
       "L1",
       EnergyMode::kQuadratic,
       args["pcr3bp_h0"],
       args["pcr3bp_d0"],
       1.0},
  };

  BisectionOptions options;
  options.rays = static_cast<int>(args["rays"]);
  options.tolerance = args["tolerance"];
  options.threads = static_cast<int>(args["threads"]);

  auto table = out.csv("convergence.csv",
                       {"system", "h", "offset", "trace_major", "trace_minor", "size", "rays_ok",
                        "integrations", "undecided", "relative_hausdorff", "relative_area_linear",
                        "relative_area_bisection", "relative_area_overlap", "area_error",
                        "symmetric_difference", "neck_half_width", "wall_seconds", "cpu_seconds"});
  auto curves = out.csv("boundaries.csv",
                        {"system", "energy", "angle", "u", "v", "u_linear", "v_linear", "radius"});
  nlohmann::json systems_meta = nlohmann::json::array();
  nlohmann::json fits = nlohmann::json::object();
  long total_integrations = 0;

  for (std::size_t s = 0; s < systems.size(); ++s) {
    const SystemCase& c = systems[s];
    const ModelEntry& entry = find_model(c.model);
    const ParameterValues values = entry.resolve(c.overrides);
    const std::shared_ptr<const DynamicalSystem> system = entry.make_system(values);
    const Saddle general_saddle =
        analyze_saddle(*system, find_equilibrium(entry, values, c.equilibrium).guess);
    // The fixed-size form for the 2-DOF spectrum and normal form the summary reports.
    const TwoDofSaddle saddle = two_dof_saddle(general_saddle);

    std::vector<Row> rows;
    nlohmann::json per_energy = nlohmann::json::array();
    for (int k = 0; k < energies; ++k) {
      Row row;
      row.h = c.h0 * std::pow(10.0, -decades * k / (energies - 1));
      row.offset = c.d0 * std::sqrt(row.h / c.h0);
      const TransitProblem problem(system, general_saddle,
                                   make_section(0, row.offset, entry.coordinate_names), row.h,
                                   c.mode);
      if (!problem.reaches_section()) {
        throw std::runtime_error(c.name + ": empty linear trace at h = " + format_number(row.h) +
                                 ": " + reference_trace(problem, 8).reason);
      }
      const Ellipse2 reference = reference_ellipse(problem);
      row.major = reference.semi_axes()[0];
      row.minor = reference.semi_axes()[1];

      // The neck: `neck_factor` times the largest |xi| the section reaches on the trace.
      options.neck_factor = args["neck_factor"];
      const auto wall0 = std::chrono::steady_clock::now();
      const double cpu0 = process_cpu_seconds();
      const TransitBoundary boundary = bisection_boundary(problem, options);
      row.cpu = process_cpu_seconds() - cpu0;
      row.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      row.summary = boundary.summary;
      row.half_width = boundary.bisection->neck_half_width;
      if (!boundary.closed()) {
        throw std::runtime_error(c.name + " at h = " + format_number(row.h) + ": " +
                                 format_number(row.summary.rays_failed) +
                                 " rays failed; first: " + boundary.first_failure());
      }
      // Both polygons at the rays' angles, so they are compared vertex for vertex.
      Curve nonlinear, linear_points;
      for (const BoundaryPoint& ray : boundary.points) {
        const Eigen::Vector2d lp = trace_point(reference, ray.angle);
        nonlinear.emplace_back(ray.point[0], ray.point[1]);
        linear_points.push_back(lp);
        curves.row({static_cast<double>(s), static_cast<double>(k), ray.angle, ray.point[0],
                    ray.point[1], lp[0], lp[1], ray.radius});
      }
      row.comparison = compare_boundaries(nonlinear, linear_points, reference);
      LinearErrorOptions worst_options;
      worst_options.bisection = options;
      row.worst = locate_linear_error(problem, boundary, worst_options);
      const BoundaryComparison& m = row.comparison;
      row.area_error = std::abs(m.area_first / m.area_second - 1.0);
      row.symmetric_difference =
          (m.area_first + m.area_second - 2.0 * m.area_overlap) / m.area_second;
      total_integrations += row.summary.integrations;
      table.row({static_cast<double>(s), row.h, row.offset, row.major, row.minor, row.major,
                 static_cast<double>(row.summary.rays_ok),
                 static_cast<double>(row.summary.integrations),
                 static_cast<double>(row.summary.undecided), m.relative_hausdorff,
                 m.relative_area_second, m.relative_area_first, m.relative_area_overlap,
                 row.area_error, row.symmetric_difference, row.half_width, row.wall, row.cpu});
      per_energy.push_back(
          {{"h", row.h},
           {"offset", row.offset},
           {"integrations", row.summary.integrations},
           {"integrations_per_ray", static_cast<double>(row.summary.integrations) / options.rays},
           {"undecided", row.summary.undecided},
           {"relative_hausdorff", m.relative_hausdorff},
           {"wall_seconds", row.wall},
           {"cpu_seconds", row.cpu},
           {"threads", row.summary.threads},
           {"worst_case",
            {{"max_distance_linear", row.worst.farthest.distance},
             {"angle", row.worst.farthest.point.angle},
             {"signed", row.worst.farthest.signed_distance},
             {"max_distance_rays", max_radial_distance(boundary.radii())},
             {"min_distance_linear", row.worst.nearest.distance},
             {"evaluations", row.worst.evaluations},
             {"integrations", row.worst.integrations},
             {"converged", row.worst.converged()},
             {"stop", to_string(row.worst.stop())},
             {"cpu_seconds", row.worst.cpu_seconds}}}});
      std::cout << c.name << " h = " << row.h << " d = " << row.offset
                << ": d_rel = " << m.relative_hausdorff
                << ", located max |r - 1| = " << row.worst.farthest.distance << " ("
                << row.worst.evaluations << " ray solves, " << to_string(row.worst.stop()) << "), "
                << boundary.message << ", CPU " << row.cpu << " s\n";
      rows.push_back(row);
    }

    std::vector<double> size, hausdorff, area, symmetric, worst;
    for (const Row& r : rows) {
      size.push_back(r.major);
      worst.push_back(r.worst.farthest.distance);
      hausdorff.push_back(r.comparison.relative_hausdorff);
      area.push_back(r.area_error);
      symmetric.push_back(r.symmetric_difference);
    }
    auto fit_json = [](const PowerLawFit& f) {
      return nlohmann::json{{"order", f.order},
                            {"prefactor", f.prefactor},
                            {"rms_log_residual", f.rms_residual},
                            {"local_orders", f.local_orders}};
    };
    const PowerLawFit fit = fit_power_law(size, hausdorff);
    fits[c.name] = {{"relative_hausdorff", fit_json(fit)},
                    {"area_error", fit_json(fit_power_law(size, area))},
                    {"symmetric_difference", fit_json(fit_power_law(size, symmetric))},
                    {"max_distance_linear", fit_json(fit_power_law(size, worst))},
                    {"expected_order", c.expected_order}};
    const TwoDofDampedSpectrum& spectrum = saddle.normal_form.damped;
    systems_meta.push_back({{"name", c.name},
                            {"description", c.description},
                            {"model", c.model},
                            {"parameters", to_json(values)},
                            {"equilibrium", c.equilibrium},
                            {"equilibrium_state", to_json(saddle.state())},
                            {"energy_mode", to_string(c.mode)},
                            {"h0", c.h0},
                            {"d0", c.d0},
                            {"lambda", saddle.normal_form.lambda},
                            {"omega_p", saddle.normal_form.omega_p},
                            {"beta1", spectrum.beta1},
                            {"beta2", spectrum.beta2},
                            {"delta", spectrum.delta},
                            {"coupled", saddle.normal_form.coupled},
                            {"expected_order", c.expected_order},
                            {"energies", per_energy}});
    std::cout << c.name << ": fitted order " << fit.order << " (expected about " << c.expected_order
              << ")\n";
  }

  auto& meta = out.meta();
  meta["description"] =
      "relative Hausdorff distance between the bisection boundary and the linear trace on a "
      "section at offset d0 sqrt(h / h0), fitted as d_rel ~ size^p (size = the trace's major "
      "semi-axis, proportional to sqrt(h))";
  meta["parameters"] = nlohmann::json(args.values);
  meta["bisection"] = {{"rays", options.rays},
                       {"tolerance", options.tolerance},
                       {"threads", options.threads},
                       {"flow", "neck classifier defaults (CVODES Adams, rtol 1e-12, atol 1e-14)"}};
  meta["systems"] = systems_meta;
  meta["fits"] = fits;
  meta["total_integrations"] = total_integrations;
  meta["cpu_seconds"] = process_cpu_seconds();
  meta["hardware_threads"] = std::thread::hardware_concurrency();
  meta["timing_note"] =
      "measured on a shared 2-core machine under load: wall times are inflated, CPU times "
      "(all threads) are the better guide";
  meta["files_note"] = "convergence.csv system = index into systems";
  out.write_meta();
}

}  // namespace

int main(int argc, char** argv) {
  return run_driver(argc, argv, kStudy,
                    "convergence of the bisection boundary to the linear trace as h -> 0",
                    {{"rays", 64},
                     {"tolerance", 1e-8},
                     {"threads", 0},
                     {"energies", 6},
                     {"decades", 2},
                     {"neck_factor", 5},
                     {"c_d", 2.0},
                     {"omega", 1.0},
                     {"ball_h0", 0.04},
                     {"ball_d0", -0.04},
                     {"mu", 9.537e-4},
                     {"c_h", 0.05},
                     {"pcr3bp_h0", 1e-4},
                     {"pcr3bp_d0", -0.003}},
                    run);
}
