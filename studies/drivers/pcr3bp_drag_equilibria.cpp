// Study: the shifted collinear points of the PCR3BP with external drag (Zhong & Ross,
// section 4.3, right panel of the figure "T: dissipative position space": the curves of
// the equilibria L1 and L2 in the rotating frame as the drag coefficient c_h grows from 0).
//
// Problem. With the inertial drag Q = -c_h (p_x, p_y) the equilibria (x_e, y_e, -y_e, x_e)
// solve grad U (x_e, y_e) = c_h (y_e, -x_e): they leave the x-axis (y_e < 0). Each branch is
// followed by pseudo-arclength continuation in c_h (escape::continue_equilibrium, Ceres
// corrector, max |F| <= 1e-12) from the undamped collinear point:
//   L1: from c_h = 0 to c_h_max;
//   L2: from c_h = 0 towards c_h_max; it meets the equilibrium that starts at L5 in a
//       saddle-node (fold) at c_h = 0.17561 and turns back; the run follows it down to the
//       bound c_h = 0, where it ends on L5.
// Along each branch: the linear stability (unstable count), the saddle's lambda, omega_p
// where it is an index-1 saddle, and b1, b2, b3 of the effective quadratic Hamiltonian.
// The shifted points at c_h = 0.01, 0.05, 0.1 (and 0.2 for L1) are solved directly from the
// branch and listed in meta.json.
//
// Output (directory = first argument, default out/pcr3bp_drag_equilibria):
//   branches.csv        branch (1 = L1, 2 = L2), index, c_h, x, y, px, py, unstable_count,
//                       is_saddle, lambda, omega_p, b1, b2, b3 (empty cells: not a saddle)
//   special_points.csv  branch, type (0 fold, 1 hopf, 2 branch/saddle-node, 3 stability
//                       change), c_h, x, y
//   meta.json           parameters, each branch's summary (stop reason, steps, corrector
//                       iterations, wall and CPU time), special points, quoted points
//
// Usage: study_pcr3bp_drag_equilibria [OUTPUT_DIR] [NAME=VALUE ...]

#include <cmath>
#include <ctime>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "escape/continuation/equilibrium_family.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/format.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

const std::string kStudy = "pcr3bp_drag_equilibria";

Pcr3bpParameters drag_parameters(double mu, double c_h) {
  Pcr3bpParameters p;
  p.mu = mu;
  p.drag = Pcr3bpDrag::kExternal;
  p.c_h = c_h;
  return p;
}

struct RunTime {
  double wall = 0.0, cpu = 0.0;
};

EquilibriumBranch follow(double mu, int which, double c_h_max, RunTime* time) {
  const SystemAtParameter system_at = [mu](double c_h) {
    return make_system(Pcr3bp(drag_parameters(mu, c_h)));
  };
  EquilibriumContinuationOptions options;
  options.parameter_name = "c_h";
  options.continuation.corrector.residual_tolerance = 1e-12;
  options.continuation.parameter_min = 0.0;
  options.continuation.max_step = 0.01;  // a point at least every 0.01 in c_h
  options.continuation.max_steps = 1000;
  const std::clock_t cpu_start = std::clock();
  EquilibriumBranch family = continue_equilibrium(
      system_at, Eigen::VectorXd(Pcr3bp::lagrange_point(mu, which)), 0.0, c_h_max, options);
  time->cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  time->wall = family.branch.summary.wall_time_seconds;
  return family;
}

double type_code(SpecialPointType type) {
  switch (type) {
    case SpecialPointType::kFold:
      return 0;
    case SpecialPointType::kHopf:
      return 1;
    case SpecialPointType::kBranchSaddleNode:
      return 2;
    case SpecialPointType::kStabilityChange:
      return 3;
  }
  return 3;
}

// The equilibrium at c_h solved from the first pair of branch points that brackets it.
nlohmann::json quoted_point(double mu, const EquilibriumBranch& family, double c_h) {
  const auto& points = family.branch.points;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double s0 = points[i - 1].parameter, s1 = points[i].parameter;
    if ((s0 - c_h) * (s1 - c_h) > 0.0) continue;
    const double t = s1 == s0 ? 0.0 : (c_h - s0) / (s1 - s0);
    const Eigen::VectorXd guess = (1 - t) * family.state(i - 1) + t * family.state(i);
    const Equilibrium eq = solve_equilibrium(*make_system(Pcr3bp(drag_parameters(mu, c_h))), guess);
    return {{"c_h", c_h},
            {"x", eq.state[0]},
            {"y", eq.state[1]},
            {"residual", eq.summary.final_residual},
            {"converged", eq.summary.converged}};
  }
  return nullptr;
}

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  const double mu = args["mu"];
  const double c_h_max = args["c_h_max"];
  Pcr3bp(drag_parameters(mu, c_h_max));  // validates mu and c_h_max
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto branches =
      out.csv("branches.csv", {"branch", "index", "c_h", "x", "y", "px", "py", "unstable_count",
                               "is_saddle", "lambda", "omega_p", "b1", "b2", "b3"});
  auto specials = out.csv("special_points.csv", {"branch", "type", "c_h", "x", "y"});
  nlohmann::json meta_branches = nlohmann::json::array();
  for (int which : {1, 2}) {
    RunTime time;
    const EquilibriumBranch family = follow(mu, which, c_h_max, &time);
    const Branch& branch = family.branch;
    for (std::size_t i = 0; i < branch.points.size(); ++i) {
      const BranchPoint& p = branch.points[i];
      const auto b = Pcr3bp::quadratic_coefficients(mu, p.state[0], p.state[1]);
      const auto& rates = family.saddle[i];
      branches.row({double(which), double(i), p.parameter, p.state[0], p.state[1], p.state[2],
                    p.state[3], p.unstable_count ? double(*p.unstable_count) : nan,
                    rates ? 1.0 : 0.0, rates ? rates->lambda : nan, rates ? rates->omega_p() : nan,
                    b.b1, b.b2, b.b3});
    }
    nlohmann::json special = nlohmann::json::array();
    for (const SpecialPoint& p : branch.special_points) {
      specials.row({double(which), type_code(p.type), p.parameter, p.state[0], p.state[1]});
      special.push_back({{"type", to_string(p.type)},
                         {"c_h", p.parameter},
                         {"x", p.state[0]},
                         {"y", p.state[1]},
                         {"located", p.located}});
    }
    nlohmann::json quoted = nlohmann::json::array();
    for (double c_h : {0.01, 0.05, 0.1, 0.2}) {
      if (c_h <= c_h_max) quoted.push_back(quoted_point(mu, family, c_h));
    }
    const ContinuationSummary& s = branch.summary;
    meta_branches.push_back({{"name", "L" + format_number(which)},
                             {"stop_reason", to_string(s.stop_reason)},
                             {"message", s.message},
                             {"steps", s.steps},
                             {"rejected_steps", s.rejected_steps},
                             {"corrector_iterations", s.newton_iterations},
                             {"max_residual", s.max_residual},
                             {"wall_time_seconds", time.wall},
                             {"cpu_time_seconds", time.cpu},
                             {"special_points", special},
                             {"shifted_points", quoted}});
    std::cout << kStudy << ": L" << which << ": " << s.BriefReport() << " (CPU " << time.cpu
              << " s)\n";
  }
  auto& meta = out.meta();
  meta["description"] =
      "equilibria L1, L2 of the Sun-Jupiter PCR3BP with external drag, continued in c_h";
  meta["model"] = "pcr3bp";
  meta["parameters"] = {{"mu", mu}, {"drag", "external"}, {"c_h_max", c_h_max}};
  meta["corrector_tolerance"] = 1e-12;
  meta["primaries"] = {{"m1", {-mu, 0.0}}, {"m2", {1.0 - mu, 0.0}}};
  meta["lagrange_points"] = {
      {"L1", {Pcr3bp::lagrange_point(mu, 1)[0], 0.0}},
      {"L2", {Pcr3bp::lagrange_point(mu, 2)[0], 0.0}},
      {"L5", {Pcr3bp::lagrange_point(mu, 5)[0], Pcr3bp::lagrange_point(mu, 5)[1]}}};
  meta["branches"] = meta_branches;
  const auto meta_path = out.write_meta();
  std::cout << kStudy << ": wrote " << branches.rows() << " branch points to "
            << branches.path().string() << " and " << meta_path.string() << " in "
            << out.elapsed_seconds() << " s\n";
}

}  // namespace

int main(int argc, char** argv) {
  return run_driver(argc, argv, kStudy,
                    "Equilibria L1, L2 of the PCR3BP with external drag continued in c_h from 0 "
                    "to c_h_max\n(L2 through its fold with the equilibrium from L5).",
                    {{"mu", kSunJupiterMu}, {"c_h_max", 0.2}}, run);
}
