#include "escape/core/equilibrium.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "escape/core/ceres_logging.hpp"
#include "escape/core/errors.hpp"
#include "escape/core/format.hpp"
#include "escape/core/model_evaluation.hpp"

namespace escape {
namespace {

// Residual f(z) with the exact Jacobian df/dz supplied by the system's autodiff; the same
// for the 2-DOF TwoDofSystem (State) and the N-DOF DynamicalSystem (Eigen::VectorXd).
// A state where the model is not finite is an unsuccessful step for Ceres (which backs off);
// the first such state is kept for the message, and an exception of the model is kept to be
// rethrown after Ceres (it must not cross Ceres' frames).
template <class System, class Vector>
class VectorFieldResidual final : public ceres::CostFunction {
 public:
  VectorFieldResidual(const System& system, int dimension)
      : system_(system), dimension_(dimension) {
    set_num_residuals(dimension);
    mutable_parameter_block_sizes()->push_back(dimension);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Vector z = Eigen::Map<const Eigen::VectorXd>(parameters[0], dimension_);
    try {
      const Vector f = system_.vector_field(z);
      if (!f.allFinite()) return failed(z, ModelDerivatives::kVectorField);
      Eigen::Map<Eigen::VectorXd>(residuals, dimension_) = f;
      if (jacobians != nullptr && jacobians[0] != nullptr) {
        const auto jacobian = system_.vector_field_jacobian(z);
        if (!jacobian.allFinite()) return failed(z, ModelDerivatives::kJacobian);
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            jacobians[0], dimension_, dimension_) = jacobian;
      }
      return true;
    } catch (...) {
      if (!exception_) exception_ = std::current_exception();
      return false;
    }
  }

  int failed_evaluations() const { return failed_evaluations_; }
  // The first state where the model was not finite and what was not, or empty.
  const std::string& first_failure() const { return first_failure_; }
  const std::exception_ptr& exception() const { return exception_; }

 private:
  bool failed(const Vector& z, ModelDerivatives needs) const {
    if (failed_evaluations_++ == 0) {
      first_failure_ = "z = " + format_state(z) + ": " + non_finite_evaluation(system_, z, needs);
    }
    return false;
  }

  const System& system_;
  int dimension_;
  mutable int failed_evaluations_ = 0;
  mutable std::string first_failure_;
  mutable std::exception_ptr exception_;
};

// Levenberg-Marquardt from `guess` to a zero of the vector field; result.state must hold the
// guess on entry.
template <class System, class Result>
void solve(const System& system, const EquilibriumOptions& options, Result& result) {
  using Vector = std::decay_t<decltype(result.state)>;
  std::string error;
  if (!options.IsValid(&error)) {
    throw std::invalid_argument("solve_equilibrium: invalid options: " + error);
  }
  if (!result.state.allFinite()) {
    throw std::invalid_argument("solve_equilibrium: the guess has a non-finite component");
  }
  const Vector guess = result.state;
  // The model at the guess, outside Ceres: an exception of the model propagates as it is, and
  // a model that is not finite there is said to be so rather than "not converged".
  if (const std::string problem = non_finite_evaluation(system, guess, ModelDerivatives::kJacobian);
      !problem.empty()) {
    throw EquilibriumError("solve_equilibrium: " + model_label(system) +
                           " cannot be evaluated at the guess z = " + format_state(guess) + ": " +
                           problem);
  }
  result.summary.residual_tolerance = options.residual_tolerance;
  result.summary.initial_residual = system.vector_field(guess).cwiseAbs().maxCoeff();

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  auto* residual = new VectorFieldResidual<System, Vector>(system, static_cast<int>(guess.size()));
  problem.AddResidualBlock(residual, nullptr, result.state.data());

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;

  quiet_ceres_logging();
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &problem, &ceres_summary);
  if (residual->exception()) std::rethrow_exception(residual->exception());

  auto& summary = result.summary;
  summary.iterations = std::max(0, static_cast<int>(ceres_summary.iterations.size()) - 1);
  summary.termination = ceres::TerminationTypeToString(ceres_summary.termination_type);
  summary.message = ceres_summary.message;
  summary.failed_evaluations = residual->failed_evaluations();
  const Vector f = system.vector_field(result.state);
  summary.final_residual =
      f.allFinite() ? f.cwiseAbs().maxCoeff() : std::numeric_limits<double>::infinity();
  summary.converged =
      result.state.allFinite() && summary.final_residual <= options.residual_tolerance;
  if (!summary.converged) {
    std::string message =
        "solve_equilibrium failed: " + summary.BriefReport() + " (" + summary.message + ")";
    if (summary.failed_evaluations > 0) {
      message += "; " + model_label(system) + " was not finite at " +
                 format_number(summary.failed_evaluations) +
                 " of the states the solver tried, first at " + residual->first_failure();
    }
    throw EquilibriumError(message);
  }
}

}  // namespace

bool EquilibriumOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(residual_tolerance > 0.0)) return fail("residual_tolerance must be > 0");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) ||
      !(parameter_tolerance >= 0.0)) {
    return fail("Ceres tolerances must be >= 0");
  }
  return true;
}

std::string EquilibriumSummary::BriefReport() const {
  std::ostringstream out;
  out.precision(3);
  out << "equilibrium: " << (converged ? "converged" : "NOT converged") << " after " << iterations
      << " iterations, residual " << std::scientific << initial_residual << " -> " << final_residual
      << " (tolerance " << residual_tolerance << "), termination " << termination;
  return out.str();
}

TwoDofEquilibrium solve_equilibrium(const TwoDofSystem& system, const State& guess,
                                    const EquilibriumOptions& options) {
  TwoDofEquilibrium result;
  result.state = guess;
  solve(system, options, result);
  return result;
}

Equilibrium solve_equilibrium(const DynamicalSystem& system, const Eigen::VectorXd& guess,
                              const EquilibriumOptions& options) {
  if (guess.size() != system.state_dimension()) {
    throw std::invalid_argument(
        "solve_equilibrium: the guess has " + format_number(static_cast<double>(guess.size())) +
        " components, the system's state " + format_number(system.state_dimension()));
  }
  Equilibrium result;
  result.state = guess;
  solve(system, options, result);
  return result;
}

}  // namespace escape
