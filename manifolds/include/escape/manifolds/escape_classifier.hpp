#pragma once
// Whether an orbit started anywhere on one side of a saddle's neck escapes across it, in the
// full nonlinear flow with the model's damping. Unlike the neck classifier (which needs a start
// inside the neck and decides at the first bounding section reached) the start may be far
// from the saddle, e.g. at the bottom of a well.
//
// Any number N >= 2 of degrees of freedom (states of size 2N, the N-DOF flow flow.hpp).
//
// Sides are the half-spaces of the saddle's neck coordinate xi (NeckCoordinate,
// neck_coordinate.hpp): the
// orbit escapes to the target side s (+1 right, -1 left) when
//   - it crosses the far bounding section {xi = s w} moving outwards, or
//   - its energy E = H - H(z*) falls below 0 where s xi > 0 (it is trapped beyond the neck);
// it is captured when
//   - its energy falls below 0 where s xi < 0 (or starts there with E <= 0), or
//   - (criterion kFirstPassage only) it leaves through the near section {xi = -s w_near}
//     moving away from the saddle;
// otherwise it is undecided at the time limit (reported, never guessed).
//
// Why an energy below the saddle's decides: near the saddle {E < 0} has two components, one
// on each side of the neck, told apart by the sign of xi, and a force with dH/dt = dH/dp . Q
// <= 0 (dissipative) keeps an orbit in {E < 0} for ever, so it can never cross. The library's
// models with internal damping are dissipative; external damping in a rotating frame (the
// rotating ball or the PCR3BP with external drag) need not be. The classifier checks
// dH/dt <= 0 along every orbit up to its decision (an event on dH/dt - tol |dH/dp| |Q|) and
// reports an orbit where the energy rises as undecided (kEnergyGain); it cannot check the
// future of a captured orbit, so capture assumes the force stays dissipative on the start's
// side. For a conservative system the energy decides only a start below the saddle's energy;
// every other orbit that does not escape is undecided unless the criterion is kFirstPassage.
//
// The bounding sections are hyperplanes in phase space, not the neck alone: an orbit that
// reaches {s xi >= w} by another route (e.g. over another saddle of the same energy and round)
// escapes too.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "escape/core/flow.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/neck_classifier.hpp"

namespace escape {

enum class EscapeOutcome { kEscaped, kCaptured, kUndecided };

// "escaped", "captured", "undecided".
std::string to_string(EscapeOutcome outcome);

// How the outcome was decided.
enum class EscapeReason {
  kFarSection,          // escaped: crossed the far bounding section
  kTrappedBeyond,       // escaped: energy below the saddle's beyond xi = 0
  kBelowSaddleEnergy,   // captured: energy below the saddle's on the start's side
  kReturned,            // captured (kFirstPassage): left through the near section
  kTimeLimit,           // undecided: neither by the time limit
  kEnergyGain,          // undecided: dH/dt > 0 somewhere on the orbit
  kIntegrationFailure,  // undecided: the flow stopped (a collision, max steps, ...)
};

// "far section", "trapped beyond the neck", "below the saddle's energy", "returned through the
// near section", "time limit", "energy gain", "integration failure".
std::string to_string(EscapeReason reason);

enum class EscapeCriterion {
  // An orbit that does not escape must be captured by the energy (dissipative systems):
  // escape at any time before the capture counts, after any number of visits to the neck.
  kBeforeCapture,
  // An orbit must cross on its first visit to the neck: leaving it back through the near
  // section {xi = -s w_near} is a non-escape (the neck classifier's rule; for systems in
  // which nothing brings an orbit back, such as the linearized model, or conservative ones).
  kFirstPassage,
};

std::string to_string(EscapeCriterion criterion);

struct EscapeClassifierOptions {
  int target_side = 1;      // +1: escape through {xi = +w}; -1: through {xi = -w}
  double half_width = 0.0;  // w > 0, in units of the neck position coordinate
  // kFirstPassage: the near section at xi = -target_side * near_half_width; 0: half_width.
  double near_half_width = 0.0;
  EscapeCriterion criterion = EscapeCriterion::kBeforeCapture;
  // 0: automatic, 60 / beta1 + 10 / delta_slow (delta_slow the slowest decay rate of the
  // saddle's damped spectrum; no such term without damping).
  double time_limit = 0.0;
  int undecided_retries = 1;  // re-integrations with a 4x longer time limit
  // dH/dt counts as positive above energy_rate_tolerance * |dH/dp| |Q|.
  double energy_rate_tolerance = 1e-8;
  FlowOptions flow = DefaultFlow();

  static FlowOptions DefaultFlow();  // DOP853 at rtol 1e-12, atol 1e-14

  bool IsValid(std::string* error) const;
};

struct EscapeResult {
  EscapeOutcome outcome = EscapeOutcome::kUndecided;
  EscapeReason reason = EscapeReason::kTimeLimit;
  double time = 0.0;  // of the decision (0 for a start below the saddle's energy)
  // Escaped: when the orbit last entered the target side of the dividing surface {xi = 0}
  // before the decision (0 if it started there), i.e. when it crossed the neck. 0 otherwise.
  double transit_time = 0.0;
  double start_energy = 0.0;  // H - H(z*) at the start
  double start_xi = 0.0;      // xi at the start
  int decision_side = 0;      // sign of xi at the decision (0 if undecided)
  FlowStop flow_stop = FlowStop::kReachedEnd;
  std::string message;  // why it is undecided
  long steps = 0;       // integrator steps, retries included
  int retries = 0;      // longer time limits used

  bool decided() const { return outcome != EscapeOutcome::kUndecided; }
  bool escaped() const { return outcome == EscapeOutcome::kEscaped; }
};

class EscapeClassifier {
 public:
  // Throws std::invalid_argument for invalid options.
  EscapeClassifier(const DynamicalSystem& system, const Saddle& saddle,
                   const EscapeClassifierOptions& options);

  // Throws std::invalid_argument for a non-finite state, a start beyond the far section
  // (s xi >= w) or, with kFirstPassage, on the near section. An exception of the model passes
  // through.
  EscapeResult classify(const Eigen::VectorXd& z) const;

  // A signed, continuous measure of how far the orbit is from the escape threshold:
  // +exp(-rate T) for an escape, -exp(-rate T) for a capture, with T the decision time and
  // rate = beta1 (lambda without damping); 0 for an undecided orbit, which is never a root
  // (threshold searches stop on it). Near the threshold the orbit lingers near the saddle on
  // its stable manifold for T ~ -log(distance) / beta1, so the indicator changes sign like a
  // function with a kink there.
  double indicator(const EscapeResult& result) const;

  double neck_coordinate(const Eigen::VectorXd& z) const { return xi_(z); }
  double energy(const Eigen::VectorXd& z) const { return system_.hamiltonian(z) - saddle_energy_; }
  double saddle_energy() const { return saddle_energy_; }
  double rate() const { return rate_; }
  double time_limit() const { return time_limit_; }
  const EscapeClassifierOptions& options() const { return options_; }

 private:
  EscapeResult classify_once(const Eigen::VectorXd& z, double time_limit) const;

  const DynamicalSystem& system_;
  NeckCoordinate xi_;
  EscapeClassifierOptions options_;
  double saddle_energy_ = 0.0;
  double rate_ = 0.0;
  double time_limit_ = 0.0;
  double near_half_width_ = 0.0;
  // far section, energy, dividing surface (not terminal), [near section], [energy rate]
  std::vector<FlowEvent> events_;
  int near_event_ = -1;  // index of the near section, -1 without
  int rate_event_ = -1;  // index of the energy-rate check, -1 without
};

}  // namespace escape
