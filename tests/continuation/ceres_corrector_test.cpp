#include "escape/continuation/ceres_corrector.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <cmath>

#include "escape/continuation/newton_corrector.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

TEST(continuationCeresCorrector, AgreesWithNewton) {
  const ContinuationProblem problem = testing::circle_problem();
  const HyperplaneConstraint constraint{Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(0.0, 0.0)};
  const Eigen::Vector2d guess(0.9, 0.6);
  const CorrectionResult ceres = CeresCorrector().correct(problem, guess, constraint, {});
  const CorrectionResult newton = NewtonCorrector().correct(problem, guess, constraint, {});
  ASSERT_TRUE(ceres.converged()) << ceres.message;
  ASSERT_TRUE(newton.converged());
  EXPECT_LT((ceres.solution - newton.solution).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LE(ceres.residual, 1e-12);
  EXPECT_GE(ceres.iterations, 1);
  EXPECT_EQ(CeresCorrector().name(), "ceres");
}

TEST(continuationCeresCorrector, ReportsNonConvergence) {
  const HyperplaneConstraint constraint{Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(0.0, 2.0)};
  const CorrectionResult result = CeresCorrector().correct(
      testing::circle_problem(), Eigen::Vector2d(0.5, 2.0), constraint, {});
  EXPECT_FALSE(result.converged());
  EXPECT_EQ(result.stop, CorrectionStop::kMaxIterations);
  EXPECT_NE(result.message.find("Ceres did not converge"), std::string::npos) << result.message;
}

TEST(continuationCeresCorrector, FailedEvaluationAtTheGuessIsReported) {
  ContinuationProblem problem;
  problem.function = [](const Eigen::VectorXd&, double, Eigen::VectorXd*, Eigen::MatrixXd*) {
    return false;
  };
  const HyperplaneConstraint constraint{Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(0.0, 0.0)};
  const CorrectionResult result =
      CeresCorrector().correct(problem, Eigen::Vector2d(0.0, 0.0), constraint, {});
  EXPECT_FALSE(result.converged());
  EXPECT_EQ(result.stop, CorrectionStop::kEvaluationFailed);
  EXPECT_NE(result.message.find("could not be evaluated"), std::string::npos) << result.message;
}

// A problem that cannot be evaluated because of bad input says why: the exception's message
// is the reason (e.g. a model rejecting the parameter value).
TEST(continuationCeresCorrector, TheReasonAnEvaluationFailedIsKept) {
  ContinuationProblem problem;
  problem.function = [](const Eigen::VectorXd&, double s, Eigen::VectorXd*,
                        Eigen::MatrixXd*) -> bool {
    throw std::invalid_argument("toy: s = " + std::to_string(s) + " needs drag");
  };
  const HyperplaneConstraint constraint{Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(0.0, 0.0)};
  const CorrectionResult result =
      CeresCorrector().correct(problem, Eigen::Vector2d(0.0, 0.0), constraint, {});
  EXPECT_EQ(result.stop, CorrectionStop::kEvaluationFailed);
  EXPECT_NE(result.message.find("needs drag"), std::string::npos) << result.message;
}

}  // namespace
}  // namespace escape
