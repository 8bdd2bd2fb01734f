// Study: the linear transition tube and transition ellipsoids of the spatial Sun-Jupiter
// CR3BP at L1 traced on a section x = x_L1 + dx (approach side), with and without drag.
//
// Problem. Spatial CR3BP (cr3bp, preset sun-jupiter) at L1, energy H2 = h above the saddle
// (the quadratic energy of the displacement), section {dx = d} with d < 0 (the side of the
// Sun). On the section the trace of the transit boundary is a 3-ellipsoid in the free
// coordinates (dy, dz, dpy, dpz) (linear_section_trace.hpp): of the tube (drag none) and of
// the transition ellipsoid (drag internal or external, coefficient c_h). Shown:
//   - the trace of the tube and of the two damped ellipsoids at c_h = args["c_h"] as
//     projections onto the planes (dy, dpy), (dz, dpz), (dy, dz) (ellipses of the Schur
//     complement of the shape matrix) and as the slices dz = dpz = 0 and dy = dpy = 0
//     (ellipses of the shape matrix restricted to the plane), beside the same projections
//     and slices of the section's energy region (below);
//   - the transit fraction of the section's energy surface against c_h (internal and
//     external drag): vol(trace solid) / vol(energy region), 4-volumes in the free
//     coordinates, cross-checked by Monte Carlo: points uniform in the energy region, the
//     energy closed on the branch moving towards the saddle (close_linear_energy), each
//     classified by the exact linear flow (LinearClassifier) and counted if it transits.
//
// The energy region. On the section the displacement is d e_x + P x + s e_px with x the free
// coordinates and s = dpx; H2 - h = a s^2 + b(x) s + c(x) with a = Hess(px, px) / 2, b affine
// and c quadratic in x. A real px of energy h exists iff the discriminant b^2 - 4 a c >= 0,
// i.e. iff c - b^2 / (4a) = min_s H2 - h <= 0. That minimum is the quadratic form of the
// Hessian with px eliminated, Hs = Hess - Hess e_px e_px^T Hess / Hess(px, px), so the region
// is {x : (d e_x + P x)^T Hs (d e_x + P x) / 2 <= h}: an ellipsoid when P^T Hs P is positive
// definite (at a collinear point U_yy > 0 and U_zz > 0: the (y, z, py, pz) part of H2 with
// px + y = 0 is positive definite). Its boundary is where the two roots of px meet; inside,
// exactly one root moves towards the saddle (xdot = px + y changes sign between the roots),
// so the toward-saddle sheet of the energy surface covers the region once and the uniform
// measure of x is the measure the fraction refers to.
//
// Output (directory = first argument, default out/spatial_cr3bp_traces):
//   curves.csv   curve, u, v: the ellipses of the panels (projections and slices of each
//                case's trace and energy region; meta.json "curves" names them)
//   points.csv   case, dy, dz, dpy, dpz: quasi-uniform points on each case's trace
//   sweep.csv    drag (0 none, 1 internal, 2 external), c_h, the equilibrium's x and y, trace
//                volume and semi-axes, region volume, fraction, Monte-Carlo fraction, its
//                standard error, deviation in standard errors, samples, transits,
//                disagreements with the ellipsoid's level, beta1
//   meta.json    parameters, the three cases of the panels (equilibrium, spectrum, trace,
//                region, fraction, Monte Carlo), the sweep's summary and the conservative
//                limit, the curves' legend, timing
//
// Usage: study_spatial_cr3bp_traces [OUTPUT_DIR] [NAME=VALUE ...]

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/linear_classifier.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const std::string kStudy = "spatial_cr3bp_traces";
constexpr double kPi = std::numbers::pi;
constexpr int kFixed = 0;  // the section fixes x
// Tolerance of the drawing's self-checks (levels of points that must lie on or inside).
constexpr double kLevelTolerance = 1e-9;

const std::vector<std::string> kDragNames = {"none", "internal", "external"};
const std::vector<std::string> kFreeNames = {"dy", "dz", "dpy", "dpz"};

// One drag variant at one c_h: the saddle, the trace and the energy region on the section.
struct Case {
  int drag = 0;  // index into kDragNames
  double c_h = 0.0;
  ParameterValues values;
  Saddle saddle;
  SectionTrace trace;
  HyperEllipsoid region;
  double fraction = 0.0;  // trace volume / region volume
};

// The energy region of the section's free coordinates (see the header comment).
HyperEllipsoid energy_region(const MatrixXd& hessian, double displacement, double h) {
  const int n = static_cast<int>(hessian.rows()), dof = n / 2, j = dof + kFixed;
  if (!(hessian(j, j) > 0.0)) {
    throw std::logic_error("H2 is not convex in the closed momentum: Hess(px, px) = " +
                           format_number(hessian(j, j)));
  }
  const MatrixXd Hs = hessian - hessian.col(j) * hessian.row(j) / hessian(j, j);
  MatrixXd P = MatrixXd::Zero(n, n - 2);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    if (i != kFixed && i != j) P(i, k++) = 1.0;
  }
  VectorXd offset = VectorXd::Zero(n);
  offset[kFixed] = displacement;
  const auto region = hyper_ellipsoid_from_quadratic(
      P.transpose() * Hs * P, P.transpose() * Hs * offset, 0.5 * offset.dot(Hs * offset) - h);
  if (!region) {
    throw std::logic_error("no state of energy " + format_number(h) +
                           " on the section dx = " + format_number(displacement));
  }
  return *region;
}

Case make_case(const ModelEntry& entry, int drag, double c_h, double h, double dx) {
  Case c;
  c.drag = drag;
  c.c_h = c_h;
  c.values = entry.resolve({{"preset", "sun-jupiter"},
                            {"drag", kDragNames.at(static_cast<std::size_t>(drag))},
                            {"c_h", format_number(c_h)}});
  const auto system = entry.make_system(c.values);
  c.saddle = analyze_saddle(*system, find_equilibrium(entry, c.values, "L1").guess);
  const Linearization& lin = c.saddle.linearization;
  c.trace = linear_section_trace(lin.hessian, lin.A, transit_functional(c.saddle.normal_form),
                                 kFixed, dx, h);
  if (c.trace.empty) {
    throw std::runtime_error("drag " + kDragNames.at(static_cast<std::size_t>(drag)) +
                             ", c_h = " + format_number(c_h) + ": " + c.trace.reason);
  }
  if (c.trace.free.size() != kFreeNames.size()) {
    throw std::logic_error("the section has " +
                           format_number(static_cast<double>(c.trace.free.size())) +
                           " free coordinates, expected 4");
  }
  c.region = energy_region(lin.hessian, dx, h);
  c.fraction = c.trace.ellipsoid.volume() / c.region.volume();
  return c;
}

// Monte Carlo of the transit fraction: `samples` points uniform in the energy region (unit
// ball by rejection from the cube, mapped by the region's axes), the energy closed towards
// the saddle, classified by the linear flow. Uniform doubles from the bits of mt19937_64 (the
// engine is specified by the standard, its distributions are not): the same points on every
// platform.
struct MonteCarlo {
  int samples = 0;
  int transits = 0;
  int not_closed = 0;     // no root of px moving towards the saddle (expected 0)
  int disagreements = 0;  // transit but outside the trace, or inside and not transit
  int asymptotic = 0;
  double fraction = 0.0;
  double standard_error = 0.0;
  double deviation_sigma = 0.0;  // (fraction - exact) / standard_error
};

MonteCarlo monte_carlo(const Case& c, double dx, double h, int samples, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  auto uniform = [&engine]() {  // in [-1, 1)
    return 2.0 * static_cast<double>(engine() >> 11) * 0x1.0p-53 - 1.0;
  };
  const Linearization& lin = c.saddle.linearization;
  const LinearClassifier classifier(c.saddle.normal_form);
  const int m = c.region.dimension();
  const MatrixXd map = c.region.axes * c.region.semi_axes.asDiagonal();
  MonteCarlo mc;
  mc.samples = samples;
  VectorXd u(m);
  for (int k = 0; k < samples; ++k) {
    do {
      for (int i = 0; i < m; ++i) u[i] = uniform();
    } while (u.squaredNorm() >= 1.0);
    const VectorXd x = c.region.center + map * u;
    const auto dz = close_linear_energy(lin.hessian, lin.A, kFixed, dx, x, h);
    if (!dz) {
      ++mc.not_closed;
      continue;
    }
    const LinearOutcome outcome = classifier.classify(*dz);
    const bool transit = outcome == LinearOutcome::kTransitRight;
    if (outcome == LinearOutcome::kAsymptotic) ++mc.asymptotic;
    if (transit) ++mc.transits;
    if (transit != (c.trace.ellipsoid.level(x) < 1.0)) ++mc.disagreements;
  }
  mc.fraction = static_cast<double>(mc.transits) / samples;
  mc.standard_error = std::sqrt(c.fraction * (1.0 - c.fraction) / samples);
  mc.deviation_sigma = (mc.fraction - c.fraction) / mc.standard_error;
  return mc;
}

// An ellipse (u - center)^T shape (u - center) <= 1 in a coordinate plane (i, j) of the free
// coordinates; empty when a slice misses the ellipsoid.
struct PlaneEllipse {
  bool empty = false;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Matrix2d shape = Eigen::Matrix2d::Identity();

  Eigen::Vector2d semi_axes() const {  // largest first
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(shape);
    return eig.eigenvalues().cwiseInverse().cwiseSqrt();
  }
  double level(const Eigen::Vector2d& p) const { return (p - center).dot(shape * (p - center)); }
  std::vector<Eigen::Vector2d> outline(int count) const {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(shape);
    const Eigen::Matrix2d map =
        eig.eigenvectors() * eig.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal();
    std::vector<Eigen::Vector2d> points;
    for (int k = 0; k < count; ++k) {
      const double t = 2.0 * kPi * k / (count - 1);
      points.push_back(center + map * Eigen::Vector2d(std::cos(t), std::sin(t)));
    }
    return points;
  }
};

// Splits the free coordinates into the plane's (i, j) and the other two.
std::array<int, 2> others(int i, int j) {
  std::array<int, 2> rest{};
  int k = 0;
  for (int a = 0; a < 4; ++a) {
    if (a != i && a != j) rest[static_cast<std::size_t>(k++)] = a;
  }
  return rest;
}

MatrixXd block(const MatrixXd& S, const std::array<int, 2>& rows, const std::array<int, 2>& cols) {
  MatrixXd b(2, 2);
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) {
      b(r, c) = S(rows[static_cast<std::size_t>(r)], cols[static_cast<std::size_t>(c)]);
    }
  }
  return b;
}

// The shadow of the ellipsoid on the plane (i, j): the Schur complement of the other block.
PlaneEllipse projection(const HyperEllipsoid& e, int i, int j) {
  const std::array<int, 2> I{i, j}, J = others(i, j);
  const MatrixXd SII = block(e.shape, I, I), SIJ = block(e.shape, I, J), SJJ = block(e.shape, J, J);
  PlaneEllipse p;
  p.center = Eigen::Vector2d(e.center[i], e.center[j]);
  p.shape = SII - SIJ * SJJ.llt().solve(SIJ.transpose());
  return p;
}

// The slice of the ellipsoid by the plane where the other two free coordinates are zero:
// with y = x_I - c_I and w = -c_J, y^T S_II y + 2 y^T S_IJ w + w^T S_JJ w <= 1, an ellipse of
// shape S_II / r2 about c_I - S_II^-1 S_IJ w, r2 = 1 - w^T (S_JJ - S_JI S_II^-1 S_IJ) w.
PlaneEllipse slice(const HyperEllipsoid& e, int i, int j) {
  const std::array<int, 2> I{i, j}, J = others(i, j);
  const MatrixXd SII = block(e.shape, I, I), SIJ = block(e.shape, I, J), SJJ = block(e.shape, J, J);
  const Eigen::Vector2d w(-e.center[J[0]], -e.center[J[1]]);
  const Eigen::LLT<MatrixXd> llt(SII);
  const double r2 = 1.0 - w.dot((SJJ - SIJ.transpose() * llt.solve(SIJ)) * w);
  PlaneEllipse p;
  if (!(r2 > 0.0)) {
    p.empty = true;
    return p;
  }
  p.center = Eigen::Vector2d(e.center[i], e.center[j]) - llt.solve(SIJ * w);
  p.shape = SII / r2;
  return p;
}

// Self-checks of the drawing: every surface point of the ellipsoid projects into its
// projection (and some onto its outline); the outline of a slice lies on the ellipsoid.
void check_projection(const HyperEllipsoid& e, const PlaneEllipse& p, int i, int j,
                      const std::string& what) {
  double most = 0.0;
  for (const VectorXd& x : e.sample(512)) {
    most = std::max(most, p.level(Eigen::Vector2d(x[i], x[j])));
  }
  if (most > 1.0 + kLevelTolerance || most < 0.8) {
    throw std::logic_error(what +
                           ": the projection does not bound the ellipsoid's points "
                           "(largest level " +
                           format_number(most) + ")");
  }
}

void check_slice(const HyperEllipsoid& e, const PlaneEllipse& p, int i, int j,
                 const std::string& what) {
  if (p.empty) return;
  for (const Eigen::Vector2d& q : p.outline(16)) {
    VectorXd x = VectorXd::Zero(4);
    x[i] = q[0];
    x[j] = q[1];
    if (std::abs(e.level(x) - 1.0) > kLevelTolerance) {
      throw std::logic_error(what + ": a point of the slice's outline has level " +
                             format_number(e.level(x)) + " on the ellipsoid");
    }
  }
}

struct Panel {
  std::string kind;  // "projection" or "slice"
  int i = 0, j = 0;
};
const std::vector<Panel> kPanels = {{"projection", 0, 2},
                                    {"projection", 1, 3},
                                    {"projection", 0, 1},
                                    {"slice", 0, 2},
                                    {"slice", 1, 3}};

nlohmann::json vector_json(const VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json ellipsoid_json(const HyperEllipsoid& e) {
  nlohmann::json axes = nlohmann::json::array();
  for (Eigen::Index k = 0; k < e.axes.cols(); ++k) axes.push_back(vector_json(e.axes.col(k)));
  return {{"center", vector_json(e.center)},
          {"semi_axes", vector_json(e.semi_axes)},
          {"axes", axes},
          {"volume", e.volume()}};
}

nlohmann::json monte_carlo_json(const MonteCarlo& mc) {
  return {{"samples", mc.samples},
          {"transits", mc.transits},
          {"fraction", mc.fraction},
          {"standard_error", mc.standard_error},
          {"deviation_sigma", mc.deviation_sigma},
          {"abs_deviation_sigma", std::abs(mc.deviation_sigma)},
          {"not_closed", mc.not_closed},
          {"asymptotic", mc.asymptotic},
          {"disagreements_with_trace", mc.disagreements}};
}

nlohmann::json case_json(const Case& c, const MonteCarlo& mc) {
  const SymplecticNormalForm& nf = c.saddle.normal_form;
  return {
      {"drag", kDragNames.at(static_cast<std::size_t>(c.drag))},
      {"c_h", c.c_h},
      {"kind", nf.damped.damped ? "transition ellipsoid" : "transition tube"},
      {"parameters", to_json(c.values)},
      {"equilibrium", vector_json(c.saddle.state())},
      {"spectrum",
       {{"lambda", nf.lambda},
        {"omegas", nf.omegas},
        {"beta1", nf.damped.beta1},
        {"description", nf.damped.description},
        {"coupled", nf.coupled}}},
      {"trace", ellipsoid_json(c.trace.ellipsoid)},
      {"toward_saddle_fraction", c.trace.toward_saddle_fraction},
      // Largest entry of the shape matrix between (dy, dpy) and (dz, dpz): 0 when the
      // vertical motion decouples (then the slice dz = dpz = 0 is the projection).
      {"vertical_coupling", block(c.trace.ellipsoid.shape, {0, 2}, {1, 3}).cwiseAbs().maxCoeff()},
      {"energy_region", ellipsoid_json(c.region)},
      {"fraction", c.fraction},
      {"monte_carlo", monte_carlo_json(mc)}};
}

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  const double h = args["h"], dx = args["dx"], c_h = args["c_h"];
  const int samples = static_cast<int>(args["mc_samples"]);
  const auto seed = static_cast<std::uint64_t>(args["seed"]);
  const int per_decade = static_cast<int>(args["per_decade"]);
  const double lo = args["c_h_min"], hi = args["c_h_max"];
  if (!(dx < 0.0)) {
    throw std::invalid_argument("dx must be < 0 (the approach side of L1), got " +
                                format_number(dx));
  }
  if (samples < 1000 || per_decade < 1 || !(lo > 0.0) || !(hi > lo)) {
    throw std::invalid_argument(
        "need mc_samples >= 1000, per_decade >= 1, 0 < c_h_min < "
        "c_h_max; got " +
        format_number(samples) + ", " + format_number(per_decade) + ", " + format_number(lo) +
        ", " + format_number(hi));
  }
  const ModelEntry& entry = find_model("cr3bp");
  const double cpu0 = process_cpu_seconds();

  // The three cases of the trace panels.
  std::vector<Case> cases;
  for (int drag = 0; drag < 3; ++drag) {
    cases.push_back(make_case(entry, drag, drag == 0 ? 0.0 : c_h, h, dx));
  }
  std::vector<MonteCarlo> case_mc;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    case_mc.push_back(monte_carlo(cases[k], dx, h, samples, seed + k));
  }

  // Curves of the panels and points on the traces.
  auto curves_csv = out.csv("curves.csv", {"curve", "u", "v"});
  nlohmann::json curves = nlohmann::json::array();
  const int outline = static_cast<int>(args["outline_points"]);
  for (const Case& c : cases) {
    const std::string drag = kDragNames.at(static_cast<std::size_t>(c.drag));
    for (const bool is_trace : {true, false}) {
      const HyperEllipsoid& e = is_trace ? c.trace.ellipsoid : c.region;
      for (const Panel& panel : kPanels) {
        const std::string what = drag + " " + (is_trace ? "trace" : "energy region") + " " +
                                 panel.kind + " (" + kFreeNames[panel.i] + ", " +
                                 kFreeNames[panel.j] + ")";
        PlaneEllipse p;
        if (panel.kind == "projection") {
          p = projection(e, panel.i, panel.j);
          check_projection(e, p, panel.i, panel.j, what);
        } else {
          p = slice(e, panel.i, panel.j);
          check_slice(e, p, panel.i, panel.j, what);
        }
        nlohmann::json info = {{"curve", curves.size()},
                               {"case", drag},
                               {"object", is_trace ? "trace" : "energy_region"},
                               {"kind", panel.kind},
                               {"u", kFreeNames[panel.i]},
                               {"v", kFreeNames[panel.j]},
                               {"empty", p.empty}};
        if (!p.empty) {
          const Eigen::Vector2d a = p.semi_axes();
          info["center"] = {p.center[0], p.center[1]};
          info["semi_axes"] = {a[0], a[1]};
          info["area"] = kPi * a[0] * a[1];
          for (const Eigen::Vector2d& q : p.outline(outline)) {
            curves_csv.row({static_cast<double>(curves.size()), q[0], q[1]});
          }
        }
        curves.push_back(info);
      }
    }
  }
  auto points_csv = out.csv("points.csv", {"case", "dy", "dz", "dpy", "dpz"});
  for (const Case& c : cases) {
    for (const VectorXd& x : c.trace.ellipsoid.sample(static_cast<int>(args["trace_points"]))) {
      points_csv.row({static_cast<double>(c.drag), x[0], x[1], x[2], x[3]});
    }
  }

  // The sweep in c_h: cases and Monte Carlo in parallel, one seed per point.
  const int decades = static_cast<int>(std::lround(std::log10(hi / lo) * per_decade));
  std::vector<double> c_hs;
  for (int k = 0; k <= decades; ++k) c_hs.push_back(lo * std::pow(hi / lo, double(k) / decades));
  const std::size_t count = 2 * c_hs.size();
  std::vector<Case> sweep(count);
  std::vector<MonteCarlo> sweep_mc(count);
  run_in_parallel(count, static_cast<int>(args["threads"]), [&](std::size_t k) {
    const int drag = 1 + static_cast<int>(k / c_hs.size());
    sweep[k] = make_case(entry, drag, c_hs[k % c_hs.size()], h, dx);
    sweep_mc[k] = monte_carlo(sweep[k], dx, h, samples, seed + 1000 + k);
  });
  auto sweep_csv = out.csv("sweep.csv", {"drag", "c_h", "x_e", "y_e", "trace_volume", "a1", "a2",
                                         "a3", "a4", "region_volume", "fraction", "mc_fraction",
                                         "mc_standard_error", "mc_deviation_sigma", "mc_samples",
                                         "mc_transits", "mc_disagreements", "beta1"});
  auto sweep_row = [&](const Case& c, const MonteCarlo& mc) {
    const VectorXd& a = c.trace.ellipsoid.semi_axes;
    sweep_csv.row({static_cast<double>(c.drag), c.c_h, c.saddle.state()[0], c.saddle.state()[1],
                   c.trace.ellipsoid.volume(), a[0], a[1], a[2], a[3], c.region.volume(),
                   c.fraction, mc.fraction, mc.standard_error, mc.deviation_sigma,
                   static_cast<double>(mc.samples), static_cast<double>(mc.transits),
                   static_cast<double>(mc.disagreements), c.saddle.normal_form.damped.beta1});
  };
  sweep_row(cases[0], case_mc[0]);
  for (std::size_t k = 0; k < count; ++k) sweep_row(sweep[k], sweep_mc[k]);

  // The sweep's summary: the worst Monte-Carlo deviation, the disagreements, and how the
  // fraction approaches the conservative one as c_h -> 0 (relative difference at c_h_min;
  // its ratio between the two smallest c_h, about the ratio of c_h for a linear approach).
  const double f0 = cases[0].fraction;
  double worst = std::abs(case_mc[0].deviation_sigma);
  int disagreements = case_mc[0].disagreements, not_closed = case_mc[0].not_closed;
  for (std::size_t k = 0; k < count; ++k) {
    worst = std::max(worst, std::abs(sweep_mc[k].deviation_sigma));
    disagreements += sweep_mc[k].disagreements;
    not_closed += sweep_mc[k].not_closed;
  }
  for (std::size_t k = 1; k < cases.size(); ++k) {
    worst = std::max(worst, std::abs(case_mc[k].deviation_sigma));
    disagreements += case_mc[k].disagreements;
    not_closed += case_mc[k].not_closed;
  }
  nlohmann::json limit = nlohmann::json::object();
  double worst_difference = 0.0, worst_rate = 0.0;
  for (int drag = 1; drag <= 2; ++drag) {
    const std::size_t first = static_cast<std::size_t>(drag - 1) * c_hs.size();
    const double d0 = std::abs(sweep[first].fraction - f0) / f0;
    const double d1 = std::abs(sweep[first + 1].fraction - f0) / f0;
    worst_difference = std::max(worst_difference, d0);
    worst_rate = std::max(worst_rate, std::abs(d1 / d0 / (c_hs[1] / c_hs[0]) - 1.0));
    nlohmann::json fractions = nlohmann::json::object();
    for (const double decade : {1e-5, 1e-4, 1e-3, 1e-2, 1e-1}) {
      for (std::size_t k = 0; k < c_hs.size(); ++k) {
        if (std::abs(c_hs[k] / decade - 1.0) < 1e-9) {
          fractions[format_number(decade)] = sweep[first + k].fraction;
        }
      }
    }
    limit[kDragNames[static_cast<std::size_t>(drag)]] = {
        {"relative_difference_at_c_h_min", d0},
        {"relative_difference_next", d1},
        {"difference_ratio", d1 / d0},
        {"c_h_ratio", c_hs[1] / c_hs[0]},
        {"fraction_at_decades", fractions},
        {"fraction_at_c_h_max", sweep[first + c_hs.size() - 1].fraction}};
  }
  limit["worst_relative_difference_at_c_h_min"] = worst_difference;
  // 0 for a difference exactly linear in c_h between the two smallest c_h.
  limit["worst_departure_from_linear"] = worst_rate;
  const double cpu = process_cpu_seconds() - cpu0;

  auto& meta = out.meta();
  meta["description"] =
      "Spatial Sun-Jupiter CR3BP at L1: traces of the transition tube (no drag) and of the "
      "transition ellipsoids (internal, external drag) on the section dx = const as "
      "3-ellipsoids in (dy, dz, dpy, dpz), their projections and slices; the transit fraction "
      "of the section's energy surface against c_h, with a Monte-Carlo check";
  meta["parameters"] = nlohmann::json(args.values);
  meta["model"] = "cr3bp";
  meta["section"] = {{"coordinate", "x"},
                     {"displacement", dx},
                     {"free_coordinates", kFreeNames},
                     {"energy", "H2 of the displacement = h"}};
  meta["cases"] = nlohmann::json::array();
  for (std::size_t k = 0; k < cases.size(); ++k) {
    meta["cases"].push_back(case_json(cases[k], case_mc[k]));
  }
  meta["conservative_fraction"] = f0;
  meta["sweep"] = {{"c_h", c_hs},
                   {"points", count},
                   {"mc_samples_per_point", samples},
                   {"worst_abs_deviation_sigma", worst},
                   {"disagreements_with_trace", disagreements},
                   {"not_closed", not_closed}};
  meta["conservative_limit"] = limit;
  meta["curves"] = curves;
  meta["cpu_seconds"] = cpu;
  meta["drag_legend"] = {{"0", "none"}, {"1", "internal"}, {"2", "external"}};
  std::cout << "fraction: conservative " << f0 << ", internal " << cases[1].fraction
            << ", external " << cases[2].fraction << " (c_h " << c_h << "); Monte Carlo worst "
            << worst << " sigma, " << disagreements << " disagreements over "
            << (count + 3) * static_cast<std::size_t>(samples) << " points; CPU " << cpu << " s\n";
  out.write_meta();
}

}  // namespace

int main(int argc, char** argv) {
  return run_driver(argc, argv, kStudy,
                    "spatial Sun-Jupiter CR3BP at L1: linear transition tube and ellipsoids "
                    "on a section, their projections and slices, the transit fraction in c_h",
                    {{"h", 1e-4},
                     {"dx", -0.01},
                     {"c_h", 0.05},
                     {"c_h_min", 1e-5},
                     {"c_h_max", 1e-1},
                     {"per_decade", 4},
                     {"mc_samples", 100000},
                     {"seed", 20261216},
                     {"threads", 0},
                     {"outline_points", 241},
                     {"trace_points", 150}},
                    run);
}
