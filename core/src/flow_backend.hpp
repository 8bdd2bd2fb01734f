#pragma once
// Internal to the flow: what the front end (flow.cpp: option validation, dispatch) hands to
// the two backends, the native DOP853 (flow_dop853.cpp) and SUNDIALS (flow_sundials.cpp),
// and the pieces both use. Every backend keeps the contract of flow.hpp: the stop reasons,
// events with direction and terminal flag, dense output and the messages.

#include <Eigen/Core>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "escape/core/flow.hpp"
#include "escape/core/model_evaluation.hpp"

namespace escape::detail {

// How the backends work inside, for the tests that check that the choices give the same
// results; integrate() and integrate_variational() use the defaults.
struct FlowSwitches {
  // CVODES methods: re-initialize one of this thread's integrators instead of creating one
  // per call (same results, bit for bit).
  bool reuse_integrator = true;
  // kDop853 with 1 to 4 tangent columns: the stepper works on fixed-size vectors on the
  // stack instead of heap-allocated dynamic ones (same results to round-off: the error norm
  // sums in another order).
  bool fixed_size_tangents = true;
};

// integrate() and integrate_variational() with the switches given.
TwoDofFlowResult integrate(const TwoDofSystem& system, const State& z0, double t_start,
                           double t_end, const std::vector<TwoDofFlowEvent>& events,
                           const FlowOptions& options, const FlowSwitches& switches);
TwoDofVariationalResult integrate_variational(const TwoDofSystem& system, const State& z0,
                                              const TangentMatrix& tangents, double t_start,
                                              double t_end,
                                              const std::vector<TwoDofFlowEvent>& events,
                                              const FlowOptions& options,
                                              const FlowSwitches& switches);

// A validated call: y = (z, V) with V the tangent columns (none for a plain flow).
struct FlowProblem {
  const TwoDofSystem& system;
  const State& z0;
  const TangentMatrix& v0;
  double t_start = 0.0;
  double t_end = 0.0;
  const std::vector<TwoDofFlowEvent>& events;
  const FlowOptions& options;
  std::vector<double> outputs;  // options.output_times, sorted in the direction of integration
  FlowSwitches switches;

  int tangents() const { return static_cast<int>(v0.cols()); }
  double direction() const { return t_end > t_start ? 1.0 : -1.0; }
};

// Where a backend puts the tangents (both null for a plain flow).
struct TangentOutputs {
  std::vector<TangentMatrix>* at_events = nullptr;
  TangentMatrix* at_end = nullptr;
};

TwoDofFlowResult integrate_dop853(const FlowProblem& problem, const TangentOutputs& tangents);
TwoDofFlowResult integrate_sundials(const FlowProblem& problem, const TangentOutputs& tangents);
// The SUNDIALS methods in N DOF (validated arguments): y = (z, V) with the columns of
// `tangents` (none for a plain flow) after the state, `targets` the output times sorted along
// the flow; the tangents at the events and at the end go where the pointers say (null: not
// wanted).
FlowResult integrate_sundials(const DynamicalSystem& system, const Eigen::VectorXd& z0,
                              const Eigen::MatrixXd& tangents, double t_start, double t_end,
                              const std::vector<FlowEvent>& events, const FlowOptions& options,
                              const std::vector<double>& targets,
                              std::vector<Eigen::MatrixXd>* tangents_at_events,
                              Eigen::MatrixXd* tangents_at_end);

using TangentMap = Eigen::Map<Eigen::Matrix<double, 4, Eigen::Dynamic>>;

inline Eigen::Map<State> as_state(double* v) {
  return Eigen::Map<State>(v);
}

// "t = ..., z = (...)" at full precision, for messages (2 DOF; N DOF).
std::string describe(double t, const State& z);
std::string describe(double t, const Eigen::VectorXd& z);

// The right-hand side for y = (z, V) with `tangents` columns V after the state: f(z) and the
// variational equations V' = (df/dz) V. False, with the reason in *error, when the vector
// field or its Jacobian is not finite or the model throws. Inline: it is the inner loop of
// the DOP853 stepper.
inline bool evaluate_rhs(const TwoDofSystem& system, int tangents, double t, const double* y,
                         double* ydot, std::string* error) {
  const State z = Eigen::Map<const State>(y);
  auto not_finite = [&] {
    *error = "the vector field is not finite at " + describe(t, z) +
             non_finite_detail(system, z, ModelDerivatives::kVectorField) +
             " (a singularity of the model, e.g. a collision)";
    return false;
  };
  try {
    if (tangents == 0) {
      const State f = system.vector_field(z);
      if (!z.allFinite() || !f.allFinite()) return not_finite();
      as_state(ydot) = f;
      return true;
    }
    const TwoDofFieldAndJacobian fj = system.vector_field_with_jacobian(z);
    if (!z.allFinite() || !fj.f.allFinite()) return not_finite();
    if (!fj.jacobian.allFinite()) {
      *error = "the Jacobian is not finite at " + describe(t, z) +
               non_finite_detail(system, z, ModelDerivatives::kJacobian);
      return false;
    }
    as_state(ydot) = fj.f;
    for (int c = 0; c < tangents; ++c) {
      const double* v = y + 4 * (1 + c);
      as_state(ydot + 4 * (1 + c)) = fj.jacobian.col(0) * v[0] + fj.jacobian.col(1) * v[1] +
                                     fj.jacobian.col(2) * v[2] + fj.jacobian.col(3) * v[3];
    }
    return true;
  } catch (const std::exception& e) {
    *error = std::string("the model threw at ") + describe(t, z) + ": " + e.what();
    return false;
  }
}

// The same for a DynamicalSystem: y = (z, V), z of d = 2N entries (D where known at compile
// time) and `columns` tangent columns V after it, the Jacobian evaluated into `jacobian` (d x d,
// column-major: fixed size D x D or dynamic). In 2 DOF V' = J V is summed column by column as
// evaluate_rhs does, so that both take the same steps. A non-finite y (tangents included) or f
// is reported as the vector field's.
template <int D, class Jacobian>
inline bool evaluate_rhs(const DynamicalSystem& system, int columns, double t, const double* y,
                           double* ydot, Jacobian& jacobian, std::string* error) {
  const int d = system.state_dimension();
  auto state = [&] { return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(y, d)); };
  try {
    if (columns == 0) {
      system.vector_field_into(y, ydot);
    } else {
      system.vector_field_with_jacobian_into(y, ydot, jacobian.data());
    }
    const Eigen::Index length = static_cast<Eigen::Index>(d) * (1 + columns);
    if (!Eigen::Map<const Eigen::VectorXd>(y, length).allFinite() ||
        !Eigen::Map<const Eigen::Matrix<double, D, 1>>(ydot, d).allFinite()) {
      *error = "the vector field is not finite at " + describe(t, state()) +
               non_finite_detail(system, state(), ModelDerivatives::kVectorField) +
               " (a singularity of the model, e.g. a collision)";
      return false;
    }
    if (columns == 0) return true;
    if (!jacobian.allFinite()) {
      *error = "the Jacobian is not finite at " + describe(t, state()) +
               non_finite_detail(system, state(), ModelDerivatives::kJacobian);
      return false;
    }
    if (d == 4) {
      const Eigen::Map<const Eigen::Matrix4d> j(jacobian.data());
      for (int c = 0; c < columns; ++c) {
        const double* v = y + 4 * (1 + c);
        Eigen::Map<Eigen::Vector4d>(ydot + 4 * (1 + c)) =
            j.col(0) * v[0] + j.col(1) * v[1] + j.col(2) * v[2] + j.col(3) * v[3];
      }
    } else {
      using Tangents = Eigen::Matrix<double, D, Eigen::Dynamic>;
      Eigen::Map<Tangents>(ydot + d, d, columns).noalias() =
          jacobian * Eigen::Map<const Tangents>(y + d, d, columns);
    }
  } catch (const std::exception& e) {
    *error = std::string("the model threw at ") + describe(t, state()) + ": " + e.what();
    return false;
  }
  return true;
}

// The value of an event function; false, with the reason in *error, when it is not finite
// or throws. event_value_of for any event and state type with a describe() above.
bool event_value(const TwoDofFlowEvent& event, double t, const State& z, double* g,
                 std::string* error);
template <class Event, class Z>
bool event_value_of(const Event& event, double t, const Z& z, double* g, std::string* error) {
  try {
    *g = event.function(t, z);
  } catch (const std::exception& e) {
    *error = std::string("an event function threw at ") + describe(t, z) + ": " + e.what();
    return false;
  }
  if (!std::isfinite(*g)) {
    *error = "event '" + event.name + "' is not finite at " + describe(t, z);
    return false;
  }
  return true;
}

}  // namespace escape::detail
