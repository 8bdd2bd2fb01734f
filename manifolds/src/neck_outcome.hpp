#pragma once
// Internal to the neck classifiers (neck_classifier.cpp in 2 DOF, neck_classifier.cpp in
// N DOF): the result of a classification from its flow between the two bounding sections
// (event 0 the right one, event 1 the left one), for FlowResult and FlowResultN alike.

#include <string>

#include "escape/core/format.hpp"
#include "escape/manifolds/neck_classifier.hpp"

namespace escape::detail {

// xi: the neck coordinate of the start state.
template <class Flow>
NeckResult neck_result(const Flow& flow, double xi, double time_limit) {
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

}  // namespace escape::detail
