#pragma once
// Internal to the DOP853 flows (flow_dop853.cpp for 2 DOF with tangents, flow.cpp for N
// DOF): one integration on the DOP853 stepper with the contract of flow.hpp (stop reasons,
// events with direction and terminal flag, dense output, messages). Events are found from the
// sign of each event function at the ends of every step and located by locate_event.
//
// Hooks, on the stepper's vector type Vec (the state, then any tangents):
//   bool rhs(double t, const Vec& y, Vec& f)          false with the reason in `error`
//   bool event(std::size_t i, double t, const Vec& y, double* g)   likewise
//   state(const Vec& y)                               the state reported in the result
//   std::string describe(double t, const Vec& y)      "t = ..., z = (...)" for messages
//   void on_event(const Vec& y), void on_end(const Vec& y)   e.g. the tangents there
//   std::string error
//   static constexpr bool kDynamicOrderSums   optional (default false): dop853::Stepper's
//                                             option of the same name
// Result has the members of TwoDofFlowResult; Event has name, direction and terminal.

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dop853.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/format.hpp"
#include "event_location.hpp"

namespace escape::detail {

template <class Hooks>
constexpr bool dynamic_order_sums() {
  if constexpr (requires { Hooks::kDynamicOrderSums; }) {
    return Hooks::kDynamicOrderSums;
  } else {
    return false;
  }
}

template <class Result, class Vec, class Event, class Hooks>
Result run_dop853(Hooks& hooks, const Vec& y0, double t_start, double t_end,
                  const std::vector<Event>& events, const FlowOptions& options,
                  const std::vector<double>& outputs) {
  auto rhs = [&](double t, const Vec& y, Vec& f) -> bool { return hooks.rhs(t, y, f); };
  auto event_at = [&](std::size_t i, double t, const Vec& y, double* g) -> bool {
    return hooks.event(i, t, y, g);
  };

  Result result;
  const double direction = t_end > t_start ? 1.0 : -1.0;
  dop853::Stepper<Vec, dynamic_order_sums<Hooks>()> stepper;
  auto finish = [&](FlowStop stop, const std::string& message, double t, const Vec& y) {
    result.stop = stop;
    result.message = message;
    result.t_final = t;
    result.z_final = hooks.state(y);
    result.rhs_evaluations = stepper.evaluations();
    hooks.on_end(y);
    return result;
  };
  if (!stepper.start(rhs, t_start, y0, direction, options.relative_tolerance,
                     options.absolute_tolerance, options.max_step_size)) {
    return finish(FlowStop::kNonFiniteState, hooks.error, t_start, y0);
  }
  std::vector<double> g_old(events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (!event_at(i, t_start, y0, &g_old[i])) {
      return finish(FlowStop::kNonFiniteState, hooks.error, t_start, y0);
    }
  }
  std::size_t next_output = 0;
  while (next_output < outputs.size() && outputs[next_output] == t_start) {
    result.samples.push_back({t_start, hooks.state(y0)});
    ++next_output;
  }

  struct Crossing {
    double t;
    std::size_t index;
  };
  std::vector<double> g_new(events.size());
  std::vector<Crossing> crossings;
  while (true) {
    if (result.steps >= options.max_steps) {
      return finish(FlowStop::kMaxSteps,
                    "max_steps = " + format_number(options.max_steps) + " reached at " +
                        hooks.describe(stepper.t(), stepper.y()),
                    stepper.t(), stepper.y());
    }
    const dop853::StepStatus status = stepper.step(rhs, t_end);
    if (status == dop853::StepStatus::kRhsFailure) {
      return finish(FlowStop::kNonFiniteState, hooks.error, stepper.t(), stepper.y());
    }
    if (status == dop853::StepStatus::kStepTooSmall) {
      return finish(
          FlowStop::kIntegratorFailure,
          "dop853: the step size became too small at " + hooks.describe(stepper.t(), stepper.y()),
          stepper.t(), stepper.y());
    }
    ++result.steps;
    const double t_old = stepper.t_old(), t_new = stepper.t();
    bool dense_ready = false;
    auto dense = [&](double t) -> std::optional<Vec> {
      if (!dense_ready && !stepper.prepare_dense(rhs)) return std::nullopt;
      dense_ready = true;
      return stepper.dense(t);
    };

    crossings.clear();
    for (std::size_t i = 0; i < events.size(); ++i) {
      if (!event_at(i, t_new, stepper.y(), &g_new[i])) {
        return finish(FlowStop::kNonFiniteState, hooks.error, t_new, stepper.y());
      }
      const double a = g_old[i], b = g_new[i];
      const bool up = a < 0.0 && b >= 0.0, down = a > 0.0 && b <= 0.0;
      const EventDirection d = events[i].direction;
      if (!((up && d != EventDirection::kDecreasing) ||
            (down && d != EventDirection::kIncreasing))) {
        continue;
      }
      // Where the dense output or the event function failed during the location.
      std::optional<std::pair<double, Vec>> failed;
      const std::optional<double> t = locate_event(t_old, t_new, a, b, [&](double s, double* g) {
        const std::optional<Vec> y = dense(s);
        if (!y) return false;
        if (event_at(i, s, *y, g)) return true;
        failed.emplace(s, *y);
        return false;
      });
      if (!t) {
        return failed
                   ? finish(FlowStop::kNonFiniteState, hooks.error, failed->first, failed->second)
                   : finish(FlowStop::kNonFiniteState, hooks.error, t_old, stepper.y());
      }
      crossings.push_back({*t, i});
    }
    std::sort(crossings.begin(), crossings.end(), [&](const Crossing& x, const Crossing& y) {
      return direction * x.t < direction * y.t;
    });
    // Events up to and including the first terminal one; outputs up to where it stops.
    std::size_t recorded = crossings.size();
    bool terminal = false;
    for (std::size_t k = 0; k < crossings.size(); ++k) {
      if (events[crossings[k].index].terminal) {
        recorded = k + 1;
        terminal = true;
        break;
      }
    }
    const double t_stop = terminal ? crossings[recorded - 1].t : t_new;
    while (next_output < outputs.size() && direction * (outputs[next_output] - t_stop) <= 0.0) {
      const double t = outputs[next_output++];
      const std::optional<Vec> y = t == t_new ? std::optional<Vec>(stepper.y()) : dense(t);
      if (!y) return finish(FlowStop::kNonFiniteState, hooks.error, t_old, stepper.y());
      result.samples.push_back({t, hooks.state(*y)});
    }
    for (std::size_t k = 0; k < recorded; ++k) {
      const Crossing& c = crossings[k];
      const std::optional<Vec> y = c.t == t_new ? std::optional<Vec>(stepper.y()) : dense(c.t);
      if (!y) return finish(FlowStop::kNonFiniteState, hooks.error, t_old, stepper.y());
      result.events.push_back(
          {static_cast<int>(c.index), events[c.index].name, c.t, hooks.state(*y)});
      hooks.on_event(*y);
      if (k + 1 == recorded && terminal) {
        return finish(FlowStop::kTerminalEvent,
                      "terminal event '" + events[c.index].name + "' at t = " + format_number(c.t),
                      c.t, *y);
      }
    }
    g_old = g_new;
    if (t_new == t_end) {
      return finish(FlowStop::kReachedEnd, "reached t_end = " + format_number(t_end), t_new,
                    stepper.y());
    }
  }
}

}  // namespace escape::detail
