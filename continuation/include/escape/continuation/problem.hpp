#pragma once
// ContinuationProblem: the equations F(x, s) = 0, F: R^(n+1) -> R^n, whose solution curve
// (a branch) the continuation engine traces. x is the state (any size n >= 1), s the scalar
// parameter; y = (x, s) is the point of the branch in R^(n+1), with s last.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace escape {

// Evaluates F(x, s) into *residual (size n) and, when jacobian != nullptr, the full
// Jacobian [dF/dx | dF/ds] (n x (n+1)) into *jacobian. Returns false, or throws a
// std::exception whose message says why, when F cannot be evaluated at (x, s) (the
// corrector then treats the point as a failed step and keeps the reason), like a Ceres
// cost function. The engine never differentiates F itself: the caller supplies the
// Jacobian, or wraps a residual with with_central_difference_jacobian.
using ProblemFunction = std::function<bool(const Eigen::VectorXd& x, double s,
                                           Eigen::VectorXd* residual, Eigen::MatrixXd* jacobian)>;

// Eigenvalues of some matrix at a point of the branch (for an equilibrium: of the Jacobian
// of the vector field there). The number with positive real part decides the stability.
using StabilityFunction = std::function<Eigen::VectorXcd(const Eigen::VectorXd& x, double s)>;

struct ContinuationProblem {
  ProblemFunction function;     // required
  StabilityFunction stability;  // optional: enables stability changes (hopf, saddle-node)
  // Used by the writers: the key of the parameter in JSON, the CSV column names.
  std::string parameter_name = "s";
  // Optional, one per state component; empty means x0, x1, ...
  std::vector<std::string> state_names;

  // False (and the reason in *error) without a function, with an empty or repeated name,
  // or with a parameter name that is one of the writers' own keys ("state", "residual",
  // ... see branch_json.hpp).
  bool IsValid(std::string* error) const;
};

// Residual only: F(x, s), size n.
using ResidualFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd& x, double s)>;

// A ProblemFunction whose Jacobian is built by central finite differences of `residual`
// with steps h_i = relative_step * max(1, |y_i|). Its Jacobian is accurate to ~1e-10 at
// best, not exact: meant for tests and toy problems, never for production models (those
// have exact derivatives from automatic differentiation). A non-finite residual makes the
// evaluation fail. Throws std::invalid_argument unless relative_step is positive and finite.
ProblemFunction with_central_difference_jacobian(ResidualFunction residual,
                                                 double relative_step = 1e-6);

}  // namespace escape
