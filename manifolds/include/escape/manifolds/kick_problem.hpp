#pragma once
// KickProblem: the escape question of a kick. A system, its index-1 saddle and a
// configuration q0 (any point on one side of the neck: a well bottom, the upright ship, a point
// near the neck); a velocity qdot at q0 (dq/dt, in the model's units) gives the initial state
// (q0, p(qdot)) (momentum_from_velocity.hpp), whose orbit the escape classifier decides
// (escape_classifier.hpp).
//
// q0's side is the sign of xi at q0 at rest, xi(q0, p(0)) (for a system without gyroscopic
// terms xi is a function of the configuration alone, so it is the side of every start at
// q0). The orbit escapes to the other side, through the far section {xi = s w} with, by
// default, w = |xi(q0, p(0))|: the mirror image of q0 across the saddle (for the symmetric
// arch kicked at the well W1 it is the other well W2). A configuration on the dividing
// surface (|xi(q0, p(0))| <= 1e-10 |q0 - q*|) has no side: give target_side and half_width.
// A configuration near it has a side, but its mirror image may be too close to the saddle for
// a decisive far section; give half_width there too.
//
// Configurations, velocities and directions are vectors with one entry per degree of freedom
// N of the system (degrees_of_freedom(), any N >= 2); states have 2N entries.
//
//   const KickProblem problem(system, analyze_saddle(*system, guess), q0);
//   const MinimumEscapeSpeed m = minimum_escape_speed(problem);   // minimum_escape_speed.hpp

#include <Eigen/Core>
#include <memory>

#include "escape/core/model_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/escape_classifier.hpp"
#include "escape/manifolds/momentum_from_velocity.hpp"

namespace escape {

struct KickOptions {
  // Counts of work per kick: each retry of an undecided orbit integrates 4x longer again;
  // each Newton iteration of the momentum is one solve.
  static constexpr int kMaxUndecidedRetries = 10;
  static constexpr int kMaxMomentumIterations = 1000;

  int target_side = 0;      // +1 or -1; 0: the side opposite to q0's
  double half_width = 0.0;  // w of the far section; 0: |xi(q0, p(0))|
  // The escape decision; its target_side and half_width are replaced by the two above. With
  // kFirstPassage a near_half_width of 0 means |xi(q0, p(0))| + w: the near section lies
  // behind q0 by the far section's width. undecided_retries at most kMaxUndecidedRetries.
  EscapeClassifierOptions escape;
  MomentumOptions momentum;  // max_iterations at most kMaxMomentumIterations

  bool IsValid(std::string* error) const;
};

class KickProblem {
 public:
  // Throws std::invalid_argument for no system, invalid options, a saddle whose damped
  // spectrum is not a saddle's, a configuration outside the model's domain (the model's own
  // message is kept) or on the dividing surface without target_side and half_width.
  // A configuration with the wrong number of entries or not finite is named in the message.
  KickProblem(std::shared_ptr<const DynamicalSystem> system, const Saddle& saddle,
              const Eigen::VectorXd& configuration, const KickOptions& options = {});

  int degrees_of_freedom() const { return system_->degrees_of_freedom(); }

  const DynamicalSystem& system() const { return *system_; }
  const Saddle& saddle() const { return saddle_; }
  const Eigen::VectorXd& configuration() const { return configuration_; }
  const Eigen::VectorXd& rest_state() const { return rest_state_; }  // (q0, p(0))
  double rest_energy() const { return rest_energy_; }                // H - H(z*) at rest
  double rest_xi() const { return rest_xi_; }                        // xi(q0, p(0))
  int target_side() const { return classifier_.options().target_side; }
  double half_width() const { return classifier_.options().half_width; }
  const EscapeClassifier& classifier() const { return classifier_; }

  // (q0, p(velocity)). Throws std::runtime_error naming the velocity if the momentum does
  // not converge, std::invalid_argument for a velocity of the wrong size or not finite; an
  // exception of the model passes through.
  Eigen::VectorXd state(const Eigen::VectorXd& velocity) const;
  double energy(const Eigen::VectorXd& velocity) const;  // H - H(z*) of state(velocity)
  // The orbit of state(velocity). Throws std::invalid_argument naming the kick if it starts
  // beyond the far section (xi depends on the momentum where the model has gyroscopic terms:
  // a larger half_width is needed).
  EscapeResult classify(const Eigen::VectorXd& velocity) const;

  // The energetic lower bound v_E(d) along a unit direction d: the speed at which
  // H - H(z*) reaches 0 (below it there is no escape for a dissipative or conservative
  // force); 0 if q0 at rest is already at or above the saddle's energy. The energy grows with
  // the speed where d2H/dp2 is positive definite (then dH/dv = v d . (d2H/dp2)^-1 d). Throws
  // std::invalid_argument for a direction of the wrong size, not finite or zero.
  double energetic_bound(const Eigen::VectorXd& direction) const;

  // The speed scale beta1 w of the neck (rate times the distance to the far section), the
  // scan's unit where the energetic bound is 0.
  double speed_scale() const { return classifier_.rate() * half_width(); }

 private:
  std::shared_ptr<const DynamicalSystem> system_;
  Saddle saddle_;
  Eigen::VectorXd configuration_;
  KickOptions options_;
  Eigen::VectorXd rest_state_;
  double rest_energy_ = 0.0;
  double rest_xi_ = 0.0;
  EscapeClassifier classifier_;
};

}  // namespace escape
