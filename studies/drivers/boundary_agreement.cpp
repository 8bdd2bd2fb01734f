// Study boundary_agreement: the stable-manifold boundary against the bisection boundary
// on the damped saddles of every model: the
// ball on the stationary and on the rotating surface, the ship, the arch (S1) and the
// PCR3BP with external drag (Sun-Jupiter, shifted L1, quadratic energy), two energies each.
// Both boundaries on the same `rays` rays of the linear trace, to `tolerance`; the table
// gives the relative Hausdorff distance and the largest distance ray by ray (in units of
// the linear trace), and each method's integrations and CPU time.
//
// Output (out/boundary_agreement/): agreement.csv (one row per case; `closed` = 0 where the
// manifold continuation did not close or a ray's Newton failed, its distances are then NaN;
// manifold_points_ok says how many rays it solved), meta.json with the cases and each
// method's Summary, and the plot studies/plot/boundary_agreement.py.
//
//   build/release/studies/drivers/study_boundary_agreement out/boundary_agreement

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/section.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "linear_ball.hpp"
#include "study_output.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

constexpr const char* kStudy = "boundary_agreement";

struct AgreementCase {
  std::string name;
  std::string model;
  std::map<std::string, std::string> overrides;
  std::string equilibrium;
  int coordinate = 0;         // the section is coordinate = saddle + displacement
  double displacement = 0.0;  // in the model's units
  double h = 0.0;
  EnergyMode mode = EnergyMode::kFull;
};

std::vector<AgreementCase> cases() {
  const std::map<std::string, std::string> stationary = {{"omega", "0"}, {"c_d", "0.5"}};
  const std::map<std::string, std::string> rotating = {{"omega", "1"}, {"c_d", "0.5"}};
  const std::map<std::string, std::string> ship = {{"c_1", "0.5"}, {"c_2", "0.5"}};
  const std::map<std::string, std::string> arch = {{"c_d", "0.5"}};
  const std::map<std::string, std::string> pcr3bp = {
      {"mu", "9.537e-4"}, {"drag", "external"}, {"c_h", "0.05"}};
  const EnergyMode full = EnergyMode::kFull, quadratic = EnergyMode::kQuadratic;
  return {
      {"ball_stationary_h0.01", "ball", stationary, "saddle", 0, -0.02, 0.01, full},
      {"ball_stationary_h0.04", "ball", stationary, "saddle", 0, -0.04, 0.04, full},
      {"ball_rotating_h0.01", "ball", rotating, "saddle", 0, -0.02, 0.01, full},
      {"ball_rotating_h0.02", "ball", rotating, "saddle", 0, -0.028, 0.02, full},
      {"ship_h0.0025", "ship", ship, "saddle+", 0, -0.05, 0.0025, full},
      {"ship_h0.005", "ship", ship, "saddle+", 0, -0.07, 0.005, full},
      {"arch_S1_h1e-6", "arch", arch, "S1", 0, -1e-4, 1e-6, full},
      {"arch_S1_h1e-5", "arch", arch, "S1", 0, -1e-4, 1e-5, full},
      {"pcr3bp_L1_h1e-4", "pcr3bp", pcr3bp, "L1", 0, -0.006, 1e-4, quadratic},
      {"pcr3bp_L1_h4e-4", "pcr3bp", pcr3bp, "L1", 0, -0.012, 4e-4, quadratic},
  };
}

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  const int rays = static_cast<int>(args["rays"]);
  const double tolerance = args["tolerance"];
  if (rays < 8) throw std::invalid_argument("rays must be >= 8, got " + format_number(rays));
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  auto table =
      out.csv("agreement.csv", {"case", "h", "closed", "manifold_points_ok", "relative_hausdorff",
                                "max_ray_distance", "manifold_shots", "manifold_cpu",
                                "bisection_integrations", "bisection_cpu"});
  nlohmann::json listed = nlohmann::json::array();
  double worst_ok = 0.0;
  for (std::size_t i = 0; i < cases().size(); ++i) {
    const AgreementCase k = cases()[i];
    const ModelEntry& entry = find_model(k.model);
    const ParameterValues values = entry.resolve(k.overrides);
    const std::shared_ptr<const DynamicalSystem> system = entry.make_system(values);
    const Saddle saddle =
        analyze_saddle(*system, find_equilibrium(entry, values, k.equilibrium).guess);
    const SectionPlane plane = make_section(k.coordinate, k.displacement, entry.coordinate_names);
    const TransitProblem problem(system, saddle, plane, k.h, k.mode);
    const Ellipse2 reference = reference_ellipse(problem);

    ManifoldBoundaryOptions manifold_options;
    manifold_options.points = rays;
    manifold_options.tolerance = tolerance;
    manifold_options.threads = 1;  // CPU time comparable with the single-threaded bisection
    double cpu0 = process_cpu_seconds();
    const TransitBoundary manifold = stable_manifold_boundary(problem, manifold_options);
    const double manifold_cpu = process_cpu_seconds() - cpu0;

    BisectionOptions bisection_options;
    bisection_options.rays = rays;
    bisection_options.tolerance = tolerance;
    bisection_options.threads = 1;
    cpu0 = process_cpu_seconds();
    const TransitBoundary bisection = bisection_boundary(problem, bisection_options);
    const double bisection_cpu = process_cpu_seconds() - cpu0;
    if (!bisection.closed()) throw std::runtime_error(k.name + ": " + bisection.message);

    const bool closed = manifold.closed();
    double hausdorff = kNaN, ray_distance = kNaN;
    if (closed) {
      hausdorff =
          compare_boundaries(manifold.curve(), bisection.curve(), reference).relative_hausdorff;
      const Curve a = normalize(manifold.curve(), reference);
      const Curve b = normalize(bisection.curve(), reference);
      ray_distance = 0.0;
      for (std::size_t r = 0; r < a.size(); ++r) {
        ray_distance = std::max(ray_distance, (a[r] - b[r]).norm());
      }
      worst_ok = std::max(worst_ok, hausdorff);
    }
    table.row({static_cast<double>(i), k.h, closed ? 1.0 : 0.0,
               static_cast<double>(manifold.points_ok()), hausdorff, ray_distance,
               static_cast<double>(manifold.manifold->summary.integrations), manifold_cpu,
               static_cast<double>(bisection.summary.integrations), bisection_cpu});
    listed.push_back({{"index", i},
                      {"name", k.name},
                      {"model", k.model},
                      {"parameters", to_json(values)},
                      {"equilibrium", k.equilibrium},
                      {"section", plane.spec},
                      {"h", k.h},
                      {"energy_mode", to_string(k.mode)},
                      {"manifold", manifold.message},
                      {"bisection", bisection.message}});
  }
  out.meta()["rays"] = rays;
  out.meta()["tolerance"] = tolerance;
  out.meta()["cases"] = listed;
  out.meta()["worst_relative_hausdorff_of_closed_cases"] = worst_ok;
  out.meta()["cpu_seconds"] = process_cpu_seconds();
  out.write_meta();
}

}  // namespace

int main(int argc, char** argv) {
  return run_driver(argc, argv, kStudy,
                    "stable-manifold boundary against bisection on the damped saddles of every "
                    "model",
                    {{"rays", 32}, {"tolerance", 1e-10}}, run);
}
