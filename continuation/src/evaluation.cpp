#include "evaluation.hpp"

#include <stdexcept>

#include "escape/core/format.hpp"

namespace escape::detail {

Evaluation evaluate(const ContinuationProblem& problem, const Eigen::VectorXd& y,
                    bool with_jacobian) {
  Evaluation e;
  const Eigen::Index n = y.size() - 1;
  const Eigen::VectorXd x = y.head(n);
  const double s = y(n);
  try {
    if (!problem.function(x, s, &e.residual, with_jacobian ? &e.jacobian : nullptr)) {
      e.failure = "F could not be evaluated";
      return e;
    }
  } catch (const std::exception& error) {
    e.failure = std::string("F could not be evaluated (") + error.what() + ")";
    return e;
  }
  if (e.residual.size() != n) {
    throw std::invalid_argument(
        "ContinuationProblem: F returned " + format_number(e.residual.size()) +
        " residuals for a state of size " + format_number(n) + " (F: R^(n+1) -> R^n)");
  }
  if (with_jacobian && (e.jacobian.rows() != n || e.jacobian.cols() != n + 1)) {
    throw std::invalid_argument(
        "ContinuationProblem: the Jacobian is " + format_number(e.jacobian.rows()) + " x " +
        format_number(e.jacobian.cols()) + ", expected " + format_number(n) + " x " +
        format_number(n + 1) + " ([dF/dx | dF/ds])");
  }
  if (!e.residual.allFinite()) {
    e.failure = "F is not finite";
    return e;
  }
  if (with_jacobian && !e.jacobian.allFinite()) {
    e.failure = "the Jacobian of F is not finite";
    return e;
  }
  e.ok = true;
  return e;
}

void check_correction_input(const Eigen::VectorXd& guess, const Eigen::VectorXd& normal,
                            const Eigen::VectorXd& anchor, const char* who) {
  if (guess.size() < 2 || normal.size() != guess.size() || anchor.size() != guess.size()) {
    throw std::invalid_argument(std::string(who) + ": the guess (size " +
                                format_number(guess.size()) + "), constraint normal (size " +
                                format_number(normal.size()) + ") and anchor (size " +
                                format_number(anchor.size()) + ") must all have size n + 1 >= 2");
  }
}

}  // namespace escape::detail
