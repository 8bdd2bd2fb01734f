#pragma once
// Trajectories of a system with SUNDIALS (ARKODE explicit Runge-Kutta or CVODES Adams / BDF),
// with events mapped onto SUNDIALS root finding, or with a native DOP853 (events located on
// its 7th-order dense output): of a DynamicalSystem of any number N >= 2 of degrees of freedom
// on states of size 2N in Eigen::VectorXd (FlowEvent, FlowResult, VariationalResult; DOP853 by
// default, dop853_flow_options()), or of a TwoDofSystem on 4-vectors (the TwoDof results). Both
// have the same options, stop reasons, event semantics and dense output, and on a 2-DOF model
// the general flow takes the 2-DOF flow's steps bit for bit, for every FlowMethod.
//
//   FlowEvent section{"x = -0.02", [](double, const Eigen::VectorXd& z) { return z[0] + 0.02; },
//                     EventDirection::kIncreasing, /*terminal=*/true};
//   FlowResult r = integrate(system, z0, 0.0, 10.0, {section}, dop853_flow_options());
//   // r.stop, r.events (index, name, t, z), r.samples at options.output_times
//
// Integration runs forward when t_end > t_start and backward when t_end < t_start.
// Integrator failures, a non-finite vector field (e.g. a collision singularity) and an
// exception thrown by the model are reported in the result's stop and message, never hidden
// and never propagated through the C library.

#include <functional>
#include <string>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/types.hpp"

namespace escape {

enum class FlowMethod {
  kFehlberg8,       // ARKODE ERKStep, Fehlberg 13-stage order 8(7)
  kVerner6,         // ARKODE ERKStep, Verner 8-stage order 6(5)
  kDormandPrince5,  // ARKODE ERKStep, Dormand-Prince 7-stage order 5(4)
  kAdams,           // CVODES Adams-Moulton, fixed-point iteration (default: the fewest
                    // right-hand sides for these small non-stiff systems, docs/nonlinear.md)
  kBdf,             // CVODES BDF with a dense Newton solver and the exact Jacobian (stiff)
  kDop853,          // native DOP853 (Dormand-Prince 8(5,3), 7th-order dense output), no
                    // SUNDIALS: ~5x less CPU per trajectory on these 4-dimensional systems
                    // (docs/nonlinear.md "Performance"); the neck classifier's default
};

std::string to_string(FlowMethod method);

enum class EventDirection { kAny, kIncreasing, kDecreasing };

struct TwoDofFlowEvent {
  std::string name;
  std::function<double(double t, const State& z)> function;  // the event is a root of this
  EventDirection direction = EventDirection::kAny;
  bool terminal = true;  // stop the integration at the first hit
};

struct FlowOptions {
  FlowMethod method = FlowMethod::kAdams;
  double relative_tolerance = 1e-12;
  double absolute_tolerance = 1e-14;
  long max_steps = 200000;     // internal steps for the whole run
  double max_step_size = 0.0;  // 0: no limit
  // Dense output: the state is recorded at these times (in the direction of integration,
  // between t_start and t_end; others are rejected).
  std::vector<double> output_times;

  bool IsValid(std::string* error) const;
};

enum class FlowStop {
  kReachedEnd,         // t_end reached
  kTerminalEvent,      // a terminal event fired
  kMaxSteps,           // max_steps exceeded before t_end
  kNonFiniteState,     // the vector field was not finite (singularity) or the model threw
  kIntegratorFailure,  // any other SUNDIALS failure (message has the flag)
};

std::string to_string(FlowStop stop);

struct TwoDofEventHit {
  int index = 0;  // into the events given to integrate()
  std::string name;
  double t = 0.0;
  State z = State::Zero();
};

struct TwoDofFlowSample {
  double t = 0.0;
  State z = State::Zero();
};

struct TwoDofFlowResult {
  FlowStop stop = FlowStop::kIntegratorFailure;
  std::string message;
  double t_final = 0.0;
  State z_final = State::Zero();
  std::vector<TwoDofEventHit> events;
  std::vector<TwoDofFlowSample> samples;
  long steps = 0;
  long rhs_evaluations = 0;

  bool ok() const { return stop == FlowStop::kReachedEnd || stop == FlowStop::kTerminalEvent; }
};

// Throws std::invalid_argument for invalid options, a non-finite z0 or times, or an
// event without a function. Everything that happens during the integration is reported
// in the result.
TwoDofFlowResult integrate(const TwoDofSystem& system, const State& z0, double t_start,
                           double t_end, const std::vector<TwoDofFlowEvent>& events = {},
                           const FlowOptions& options = {});

// Tangent vectors carried along a trajectory: V(t) = Phi(t, t_start) V(t_start), with
// Phi the state transition matrix, from the variational equations V' = (df/dz) V.
using TangentMatrix = Eigen::Matrix<double, kStateDimension, Eigen::Dynamic>;

struct TwoDofVariationalResult {
  TwoDofFlowResult flow;
  std::vector<TangentMatrix> tangents_at_events;  // one per entry of flow.events
  TangentMatrix tangents_final;                   // at flow.t_final
};

// integrate() with the variational equations for the given tangent columns (use the
// identity for the full state transition matrix). The step size control includes the
// tangents. BDF is not available here.
TwoDofVariationalResult integrate_variational(const TwoDofSystem& system, const State& z0,
                                              const TangentMatrix& tangents, double t_start,
                                              double t_end,
                                              const std::vector<TwoDofFlowEvent>& events = {},
                                              const FlowOptions& options = {});

// ---- Any number N >= 2 of degrees of freedom (states of size 2N in Eigen::VectorXd) ----

struct FlowEvent {
  std::string name;
  std::function<double(double t, const Eigen::VectorXd& z)> function;  // a root is the event
  EventDirection direction = EventDirection::kAny;
  bool terminal = true;
};

struct EventHit {
  int index = 0;  // into the events given to integrate()
  std::string name;
  double t = 0.0;
  Eigen::VectorXd z;
};

struct FlowSample {
  double t = 0.0;
  Eigen::VectorXd z;
};

struct FlowResult {
  FlowStop stop = FlowStop::kIntegratorFailure;
  std::string message;
  double t_final = 0.0;
  Eigen::VectorXd z_final;
  std::vector<EventHit> events;
  std::vector<FlowSample> samples;
  long steps = 0;
  long rhs_evaluations = 0;

  bool ok() const { return stop == FlowStop::kReachedEnd || stop == FlowStop::kTerminalEvent; }
};

// FlowOptions with method = kDop853, the N-DOF flow's default (FlowOptions' own default is
// CVODES Adams).
FlowOptions dop853_flow_options();

// Throws std::invalid_argument for invalid options, a z0 that is
// not finite or not of size 2N, non-finite or equal times, output times outside [t_start,
// t_end], or an event without a function. Everything that happens during the integration is
// reported in the result.
FlowResult integrate(const DynamicalSystem& system, const Eigen::VectorXd& z0, double t_start,
                     double t_end, const std::vector<FlowEvent>& events = {},
                     const FlowOptions& options = dop853_flow_options());

// Tangent vectors carried along an N-DOF trajectory, as the 2-DOF integrate_variational:
// V(t) = Phi(t, t_start) V(t_start) from V' = (df/dz) V, with the step size control on the
// state and the tangents together.
struct VariationalResult {
  FlowResult flow;
  std::vector<Eigen::MatrixXd> tangents_at_events;  // one per entry of flow.events
  Eigen::MatrixXd tangents_final;                   // at flow.t_final
};

// Throws as integrate() does, for tangents that do not have 2N rows or are not finite, and for
// the BDF method (its Newton iteration would need the tangents' Jacobian).
VariationalResult integrate_variational(const DynamicalSystem& system, const Eigen::VectorXd& z0,
                                        const Eigen::MatrixXd& tangents, double t_start,
                                        double t_end, const std::vector<FlowEvent>& events = {},
                                        const FlowOptions& options = dop853_flow_options());

}  // namespace escape
