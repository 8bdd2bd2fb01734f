#include "escape/continuation/newton_corrector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "test_support.hpp"

namespace escape {
namespace {

// On the circle x^2 + s^2 = 1 the hyperplane x = s through the origin meets the branch at
// x = s = 1 / sqrt 2.
TEST(continuationNewtonCorrector, SolvesTheBorderedSystemQuadratically) {
  const ContinuationProblem problem = testing::circle_problem();
  const HyperplaneConstraint constraint{Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(0.0, 0.0)};
  const CorrectionResult result =
      NewtonCorrector().correct(problem, Eigen::Vector2d(0.9, 0.6), constraint, {});
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_NEAR(result.solution(0), 1.0 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(result.solution(1), 1.0 / std::sqrt(2.0), 1e-14);
  EXPECT_LE(result.residual, 1e-12);
  EXPECT_GE(result.iterations, 3);
  EXPECT_LE(result.iterations, 6);
  EXPECT_TRUE(result.message.empty());
  EXPECT_EQ(result.stop, CorrectionStop::kConverged);
}

TEST(continuationNewtonCorrector, ReportsNonConvergence) {
  // The hyperplane s = 2 misses the circle.
  const HyperplaneConstraint constraint{Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(0.0, 2.0)};
  CorrectorOptions options;
  options.max_iterations = 7;
  const CorrectionResult result = NewtonCorrector().correct(
      testing::circle_problem(), Eigen::Vector2d(0.5, 2.0), constraint, options);
  EXPECT_FALSE(result.converged());
  EXPECT_EQ(result.stop, CorrectionStop::kMaxIterations);
  EXPECT_EQ(result.iterations, 7);
  EXPECT_NE(result.message.find("did not converge in 7 iterations"), std::string::npos)
      << result.message;
}

TEST(continuationNewtonCorrector, ReportsASingularSystem) {
  // At x = 0 on the hyperplane s = 0 the bordered Jacobian [[2x, 2s], [0, 1]] is singular.
  const HyperplaneConstraint constraint{Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(0.0, 0.0)};
  const CorrectionResult result = NewtonCorrector().correct(
      testing::circle_problem(), Eigen::Vector2d(0.0, 0.0), constraint, {});
  EXPECT_FALSE(result.converged());
  EXPECT_EQ(result.stop, CorrectionStop::kSingular);
  EXPECT_NE(result.message.find("singular"), std::string::npos) << result.message;
}

TEST(continuationNewtonCorrector, WrongSizesThrow) {
  const HyperplaneConstraint constraint{Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector2d(0.0, 0.0)};
  EXPECT_THROW(NewtonCorrector().correct(testing::circle_problem(), Eigen::Vector2d(0.5, 0.5),
                                         constraint, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace escape
