// Cost of the nonlinear transit boundary by bisection along rays, per boundary point, at
// tolerance 1e-10 (relative to the linear trace): integrations per point, wall and CPU
// time per point, single thread and all threads.
//
// Cases:
//   pcr3bp: Sun-Jupiter PCR3BP (mu = 9.537e-4) with external drag c_h = 0.05 at the
//           shifted L1, quadratic energy H2 = 1e-4, section dx = -0.003, neck half width
//           5x the section's reach along the neck coordinate (the paper's section 5.3
//           case; a SciPy DOP853 bisection takes ~36 integrations and ~126 ms per point);
//   ball:   the stationary damped ball (c_d = 0.5, h = 0.01, section dx = -0.02, neck 0.2),
//           as in boundary_benchmark.cpp.
// Arguments: rays, threads (0: all), search (0 secant, 1 plain bisection).
// Counters: integrations_per_point, time_per_point (wall), cpu_per_point (process CPU
// time, the better guide on a loaded machine).
//
//   build/release/tests/benchmarks/bisection_benchmark --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <thread>

#include "escape/core/model_system.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

struct BoundaryCase {
  TransitProblem problem;
  NeckOptions neck;
};

// Sun-Jupiter, external drag c_h = 0.05 at the shifted L1, quadratic energy 1e-4, the neck
// 5x the section's reach in xi.
const BoundaryCase& pcr3bp_case() {
  static const BoundaryCase c = [] {
    Pcr3bpParameters p;
    p.drag = Pcr3bpDrag::kExternal;
    p.c_h = 0.05;
    const std::shared_ptr<const DynamicalSystem> system = make_system(Pcr3bp(p));
    const TransitProblem problem(
        system, analyze_saddle(*system, Eigen::VectorXd(Pcr3bp::lagrange_point(p.mu, 1))),
        make_section(0, -0.003, {"x", "y", "px", "py"}), 1e-4, EnergyMode::kQuadratic);
    return BoundaryCase{problem, problem.neck()};
  }();
  return c;
}

const BoundaryCase& ball_case() {
  static const BoundaryCase c = [] {
    const testing::SaddleCase ball(testing::ball(0.0, 0.5), 0.01, -0.02, false);
    return BoundaryCase{ball.problem(), testing::neck_options(0.2)};
  }();
  return c;
}

void run(benchmark::State& state, const BoundaryCase& c) {
  BisectionOptions options;
  options.neck = c.neck;
  options.rays = static_cast<int>(state.range(0));
  options.threads = static_cast<int>(state.range(1));
  options.search = state.range(2) == 0 ? BoundarySearch::kSecant : BoundarySearch::kBisection;
  long integrations = 0;
  int failed = 0;
  double cpu = 0.0;
  int threads = 0;
  for (auto _ : state) {
    const std::clock_t start = std::clock();
    const TransitBoundary b = bisection_boundary(c.problem, options);
    cpu += static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    integrations += b.summary.integrations;
    failed += static_cast<int>(b.points.size()) - b.points_ok();
    threads = b.summary.threads;
  }
  const double points = static_cast<double>(state.iterations()) * options.rays;
  state.counters["integrations_per_point"] = static_cast<double>(integrations) / points;
  state.counters["time_per_point"] =
      benchmark::Counter(points, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["cpu_per_point"] = cpu / points;
  state.counters["failed_rays"] = failed;
  state.counters["threads"] = threads;
  state.SetLabel(to_string(options.search));
}

void BM_Pcr3bpBoundary(benchmark::State& state) {
  run(state, pcr3bp_case());
}
void BM_BallBoundary(benchmark::State& state) {
  run(state, ball_case());
}

const long kAllThreads = static_cast<long>(std::max(1u, std::thread::hardware_concurrency()));

BENCHMARK(BM_Pcr3bpBoundary)
    ->Args({64, 1, 0})
    ->Args({64, kAllThreads, 0})
    ->Args({64, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_BallBoundary)
    ->Args({64, 1, 0})
    ->Args({64, kAllThreads, 0})
    ->Args({64, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace escape

BENCHMARK_MAIN();
