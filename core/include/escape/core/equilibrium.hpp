#pragma once
// Equilibria f(z) = 0 of a TwoDofSystem (2 DOF) or DynamicalSystem (N DOF), solved from a guess
// with Ceres (Levenberg-Marquardt on the residual f, Jacobian from automatic differentiation).

#include <Eigen/Core>
#include <string>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/types.hpp"

namespace escape {

struct EquilibriumOptions {
  int max_iterations = 200;
  // The solve is accepted when max_i |f_i(z)| <= residual_tolerance.
  double residual_tolerance = 1e-11;
  // Passed to Ceres; tight, so that Ceres stops at round-off rather than early.
  double function_tolerance = 1e-20;
  double gradient_tolerance = 1e-20;
  double parameter_tolerance = 1e-16;

  // False (and a reason in *error) if an option is out of range.
  bool IsValid(std::string* error) const;
};

struct EquilibriumSummary {
  bool converged = false;
  int iterations = 0;
  double initial_residual = 0.0;  // max |f| at the guess
  double final_residual = 0.0;    // max |f| at the result
  double residual_tolerance = 0.0;
  std::string termination;     // Ceres termination type, e.g. "CONVERGENCE"
  std::string message;         // Ceres' own message
  int failed_evaluations = 0;  // states Ceres tried where the model was not finite

  std::string BriefReport() const;
};

struct TwoDofEquilibrium {
  State state = State::Zero();
  EquilibriumSummary summary;
};

// Throws std::invalid_argument for invalid options or a non-finite guess, and
// EquilibriumError if the model is not finite at the guess (saying what of it is not,
// model_evaluation.hpp) or the residual tolerance is not met (with the summary and, where
// the solver stepped onto states where the model is not finite, the first of them). An
// exception the model throws propagates unchanged.
TwoDofEquilibrium solve_equilibrium(const TwoDofSystem& system, const State& guess,
                                    const EquilibriumOptions& options = {});

// The same in N degrees of freedom; also throws std::invalid_argument for a guess whose size
// is not the system's 2N.
struct Equilibrium {
  Eigen::VectorXd state;
  EquilibriumSummary summary;
};
Equilibrium solve_equilibrium(const DynamicalSystem& system, const Eigen::VectorXd& guess,
                              const EquilibriumOptions& options = {});

}  // namespace escape
