#include "escape/continuation/newton_corrector.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <sstream>

#include "escape/core/format.hpp"
#include "evaluation.hpp"

namespace escape {

CorrectionResult NewtonCorrector::correct(const ContinuationProblem& problem,
                                          const Eigen::VectorXd& guess,
                                          const HyperplaneConstraint& constraint,
                                          const CorrectorOptions& options) const {
  detail::check_correction_input(guess, constraint.normal, constraint.anchor, "NewtonCorrector");
  const Eigen::Index size = guess.size();
  const double constraint_tolerance =
      options.residual_tolerance * std::max(1.0, detail::max_abs(constraint.anchor));

  CorrectionResult result;
  result.solution = guess;
  Eigen::VectorXd& y = result.solution;
  for (int k = 0;; ++k) {
    const detail::Evaluation e = detail::evaluate(problem, y, /*with_jacobian=*/true);
    if (!e.ok) {
      result.stop = CorrectionStop::kEvaluationFailed;
      result.message = e.failure + " at Newton iteration " + format_number(k);
      return result;
    }
    result.residual = detail::max_abs(e.residual);
    const double c = constraint.normal.dot(y - constraint.anchor);
    if (result.residual <= options.residual_tolerance && std::abs(c) <= constraint_tolerance) {
      result.stop = CorrectionStop::kConverged;
      return result;
    }
    if (k == options.max_iterations) {
      std::ostringstream out;
      out << "Newton did not converge in " << k << " iterations (max |F| = " << result.residual
          << ", tolerance " << options.residual_tolerance << ")";
      result.stop = CorrectionStop::kMaxIterations;
      result.message = out.str();
      return result;
    }
    Eigen::MatrixXd bordered(size, size);
    bordered << e.jacobian, constraint.normal.transpose();
    Eigen::VectorXd rhs(size);
    rhs << -e.residual, -c;
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(bordered);
    if (qr.rank() < size) {
      result.stop = CorrectionStop::kSingular;
      result.message = "the bordered Jacobian is singular at Newton iteration " + format_number(k);
      return result;
    }
    const Eigen::VectorXd dy = qr.solve(rhs);
    if (!dy.allFinite()) {
      result.stop = CorrectionStop::kNotFinite;
      result.message = "the Newton update is not finite at iteration " + format_number(k);
      return result;
    }
    y += dy;
    result.iterations = k + 1;
  }
}

}  // namespace escape
