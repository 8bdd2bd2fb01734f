// Study: the nonlinear transit boundary of the spatial Sun-Jupiter CR3BP at L1 on a section,
// by bisection over S^3 and as the stable manifold of the damped saddle, against the linear
// trace (the transition ellipsoid's).
//
// Problem. Spatial CR3BP (cr3bp, preset sun-jupiter) at L1 with internal drag c_h, energy h
// above the saddle (full energy), section {dx = d} with d < 0 (the Sun's side). On the
// section the linear trace is a 3-ellipsoid in the free coordinates (dy, dz, dpy, dpz); the
// nonlinear boundary is found on rays x = c + r E u from its centre c (E = axes
// diag(semi_axes), r = 1 on the linear trace; bisection_boundary.hpp). Shown:
//   - at h = args["h"], d = args["dx"]: the boundary also as the stable manifold on the same
//     rays (stable_manifold_shooting.hpp), its radii against the bisection's;
//   - at h = args["h"], d = args["dx"]: slices of both boundaries in the planes (dy, dpy) and
//     (dz, dpz) through c. The rays' directions u are the library's quasi-uniform set on S^3
//     (BisectionOptions takes no directions of its own), so a slice draws the rays whose image
//     E u lies within a band around the plane: the part of E u off the plane at most
//     args["band"] of |E u|; beside them the linear trace's slice through c (an ellipse of
//     the shape matrix restricted to the plane) and the linear points c + E u of the same rays;
//   - against h (args["energies"] energies from h_min to h_max, log-spaced; the section
//     offset scaled like sqrt(h), d = dx sqrt(h / h), as the convergence test does): the
//     volume ratio V_nonlinear / V_linear (compare_with_linear) and the max relative radial
//     error |r - 1|, with power laws fitted to the error and to |V_nl / V_lin - 1|.
//
// Output (directory = first argument, default out/spatial_cr3bp_nonlinear):
//   points.csv   ray, ok, radius, the direction's off-plane fractions for (dy, dpy) and
//                (dz, dpz), the nonlinear point (dy, dz, dpy, dpz) and the linear one
//                (ldy, ldz, ldpy, ldpz), the stable manifold's radius_manifold and point
//                (mdy, mdz, mdpy, mdpz): every ray at the figure's energy
//   slices.csv   plane (0: (dy, dpy), 1: (dz, dpz)), u, v: the linear slices' outlines
//   sweep.csv    h, dx, rays, rays_ok, volume_ratio, max_relative_error, rms_relative_error,
//                max_radial_error, hausdorff, integrations, cpu_seconds
//   meta.json    parameters, the figure's boundary (comparison, summary, band counts), the
//                stable manifold's (difference from the bisection, cost), the sweep's fits,
//                timing
//
// Usage: study_spatial_cr3bp_nonlinear [OUTPUT_DIR] [NAME=VALUE ...]

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/linear_comparison.hpp"
#include "escape/manifolds/power_law_fit.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::string kStudy = "spatial_cr3bp_nonlinear";
constexpr int kFixed = 0;  // the section fixes x
// The slices' planes in the free coordinates (dy, dz, dpy, dpz) and the other two of each.
const std::array<std::array<int, 2>, 2> kPlanes = {{{0, 2}, {1, 3}}};
const std::array<std::array<int, 2>, 2> kOthers = {{{1, 3}, {0, 2}}};

TransitProblem make_problem(const ModelEntry& entry, const ParameterValues& values, double h,
                            double dx) {
  TransitProblem problem = make_transit_problem(entry, values, "L1", kFixed, dx, h);
  if (problem.linear_trace().toward_saddle_fraction != 1.0) {
    throw std::runtime_error("the section dx = " + format_number(dx) +
                             " at h = " + format_number(h) +
                             " is not crossed towards the saddle on the whole trace (fraction " +
                             format_number(problem.linear_trace().toward_saddle_fraction) + ")");
  }
  return problem;
}

BisectionOptions bisection_options(const StudyArgs& args, int rays) {
  BisectionOptions options;
  options.rays = rays;
  options.tolerance = args["tolerance"];
  options.threads = static_cast<int>(args["threads"]);
  return options;
}

// The part of E u off the plane, relative to |E u|.
double off_plane(const VectorXd& image, int plane) {
  const auto& o = kOthers[static_cast<std::size_t>(plane)];
  return std::hypot(image[o[0]], image[o[1]]) / image.norm();
}

nlohmann::json fit_json(const PowerLawFit& f) {
  return {{"order", f.order},
          {"prefactor", f.prefactor},
          {"rms_residual", f.rms_residual},
          {"points", f.points},
          {"local_orders", f.local_orders}};
}

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  const double h = args["h"], dx = args["dx"], c_h = args["c_h"], band = args["band"];
  const double lo = args["h_min"], hi = args["h_max"];
  const int energies = static_cast<int>(args["energies"]);
  const int rays = static_cast<int>(args["rays"]),
            sweep_rays = static_cast<int>(args["sweep_rays"]);
  if (!(h > 0.0) || !(dx < 0.0) || !(c_h >= 0.0) || !(band > 0.0 && band < 1.0) || !(lo > 0.0) ||
      !(hi > lo) || energies < 3 || rays < 16 || sweep_rays < 16) {
    throw std::invalid_argument(
        "need h > 0, dx < 0, c_h >= 0, 0 < band < 1, 0 < h_min < h_max, energies >= 3, rays "
        ">= 16, sweep_rays >= 16; got " +
        format_number(h) + ", " + format_number(dx) + ", " + format_number(c_h) + ", " +
        format_number(band) + ", " + format_number(lo) + ", " + format_number(hi) + ", " +
        format_number(energies) + ", " + format_number(rays) + ", " + format_number(sweep_rays));
  }
  const double cpu0 = process_cpu_seconds();
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values =
      entry.resolve({{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", format_number(c_h)}});

  // The figure's boundary and its slices.
  const TransitProblem problem = make_problem(entry, values, h, dx);
  const TransitBoundary boundary = bisection_boundary(problem, bisection_options(args, rays));
  if (boundary.stop != BoundaryStop::kComplete) {
    throw std::runtime_error("the boundary at h = " + format_number(h) + ": " + boundary.message);
  }
  const LinearComparison comparison = compare_with_linear(boundary);
  // The same boundary as the damped saddle's stable manifold, on the same rays: the two
  // methods answer one question, so their radii must agree.
  ManifoldShootingOptions manifold_options;
  manifold_options.rays = rays;
  manifold_options.threads = static_cast<int>(args["threads"]);
  const double manifold_cpu0 = process_cpu_seconds();
  const TransitBoundary manifold = stable_manifold_boundary(problem, manifold_options);
  const double manifold_cpu = process_cpu_seconds() - manifold_cpu0;
  if (manifold.stop != BoundaryStop::kComplete) {
    throw std::runtime_error("the stable manifold at h = " + format_number(h) + ": " +
                             manifold.message);
  }
  double max_difference = 0.0, sum_squares = 0.0;
  for (std::size_t k = 0; k < boundary.points.size(); ++k) {
    const double difference =
        std::abs(manifold.points[k].radius - boundary.points[k].radius) / boundary.points[k].radius;
    max_difference = std::max(max_difference, difference);
    sum_squares += difference * difference;
  }
  const HyperEllipsoid& e = boundary.reference;
  const MatrixXd map = e.axes * e.semi_axes.asDiagonal();
  auto points_csv = out.csv("points.csv", {"ray", "ok", "radius", "off_plane_0", "off_plane_1",
                                           "dy", "dz", "dpy", "dpz", "ldy", "ldz", "ldpy", "ldpz",
                                           "radius_manifold", "mdy", "mdz", "mdpy", "mdpz"});
  std::array<int, 2> in_band{0, 0};
  std::array<double, 2> band_max_error{0.0, 0.0};
  for (std::size_t k = 0; k < boundary.points.size(); ++k) {
    const BoundaryPoint& p = boundary.points[k];
    const VectorXd image = map * p.direction;
    const VectorXd linear = boundary.linear_point(p.direction);
    const std::array<double, 2> off{off_plane(image, 0), off_plane(image, 1)};
    for (std::size_t q = 0; q < 2; ++q) {
      if (p.ok && off[q] <= band) {
        ++in_band[q];
        band_max_error[q] = std::max(band_max_error[q], std::abs(p.radius - 1.0));
      }
    }
    const VectorXd x = p.ok ? p.point : VectorXd::Constant(4, NAN);
    const BoundaryPoint& m = manifold.points[k];
    points_csv.row({static_cast<double>(k), p.ok ? 1.0 : 0.0, p.ok ? p.radius : NAN, off[0], off[1],
                    x[0], x[1], x[2], x[3], linear[0], linear[1], linear[2], linear[3], m.radius,
                    m.point[0], m.point[1], m.point[2], m.point[3]});
  }
  // The linear slices through c: {c + y : y_J = 0, y_I^T S_II y_I <= 1}.
  auto slices_csv = out.csv("slices.csv", {"plane", "u", "v"});
  nlohmann::json slices = nlohmann::json::array();
  const int outline = static_cast<int>(args["outline_points"]);
  for (std::size_t q = 0; q < 2; ++q) {
    const auto& I = kPlanes[q];
    Eigen::Matrix2d S;
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) S(r, c) = e.shape(I[r], I[c]);
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(S);
    const Eigen::Matrix2d to_plane =
        eig.eigenvectors() * eig.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal();
    for (int k = 0; k < outline; ++k) {
      const double t = 2.0 * std::numbers::pi * k / (outline - 1);
      const Eigen::Vector2d w = to_plane * Eigen::Vector2d(std::cos(t), std::sin(t));
      slices_csv.row({static_cast<double>(q), e.center[I[0]] + w[0], e.center[I[1]] + w[1]});
    }
    const Eigen::Vector2d a = eig.eigenvalues().cwiseInverse().cwiseSqrt();
    slices.push_back({{"plane", q},
                      {"u", I[0]},
                      {"v", I[1]},
                      {"semi_axes", {a[0], a[1]}},  // largest first
                      {"rays_in_band", in_band[q]},
                      {"band_max_relative_error", band_max_error[q]}});
  }

  // The sweep in h, the offset scaled like sqrt(h).
  std::vector<double> hs, ds;
  for (int k = 0; k < energies; ++k) {
    hs.push_back(lo * std::pow(hi / lo, static_cast<double>(k) / (energies - 1)));
    ds.push_back(dx * std::sqrt(hs.back() / h));
  }
  auto sweep_csv =
      out.csv("sweep.csv", {"h", "dx", "rays", "rays_ok", "volume_ratio", "max_relative_error",
                            "rms_relative_error", "max_radial_error", "hausdorff", "integrations",
                            "cpu_seconds"});
  std::vector<double> errors, volume_errors;
  nlohmann::json sweep = nlohmann::json::array();
  for (std::size_t k = 0; k < hs.size(); ++k) {
    const double cpu_k = process_cpu_seconds();
    const TransitProblem pk = make_problem(entry, values, hs[k], ds[k]);
    const TransitBoundary bk = bisection_boundary(pk, bisection_options(args, sweep_rays));
    if (bk.stop != BoundaryStop::kComplete) {
      throw std::runtime_error("the boundary at h = " + format_number(hs[k]) + ": " + bk.message);
    }
    const LinearComparison ck = compare_with_linear(bk);
    const double cpu = process_cpu_seconds() - cpu_k;
    sweep_csv.row({hs[k], ds[k], static_cast<double>(bk.summary.rays),
                   static_cast<double>(bk.summary.rays_ok), ck.volume_ratio, ck.max_relative_error,
                   ck.rms_relative_error, ck.max_radial_error, ck.hausdorff,
                   static_cast<double>(bk.summary.integrations), cpu});
    errors.push_back(ck.max_relative_error);
    volume_errors.push_back(std::abs(ck.volume_ratio - 1.0));
    nlohmann::json row = comparison_to_json(ck);
    row["h"] = hs[k];
    row["dx"] = ds[k];
    row["rays_failed"] = bk.summary.rays_failed;
    sweep.push_back(row);
  }
  const PowerLawFit error_fit = fit_power_law(hs, errors);
  const PowerLawFit volume_fit = fit_power_law(hs, volume_errors);
  const double cpu = process_cpu_seconds() - cpu0;

  auto& meta = out.meta();
  meta["description"] =
      "Spatial Sun-Jupiter CR3BP at L1 with internal drag: the nonlinear transit boundary on "
      "the section dx = const by bisection over S^3 against the linear trace (transition "
      "ellipsoid): slices in (dy, dpy) and (dz, dpz), and the volume ratio and the radial "
      "error against h";
  meta["parameters"] = nlohmann::json(args.values);
  meta["model"] = "cr3bp";
  meta["model_parameters"] = to_json(values);
  meta["section"] = {{"coordinate", "x"},
                     {"displacement", dx},
                     {"free_coordinates", {"dy", "dz", "dpy", "dpz"}},
                     {"energy", "full energy h above the saddle"}};
  meta["equilibrium"] =
      std::vector<double>(problem.saddle().state().data(), problem.saddle().state().data() + 6);
  meta["beta1"] = problem.saddle().normal_form.damped.beta1;
  meta["trace"] = {{"center", std::vector<double>(e.center.data(), e.center.data() + 4)},
                   {"semi_axes", std::vector<double>(e.semi_axes.data(), e.semi_axes.data() + 4)},
                   {"volume", e.volume()}};
  meta["boundary"] = comparison_to_json(comparison);
  meta["boundary"]["rays"] = boundary.summary.rays;
  meta["boundary"]["rays_failed"] = boundary.summary.rays_failed;
  meta["boundary"]["integrations"] = boundary.summary.integrations;
  meta["boundary"]["summary"] = boundary.message;
  const ManifoldShootingSummary& ms = manifold.manifold_shooting->summary;
  meta["manifold"] = {
      {"rays", ms.rays},
      {"rays_failed", ms.rays - ms.rays_ok},
      {"tolerance", ms.tolerance},
      {"max_relative_difference", max_difference},
      {"rms_relative_difference", std::sqrt(sum_squares / static_cast<double>(rays))},
      {"volume_ratio", compare_with_linear(manifold).volume_ratio},
      {"shots_per_ray", static_cast<double>(ms.shots) / rays},
      {"forward_flights_per_ray", static_cast<double>(ms.refinement_integrations) / rays},
      {"cpu_seconds", manifold_cpu},
      {"wall_seconds", ms.wall_seconds},
      {"summary", ms.BriefReport()}};
  meta["slices"] = slices;
  meta["sweep"] = sweep;
  meta["fits"] = {{"max_relative_error", fit_json(error_fit)},
                  {"volume_ratio_minus_one", fit_json(volume_fit)}};
  meta["cpu_seconds"] = cpu;
  std::cout << "h = " << format_number(h) << ": volume ratio "
            << format_number(comparison.volume_ratio) << ", max relative error "
            << format_number(comparison.max_relative_error) << "; stable manifold within "
            << format_number(max_difference) << " of the bisection; orders: error "
            << format_number(error_fit.order) << ", volume " << format_number(volume_fit.order)
            << "; CPU " << format_number(cpu) << " s\n";
  out.write_meta();
}

}  // namespace

int main(int argc, char** argv) {
  return run_driver(argc, argv, kStudy,
                    "spatial Sun-Jupiter CR3BP at L1 with internal drag: nonlinear transit "
                    "boundary by bisection over S^3 against the linear trace",
                    {{"h", 1e-4},
                     {"dx", -0.005},
                     {"c_h", 1e-3},
                     {"rays", 2048},
                     {"band", 0.3},
                     {"h_min", 2.5e-5},
                     {"h_max", 1e-3},
                     {"energies", 5},
                     {"sweep_rays", 256},
                     {"tolerance", 1e-9},
                     {"threads", 0},
                     {"outline_points", 241}},
                    run);
}
