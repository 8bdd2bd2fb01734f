#include <cstddef>
#include <string>
#include <vector>

#include "dop853_run.hpp"
#include "flow_backend.hpp"

namespace escape::detail {
namespace {

// The 2-DOF flow with `tangents` columns after the state in y = (z, V).
template <class Vec>
struct TwoDofHooks {
  const TwoDofSystem& system;
  int tangents;
  const std::vector<TwoDofFlowEvent>& events;
  const TangentOutputs& out;
  std::string error;

  bool rhs(double t, const Vec& y, Vec& f) {
    return evaluate_rhs(system, tangents, t, y.data(), f.data(), &error);
  }
  bool event(std::size_t i, double t, const Vec& y, double* g) {
    return event_value(events[i], t, y.template head<4>(), g, &error);
  }
  State state(const Vec& y) const { return y.template head<4>(); }
  std::string describe(double t, const Vec& y) const {
    return detail::describe(t, State(y.template head<4>()));
  }
  TangentMatrix tangents_of(const Vec& y) const {
    return TangentMatrix(TangentMap(const_cast<double*>(y.data()) + 4, 4, tangents));
  }
  void on_event(const Vec& y) {
    if (out.at_events != nullptr) out.at_events->push_back(tangents_of(y));
  }
  void on_end(const Vec& y) {
    if (out.at_end != nullptr) *out.at_end = tangents_of(y);
  }
};

template <class Vec>
TwoDofFlowResult run(const FlowProblem& problem, const Vec& y0, const TangentOutputs& out) {
  TwoDofHooks<Vec> hooks{problem.system, problem.tangents(), problem.events, out, {}};
  return run_dop853<TwoDofFlowResult>(hooks, y0, problem.t_start, problem.t_end, problem.events,
                                      problem.options, problem.outputs);
}

}  // namespace

TwoDofFlowResult integrate_dop853(const FlowProblem& problem, const TangentOutputs& tangents) {
  const int columns = problem.tangents();
  if (columns == 0) return run<State>(problem, problem.z0, tangents);
  // y = (z, V) on the stack for up to 4 columns (a full state transition matrix), so that
  // a step allocates nothing; a dynamic vector beyond (or when asked, to check that both
  // give the same results).
  auto start = [&]<class Vec>(Vec y0) {
    y0.template head<4>() = problem.z0;
    TangentMap(y0.data() + 4, 4, columns) = problem.v0;
    return run<Vec>(problem, y0, tangents);
  };
  if (problem.switches.fixed_size_tangents) {
    switch (columns) {
      case 1:
        return start(Eigen::Matrix<double, 8, 1>());
      case 2:
        return start(Eigen::Matrix<double, 12, 1>());
      case 3:
        return start(Eigen::Matrix<double, 16, 1>());
      case 4:
        return start(Eigen::Matrix<double, 20, 1>());
      default:
        break;
    }
  }
  return start(Eigen::VectorXd(4 * (1 + columns)));
}

}  // namespace escape::detail
