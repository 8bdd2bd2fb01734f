#include "escape/core/flow.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "dop853_run.hpp"
#include "escape/core/format.hpp"
#include "escape/core/model_evaluation.hpp"
#include "flow_backend.hpp"

namespace escape {

std::string to_string(FlowMethod method) {
  switch (method) {
    case FlowMethod::kFehlberg8:
      return "arkode-fehlberg8";
    case FlowMethod::kVerner6:
      return "arkode-verner6";
    case FlowMethod::kDormandPrince5:
      return "arkode-dormand-prince5";
    case FlowMethod::kAdams:
      return "cvodes-adams";
    case FlowMethod::kBdf:
      return "cvodes-bdf";
    case FlowMethod::kDop853:
      return "dop853";
  }
  return "unknown";
}

std::string to_string(FlowStop stop) {
  switch (stop) {
    case FlowStop::kReachedEnd:
      return "reached end";
    case FlowStop::kTerminalEvent:
      return "terminal event";
    case FlowStop::kMaxSteps:
      return "max steps";
    case FlowStop::kNonFiniteState:
      return "non-finite state";
    case FlowStop::kIntegratorFailure:
      return "integrator failure";
  }
  return "unknown";
}

bool FlowOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(relative_tolerance > 0.0) || !(absolute_tolerance > 0.0)) {
    return fail("tolerances must be > 0 (relative " + format_number(relative_tolerance) +
                ", absolute " + format_number(absolute_tolerance) + ")");
  }
  if (max_steps < 1) return fail("max_steps must be >= 1, got " + format_number(max_steps));
  if (!(max_step_size >= 0.0)) return fail("max_step_size must be >= 0");
  return true;
}

namespace detail {

std::string describe(double t, const State& z) {
  std::ostringstream out;
  out.precision(17);
  out << "t = " << t << ", z = (" << z[0] << ", " << z[1] << ", " << z[2] << ", " << z[3] << ")";
  return out.str();
}

std::string describe(double t, const Eigen::VectorXd& z) {
  std::ostringstream out;
  out.precision(17);
  out << "t = " << t << ", z = (";
  for (Eigen::Index i = 0; i < z.size(); ++i) out << (i == 0 ? "" : ", ") << z[i];
  out << ")";
  return out.str();
}

bool event_value(const TwoDofFlowEvent& event, double t, const State& z, double* g,
                 std::string* error) {
  return event_value_of(event, t, z, g, error);
}

}  // namespace detail

namespace {

// The front end shared by integrate() and integrate_variational(): checks the arguments
// and hands them to the backend of the method; y = (z, V) with V the tangent columns (none
// for a plain flow).
TwoDofFlowResult run_flow(const TwoDofSystem& system, const State& z0, const TangentMatrix& v0,
                          double t_start, double t_end, const std::vector<TwoDofFlowEvent>& events,
                          const FlowOptions& options, const detail::FlowSwitches& switches,
                          const detail::TangentOutputs& tangents) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("integrate: " + error);
  if (!z0.allFinite()) throw std::invalid_argument("integrate: the initial state is not finite");
  if (!std::isfinite(t_start) || !std::isfinite(t_end) || t_start == t_end) {
    throw std::invalid_argument("integrate: need finite t_start != t_end, got " +
                                format_number(t_start) + ", " + format_number(t_end));
  }
  for (const auto& e : events) {
    if (!e.function)
      throw std::invalid_argument("integrate: event '" + e.name + "' has no function");
  }
  const double direction = t_end > t_start ? 1.0 : -1.0;
  std::vector<double> targets;
  for (double t : options.output_times) {
    if (!std::isfinite(t) || direction * (t - t_start) < 0.0 || direction * (t - t_end) > 0.0) {
      throw std::invalid_argument("integrate: output time " + format_number(t) +
                                  " is outside [t_start, t_end]");
    }
    targets.push_back(t);
  }
  std::sort(targets.begin(), targets.end(),
            [&](double a, double b) { return direction * a < direction * b; });
  if (v0.cols() > 0 && options.method == FlowMethod::kBdf) {
    throw std::invalid_argument(
        "integrate_variational: use an explicit or the Adams method, not BDF");
  }
  if (!v0.allFinite()) throw std::invalid_argument("integrate_variational: tangents not finite");
  const detail::FlowProblem problem{
      system, z0, v0, t_start, t_end, events, options, std::move(targets), switches};
  return options.method == FlowMethod::kDop853 ? detail::integrate_dop853(problem, tangents)
                                               : detail::integrate_sundials(problem, tangents);
}

}  // namespace

namespace detail {

TwoDofFlowResult integrate(const TwoDofSystem& system, const State& z0, double t_start,
                           double t_end, const std::vector<TwoDofFlowEvent>& events,
                           const FlowOptions& options, const FlowSwitches& switches) {
  return run_flow(system, z0, TangentMatrix(4, 0), t_start, t_end, events, options, switches, {});
}

TwoDofVariationalResult integrate_variational(const TwoDofSystem& system, const State& z0,
                                              const TangentMatrix& tangents, double t_start,
                                              double t_end,
                                              const std::vector<TwoDofFlowEvent>& events,
                                              const FlowOptions& options,
                                              const FlowSwitches& switches) {
  if (tangents.cols() < 1) {
    throw std::invalid_argument("integrate_variational: give at least one tangent column");
  }
  TwoDofVariationalResult result;
  result.flow = run_flow(system, z0, tangents, t_start, t_end, events, options, switches,
                         {&result.tangents_at_events, &result.tangents_final});
  return result;
}

}  // namespace detail

TwoDofFlowResult integrate(const TwoDofSystem& system, const State& z0, double t_start,
                           double t_end, const std::vector<TwoDofFlowEvent>& events,
                           const FlowOptions& options) {
  return detail::integrate(system, z0, t_start, t_end, events, options, {});
}

TwoDofVariationalResult integrate_variational(const TwoDofSystem& system, const State& z0,
                                              const TangentMatrix& tangents, double t_start,
                                              double t_end,
                                              const std::vector<TwoDofFlowEvent>& events,
                                              const FlowOptions& options) {
  return detail::integrate_variational(system, z0, tangents, t_start, t_end, events, options, {});
}

namespace {

using Eigen::VectorXd;

// The N-DOF flow: y = z, no tangents, on the stepper's vector Vec (fixed size for the common
// dimensions, so that a step allocates nothing; Eigen::VectorXd beyond).
template <class Vec>
struct GeneralHooks {
  // The steps of the dynamic-size stepper, bit for bit, whatever the size of Vec.
  static constexpr bool kDynamicOrderSums = true;
  const DynamicalSystem& system;
  const std::vector<FlowEvent>& events;
  VectorXd z;  // y as the event functions take it, allocated once
  std::string error;
  Eigen::MatrixXd no_jacobian;  // a plain flow evaluates none

  bool rhs(double t, const Vec& y, Vec& f) {
    f.resizeLike(y);
    return detail::evaluate_rhs<Vec::RowsAtCompileTime>(system, 0, t, y.data(), f.data(),
                                                          no_jacobian, &error);
  }
  bool event(std::size_t i, double t, const Vec& y, double* g) {
    z = y;
    return detail::event_value_of(events[i], t, z, g, &error);
  }
  VectorXd state(const Vec& y) const { return y; }
  std::string describe(double t, const Vec& y) const { return detail::describe(t, state(y)); }
  void on_event(const Vec&) {}
  void on_end(const Vec&) {}
};

// The N-DOF flow with `columns` tangents after the state in y = (z, vec V); the Jacobian of
// the D = 2N state coordinates (fixed size for the common dimensions) is evaluated into
// storage of the hooks, so that a step allocates nothing. Vec is Eigen::VectorXd, or for
// D = 4 with 1 to 4 columns the fixed size 4 (1 + columns) of the 2-DOF variational flow
// (flow_dop853.cpp), whose steps it then takes bit for bit: the same vector type, the same
// error-norm order and, for D = 4, the tangents' derivative J V summed column by column as
// there.
template <int D, class Vec = VectorXd>
struct GeneralVariationalHooks {
  const DynamicalSystem& system;
  int columns;
  const std::vector<FlowEvent>& events;
  std::vector<Eigen::MatrixXd>* at_events;
  Eigen::MatrixXd* at_end;
  Eigen::Matrix<double, D, D> jacobian;
  VectorXd z;  // the state part of y, for event functions and messages
  std::string error;

  int dimension() const { return system.state_dimension(); }
  bool rhs(double t, const Vec& y, Vec& f) {
    f.resize(y.size());
    return detail::evaluate_rhs<D>(system, columns, t, y.data(), f.data(), jacobian, &error);
  }
  bool event(std::size_t i, double t, const Vec& y, double* g) {
    z = y.head(dimension());
    return detail::event_value_of(events[i], t, z, g, &error);
  }
  VectorXd state(const Vec& y) const { return y.head(dimension()); }
  std::string describe(double t, const Vec& y) const { return detail::describe(t, state(y)); }
  Eigen::MatrixXd tangents_of(const Vec& y) const {
    return Eigen::Map<const Eigen::MatrixXd>(y.data() + dimension(), dimension(), columns);
  }
  void on_event(const Vec& y) { at_events->push_back(tangents_of(y)); }
  void on_end(const Vec& y) { *at_end = tangents_of(y); }
};

// The checks both N-DOF flows make before integrating; the targets sorted along the flow.
std::vector<double> checked_output_times(const DynamicalSystem& system, const VectorXd& z0,
                                         double t_start, double t_end,
                                         const std::vector<FlowEvent>& events,
                                         const FlowOptions& options, const char* who) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(who + error);
  if (z0.size() != system.state_dimension()) {
    throw std::invalid_argument(std::string(who) + "the initial state must have " +
                                format_number(system.state_dimension()) + " entries, got " +
                                format_number(static_cast<double>(z0.size())));
  }
  if (!z0.allFinite())
    throw std::invalid_argument(std::string(who) + "the initial state is not finite");
  if (!std::isfinite(t_start) || !std::isfinite(t_end) || t_start == t_end) {
    throw std::invalid_argument(std::string(who) + "need finite t_start != t_end, got " +
                                format_number(t_start) + ", " + format_number(t_end));
  }
  for (const auto& e : events) {
    if (!e.function) {
      throw std::invalid_argument(std::string(who) + "event '" + e.name + "' has no function");
    }
  }
  const double direction = t_end > t_start ? 1.0 : -1.0;
  std::vector<double> targets;
  for (double t : options.output_times) {
    if (!std::isfinite(t) || direction * (t - t_start) < 0.0 || direction * (t - t_end) > 0.0) {
      throw std::invalid_argument(std::string(who) + "output time " + format_number(t) +
                                  " is outside [t_start, t_end]");
    }
    targets.push_back(t);
  }
  std::sort(targets.begin(), targets.end(),
            [&](double a, double b) { return direction * a < direction * b; });
  return targets;
}

}  // namespace

FlowOptions dop853_flow_options() {
  FlowOptions options;
  options.method = FlowMethod::kDop853;
  return options;
}

FlowResult integrate(const DynamicalSystem& system, const VectorXd& z0, double t_start,
                     double t_end, const std::vector<FlowEvent>& events,
                     const FlowOptions& options) {
  const std::vector<double> targets =
      checked_output_times(system, z0, t_start, t_end, events, options, "integrate (N DOF): ");
  if (options.method != FlowMethod::kDop853) {
    return detail::integrate_sundials(system, z0, Eigen::MatrixXd(z0.size(), 0), t_start, t_end,
                                      events, options, targets, nullptr, nullptr);
  }
  auto run = [&]<class Vec>(const Vec& y0) {
    GeneralHooks<Vec> hooks{system, events, VectorXd(z0.size()), {}, {}};
    return detail::run_dop853<FlowResult>(hooks, y0, t_start, t_end, events, options, targets);
  };
  switch (z0.size()) {
    case 4:
      return run(Eigen::Matrix<double, 4, 1>(z0));
    case 6:
      return run(Eigen::Matrix<double, 6, 1>(z0));
    case 8:
      return run(Eigen::Matrix<double, 8, 1>(z0));
    default:
      return run(z0);
  }
}

VariationalResult integrate_variational(const DynamicalSystem& system, const VectorXd& z0,
                                        const Eigen::MatrixXd& tangents, double t_start,
                                        double t_end, const std::vector<FlowEvent>& events,
                                        const FlowOptions& options) {
  const char* who = "integrate_variational (N DOF): ";
  const std::vector<double> targets =
      checked_output_times(system, z0, t_start, t_end, events, options, who);
  const int d = system.state_dimension();
  if (tangents.rows() != d || !tangents.allFinite()) {
    throw std::invalid_argument(std::string(who) + "the tangents must be finite with " +
                                format_number(d) + " rows, got " +
                                format_number(static_cast<double>(tangents.rows())));
  }
  VariationalResult result;
  if (tangents.cols() > 0 && options.method == FlowMethod::kBdf) {
    throw std::invalid_argument(std::string(who) + "use an explicit or the Adams method, not BDF");
  }
  if (options.method != FlowMethod::kDop853) {
    result.flow =
        detail::integrate_sundials(system, z0, tangents, t_start, t_end, events, options, targets,
                                   &result.tangents_at_events, &result.tangents_final);
    return result;
  }
  const int columns = static_cast<int>(tangents.cols());
  VectorXd y0(d * (1 + columns));
  y0.head(d) = z0;
  Eigen::Map<Eigen::MatrixXd>(y0.data() + d, d, columns) = tangents;
  // The Jacobian's storage of fixed size D = 2N for the common dimensions.
  auto run = [&]<int D, class Vec = VectorXd>(std::integral_constant<int, D>, const Vec& start) {
    GeneralVariationalHooks<D, Vec> hooks{system,
                                          columns,
                                          events,
                                          &result.tangents_at_events,
                                          &result.tangents_final,
                                          Eigen::Matrix<double, D, D>::Zero(d, d),
                                          VectorXd(d),
                                          {}};
    result.flow =
        detail::run_dop853<FlowResult>(hooks, start, t_start, t_end, events, options, targets);
  };
  constexpr std::integral_constant<int, 4> kFour{};
  switch (d) {
    case 4:
      // 2 DOF: the 2-DOF variational flow's vectors (flow_dop853.cpp).
      switch (columns) {
        case 1:
          run(kFour, Eigen::Matrix<double, 8, 1>(y0));
          break;
        case 2:
          run(kFour, Eigen::Matrix<double, 12, 1>(y0));
          break;
        case 3:
          run(kFour, Eigen::Matrix<double, 16, 1>(y0));
          break;
        case 4:
          run(kFour, Eigen::Matrix<double, 20, 1>(y0));
          break;
        default:
          run(kFour, y0);
      }
      break;
    case 6:
      run(std::integral_constant<int, 6>{}, y0);
      break;
    case 8:
      run(std::integral_constant<int, 8>{}, y0);
      break;
    default:
      run(std::integral_constant<int, Eigen::Dynamic>{}, y0);
  }
  return result;
}

}  // namespace escape
