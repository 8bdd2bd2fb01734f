#pragma once
// Where a model cannot be evaluated: which of H, grad H, Q (and Hess H, dQ/dz) is not finite
// at a state, for the messages of the methods that evaluate models (the equilibrium solver,
// the linearization, the boundary methods):
//
//   model 'cone' cannot be evaluated at the guess z = (0, 0, 0, 0): grad H = (nan, nan, nan, nan)
//   is not finite though H = 0 is: H is not differentiable there
//
// A finite value with a non-finite derivative is a model that is not differentiable at z
// (sqrt at 0, hypot(0, 0): elementary_functions.hpp).

#include <Eigen/Core>
#include <string>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/types.hpp"

namespace escape {

// What a method evaluates: the vector field (H, grad H, Q) or also its Jacobian (Hess H, dQ/dz).
enum class ModelDerivatives { kVectorField, kJacobian };

// What is not finite at z, the parts separated by "; "; empty when all that `needs` names is
// finite. An exception the model throws propagates unchanged.
std::string non_finite_evaluation(const TwoDofSystem& system, const State& z,
                                  ModelDerivatives needs);
std::string non_finite_evaluation(const DynamicalSystem& system, const Eigen::VectorXd& z,
                                  ModelDerivatives needs);

// ": model 'x': H = nan", what of the model is not finite at z, to follow a message that
// says where; empty when z itself is not finite (an orbit that diverged) or nothing is.
std::string non_finite_detail(const TwoDofSystem& system, const State& z, ModelDerivatives needs);
std::string non_finite_detail(const DynamicalSystem& system, const Eigen::VectorXd& z,
                              ModelDerivatives needs);

// "model 'ball'", or "the system" for one that runs no named model.
std::string model_label(const TwoDofSystem& system);
std::string model_label(const DynamicalSystem& system);

// "(0.1, 0, -2, 3)".
std::string format_state(const Eigen::VectorXd& z);

}  // namespace escape
