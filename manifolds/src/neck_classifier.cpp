#include "escape/manifolds/neck_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "escape/core/format.hpp"

namespace escape {
namespace {

// The result of a classification from its flow between the two bounding sections (event 0
// the right one, event 1 the left one); xi: the neck coordinate of the start state.
NeckResult neck_result(const FlowResult& flow, double xi, double time_limit) {
  NeckResult result;
  result.start_side = xi < 0.0 ? -1 : 1;
  result.flow_stop = flow.stop;
  result.steps = flow.steps;
  if (flow.stop != FlowStop::kTerminalEvent) {
    result.outcome = NeckOutcome::kUndecided;
    result.message = flow.stop == FlowStop::kReachedEnd
                         ? "still in the neck at the time limit " + format_number(time_limit)
                         : to_string(flow.stop) + ": " + flow.message;
    return result;
  }
  result.exit_side = flow.events.back().index == 0 ? 1 : -1;
  result.exit_time = flow.events.back().t;
  if (result.exit_side == result.start_side) {
    result.outcome = NeckOutcome::kNonTransit;
  } else {
    result.outcome = result.exit_side > 0 ? NeckOutcome::kTransitRight : NeckOutcome::kTransitLeft;
  }
  return result;
}

}  // namespace

std::string to_string(NeckOutcome outcome) {
  switch (outcome) {
    case NeckOutcome::kTransitRight:
      return "transit right";
    case NeckOutcome::kTransitLeft:
      return "transit left";
    case NeckOutcome::kNonTransit:
      return "non-transit";
    case NeckOutcome::kUndecided:
      return "undecided";
  }
  return "unknown";
}

FlowOptions NeckOptions::DefaultFlow() {
  FlowOptions flow;
  flow.method = FlowMethod::kDop853;
  return flow;
}

bool NeckOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(half_width > 0.0) || !std::isfinite(half_width)) {
    return fail("half_width must be a finite number > 0, got " + format_number(half_width));
  }
  if (!(time_limit >= 0.0) || !std::isfinite(time_limit)) {
    return fail("time_limit must be >= 0 (0: automatic), got " + format_number(time_limit));
  }
  return flow.IsValid(error);
}

NeckClassifier::NeckClassifier(const DynamicalSystem& system, NeckCoordinate xi, double lambda,
                               const NeckOptions& options)
    : system_(system), xi_(std::move(xi)), options_(options), lambda_(lambda) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("NeckClassifier: " + error);
  const Eigen::VectorXd f = xi_.functional();
  const Eigen::VectorXd eq = xi_.equilibrium();
  const double w = options.half_width;
  events_ = {
      {"right bounding section",
       [f, eq, w](double, const Eigen::VectorXd& s) { return f.dot(s - eq) - w; },
       EventDirection::kIncreasing, true},
      {"left bounding section",
       [f, eq, w](double, const Eigen::VectorXd& s) { return f.dot(s - eq) + w; },
       EventDirection::kDecreasing, true},
  };
  time_limit_ = options.time_limit > 0.0 ? options.time_limit : 60.0 / lambda_;
}

NeckClassifier::NeckClassifier(const DynamicalSystem& system, const Saddle& saddle,
                               const NeckOptions& options)
    : NeckClassifier(system, NeckCoordinate(saddle), saddle.normal_form.lambda, options) {}

NeckResult NeckClassifier::classify(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  return classify(z, time_limit_);
}

double NeckClassifier::transit_indicator(const NeckResult& result) const {
  if (result.outcome == NeckOutcome::kUndecided) return 0.0;
  const double magnitude = std::exp(-lambda_ * result.exit_time);
  return result.outcome == NeckOutcome::kNonTransit ? -magnitude : magnitude;
}

NeckResult NeckClassifier::classify(const Eigen::Ref<const Eigen::VectorXd>& z,
                                    double time_limit) const {
  if (!(time_limit > 0.0) || !std::isfinite(time_limit)) {
    throw std::invalid_argument("NeckClassifier::classify: time_limit must be > 0, got " +
                                format_number(time_limit));
  }
  if (z.size() != system_.state_dimension()) {
    throw std::invalid_argument("NeckClassifier::classify: the state must have " +
                                format_number(system_.state_dimension()) + " entries, got " +
                                format_number(static_cast<double>(z.size())));
  }
  if (!z.allFinite()) throw std::invalid_argument("NeckClassifier::classify: state not finite");
  const double xi = neck_coordinate(z);
  const double w = options_.half_width;
  if (std::abs(xi) >= w) {
    throw std::invalid_argument("NeckClassifier::classify: the state is outside the neck (xi = " +
                                format_number(xi) + ", half width " + format_number(w) + ")");
  }
  const FlowResult flow =
      integrate(system_, Eigen::VectorXd(z), 0.0, time_limit, events_, options_.flow);
  return neck_result(flow, xi, time_limit);
}

template <class States>
NeckOptions neck_containing(const Saddle& saddle, const States& trace_states, double factor) {
  if (trace_states.empty()) throw std::invalid_argument("neck_containing: empty trace");
  if (!(factor > 1.0) || !std::isfinite(factor)) {
    throw std::invalid_argument("neck_containing: factor must be a finite number > 1, got " +
                                format_number(factor));
  }
  std::vector<Eigen::VectorXd> states;
  for (const auto& dz : trace_states) {
    if (dz.size() != saddle.state().size()) {
      throw std::invalid_argument("neck_containing: a trace state has " +
                                  format_number(static_cast<double>(dz.size())) +
                                  " entries, the saddle's state " +
                                  format_number(static_cast<double>(saddle.state().size())));
    }
    states.push_back(saddle.state() + Eigen::VectorXd(dz));
  }
  const double reach = neck_reach(NeckCoordinate(saddle), states).extent();
  NeckOptions options;
  if (!(reach > 0.0)) {
    throw std::invalid_argument(
        "neck_containing: the trace does not leave the saddle's neck "
        "coordinate xi = 0");
  }
  options.half_width = factor * reach;
  return options;
}

template NeckOptions neck_containing(const Saddle&, const std::vector<State>&, double);
template NeckOptions neck_containing(const Saddle&, const std::vector<Eigen::VectorXd>&, double);

}  // namespace escape
