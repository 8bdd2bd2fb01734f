#pragma once
// Trajectories of a DynamicalSystemN (any number N >= 2 of degrees of freedom, states of size
// 2N in Eigen::VectorXd) on the native DOP853 stepper, with the contract of the 2-DOF flow
// (flow.hpp): the same options, stop reasons (FlowStop), event semantics (direction, terminal
// flag, location on the 7th-order dense output) and dense output at given times.
//
//   FlowEventN section{"x = -0.02",
//                      [](double, const Eigen::VectorXd& z) { return z[0] + 0.02; },
//                      EventDirection::kIncreasing, /*terminal=*/true};
//   FlowResultN r = integrate(system_n, z0, 0.0, 10.0, {section}, dop853_flow_options());
//
// Every FlowMethod runs in N DOF: the native DOP853 (the default here) and the SUNDIALS
// methods, which on a 2-DOF model take the 2-DOF flow's steps bit for bit.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "escape/core/dynamical_system_n.hpp"
#include "escape/core/flow.hpp"

namespace escape {

struct FlowEventN {
  std::string name;
  std::function<double(double t, const Eigen::VectorXd& z)> function;  // a root is the event
  EventDirection direction = EventDirection::kAny;
  bool terminal = true;
};

struct EventHitN {
  int index = 0;  // into the events given to integrate()
  std::string name;
  double t = 0.0;
  Eigen::VectorXd z;
};

struct FlowSampleN {
  double t = 0.0;
  Eigen::VectorXd z;
};

struct FlowResultN {
  FlowStop stop = FlowStop::kIntegratorFailure;
  std::string message;
  double t_final = 0.0;
  Eigen::VectorXd z_final;
  std::vector<EventHitN> events;
  std::vector<FlowSampleN> samples;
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
FlowResultN integrate(const DynamicalSystemN& system, const Eigen::VectorXd& z0, double t_start,
                      double t_end, const std::vector<FlowEventN>& events = {},
                      const FlowOptions& options = dop853_flow_options());

// Tangent vectors carried along an N-DOF trajectory, as the 2-DOF integrate_variational:
// V(t) = Phi(t, t_start) V(t_start) from V' = (df/dz) V, with the step size control on the
// state and the tangents together.
struct VariationalResultN {
  FlowResultN flow;
  std::vector<Eigen::MatrixXd> tangents_at_events;  // one per entry of flow.events
  Eigen::MatrixXd tangents_final;                   // at flow.t_final
};

// Throws as integrate() does, for tangents that do not have 2N rows or are not finite, and for
// the BDF method (its Newton iteration would need the tangents' Jacobian).
VariationalResultN integrate_variational(const DynamicalSystemN& system, const Eigen::VectorXd& z0,
                                         const Eigen::MatrixXd& tangents, double t_start,
                                         double t_end, const std::vector<FlowEventN>& events = {},
                                         const FlowOptions& options = dop853_flow_options());

}  // namespace escape
