// Cost of a full closed nonlinear transit boundary of 256 points at tolerance 1e-10:
// bisection along rays (single thread, and all threads) against the stable-manifold
// method on one thread, in one run, on
//   ball_stationary  omega = 0, c_d = 0.5, h = 0.01, section dx = -0.02
//   ball_rotating    omega = 1, c_d = 0.5, h = 0.01, section dx = -0.02
//   ship             c_1 = c_2 = 0.5, saddle+, h = 0.0025, section dX = -0.05
//   pcr3bp           Sun-Jupiter mu = 9.537e-4, external drag c_h = 0.05, L1, quadratic
//                    energy h = 1e-4, section dx = -0.006
// The manifold runs once with each start surface: the parameterization of W^s (the
// default: points solved on K without flights where it is trusted) and the quadratic graph
// with the refinement flights (the flights for every ray), both with DOP853 shots.
// Counters: min_cpu_ms, the least thread CPU time of one boundary over the iterations (the
// figure to compare on a shared machine); integrations_per_point (for the manifold: its
// variational shots and refinement flights); chart_points (solved on K); speedup, the
// single-threaded bisection's min_cpu_ms over this run's; and hausdorff_vs_bisection, the
// relative Hausdorff distance to the bisection boundary of the same run (the benchmarks of
// a case run in order: bisection first).
//   build/release/tests/benchmarks/boundary_benchmark --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <ctime>
#include <limits>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

constexpr int kPoints = 256;
constexpr double kTolerance = 1e-10;

const std::vector<testing::Case>& cases() {
  static const std::vector<testing::Case> list = {
      {"ball_stationary",
       "ball",
       {{"omega", "0"}, {"c_d", "0.5"}},
       "saddle",
       0,
       -0.02,
       0.01,
       EnergyMode::kFull},
      {"ball_rotating",
       "ball",
       {{"omega", "1"}, {"c_d", "0.5"}},
       "saddle",
       0,
       -0.02,
       0.01,
       EnergyMode::kFull},
      {"ship",
       "ship",
       {{"c_1", "0.5"}, {"c_2", "0.5"}},
       "saddle+",
       0,
       -0.05,
       0.0025,
       EnergyMode::kFull},
      {"pcr3bp",
       "pcr3bp",
       {{"mu", "9.537e-4"}, {"drag", "external"}, {"c_h", "0.05"}},
       "L1",
       0,
       -0.006,
       1e-4,
       EnergyMode::kQuadratic},
  };
  return list;
}

struct Prepared {
  testing::ModelCase c;
  TwoDofSectionTrace trace;
};

const Prepared& prepared(int index) {
  static std::map<int, Prepared> cache;
  auto it = cache.find(index);
  if (it == cache.end()) {
    Prepared p{testing::make_case(cases()[index]), {}};
    p.trace = p.c.linear_trace();
    it = cache.emplace(index, std::move(p)).first;
  }
  return it->second;
}

// The last bisection boundary of each case, for the manifold runs' accuracy counter.
std::map<int, Curve>& bisection_curves() {
  static std::map<int, Curve> curves;
  return curves;
}
// The single-threaded bisection's least CPU time per case, for the manifold runs' speedup.
std::map<int, double>& bisection_cpu() {
  static std::map<int, double> seconds;
  return seconds;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void BM_Bisection(benchmark::State& state) {
  const int index = static_cast<int>(state.range(0));
  const Prepared& p = prepared(index);
  const TransitProblem problem = p.c.problem();
  BisectionOptions options;
  options.rays = kPoints;
  options.tolerance = kTolerance;
  options.threads = static_cast<int>(state.range(1));
  options.neck = testing::neck_for(p.c, p.trace);
  long integrations = 0;
  int ok = 0;
  double least = std::numeric_limits<double>::infinity();
  for (auto _ : state) {
    const double cpu = thread_cpu_seconds();
    const TransitBoundary b = bisection_boundary(problem, options);
    least = std::min(least, thread_cpu_seconds() - cpu);
    integrations += b.summary.integrations;
    ok = b.points_ok();
    bisection_curves()[index] = b.curve();
  }
  if (options.threads == 1) bisection_cpu()[index] = least;
  state.SetLabel(cases()[index].name);
  state.counters["integrations_per_point"] =
      static_cast<double>(integrations) / state.iterations() / kPoints;
  state.counters["points_ok"] = ok;
  // The calling thread's CPU time only: meaningful for the single-threaded run.
  if (options.threads == 1) state.counters["min_cpu_ms"] = 1e3 * least;
}

void BM_StableManifold(benchmark::State& state) {
  const int index = static_cast<int>(state.range(0));
  const Prepared& p = prepared(index);
  const TransitProblem problem = p.c.problem();
  ManifoldBoundaryOptions options;
  options.points = kPoints;
  options.tolerance = kTolerance;
  options.start_surface = static_cast<StartSurface>(state.range(1));
  options.threads = 1;  // one core
  long integrations = 0, refinements = 0;
  int ok = 0, chart_points = 0;
  double least = std::numeric_limits<double>::infinity();
  Curve curve;
  for (auto _ : state) {
    const double cpu = thread_cpu_seconds();
    const TransitBoundary m = stable_manifold_boundary(problem, options);
    least = std::min(least, thread_cpu_seconds() - cpu);
    integrations += m.manifold->summary.integrations;
    refinements += m.manifold->summary.refinement_integrations;
    chart_points = m.manifold->summary.chart_points;
    ok = m.points_ok();
    curve = m.curve();
  }
  const bool parameterized = options.start_surface == StartSurface::kParameterization;
  state.SetLabel(std::string(cases()[index].name) +
                 (parameterized ? " parameterization" : " quadratic graph"));
  state.counters["integrations_per_point"] =
      static_cast<double>(integrations + refinements) / state.iterations() / kPoints;
  state.counters["chart_points"] = chart_points;
  state.counters["points_ok"] = ok;
  state.counters["min_cpu_ms"] = 1e3 * least;
  const auto bisection = bisection_cpu().find(index);
  if (bisection != bisection_cpu().end()) state.counters["speedup"] = bisection->second / least;
  const auto reference = bisection_curves().find(index);
  if (reference != bisection_curves().end() && !curve.empty() && !reference->second.empty()) {
    state.counters["hausdorff_vs_bisection"] =
        compare_boundaries(curve, reference->second, p.trace.ellipse).relative_hausdorff;
  }
}

void register_all() {
  const long threads = static_cast<long>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 0; i < static_cast<int>(cases().size()); ++i) {
    const std::string name = cases()[i].name;
    benchmark::RegisterBenchmark(("Bisection/" + name).c_str(), BM_Bisection)
        ->Args({i, 1})
        ->Args({i, threads})
        ->Iterations(3)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("StableManifold/" + name).c_str(), BM_StableManifold)
        ->Args({i, static_cast<long>(StartSurface::kParameterization)})
        ->Args({i, static_cast<long>(StartSurface::kQuadraticGraph)})
        ->Iterations(10)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
}

}  // namespace
}  // namespace escape

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  escape::register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
