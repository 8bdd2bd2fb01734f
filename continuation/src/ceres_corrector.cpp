#include "escape/continuation/ceres_corrector.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "escape/core/ceres_logging.hpp"
#include "evaluation.hpp"

namespace escape {
namespace {

// [F(y); normal . (y - anchor)] with the Jacobian [dF/dx | dF/ds; normal^T] from the problem.
class BorderedResidual final : public ceres::CostFunction {
 public:
  BorderedResidual(const ContinuationProblem& problem, const HyperplaneConstraint& constraint)
      : problem_(problem), constraint_(constraint) {
    const auto size = static_cast<int>(constraint.normal.size());
    set_num_residuals(size);
    mutable_parameter_block_sizes()->push_back(size);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Index size = constraint_.normal.size();
    const Eigen::Map<const Eigen::VectorXd> y(parameters[0], size);
    const bool with_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    detail::Evaluation e;
    try {
      e = detail::evaluate(problem_, y, with_jacobian);
    } catch (...) {
      return false;  // never let an exception cross Ceres; sizes were checked beforehand
    }
    if (!e.ok) return false;  // Ceres treats this as an unsuccessful step and backs off
    Eigen::Map<Eigen::VectorXd> r(residuals, size);
    r.head(size - 1) = e.residual;
    r(size - 1) = constraint_.normal.dot(y - constraint_.anchor);
    if (with_jacobian) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(
          jacobians[0], size, size);
      jac.topRows(size - 1) = e.jacobian;
      jac.row(size - 1) = constraint_.normal.transpose();
    }
    return true;
  }

 private:
  const ContinuationProblem& problem_;
  const HyperplaneConstraint& constraint_;
};

// Stops Ceres once |r|_2 <= tolerance, which implies max |F| <= tolerance: with the tight
// Ceres tolerances below it would otherwise keep trying steps at round-off level.
class StopAtTolerance final : public ceres::IterationCallback {
 public:
  explicit StopAtTolerance(double tolerance) : tolerance_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    return std::sqrt(2.0 * summary.cost) <= tolerance_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                                       : ceres::SOLVER_CONTINUE;
  }

 private:
  double tolerance_;
};

}  // namespace

CorrectionResult CeresCorrector::correct(const ContinuationProblem& problem,
                                         const Eigen::VectorXd& guess,
                                         const HyperplaneConstraint& constraint,
                                         const CorrectorOptions& options) const {
  detail::check_correction_input(guess, constraint.normal, constraint.anchor, "CeresCorrector");
  CorrectionResult result;
  result.solution = guess;
  // Evaluated here first so that a problem returning the wrong sizes throws outside Ceres.
  const detail::Evaluation first = detail::evaluate(problem, guess, /*with_jacobian=*/true);
  if (!first.ok) {
    result.stop = CorrectionStop::kEvaluationFailed;
    result.message = first.failure + " at the guess";
    return result;
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  ceres_problem.AddResidualBlock(new BorderedResidual(problem, constraint), nullptr,
                                 result.solution.data());

  StopAtTolerance stop(options.residual_tolerance);
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  // Start as (almost) Gauss-Newton: the guess is a predictor close to the branch. With
  // Ceres' default radius 1e4 the damping held back the steps on badly scaled problems (the
  // arch in SI units: forces ~N against states ~1e-3 m), and the radius, tripling per
  // iteration, needed the whole iteration budget for the last digits. Failed steps still
  // shrink the radius.
  solver_options.initial_trust_region_radius = 1e12;
  solver_options.function_tolerance = 1e-20;
  solver_options.gradient_tolerance = 1e-20;
  solver_options.parameter_tolerance = 1e-16;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.callbacks.push_back(&stop);

  quiet_ceres_logging();
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &ceres_problem, &summary);
  result.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);

  const detail::Evaluation last = detail::evaluate(problem, result.solution, false);
  if (!last.ok) {
    result.stop = CorrectionStop::kEvaluationFailed;
    result.message = last.failure + " after Ceres (" + summary.message + ")";
    return result;
  }
  result.residual = detail::max_abs(last.residual);
  const double c = std::abs(constraint.normal.dot(result.solution - constraint.anchor));
  const double constraint_tolerance =
      options.residual_tolerance * std::max(1.0, detail::max_abs(constraint.anchor));
  result.stop = result.residual <= options.residual_tolerance && c <= constraint_tolerance
                    ? CorrectionStop::kConverged
                    : CorrectionStop::kMaxIterations;
  if (!result.converged()) {
    std::ostringstream out;
    out << "Ceres did not converge in " << result.iterations
        << " iterations (max |F| = " << result.residual << ", tolerance "
        << options.residual_tolerance << ", termination "
        << ceres::TerminationTypeToString(summary.termination_type) << ": " << summary.message
        << ")";
    result.message = out.str();
  }
  return result;
}

}  // namespace escape
