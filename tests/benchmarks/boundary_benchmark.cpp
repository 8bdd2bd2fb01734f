// Cost of a full closed nonlinear transit boundary of 256 points at tolerance 1e-10:
// bisection along rays (single thread, and all threads) against the stable-manifold
// continuation, in one run, on
//   ball_stationary  omega = 0, c_d = 0.5, h = 0.01, section dx = -0.02
//   ball_rotating    omega = 1, c_d = 0.5, h = 0.01, section dx = -0.02
//   ship             c_1 = c_2 = 0.5, saddle+, h = 0.0025, section dX = -0.05
//   pcr3bp           Sun-Jupiter mu = 9.537e-4, external drag c_h = 0.05, L1, quadratic
//                    energy h = 1e-4, section dx = -0.006
// The manifold runs once with CVODES Adams and once with DOP853 (its default) for the
// shots. Counters: integrations per boundary, and for the manifold runs the relative Hausdorff
// distance to the bisection boundary of the same run (the benchmarks of a case run in
// order: bisection first). Google Benchmark reports both wall ("Time", UseRealTime) and
// CPU time; on a loaded machine the CPU time of the single-threaded runs is the figure to
// compare.
//   build/release/tests/benchmarks/boundary_benchmark --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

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
  SectionTrace trace;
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
  for (auto _ : state) {
    const TransitBoundary b = bisection_boundary(problem, options);
    integrations += b.cost.integrations;
    ok = b.points_ok();
    bisection_curves()[index] = b.curve();
  }
  state.SetLabel(cases()[index].name);
  state.counters["integrations"] = static_cast<double>(integrations) / state.iterations();
  state.counters["points_ok"] = ok;
}

void BM_StableManifold(benchmark::State& state) {
  const int index = static_cast<int>(state.range(0));
  const Prepared& p = prepared(index);
  const TransitProblem problem = p.c.problem();
  ManifoldBoundaryOptions options;
  options.points = kPoints;
  options.tolerance = kTolerance;
  options.flow.method = static_cast<FlowMethod>(state.range(1));
  options.threads = 1;  // one core
  long integrations = 0, refinements = 0;
  int ok = 0;
  Curve curve;
  for (auto _ : state) {
    const TransitBoundary m = stable_manifold_boundary(problem, options);
    integrations += m.manifold->summary.integrations;
    refinements += m.manifold->summary.refinement_integrations;
    ok = m.points_ok();
    curve = m.curve();
  }
  state.SetLabel(std::string(cases()[index].name) + " " + to_string(options.flow.method));
  state.counters["integrations"] = static_cast<double>(integrations) / state.iterations();
  // Forward flights refining the rays' start points onto W^s (where the method uses them).
  state.counters["refinement_flights"] = static_cast<double>(refinements) / state.iterations();
  state.counters["points_ok"] = ok;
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
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("StableManifold/" + name).c_str(), BM_StableManifold)
        ->Args({i, static_cast<long>(FlowMethod::kAdams)})
        ->Args({i, static_cast<long>(FlowMethod::kDop853)})
        ->Iterations(3)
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
