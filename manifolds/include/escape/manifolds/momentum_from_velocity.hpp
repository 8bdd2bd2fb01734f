#pragma once
// The canonical momentum of a velocity at a configuration: p with qdot = dH/dp(q, p), by
// Newton's method with d2H/dp2. For a mechanical H (quadratic in p) one step is exact; the
// residual |dH/dp(q, p) - qdot| is checked either way, so a model whose velocity is not
// affine in p converges in a few steps or reports why not.
//
// Vectors have one entry per degree of freedom N of the system (any N >= 2).
//
//   const MomentumSummary m = momentum_from_velocity(system, q, qdot);
//   if (m.converged()) use(m.state);  // (q, p)

#include <Eigen/Core>
#include <string>

#include "escape/core/model_system.hpp"

namespace escape {

enum class MomentumStop {
  kConverged,      // the residual is within the tolerance
  kMaxIterations,  // max_iterations Newton steps without that
  kSingularMass,   // d2H/dp2 is singular (or not finite) at an iterate
  kNonFinite,      // dH/dp was not finite at an iterate
};

// "converged", "max iterations", "singular d2H/dp2", "non-finite dH/dp".
std::string to_string(MomentumStop stop);

struct MomentumOptions {
  // Converged when |dH/dp(q, p) - qdot| <= tolerance * scale, with the velocity scale
  // max(|qdot|, |dH/dp(q, p_start)|, |d2H/dp2(q, p_start)| |p_start|).
  double tolerance = 1e-13;
  int max_iterations = 20;

  bool IsValid(std::string* error) const;
};

struct MomentumSummary {
  MomentumStop stop = MomentumStop::kMaxIterations;
  Eigen::VectorXd momentum;  // p
  Eigen::VectorXd state;     // (q, p)
  double residual = 0.0;     // |dH/dp(q, p) - qdot|
  double scale = 0.0;        // the velocity scale the tolerance is relative to
  int iterations = 0;        // Newton steps taken

  bool converged() const { return stop == MomentumStop::kConverged; }
};

// Newton from p = start (an empty start: p = 0). Throws std::invalid_argument for invalid
// options, a q, velocity or start of the wrong size (naming it) or not finite; an exception
// of the model (e.g. a configuration outside its domain) passes through.
MomentumSummary momentum_from_velocity(const DynamicalSystem& system, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& velocity,
                                       const MomentumOptions& options = {},
                                       const Eigen::VectorXd& start = Eigen::VectorXd());

}  // namespace escape
