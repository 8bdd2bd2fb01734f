#include "escape/manifolds/escape_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "escape/core/format.hpp"

namespace escape {

std::string to_string(EscapeOutcome outcome) {
  switch (outcome) {
    case EscapeOutcome::kEscaped:
      return "escaped";
    case EscapeOutcome::kCaptured:
      return "captured";
    case EscapeOutcome::kUndecided:
      return "undecided";
  }
  return "unknown";
}

std::string to_string(EscapeReason reason) {
  switch (reason) {
    case EscapeReason::kFarSection:
      return "far section";
    case EscapeReason::kTrappedBeyond:
      return "trapped beyond the neck";
    case EscapeReason::kBelowSaddleEnergy:
      return "below the saddle's energy";
    case EscapeReason::kReturned:
      return "returned through the near section";
    case EscapeReason::kTimeLimit:
      return "time limit";
    case EscapeReason::kEnergyGain:
      return "energy gain";
    case EscapeReason::kIntegrationFailure:
      return "integration failure";
  }
  return "unknown";
}

std::string to_string(EscapeCriterion criterion) {
  return criterion == EscapeCriterion::kBeforeCapture ? "before capture" : "first passage";
}

FlowOptions EscapeClassifierOptions::DefaultFlow() {
  FlowOptions flow;
  flow.method = FlowMethod::kDop853;
  return flow;
}

bool EscapeClassifierOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (target_side != 1 && target_side != -1) {
    return fail("target_side must be +1 or -1, got " + format_number(target_side));
  }
  if (!(half_width > 0.0) || !std::isfinite(half_width)) {
    return fail("half_width must be a finite number > 0, got " + format_number(half_width));
  }
  if (!(near_half_width >= 0.0) || !std::isfinite(near_half_width)) {
    return fail("near_half_width must be >= 0 (0: half_width), got " +
                format_number(near_half_width));
  }
  if (!(time_limit >= 0.0) || !std::isfinite(time_limit)) {
    return fail("time_limit must be >= 0 (0: automatic), got " + format_number(time_limit));
  }
  if (undecided_retries < 0) {
    return fail("undecided_retries must be >= 0, got " + format_number(undecided_retries));
  }
  if (!(energy_rate_tolerance >= 0.0) || !std::isfinite(energy_rate_tolerance)) {
    return fail("energy_rate_tolerance must be >= 0, got " + format_number(energy_rate_tolerance));
  }
  return flow.IsValid(error);
}

namespace {

// The indices of the events every classifier has (events_ in the header).
constexpr int kFarSectionEvent = 0;
constexpr int kEnergyEvent = 1;
constexpr int kDividingSurfaceEvent = 2;

// The slowest decay rate of the saddle's stable eigenvalues other than -beta2 (a focus's
// delta, or a slower node rate); 0 without damping.
double slowest_decay(const DampedSpectrum& damped) {
  if (!damped.damped) return 0.0;
  double slowest = 0.0;
  auto include = [&](double rate) {
    if (rate > 0.0 && (slowest == 0.0 || rate < slowest)) slowest = rate;
  };
  // stable_real[0] is -beta2 (fastest first).
  for (std::size_t k = 1; k < damped.stable_real.size(); ++k) {
    include(std::abs(damped.stable_real[k]));
  }
  for (const std::complex<double>& focus : damped.foci) include(std::abs(focus.real()));
  return slowest;
}

// dH/dt - tol |dH/dp| |Q|: positive where the force adds energy beyond round-off.
double energy_rate_excess(const DynamicalSystem& system, const Eigen::VectorXd& z,
                          double tolerance) {
  const EnergyRate r = system.energy_rate(z);
  return r.rate - tolerance * r.velocity_norm * r.force_norm;
}

}  // namespace

EscapeClassifier::EscapeClassifier(const DynamicalSystem& system, const Saddle& saddle,
                                   const EscapeClassifierOptions& options)
    : system_(system), xi_(saddle), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("EscapeClassifier: " + error);
  saddle_energy_ = system.hamiltonian(saddle.state());
  const DampedSpectrum& damped = saddle.normal_form.damped;
  rate_ = damped.beta1 > 0.0 ? damped.beta1 : saddle.normal_form.lambda;
  const double decay = system.is_conservative() ? 0.0 : slowest_decay(damped);
  time_limit_ = options.time_limit > 0.0 ? options.time_limit
                                         : 60.0 / rate_ + (decay > 0.0 ? 10.0 / decay : 0.0);
  near_half_width_ = options.near_half_width > 0.0 ? options.near_half_width : options.half_width;

  const Eigen::VectorXd f = xi_.functional();
  const Eigen::VectorXd eq = xi_.equilibrium();
  const double s = options.target_side;
  const double w = options.half_width;
  const DynamicalSystem* sys = &system;
  const double e0 = saddle_energy_;
  events_.push_back(
      {"far section",
       [f, eq, s, w](double, const Eigen::VectorXd& z) { return s * f.dot(z - eq) - w; },
       EventDirection::kIncreasing, true});
  events_.push_back(
      {"energy below the saddle's",
       [sys, e0](double, const Eigen::VectorXd& z) { return sys->hamiltonian(z) - e0; },
       EventDirection::kDecreasing, true});
  events_.push_back({"dividing surface",
                     [f, eq, s](double, const Eigen::VectorXd& z) { return s * f.dot(z - eq); },
                     EventDirection::kIncreasing, false});
  if (options.criterion == EscapeCriterion::kFirstPassage) {
    // Moving away from the saddle through xi = -s wn.
    const double wn = near_half_width_;
    near_event_ = static_cast<int>(events_.size());
    events_.push_back(
        {"near section",
         [f, eq, s, wn](double, const Eigen::VectorXd& z) { return s * f.dot(z - eq) + wn; },
         EventDirection::kDecreasing, true});
  }
  if (!system.is_conservative()) {
    const double tol = options.energy_rate_tolerance;
    rate_event_ = static_cast<int>(events_.size());
    events_.push_back(
        {"energy rising",
         [sys, tol](double, const Eigen::VectorXd& z) { return energy_rate_excess(*sys, z, tol); },
         EventDirection::kIncreasing, true});
  }
}

double EscapeClassifier::indicator(const EscapeResult& result) const {
  if (result.outcome == EscapeOutcome::kUndecided) return 0.0;
  const double magnitude = std::exp(-rate_ * result.time);
  return result.outcome == EscapeOutcome::kEscaped ? magnitude : -magnitude;
}

EscapeResult EscapeClassifier::classify(const Eigen::VectorXd& z) const {
  EscapeResult result = classify_once(z, time_limit_);
  double limit = time_limit_;
  long steps = result.steps;
  for (int retry = 1;
       retry <= options_.undecided_retries && result.reason == EscapeReason::kTimeLimit; ++retry) {
    limit *= 4.0;
    result = classify_once(z, limit);
    steps += result.steps;
    result.retries = retry;
  }
  result.steps = steps;
  if (result.retries > 0 && result.reason == EscapeReason::kTimeLimit) {
    // Say that the limit in the message is not the one asked for.
    result.message += " (after " + format_number(result.retries) +
                      (result.retries == 1 ? " retry" : " retries") +
                      ", each with a 4x longer time limit than the last, from " +
                      format_number(time_limit_) + ")";
  }
  return result;
}

EscapeResult EscapeClassifier::classify_once(const Eigen::VectorXd& z, double time_limit) const {
  if (z.size() != system_.state_dimension()) {
    throw std::invalid_argument("EscapeClassifier::classify: the state has " +
                                format_number(static_cast<double>(z.size())) +
                                " entries, expected " + format_number(system_.state_dimension()));
  }
  if (!z.allFinite()) throw std::invalid_argument("EscapeClassifier::classify: state not finite");
  const int s = options_.target_side;
  const double w = options_.half_width;
  EscapeResult result;
  result.start_xi = neck_coordinate(z);
  if (s * result.start_xi >= w) {
    throw std::invalid_argument(
        "EscapeClassifier::classify: the state starts beyond the far section (xi = " +
        format_number(result.start_xi) + ", far section at xi = " + format_number(s * w) + ")");
  }
  if (options_.criterion == EscapeCriterion::kFirstPassage &&
      std::abs(s * result.start_xi + near_half_width_) <= 1e-12 * near_half_width_) {
    throw std::invalid_argument(
        "EscapeClassifier::classify: the state starts on the near section (xi = " +
        format_number(result.start_xi) + "); give a near_half_width other than |xi|");
  }
  result.start_energy = energy(z);
  auto side_of = [s](double xi) { return xi * s > 0.0 ? s : -s; };
  if (result.start_energy <= 0.0) {
    result.decision_side = side_of(result.start_xi);
    const bool beyond = result.decision_side == s;
    result.outcome = beyond ? EscapeOutcome::kEscaped : EscapeOutcome::kCaptured;
    result.reason = beyond ? EscapeReason::kTrappedBeyond : EscapeReason::kBelowSaddleEnergy;
    return result;  // transit_time 0: an escaped start is beyond the dividing surface already
  }
  if (!system_.is_conservative() &&
      energy_rate_excess(system_, z, options_.energy_rate_tolerance) > 0.0) {
    result.reason = EscapeReason::kEnergyGain;
    result.message = "dH/dt > 0 at the start: the force is not dissipative here";
    return result;
  }

  const FlowResult flow = integrate(system_, z, 0.0, time_limit, events_, options_.flow);
  result.flow_stop = flow.stop;
  result.steps = flow.steps;
  if (flow.stop == FlowStop::kReachedEnd) {
    result.reason = EscapeReason::kTimeLimit;
    result.message = "neither escaped nor captured by the time limit " + format_number(time_limit);
    return result;
  }
  if (flow.stop != FlowStop::kTerminalEvent) {
    result.reason = EscapeReason::kIntegrationFailure;
    result.message = to_string(flow.stop) + ": " + flow.message;
    if (flow.stop == FlowStop::kMaxSteps) {
      // The step budget ran out long before the time limit: with light damping an orbit
      // stays in a well for ~10 / delta, the default limit.
      result.message +=
          "; the orbit was decided neither way within the step budget, far short of "
          "the time limit " +
          format_number(time_limit) +
          " (60 / beta1 + 10 / delta by default: long for light damping)";
      if (options_.criterion == EscapeCriterion::kBeforeCapture) {
        result.message += "; decide on the first passage instead (--criterion first-passage)";
      }
      result.message += ", or give a time limit the steps can reach (--time-limit)";
    }
    return result;
  }
  const EventHit& hit = flow.events.back();
  result.time = hit.t;
  result.decision_side = side_of(neck_coordinate(hit.z));
  if (hit.index == kFarSectionEvent) {
    result.outcome = EscapeOutcome::kEscaped;
    result.reason = EscapeReason::kFarSection;
    result.decision_side = s;
  } else if (hit.index == kEnergyEvent) {
    const bool beyond = result.decision_side == s;
    result.outcome = beyond ? EscapeOutcome::kEscaped : EscapeOutcome::kCaptured;
    result.reason = beyond ? EscapeReason::kTrappedBeyond : EscapeReason::kBelowSaddleEnergy;
  } else if (hit.index == near_event_) {
    result.outcome = EscapeOutcome::kCaptured;
    result.reason = EscapeReason::kReturned;
    result.decision_side = -s;
  } else if (hit.index == rate_event_) {
    result.reason = EscapeReason::kEnergyGain;
    result.decision_side = 0;
    result.message = "dH/dt > 0 at t = " + format_number(hit.t) +
                     ": the force is not dissipative there, so the energy cannot decide";
  }
  if (result.escaped()) {
    for (const EventHit& e : flow.events) {
      if (e.index == kDividingSurfaceEvent) result.transit_time = e.t;
    }
  }
  return result;
}

}  // namespace escape
