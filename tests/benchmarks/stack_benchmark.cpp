// The fixed-size 2-DOF kernels against the dimension-free N-DOF ones on the same 2-DOF
// problems, step by step down the data flow, so the cost of running a 2-DOF model through the
// N-DOF layer is known:
//   VectorField      f(z) of the system (TwoDofSystem / DynamicalSystem)
//   FieldJacobian    f and df/dz together (the variational equations' right-hand side)
//   Saddle           equilibrium, linearization and normal form (analyze_saddle)
//   Classify         one neck classification of a state half way to the linear trace (the
//                    bisection's unit of work: one flight to a bounding section)
//   Bisection        the boundary by bisection, 64 rays, tolerance 1e-10, one thread
//   Manifold         the stable-manifold boundary, 64 rays, tolerance 1e-10, one thread
// on two cases, each built from the catalogue by both layers:
//   ball    the stationary damped ball, c_d = 0.5, h = 0.01, section dx = -0.02
//   pcr3bp  Sun-Jupiter, external drag c_h = 0.05, L1, quadratic energy 1e-4, dx = -0.003
// The argument selects the layer (0: 2-DOF, 1: N-DOF); both run interleaved in one process.
// Counters: min_cpu_us, the least thread CPU time of one call over the iterations (the figure
// to compare on a shared machine), and for the boundaries integrations and points_ok.
//   build/release/tests/benchmarks/stack_benchmark --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "planar_transit.hpp"  // the planar form, internal to the kernels

namespace escape {
namespace {

constexpr int kRays = 64;
constexpr double kTolerance = 1e-10;

struct Case {
  std::string model;
  std::map<std::string, std::string> parameters;
  std::string equilibrium;
  double displacement;  // of x, the first coordinate
  double energy;
  EnergyMode mode;
};

const Case& case_of(const std::string& name) {
  static const std::map<std::string, Case> cases = {
      {"ball",
       {"ball", {{"omega", "0"}, {"c_d", "0.5"}}, "saddle", -0.02, 0.01, EnergyMode::kFull}},
      {"pcr3bp",
       {"pcr3bp",
        {{"preset", "sun-jupiter"}, {"drag", "external"}, {"c_h", "0.05"}},
        "L1",
        -0.003,
        1e-4,
        EnergyMode::kQuadratic}},
  };
  return cases.at(name);
}

// Both layers' problem of one case.
struct Problems {
  TransitProblem two;
  TransitProblem n;
};

const Problems& problems(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Problems>> built;
  auto& slot = built[name];
  if (!slot) {
    const Case& c = case_of(name);
    const ModelEntry& entry = find_model(c.model);
    const ParameterValues values = entry.resolve(c.parameters);
    const std::string section = "dx=" + std::to_string(c.displacement);
    slot = std::make_unique<Problems>(Problems{
        make_transit_problem(entry, values, c.equilibrium, section, c.energy, c.mode),
        make_transit_problem(entry, values, c.equilibrium, 0, c.displacement, c.energy, c.mode)});
  }
  return *slot;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Times `call` (which returns something to keep) and reports the least CPU time of one call.
template <class Call>
void time_calls(benchmark::State& state, Call call) {
  double least = std::numeric_limits<double>::infinity();
  for (auto _ : state) {
    const double start = thread_cpu_seconds();
    auto result = call();
    least = std::min(least, thread_cpu_seconds() - start);
    benchmark::DoNotOptimize(result);
  }
  state.counters["min_cpu_us"] = 1e6 * least;
  state.SetLabel(state.range(0) == 0 ? "2-DOF" : "N-DOF");
}

bool two_dof(const benchmark::State& state) {
  return state.range(0) == 0;
}

// A state half way from the saddle to the linear trace's first point (inside the neck).
State half_way(const TransitProblem& p) {
  return detail::planar_form(p)->saddle().state() +
         0.5 * detail::planar_form(p)->linear_trace(8).states.front();
}

void BM_VectorField(benchmark::State& state, const std::string& name) {
  const Problems& p = problems(name);
  const State z = half_way(p.two);
  const Eigen::VectorXd zn = z;
  if (two_dof(state)) {
    time_calls(state, [&] { return detail::planar_form(p.two)->system().vector_field(z); });
  } else {
    time_calls(state, [&] { return p.n.system().vector_field(zn); });
  }
}

void BM_FieldJacobian(benchmark::State& state, const std::string& name) {
  const Problems& p = problems(name);
  const State z = half_way(p.two);
  const Eigen::VectorXd zn = z;
  if (two_dof(state)) {
    time_calls(state,
               [&] { return detail::planar_form(p.two)->system().vector_field_with_jacobian(z); });
  } else {
    time_calls(state, [&] { return p.n.system().vector_field_with_jacobian(zn); });
  }
}

void BM_Saddle(benchmark::State& state, const std::string& name) {
  const Problems& p = problems(name);
  const State guess = detail::planar_form(p.two)->saddle().state();
  const Eigen::VectorXd guess_n = guess;
  if (two_dof(state)) {
    time_calls(state,
               [&] { return analyze_saddle(detail::planar_form(p.two)->system(), guess).state(); });
  } else {
    time_calls(state, [&] { return analyze_saddle(p.n.system(), guess_n).state(); });
  }
}

void BM_Classify(benchmark::State& state, const std::string& name) {
  const Problems& p = problems(name);
  const State z = half_way(p.two);
  const Eigen::VectorXd zn = z;
  if (two_dof(state)) {
    const NeckClassifier classifier(p.two.system(), p.two.saddle(), p.two.neck());
    time_calls(state, [&] { return classifier.classify(z).outcome; });
  } else {
    const NeckClassifier classifier(p.n.system(), p.n.saddle(), p.n.neck());
    time_calls(state, [&] { return classifier.classify(zn).outcome; });
  }
}

void BM_Bisection(benchmark::State& state, const std::string& name) {
  const Problems& p = problems(name);
  BisectionOptions options;
  options.rays = kRays;
  options.tolerance = kTolerance;
  options.threads = 1;
  if (two_dof(state)) {
    options.neck = p.two.neck();
    time_calls(state, [&] {
      const TransitBoundary b = bisection_boundary(p.two, options);
      state.counters["integrations"] = static_cast<double>(b.summary.integrations);
      state.counters["points_ok"] = b.summary.rays_ok;
      return b.points.size();
    });
  } else {
    options.neck = p.n.neck();
    time_calls(state, [&] {
      const TransitBoundary b = bisection_boundary(p.n, options);
      state.counters["integrations"] = static_cast<double>(b.summary.integrations);
      state.counters["points_ok"] = b.summary.rays_ok;
      return b.points.size();
    });
  }
}

void BM_Manifold(benchmark::State& state, const std::string& name) {
  const Problems& p = problems(name);
  if (two_dof(state)) {
    ManifoldBoundaryOptions options;
    options.points = kRays;
    options.tolerance = kTolerance;
    options.threads = 1;
    time_calls(state, [&] {
      const TransitBoundary b = stable_manifold_boundary(p.two, options);
      state.counters["integrations"] = static_cast<double>(b.summary.integrations);
      state.counters["points_ok"] = b.summary.rays_ok;
      return b.points.size();
    });
  } else {
    ManifoldShootingOptions options;
    options.rays = kRays;
    options.tolerance = kTolerance;
    options.threads = 1;
    time_calls(state, [&] {
      const TransitBoundary b = stable_manifold_boundary(p.n, options);
      state.counters["integrations"] = static_cast<double>(b.summary.integrations);
      state.counters["points_ok"] = b.summary.rays_ok;
      return b.points.size();
    });
  }
}

// Both layers of each step side by side, microseconds for the kernels, milliseconds for the
// boundaries.
#define ESCAPE_STACK_BENCHMARK(step, unit)                                             \
  BENCHMARK_CAPTURE(BM_##step, ball, std::string("ball"))->Arg(0)->Arg(1)->Unit(unit); \
  BENCHMARK_CAPTURE(BM_##step, pcr3bp, std::string("pcr3bp"))->Arg(0)->Arg(1)->Unit(unit)

ESCAPE_STACK_BENCHMARK(VectorField, benchmark::kNanosecond);
ESCAPE_STACK_BENCHMARK(FieldJacobian, benchmark::kNanosecond);
ESCAPE_STACK_BENCHMARK(Saddle, benchmark::kMicrosecond);
ESCAPE_STACK_BENCHMARK(Classify, benchmark::kMicrosecond);
ESCAPE_STACK_BENCHMARK(Bisection, benchmark::kMillisecond);
ESCAPE_STACK_BENCHMARK(Manifold, benchmark::kMillisecond);

}  // namespace
}  // namespace escape

BENCHMARK_MAIN();
