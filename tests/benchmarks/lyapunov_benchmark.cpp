// The Sun-Jupiter (mu = 9.537e-4) L1 Lyapunov family by collocation and pseudo-arclength
// continuation (centre_mode_family of the one centre mode, on the N-DOF stack as
// `escape lyapunov` runs it), against AUTO-07p on the same family.
//
// Cases:
// Arguments: range (0, 1 below), first mesh intervals (40 is the default, degree 6; doubled
// while an orbit fails the periodicity check on the flow).
//   BM_SunJupiterL1Family/0: h = 1e-4 to 0.0199 (AUTO's range, its E = -1.5), every orbit
//                            reported, as `escape lyapunov --energy-range 1e-4:0.0199`;
//   BM_SunJupiterL1Family/1: h = 1e-4 to 0.4469 (AUTO's last converged orbit: the family
//                            goes on smoothly in h, its period peaks near 8 and falls again).
// Counters: orbits, steps, rejected steps, Newton iterations, cpu (process CPU time per
// family, the better guide on a loaded machine), max periodicity residual (the initial
// state integrated over the period: the check on the true flow).
//
//   BM_AutoComparison: the orbits corrected at exactly AUTO's energies (the table
//   tests/benchmarks/data/auto07p_sj_l1_lyapunov.csv), the max relative period difference
//   to AUTO's NTST = 100 and NTST = 50 runs, AUTO's NTST 50 against its NTST 100 (cubic
//   interpolation in E), our self-convergence (the default mesh, 40 intervals of degree 6,
//   against 80 intervals of degree 7 at the same energies) and the unstable multiplier
//   against AUTO's (printed with 6 digits by AUTO). It prints the table of orbits.
//   BM_MultiplierCheck: the family's unstable multiplier against the monodromy matrix of the
//   variational equations integrated along the orbit from its initial state (80 intervals,
//   h up to 0.4).
//
//   BM_OrbitAndTube/0, /1: one orbit by lyapunov_orbit at h = 1e-4 and its stable tube
//   (StableTube, 64 phases) cut by x = x* - 0.005, on the fixed-size system make_system
//   builds (/0) and on the dynamic ModelSystem of the same model (/1): the cost of the
//   kernel's dynamic fallback.
//
//   build/release/tests/benchmarks/lyapunov_benchmark --benchmark_counters_tabular=true
//
// The AUTO table and how to regenerate it: docs/continuation.md, "Periodic orbits".
// AUTO's energy E = |v|^2 / 2 - (x^2 + y^2) / 2 - (1 - mu) / r1 - mu / r2 - mu (1 - mu) / 2
// (demos/r3b); h = E - E(L1), the same energy above the saddle as ours.

#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "escape/core/flow.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/manifolds/centre_mode_family.hpp"
#include "escape/manifolds/lyapunov_orbit.hpp"
#include "escape/manifolds/stable_tube.hpp"

namespace escape {
namespace {

struct Setup {
  std::unique_ptr<DynamicalSystem> system;
  Saddle saddle;
  double auto_energy_l1 = 0.0;  // AUTO's E at L1
};

const Setup& sun_jupiter() {
  static const Setup s = [] {
    Pcr3bpParameters p;
    p.mu = kSunJupiterMu;
    Setup r;
    r.system = make_system(Pcr3bp(p));
    r.saddle = analyze_saddle(*r.system, Eigen::VectorXd(Pcr3bp::lagrange_point(p.mu, 1)));
    const double x = r.saddle.state()[0], mu = p.mu;
    r.auto_energy_l1 =
        -(0.5 * x * x + (1.0 - mu) / std::abs(x + mu) + mu / std::abs(x - 1.0 + mu)) -
        0.5 * mu * (1.0 - mu);
    return r;
  }();
  return s;
}

struct AutoPoint {
  std::string run;
  int ntst = 0;
  double energy = 0.0;  // AUTO's E
  double period = 0.0;
  double multiplier_u = 0.0;
};

std::vector<AutoPoint> auto_table() {
  std::ifstream in(ESCAPE_AUTO_TABLE);
  if (!in) throw std::runtime_error(std::string("cannot read ") + ESCAPE_AUTO_TABLE);
  std::vector<AutoPoint> points;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string f[7];
    for (auto& v : f) std::getline(fields, v, ',');
    points.push_back({f[0], std::stoi(f[1]), std::stod(f[3]), std::stod(f[4]), std::stod(f[5])});
  }
  return points;
}

std::vector<AutoPoint> select(const std::vector<AutoPoint>& all, const std::string& run, int ntst) {
  std::vector<AutoPoint> r;
  for (const auto& p : all) {
    if (p.run == run && p.ntst == ntst) r.push_back(p);
  }
  return r;
}

// Cubic (4-point Lagrange) interpolation of the period in E.
double interpolate(const std::vector<AutoPoint>& table, double energy) {
  std::size_t i = 1;
  while (i + 2 < table.size() && table[i].energy < energy) ++i;
  const std::size_t a = std::min(i - 1, table.size() - 4);
  double sum = 0.0;
  for (std::size_t k = a; k < a + 4; ++k) {
    double w = 1.0;
    for (std::size_t l = a; l < a + 4; ++l) {
      if (l != k) w *= (energy - table[l].energy) / (table[k].energy - table[l].energy);
    }
    sum += w * table[k].period;
  }
  return sum;
}

void BM_SunJupiterL1Family(benchmark::State& state) {
  const Setup& s = sun_jupiter();
  const double h_end = state.range(0) == 0 ? 0.0199 : 0.4469;
  CentreModeFamilyOptions options;
  options.continuation.collocation.intervals = static_cast<int>(state.range(1));
  CentreModeFamily family;
  double cpu = 0.0;
  for (auto _ : state) {
    const std::clock_t start = std::clock();
    family = centre_mode_family(*s.system, s.saddle, 1, 1e-4, h_end, options);
    cpu += static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  }
  double residual = 0.0;
  for (const auto& c : family.periodicity) residual = std::max(residual, c.residual);
  const auto& c = family.family.summary;
  state.counters["complete"] = family.complete ? 1 : 0;
  state.counters["orbits"] = static_cast<double>(family.family.orbits.size());
  state.counters["steps"] = c.steps;
  state.counters["rejected"] = c.rejected_steps;
  state.counters["newton"] = c.newton_iterations;
  state.counters["cpu"] = cpu / static_cast<double>(state.iterations());
  state.counters["max_periodicity_residual"] = residual;
  state.counters["final_period"] =
      family.family.orbits.empty() ? 0.0 : family.family.orbits.back().period;
  state.SetLabel(family.message.substr(0, 60));
}

void BM_AutoComparison(benchmark::State& state) {
  const Setup& s = sun_jupiter();
  const std::vector<AutoPoint> all = auto_table();
  const auto auto100 = select(all, "dsmax0.01", 100);
  const auto auto50 = select(all, "dsmax0.01", 50);
  const auto far = select(all, "far", 50);
  std::vector<AutoPoint> targets = auto100;
  for (const auto& p : far) {
    if (p.energy > auto100.back().energy) targets.push_back(p);
  }
  std::vector<double> energies;
  for (const auto& p : targets) energies.push_back(p.energy - s.auto_energy_l1);
  auto run = [&](int intervals, int degree) {
    CentreModeFamilyOptions options;
    options.continuation.report_parameters = energies;
    options.continuation.collocation.intervals = intervals;
    options.continuation.collocation.degree = degree;
    return centre_mode_family(*s.system, s.saddle, 1, 1e-4, energies.back(), options);
  };
  CentreModeFamily ours, fine;
  for (auto _ : state) {
    ours = run(40, 6);
    fine = run(80, 7);
  }
  double vs100 = 0.0, vs100_far = 0.0, self = 0.0, self_far = 0.0, multiplier = 0.0;
  double fine_vs_far = 0.0;
  std::printf("%-6s %-4s %-14s %-18s %-18s %-10s %-12s %-12s\n", "run", "pt", "h", "period",
              "period AUTO", "rel diff", "lambda_u", "AUTO lambda_u");
  const auto& found = ours.family.reported;
  const auto& found_fine = fine.family.reported;
  const bool matched = found.size() == targets.size() && found_fine.size() == targets.size();
  for (std::size_t i = 0; matched && i < targets.size(); ++i) {
    const PeriodicOrbitSolution& o = found[i];
    const double lambda_u = ours.reported_multipliers[i].pairs.front().first.real();
    const double d = std::abs(o.period - targets[i].period) / targets[i].period;
    const double d_self = std::abs(o.period - found_fine[i].period) / found_fine[i].period;
    const bool near = targets[i].run == "dsmax0.01";
    (near ? vs100 : vs100_far) = std::max(near ? vs100 : vs100_far, d);
    (near ? self : self_far) = std::max(near ? self : self_far, d_self);
    if (!near) {
      fine_vs_far = std::max(
          fine_vs_far, std::abs(found_fine[i].period - targets[i].period) / targets[i].period);
    }
    multiplier =
        std::max(multiplier, std::abs(std::abs(lambda_u) - std::abs(targets[i].multiplier_u)) /
                                 std::abs(targets[i].multiplier_u));
    std::printf("%-6s %-4zu %-14.8g %-18.12f %-18.12f %-10.2e %-12.6g %-12.6g\n",
                targets[i].run.substr(0, 6).c_str(), i, energies[i], o.period, targets[i].period, d,
                lambda_u, targets[i].multiplier_u);
  }
  double auto_self = 0.0;
  for (const auto& p : auto50) {
    if (p.energy < auto100[1].energy || p.energy > auto100[auto100.size() - 2].energy) continue;
    auto_self = std::max(auto_self, std::abs(p.period - interpolate(auto100, p.energy)) /
                                        interpolate(auto100, p.energy));
  }
  state.counters["matched"] = matched ? 1 : 0;
  state.counters["orbits"] = static_cast<double>(found.size());
  state.counters["vs_auto100"] = vs100;
  state.counters["vs_auto50_far"] = vs100_far;
  state.counters["fine_vs_auto50_far"] = fine_vs_far;
  state.counters["self_convergence"] = self;
  state.counters["self_convergence_far"] = self_far;
  state.counters["auto50_vs_auto100"] = auto_self;
  state.counters["multiplier_vs_auto"] = multiplier;
}

// Far along the family (80 intervals): the family's unstable multiplier against the monodromy
// matrix from the variational equations integrated along the orbit (DOP853, 1e-13) from its
// initial state over its period.
void BM_MultiplierCheck(benchmark::State& state) {
  const Setup& s = sun_jupiter();
  const std::vector<double> energies = {0.0199, 0.0204, 0.05, 0.1, 0.2, 0.3, 0.4};
  CentreModeFamilyOptions options;
  options.continuation.report_parameters = energies;
  options.continuation.collocation.intervals = 80;
  CentreModeFamily family;
  for (auto _ : state) {
    family = centre_mode_family(*s.system, s.saddle, 1, 1e-4, energies.back(), options);
  }
  std::printf("%-8s %-18s %-14s %-14s %-10s %s\n", "h", "period", "lambda_u", "(variational)",
              "rel diff", "periodicity residual");
  double worst = 0.0;
  const FlowOptions flow = centre_mode_monodromy_flow();
  for (std::size_t i = 0; i < family.family.reported.size(); ++i) {
    const PeriodicOrbitSolution& o = family.family.reported[i];
    const double lambda_u = family.reported_multipliers[i].pairs.front().first.real();
    const VariationalResult v =
        integrate_variational(*s.system, s.saddle.state() + o.initial_state(),
                              Eigen::MatrixXd::Identity(4, 4), 0.0, o.period, {}, flow);
    const Eigen::VectorXcd eig = v.tangents_final.eigenvalues();
    double largest = 0.0;
    for (int k = 0; k < 4; ++k) {
      if (std::abs(eig[k]) > std::abs(largest)) largest = eig[k].real();
    }
    const double d = std::abs(lambda_u - largest) / std::abs(largest);
    worst = std::max(worst, d);
    std::printf("%-8.4g %-18.12f %-14.8g %-14.8g %-10.2e %.2e\n", energies[i], o.period, lambda_u,
                largest, d, family.reported_periodicity[i].residual);
  }
  state.counters["multiplier_vs_variational"] = worst;
}

void BM_OrbitAndTube(benchmark::State& state) {
  Pcr3bpParameters p;
  p.mu = kSunJupiterMu;
  const std::unique_ptr<DynamicalSystem> system =
      state.range(0) == 0 ? make_system(Pcr3bp(p))
                          : std::make_unique<ModelSystem<Pcr3bp>>(Pcr3bp(p));
  const Saddle saddle = analyze_saddle(*system, Eigen::VectorXd(Pcr3bp::lagrange_point(p.mu, 1)));
  double cpu = 0.0;
  int points_ok = 0;
  for (auto _ : state) {
    const std::clock_t start = std::clock();
    const LyapunovOrbit orbit = lyapunov_orbit(*system, saddle, 1e-4);
    const StableTube tube(*system, saddle, orbit);
    const StableTubeTrace trace = tube.trace(SectionChoice{0, -0.005});
    cpu += static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    points_ok = trace.summary.points_ok;
    benchmark::DoNotOptimize(trace);
  }
  state.counters["points_ok"] = points_ok;
  state.counters["cpu"] = cpu / static_cast<double>(state.iterations());
}

BENCHMARK(BM_OrbitAndTube)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SunJupiterL1Family)
    ->Args({0, 40})
    ->Args({1, 40})
    ->Args({1, 80})
    ->Args({1, 160})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_AutoComparison)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MultiplierCheck)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace escape

BENCHMARK_MAIN();
