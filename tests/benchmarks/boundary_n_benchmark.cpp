// Cost of the N-DOF boundaries over S^(2N-3), bisection (secant search) and stable manifold:
// the spatial CR3BP (N = 3, the rays on S^3), Sun-Jupiter L1 with internal drag c_h = 1e-3,
// energy h = 1e-4 above L1, section dx = -0.01, 1024 directions, tolerance 1e-10, on one
// thread and on all. Counters: points_per_second (boundary points per wall-clock second),
// integrations_per_point (classifications, or backward shots plus refinement flights),
// points_ok, max_relative_difference (manifold: the largest |r - r_bisection| / r_bisection
// over the directions), and on one thread min_cpu_ms (the least CPU time of the calling
// thread for one boundary; the manifold's pieces and the bisection's rays then all run on it).
//   build/release/tests/benchmarks/boundary_n_benchmark --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <string>
#include <thread>
#include <utility>

#include "escape/core/model_registry.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"

namespace escape {
namespace {

constexpr int kDirections = 1024;

const TransitProblem& problem() {
  static const TransitProblem p = [] {
    const ModelEntry& entry = find_model("cr3bp");
    const ParameterValues values =
        entry.resolve({{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "1e-3"}});
    return make_transit_problem(entry, values, "L1", 0, -0.01, 1e-4);
  }();
  return p;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

BisectionOptions bisection_options(int threads) {
  BisectionOptions options;
  options.rays = kDirections;
  options.tolerance = 1e-10;
  options.threads = threads;
  return options;
}

// The bisection's radii, once, for the manifold's agreement counter.
const TransitBoundary& bisection_reference() {
  static const TransitBoundary b = bisection_boundary(problem(), bisection_options(0));
  return b;
}

// One method's boundary, timed: `run(threads)` returns it.
template <class Run>
void time_boundary(benchmark::State& state, const std::string& label, Run run) {
  const int threads = static_cast<int>(state.range(0));
  long integrations = 0;
  int ok = 0;
  double least = std::numeric_limits<double>::infinity(), wall = 0.0, worst = 0.0;
  for (auto _ : state) {
    const double cpu = thread_cpu_seconds();
    const auto start = std::chrono::steady_clock::now();
    const TransitBoundary b = run(threads);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    least = std::min(least, thread_cpu_seconds() - cpu);
    integrations += b.summary.integrations;
    ok = b.summary.rays_ok;
    if (b.method == BoundaryMethod::kManifold) {
      state.PauseTiming();
      const TransitBoundary& reference = bisection_reference();
      for (std::size_t k = 0; k < b.points.size(); ++k) {
        if (!b.points[k].ok || !reference.points[k].ok) continue;
        worst = std::max(worst, std::abs(b.points[k].radius - reference.points[k].radius) /
                                    reference.points[k].radius);
      }
      state.ResumeTiming();
    }
  }
  state.SetLabel(label + ", " + std::to_string(threads) + " thread(s)");
  const double runs = static_cast<double>(state.iterations());
  state.counters["points_per_second"] = kDirections * runs / wall;
  state.counters["integrations_per_point"] = static_cast<double>(integrations) / runs / kDirections;
  state.counters["points_ok"] = ok;
  if (worst > 0.0) state.counters["max_relative_difference"] = worst;
  if (threads == 1) state.counters["min_cpu_ms"] = 1e3 * least;
}

void BM_BisectionN(benchmark::State& state) {
  time_boundary(state, "bisection, cr3bp sun-jupiter L1 internal drag", [](int threads) {
    return bisection_boundary(problem(), bisection_options(threads));
  });
}

void BM_ManifoldN(benchmark::State& state) {
  time_boundary(state, "stable manifold, cr3bp sun-jupiter L1 internal drag", [](int threads) {
    ManifoldShootingOptions options;
    options.rays = kDirections;
    options.tolerance = 1e-10;
    options.threads = threads;
    return stable_manifold_boundary(problem(), options);
  });
}

void register_all() {
  const long threads = static_cast<long>(std::max(1u, std::thread::hardware_concurrency()));
  using Function = void (*)(benchmark::State&);
  const std::pair<const char*, Function> methods[] = {{"BisectionN/cr3bp_l1", BM_BisectionN},
                                                      {"ManifoldN/cr3bp_l1", BM_ManifoldN}};
  for (const auto& [name, function] : methods) {
    benchmark::RegisterBenchmark(name, function)
        ->Arg(1)
        ->Arg(threads)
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
