// Study catalogue_boundaries: every model of the catalogue and its damping variants through
// the same transit computation. Each case is one TransitProblem (model, parameters,
// equilibrium, section, energy h, energy mode); for each the study reports the saddle's
// normal-form coupling verdict, the linear trace and its area, the bisection boundary on
// `rays` rays to `tolerance` with its area (ray_area) and its relative Hausdorff distance
// to the linear trace on the same rays, and, for a damped saddle, the stable-manifold
// boundary on the same rays and its distance to bisection. The conservative cases (the
// ball and the ship without damping) have a transition tube instead of an ellipsoid: the
// manifold method does not apply to them.
//
// The sections and energies are chosen where the linear trace exists and the nonlinear
// boundary differs from it by 1e-3 ... 1e-1 of its size (meta.json: cases_in_design_range).
// The study fails when a boundary does not close, or when a damped case's manifold boundary
// disagrees with bisection by more than `agreement` (reference units): the two methods
// answer the same question and must give the same curve.
//
// Output (out/catalogue_boundaries/):
//   cases.csv   one row per case: case (index), h, damped, coupled, coupling_size, the
//               linear and nonlinear (bisection) areas and their ratio, relative Hausdorff
//               bisection vs linear and the largest radial deviation |r - 1| on the rays,
//               relative Hausdorff manifold vs bisection (NaN: not applicable), the flights
//               of each method and the case's CPU seconds (its thread)
//   curves.csv  case, method (0 linear trace, 1 bisection, 2 manifold), point (ray index),
//               the section's free coordinates u, v (displacements from the saddle) and the
//               normalized radius
//   meta.json   the cases (model, variant, resolved parameters, equilibrium, section and
//               its free coordinates, energy mode, spectrum, coupling verdict, the numbers
//               and each method's stop message); plot: studies/plot/catalogue_boundaries.py
//
//   build/release/studies/drivers/study_catalogue_boundaries out/catalogue_boundaries

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "escape/core/model_registry.hpp"
#include "escape/core/normal_form.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "linear_ball.hpp"
#include "study_output.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

constexpr const char* kStudy = "catalogue_boundaries";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The range of relative Hausdorff distances (bisection vs linear) the cases are chosen in.
constexpr double kDesignLow = 1e-3;
constexpr double kDesignHigh = 1e-1;

using Overrides = std::map<std::string, std::string>;

// Where a model's cases are computed: its equilibrium, the section ("dCOORD=VALUE", a
// displacement from the saddle), the energy h and how it is measured.
struct Setting {
  std::string model;
  std::string equilibrium;
  std::string section;
  double h = 0.0;
  EnergyMode mode = EnergyMode::kFull;
};

struct CatalogueCase {
  std::string name;
  std::string variant;
  Overrides overrides;
  Setting setting;
};

std::vector<CatalogueCase> cases() {
  const Setting ball{"ball", "saddle", "dx=-0.04", 0.04, EnergyMode::kFull};
  const Setting arch{"arch", "S1", "dX=-1e-5", 1e-8, EnergyMode::kFull};
  const Setting ship{"ship", "saddle+", "dX=-0.05", 0.0025, EnergyMode::kFull};
  // External drag moves L1 and leaves no conserved H: the energy is the quadratic H2 there
  // (as in boundary_agreement); internal drag keeps L1 and the full H.
  const Setting pcr3bp_external{"pcr3bp", "L1", "dx=-0.0038", 4e-5, EnergyMode::kQuadratic};
  const Setting pcr3bp_internal{"pcr3bp", "L1", "dx=-0.0038", 4e-5, EnergyMode::kFull};
  return {
      {"ball_stationary_conservative",
       "stationary, no damping",
       {{"omega", "0"}, {"c_d", "0"}},
       ball},
      {"ball_stationary_internal",
       "stationary, internal c_d = 0.5",
       {{"omega", "0"}, {"c_d", "0.5"}, {"damping", "internal"}},
       ball},
      {"ball_rotating_internal",
       "omega = 1, internal c_d = 0.5",
       {{"omega", "1"}, {"c_d", "0.5"}, {"damping", "internal"}},
       ball},
      {"ball_rotating_external",
       "omega = 1, external c_d = 0.5",
       {{"omega", "1"}, {"c_d", "0.5"}, {"damping", "external"}},
       ball},
      {"arch_symmetric_S1",
       "symmetric, c_d = 0.5",
       {{"gamma_1", "0"}, {"gamma_2", "0"}, {"c_d", "0.5"}},
       arch},
      {"arch_imperfect_S1",
       "imperfect gamma_1 = 5e-5 m, gamma_2 = 2e-5 m, c_d = 0.5",
       {{"gamma_1", "5e-5"}, {"gamma_2", "2e-5"}, {"c_d", "0.5"}},
       arch},
      {"ship_conservative", "no damping", {{"c_1", "0"}, {"c_2", "0"}}, ship},
      {"ship_equal_damping", "c_1 = c_2 = 0.5", {{"c_1", "0.5"}, {"c_2", "0.5"}}, ship},
      {"ship_unequal_damping", "c_1 = 0.5, c_2 = 0.1", {{"c_1", "0.5"}, {"c_2", "0.1"}}, ship},
      {"pcr3bp_L1_external",
       "Sun-Jupiter, external c_h = 0.05",
       {{"preset", "sun-jupiter"}, {"drag", "external"}, {"c_h", "0.05"}},
       pcr3bp_external},
      {"pcr3bp_L1_internal",
       "Sun-Jupiter, internal c_h = 0.05",
       {{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "0.05"}},
       pcr3bp_internal},
  };
}

struct CaseResult {
  ParameterValues values;  // resolved by the model's catalogue entry
  SaddleNormalForm normal_form;
  State equilibrium = State::Zero();
  std::vector<std::string> free_names;
  bool damped = false;
  double linear_area = 0.0;
  double nonlinear_area = 0.0;
  double hausdorff_linear = 0.0;  // bisection vs linear trace, reference units
  double max_radial_deviation = 0.0;
  double hausdorff_manifold = kNaN;  // manifold vs bisection
  double max_ray_distance = kNaN;
  double cpu_seconds = 0.0;
  Curve linear;  // the linear trace on the bisection's rays
  TransitBoundary bisection;
  std::optional<TransitBoundary> manifold;
};

// The linear trace on the rays of `boundary`: radius 1 in the reference's normalized
// coordinates. (linear_boundary samples the ellipse at its own parameter angles, which are
// offset from the rays by the angle of its major axis; a polygon compared with another on
// different rays would differ by the polygons' sagitta, ~1e-3 for 64 rays.)
Curve linear_on_rays(const TransitBoundary& boundary, const Ellipse2& reference) {
  const Eigen::Matrix2d inverse_sqrt =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(reference.shape).operatorInverseSqrt();
  Curve curve;
  for (const BoundaryPoint& p : boundary.points) {
    curve.push_back(reference.center +
                    inverse_sqrt * Eigen::Vector2d(p.direction[0], p.direction[1]));
  }
  return curve;
}

// The largest distance between corresponding points of two boundaries on the same rays.
double max_ray_distance(const TransitBoundary& a, const TransitBoundary& b,
                        const Ellipse2& reference) {
  const Curve na = normalize(a.curve(), reference), nb = normalize(b.curve(), reference);
  double d = 0.0;
  for (std::size_t k = 0; k < na.size(); ++k) d = std::max(d, (na[k] - nb[k]).norm());
  return d;
}

CaseResult run_case(const CatalogueCase& k, int rays, double tolerance, double agreement) {
  const double cpu0 = thread_cpu_seconds();
  const ModelEntry& entry = find_model(k.setting.model);
  const ParameterValues values = entry.resolve(k.overrides);
  const TransitProblem problem = make_transit_problem(
      entry, values, k.setting.equilibrium, k.setting.section, k.setting.h, k.setting.mode);
  if (!problem.reaches_section()) {
    throw std::runtime_error(k.name + ": the linear trace does not reach section " +
                             k.setting.section);
  }
  const Ellipse2 reference = reference_ellipse(problem);
  const TwoDofSaddle saddle = two_dof_saddle(problem.saddle());

  CaseResult r;
  r.values = values;
  r.normal_form = saddle.normal_form;
  r.equilibrium = saddle.state();
  r.free_names =
      parse_section(k.setting.section, entry.coordinate_names, saddle.state()).free_names;
  r.damped = r.normal_form.damped.type != DampedSaddleType::kSaddleCenter;

  r.linear_area = reference.area();

  BisectionOptions bisection_options;
  bisection_options.rays = rays;
  bisection_options.tolerance = tolerance;
  bisection_options.threads = 1;  // the cases run in parallel instead
  r.bisection = bisection_boundary(problem, bisection_options);
  if (!r.bisection.closed()) {
    throw std::runtime_error(k.name + ": the bisection boundary did not close: " +
                             r.bisection.message + " (" + r.bisection.first_failure() + ")");
  }
  r.linear = linear_on_rays(r.bisection, reference);
  r.nonlinear_area = ray_area(r.bisection.radii(), reference);
  r.hausdorff_linear =
      compare_boundaries(r.bisection.curve(), r.linear, reference).relative_hausdorff;
  for (const double radius : r.bisection.radii()) {
    r.max_radial_deviation = std::max(r.max_radial_deviation, std::abs(radius - 1.0));
  }

  if (r.damped) {
    ManifoldBoundaryOptions manifold_options;
    manifold_options.points = rays;
    manifold_options.tolerance = tolerance;
    manifold_options.threads = 1;
    r.manifold = stable_manifold_boundary(problem, manifold_options);
    if (!r.manifold->closed()) {
      throw std::runtime_error(k.name +
                               ": the stable-manifold boundary of the damped saddle did "
                               "not close: " +
                               r.manifold->message + " (" + r.manifold->first_failure() + ")");
    }
    r.hausdorff_manifold =
        compare_boundaries(r.manifold->curve(), r.bisection.curve(), reference).relative_hausdorff;
    r.max_ray_distance = max_ray_distance(*r.manifold, r.bisection, reference);
    if (!(r.max_ray_distance <= agreement)) {
      throw std::runtime_error(
          k.name + ": the stable-manifold boundary and bisection disagree by " +
          format_number(r.max_ray_distance) + " (reference units) > " + format_number(agreement));
    }
  }
  r.cpu_seconds = thread_cpu_seconds() - cpu0;
  return r;
}

// Every case on a pool of `threads` threads; the first exception of a case is rethrown
// after all threads have joined.
std::vector<CaseResult> run_cases(const std::vector<CatalogueCase>& list, int threads, int rays,
                                  double tolerance, double agreement) {
  std::vector<std::optional<CaseResult>> results(list.size());
  run_in_parallel(
      list.size(), threads,
      [&](std::size_t i) { results[i] = run_case(list[i], rays, tolerance, agreement); }, "cases");
  std::vector<CaseResult> out;
  for (std::optional<CaseResult>& r : results) out.push_back(std::move(*r));
  return out;
}

nlohmann::json state_json(const State& z) {
  return {z[0], z[1], z[2], z[3]};
}

void write_curve(CsvWriter& csv, double index, double method, const Curve& curve) {
  for (std::size_t p = 0; p < curve.size(); ++p) {
    csv.row({index, method, static_cast<double>(p), curve[p][0], curve[p][1], 1.0});
  }
}

void write_curve(CsvWriter& csv, double index, double method, const TransitBoundary& b) {
  for (std::size_t p = 0; p < b.points.size(); ++p) {
    const BoundaryPoint& point = b.points[p];
    csv.row({index, method, static_cast<double>(p), point.point[0], point.point[1], point.radius});
  }
}

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  const int rays = static_cast<int>(args["rays"]);
  const double tolerance = args["tolerance"];
  const double agreement = args["agreement"];
  int threads = static_cast<int>(args["threads"]);
  if (rays < 8) throw std::invalid_argument("rays must be >= 8, got " + format_number(rays));
  if (!(tolerance > 0.0)) {
    throw std::invalid_argument("tolerance must be > 0, got " + format_number(tolerance));
  }
  if (!(agreement > 0.0)) {
    throw std::invalid_argument("agreement must be > 0, got " + format_number(agreement));
  }
  if (threads < 0) {
    throw std::invalid_argument("threads must be >= 0 (0: all hardware threads), got " +
                                format_number(threads));
  }
  if (threads == 0) threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  const std::vector<CatalogueCase> list = cases();
  const std::vector<CaseResult> results = run_cases(list, threads, rays, tolerance, agreement);

  auto table =
      out.csv("cases.csv",
              {"case", "h", "damped", "coupled", "coupling_size", "linear_area", "nonlinear_area",
               "area_ratio", "hausdorff_bisection_linear", "max_radial_deviation",
               "hausdorff_manifold_bisection", "max_ray_distance_manifold_bisection",
               "bisection_integrations", "manifold_integrations", "cpu_seconds"});
  auto curves = out.csv("curves.csv", {"case", "method", "point", "u", "v", "radius"});
  nlohmann::json listed = nlohmann::json::array();
  int coupled = 0, in_range = 0, damped = 0;
  double worst_agreement = 0.0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const CatalogueCase& k = list[i];
    const CaseResult& r = results[i];
    const SaddleNormalForm& nf = r.normal_form;
    const double index = static_cast<double>(i);
    const double area_ratio = r.nonlinear_area / r.linear_area;
    const long manifold_integrations = r.manifold ? r.manifold->summary.integrations : 0;
    table.row({index, k.setting.h, r.damped ? 1.0 : 0.0, nf.coupled ? 1.0 : 0.0, nf.coupling_size,
               r.linear_area, r.nonlinear_area, area_ratio, r.hausdorff_linear,
               r.max_radial_deviation, r.hausdorff_manifold, r.max_ray_distance,
               static_cast<double>(r.bisection.summary.integrations),
               static_cast<double>(manifold_integrations), r.cpu_seconds});
    write_curve(curves, index, 0.0, r.linear);
    write_curve(curves, index, 1.0, r.bisection);
    if (r.manifold) write_curve(curves, index, 2.0, *r.manifold);

    coupled += nf.coupled ? 1 : 0;
    damped += r.damped ? 1 : 0;
    in_range += (r.hausdorff_linear >= kDesignLow && r.hausdorff_linear <= kDesignHigh) ? 1 : 0;
    if (r.damped) worst_agreement = std::max(worst_agreement, r.hausdorff_manifold);
    nlohmann::json entry = {{"index", i},
                            {"name", k.name},
                            {"model", k.setting.model},
                            {"variant", k.variant},
                            {"parameters", to_json(r.values)},
                            {"equilibrium", k.setting.equilibrium},
                            {"equilibrium_state", state_json(r.equilibrium)},
                            {"section", k.setting.section},
                            {"free_coordinates", r.free_names},
                            {"h", k.setting.h},
                            {"energy_mode", to_string(k.setting.mode)},
                            {"saddle_type", to_string(nf.damped.type)},
                            {"lambda", nf.lambda},
                            {"omega_p", nf.omega_p},
                            {"damped", r.damped},
                            {"coupled", nf.coupled},
                            {"coupling_size", nf.coupling_size},
                            {"linear_area", r.linear_area},
                            {"nonlinear_area", r.nonlinear_area},
                            {"area_ratio", area_ratio},
                            {"hausdorff_bisection_linear", r.hausdorff_linear},
                            {"max_radial_deviation", r.max_radial_deviation},
                            {"bisection", r.bisection.message},
                            {"bisection_integrations", r.bisection.summary.integrations},
                            {"cpu_seconds", r.cpu_seconds}};
    if (r.damped) {
      entry["beta1"] = nf.damped.beta1;
      entry["manifold"] = r.manifold->message;
      entry["manifold_integrations"] = manifold_integrations;
      entry["hausdorff_manifold_bisection"] = r.hausdorff_manifold;
      entry["max_ray_distance_manifold_bisection"] = r.max_ray_distance;
    } else {
      entry["manifold"] = "not applicable: conservative saddle (a transition tube, no ellipsoid)";
    }
    listed.push_back(entry);
  }
  out.meta()["rays"] = rays;
  out.meta()["tolerance"] = tolerance;
  out.meta()["agreement"] = agreement;
  out.meta()["threads"] = threads;
  out.meta()["methods"] = {"linear", "bisection", "manifold"};
  out.meta()["cases"] = listed;
  out.meta()["case_count"] = list.size();
  out.meta()["damped_cases"] = damped;
  out.meta()["coupled_cases"] = coupled;
  out.meta()["design_range"] = {kDesignLow, kDesignHigh};
  out.meta()["cases_in_design_range"] = in_range;
  out.meta()["worst_hausdorff_manifold_bisection"] = worst_agreement;
  out.meta()["cpu_seconds"] = process_cpu_seconds();
  out.write_meta();
}

}  // namespace

int main(int argc, char** argv) {
  return run_driver(argc, argv, kStudy,
                    "every model and damping variant of the catalogue through one transit "
                    "computation: linear trace, bisection and stable-manifold boundaries",
                    {{"rays", 64}, {"tolerance", 1e-9}, {"agreement", 1e-6}, {"threads", 0}}, run);
}
