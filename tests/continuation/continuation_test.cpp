#include "escape/continuation/continuation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "escape/continuation/ceres_corrector.hpp"
#include "escape/continuation/equilibrium_family.hpp"
#include "escape/continuation/newton_corrector.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/model_registry.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

using testing::cubic_fold_offset;
using testing::cubic_problem;

std::vector<const SpecialPoint*> of_type(const Branch& branch, SpecialPointType type) {
  std::vector<const SpecialPoint*> out;
  for (const SpecialPoint& p : branch.special_points) {
    if (p.type == type) out.push_back(&p);
  }
  return out;
}

Branch cubic_branch(const Corrector& corrector) {
  ContinuationOptions options;
  options.target_parameter = 3.0;
  return continue_branch(cubic_problem(), Eigen::VectorXd::Constant(1, -1.5), -1.0, options,
                         corrector);
}

// u^3 - u - (p - 1) = 0 from p = -1 to p = 3: up to the upper fold, back to the lower one,
// and up to the target.
TEST(continuationCubic, PassesBothFoldsAndStopsExactlyOnTheTarget) {
  const Branch branch = cubic_branch(NewtonCorrector());
  const ContinuationSummary& summary = branch.summary;
  ASSERT_EQ(summary.stop_reason, ContinuationStopReason::kTargetReached) << summary.BriefReport();
  EXPECT_EQ(to_string(summary.stop_reason), "target reached");

  const BranchPoint& last = branch.points.back();
  EXPECT_EQ(last.parameter, 3.0);
  EXPECT_NEAR(last.state(0) * last.state(0) * last.state(0) - last.state(0), 2.0, 1e-12);
  for (const BranchPoint& point : branch.points) {
    EXPECT_LE(point.residual, 1e-12) << "p = " << point.parameter;
  }
  EXPECT_LE(summary.max_residual, 1e-12);

  const auto folds = of_type(branch, SpecialPointType::kFold);
  ASSERT_EQ(folds.size(), 2u);
  ASSERT_EQ(branch.special_points.size(), 2u);  // no stability callback, nothing else
  const double upper = 1.0 + cubic_fold_offset();
  const double lower = 1.0 - cubic_fold_offset();
  EXPECT_NEAR(folds[0]->parameter, upper, 1e-8);
  EXPECT_NEAR(folds[0]->state(0), -1.0 / std::sqrt(3.0), 1e-8);
  EXPECT_NEAR(folds[1]->parameter, lower, 1e-8);
  EXPECT_NEAR(folds[1]->state(0), 1.0 / std::sqrt(3.0), 1e-8);
  for (const SpecialPoint* fold : folds) {
    EXPECT_TRUE(fold->located);
    EXPECT_LE(fold->arclength_bracket, 1e-10);
    EXPECT_EQ(to_string(fold->type), "fold");
    // The fold lies between points[step - 1] and points[step], where ds changes sign.
    ASSERT_GE(fold->step, 1);
    EXPECT_LE(branch.points[fold->step - 1].tangent_parameter() *
                  branch.points[fold->step].tangent_parameter(),
              0.0);
  }
  std::cout << std::setprecision(17) << "cubic folds: p = " << folds[0]->parameter << " (error "
            << folds[0]->parameter - upper << ", u error "
            << folds[0]->state(0) + 1.0 / std::sqrt(3.0) << "), p = " << folds[1]->parameter
            << " (error " << folds[1]->parameter - lower << ", u error "
            << folds[1]->state(0) - 1.0 / std::sqrt(3.0) << ")\n"
            << std::setprecision(6) << summary.BriefReport() << "\n";

  // The branch really goes back in p between the folds.
  EXPECT_LT(branch.points[folds[1]->step].parameter, branch.points[folds[0]->step].parameter);
  EXPECT_EQ(summary.steps, static_cast<int>(branch.points.size()) - 1);
  EXPECT_GE(summary.newton_iterations, summary.steps);
  EXPECT_GT(summary.wall_time_seconds, 0.0);
  EXPECT_EQ(summary.special_points, 2);
  EXPECT_EQ(summary.corrector, "newton");
  EXPECT_NE(summary.BriefReport().find("target reached"), std::string::npos);
  EXPECT_NE(summary.message.find("p = 3"), std::string::npos) << summary.message;
}

TEST(continuationCubic, EveryPointCarriesItsRecord) {
  const Branch branch = cubic_branch(NewtonCorrector());
  ASSERT_GE(branch.points.size(), 3u);
  EXPECT_EQ(branch.points.front().parameter, -1.0);
  EXPECT_EQ(branch.points.front().step_size, 0.0);
  for (std::size_t i = 0; i < branch.points.size(); ++i) {
    const BranchPoint& point = branch.points[i];
    ASSERT_EQ(point.state.size(), 1);
    ASSERT_EQ(point.tangent.size(), 2);
    EXPECT_NEAR(point.tangent.norm(), 1.0, 1e-14);
    // The tangent is the null vector of [dF/du, dF/dp] = [3u^2 - 1, -1].
    const double u = point.state(0);
    EXPECT_NEAR((3.0 * u * u - 1.0) * point.tangent(0) - point.tangent(1), 0.0, 1e-12);
    EXPECT_FALSE(point.unstable_count.has_value());
    EXPECT_EQ(point.eigenvalues.size(), 0);
    if (i > 0) {
      EXPECT_GT(point.step_size, 0.0);
      EXPECT_LE(point.step_size, 0.1 + 1e-15);
      EXPECT_GT(point.tangent.dot(branch.points[i - 1].tangent), 0.0);  // oriented
    }
  }
}

TEST(continuationCubic, CeresCorrectorFindsTheSameFolds) {
  const Branch branch = cubic_branch(CeresCorrector());
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kTargetReached)
      << branch.summary.BriefReport();
  EXPECT_EQ(branch.summary.corrector, "ceres");
  const auto folds = of_type(branch, SpecialPointType::kFold);
  ASSERT_EQ(folds.size(), 2u);
  EXPECT_NEAR(folds[0]->parameter, 1.0 + cubic_fold_offset(), 1e-8);
  EXPECT_NEAR(folds[1]->parameter, 1.0 - cubic_fold_offset(), 1e-8);
  EXPECT_LE(branch.summary.max_residual, 1e-12);
  EXPECT_EQ(branch.points.back().parameter, 3.0);
}

TEST(continuationCircle, ClosesTheLoopThroughTwoFolds) {
  ContinuationOptions options;  // no target: leave (1, 0) with increasing s
  const Branch branch =
      continue_branch(testing::circle_problem(), Eigen::VectorXd::Constant(1, 1.0), 0.0, options);
  const ContinuationSummary& summary = branch.summary;
  ASSERT_EQ(summary.stop_reason, ContinuationStopReason::kClosedLoop) << summary.BriefReport();
  EXPECT_EQ(to_string(summary.stop_reason), "closed loop");
  const auto folds = of_type(branch, SpecialPointType::kFold);
  ASSERT_EQ(folds.size(), 2u);
  EXPECT_NEAR(folds[0]->parameter, 1.0, 1e-12);
  EXPECT_NEAR(folds[1]->parameter, -1.0, 1e-12);
  EXPECT_NEAR(folds[0]->state(0), 0.0, 1e-9);
  EXPECT_NEAR(folds[1]->state(0), 0.0, 1e-9);
  // The last point is the start again, and the loop has about the circumference's length:
  // the steps are projections on the previous tangents, sin(theta) for an arc theta, so
  // their sum falls short of 2 pi by about h^2 / 6 per unit length (h <= 0.1).
  EXPECT_NEAR(branch.points.back().state(0), 1.0, 1e-6);
  EXPECT_NEAR(branch.points.back().parameter, 0.0, 1e-6);
  EXPECT_LT(summary.arclength, 2.0 * std::numbers::pi);
  EXPECT_GT(summary.arclength, 2.0 * std::numbers::pi * (1.0 - 0.01 / 6.0));
  for (const BranchPoint& point : branch.points) EXPECT_LE(point.residual, 1e-12);
  std::cout << std::setprecision(17) << "circle folds: s = " << folds[0]->parameter
            << ", x = " << folds[0]->state(0) << "; s = " << folds[1]->parameter
            << ", x = " << folds[1]->state(0) << "\n"
            << std::setprecision(6) << summary.BriefReport() << "\n";
}

TEST(continuationCircle, CentralDifferenceJacobianGivesTheSameLoop) {
  ContinuationProblem problem;
  problem.function = with_central_difference_jacobian(testing::circle_residual);
  const Branch branch = continue_branch(problem, Eigen::VectorXd::Constant(1, 1.0), 0.0);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kClosedLoop)
      << branch.summary.BriefReport();
  const auto folds = of_type(branch, SpecialPointType::kFold);
  ASSERT_EQ(folds.size(), 2u);
  EXPECT_NEAR(folds[0]->parameter, 1.0, 1e-8);
  EXPECT_NEAR(folds[1]->parameter, -1.0, 1e-8);
}

TEST(continuationCircle, DecreasingDirectionMeetsTheLowerFoldFirst) {
  ContinuationOptions options;
  options.direction = ContinuationDirection::kDecreasingParameter;
  const Branch branch =
      continue_branch(testing::circle_problem(), Eigen::VectorXd::Constant(1, 1.0), 0.0, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kClosedLoop);
  ASSERT_EQ(branch.special_points.size(), 2u);
  EXPECT_NEAR(branch.special_points[0].parameter, -1.0, 1e-12);
  EXPECT_LT(branch.points[1].parameter, 0.0);
}

// The circle's lower fold is met at the arclength -ds of the point before it, and there
// the corrected tangent has ds = 0 exactly: the fold is then located on the nose, its
// bracket collapsed (width 0); otherwise the bracket has shrunk to the location tolerance.
TEST(continuationCircle, FoldBracketIsZeroExactlyWhereDsVanishes) {
  ContinuationOptions options;
  const Branch branch =
      continue_branch(testing::circle_problem(), Eigen::VectorXd::Constant(1, 1.0), 0.0, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kClosedLoop);
  const auto folds = of_type(branch, SpecialPointType::kFold);
  ASSERT_EQ(folds.size(), 2u);
  int exact = 0;
  for (const SpecialPoint* fold : folds) {
    const double ds = fold->tangent(fold->tangent.size() - 1);
    EXPECT_TRUE(fold->located);
    EXPECT_LE(fold->arclength_bracket, options.location_tolerance);
    EXPECT_EQ(fold->arclength_bracket == 0.0, ds == 0.0)
        << "s = " << fold->parameter << ": bracket " << fold->arclength_bracket << ", ds " << ds;
    exact += ds == 0.0 ? 1 : 0;
  }
  std::cout << exact << " of the circle's 2 folds met with ds = 0 exactly\n";
}

// F(x, s) = A(s) x with A(s) = [[s, -1], [1, s]]: the trivial branch x = 0, whose
// eigenvalues s +- i cross the imaginary axis at s = 0.
TEST(continuationStability, ComplexPairCrossingIsAHopfPoint) {
  ContinuationProblem problem;
  problem.function = [](const Eigen::VectorXd& x, double s, Eigen::VectorXd* f,
                        Eigen::MatrixXd* jacobian) {
    Eigen::Matrix2d a;
    a << s, -1.0, 1.0, s;
    *f = a * x;
    if (jacobian != nullptr) {
      jacobian->resize(2, 3);
      jacobian->leftCols(2) = a;
      jacobian->col(2) = x;  // dA/ds = I
    }
    return true;
  };
  problem.stability = [](const Eigen::VectorXd&, double s) {
    Eigen::VectorXcd eig(2);
    eig << std::complex<double>(s, 1.0), std::complex<double>(s, -1.0);
    return eig;
  };
  ContinuationOptions options;
  options.target_parameter = 1.0;
  const Branch branch = continue_branch(problem, Eigen::Vector2d(0.0, 0.0), -1.0, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kTargetReached);
  ASSERT_EQ(branch.special_points.size(), 1u);
  const SpecialPoint& hopf = branch.special_points[0];
  EXPECT_EQ(hopf.type, SpecialPointType::kHopf);
  EXPECT_EQ(to_string(hopf.type), "hopf");
  EXPECT_NEAR(hopf.parameter, 0.0, 1e-8);
  EXPECT_TRUE(hopf.located);
  EXPECT_EQ(hopf.unstable_before, 0);
  EXPECT_EQ(hopf.unstable_after, 2);
  EXPECT_EQ(branch.points.front().unstable_count, 0);
  EXPECT_EQ(branch.points.back().unstable_count, 2);
  ASSERT_EQ(branch.points.back().eigenvalues.size(), 2);
  EXPECT_NEAR(branch.points.back().eigenvalues(0).imag(), 1.0, 1e-15);  // sorted
  std::cout << "hopf at s = " << hopf.parameter << "; " << branch.summary.BriefReport() << "\n";
}

// A pitchfork s x1 - x1^3 = 0, -x2 = 0 on its trivial branch: the real eigenvalue s
// crosses zero at s = 0, where the Jacobian is singular (a branch point). From s = -0.55
// the bisection lands on s = 0 exactly, where no correction is possible: the location has
// to step around it.
TEST(continuationStability, RealEigenvalueCrossingIsABranchSaddleNodePoint) {
  ContinuationProblem problem;
  problem.function = [](const Eigen::VectorXd& x, double s, Eigen::VectorXd* f,
                        Eigen::MatrixXd* jacobian) {
    *f = Eigen::Vector2d(s * x(0) - x(0) * x(0) * x(0), -x(1));
    if (jacobian != nullptr) {
      jacobian->resize(2, 3);
      *jacobian << s - 3.0 * x(0) * x(0), 0.0, x(0), 0.0, -1.0, 0.0;
    }
    return true;
  };
  problem.stability = [](const Eigen::VectorXd& x, double s) {
    Eigen::VectorXcd eig(2);
    eig << s - 3.0 * x(0) * x(0), -1.0;
    return eig;
  };
  ContinuationOptions options;
  options.target_parameter = 0.7;
  const Branch branch = continue_branch(problem, Eigen::Vector2d(0.0, 0.0), -0.55, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kTargetReached)
      << branch.summary.BriefReport();
  ASSERT_EQ(branch.special_points.size(), 1u);
  EXPECT_EQ(branch.special_points[0].type, SpecialPointType::kBranchSaddleNode);
  EXPECT_EQ(to_string(branch.special_points[0].type), "branch/saddle-node");
  EXPECT_NEAR(branch.special_points[0].parameter, 0.0, 1e-8);
  EXPECT_TRUE(branch.special_points[0].located);
  EXPECT_EQ(branch.special_points[0].unstable_before, 0);
  EXPECT_EQ(branch.special_points[0].unstable_after, 1);
}

// s - x^2 = 0 from (x, s) = (-1, 1) with decreasing s: a saddle-node at the origin, where
// the branch turns back. The eigenvalue of dF/dx, -2x, is shifted by the stability tolerance
// so that the unstable count changes exactly there too: one event, located twice (fold and
// count change), with overlapping brackets; it is listed stability change first, whichever
// of the two locations happens to end nearer the start.
TEST(continuationStability, SaddleNodeFoldIsListedAfterItsStabilityChange) {
  ContinuationProblem problem;
  problem.function = [](const Eigen::VectorXd& x, double s, Eigen::VectorXd* f,
                        Eigen::MatrixXd* jacobian) {
    *f = Eigen::VectorXd::Constant(1, s - x(0) * x(0));
    if (jacobian != nullptr) {
      jacobian->resize(1, 2);
      *jacobian << -2.0 * x(0), 1.0;
    }
    return true;
  };
  ContinuationOptions options;
  options.direction = ContinuationDirection::kDecreasingParameter;
  options.parameter_max = 1.5;
  const double bound = options.stability_tolerance;  // eigenvalues below 1 in modulus
  problem.stability = [bound](const Eigen::VectorXd& x, double) {
    return Eigen::VectorXcd::Constant(1, bound - 2.0 * x(0));
  };
  const Branch branch = continue_branch(problem, Eigen::VectorXd::Constant(1, -1.0), 1.0, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kParameterLeftBounds)
      << branch.summary.BriefReport();
  ASSERT_EQ(branch.special_points.size(), 2u);
  const SpecialPoint& change = branch.special_points[0];
  const SpecialPoint& fold = branch.special_points[1];
  EXPECT_EQ(change.type, SpecialPointType::kBranchSaddleNode);
  EXPECT_EQ(fold.type, SpecialPointType::kFold);
  EXPECT_EQ(change.step, fold.step);
  EXPECT_EQ(change.unstable_before, 1);
  EXPECT_EQ(change.unstable_after, 0);
  for (const SpecialPoint* point : {&change, &fold}) {
    EXPECT_TRUE(point->located);
    EXPECT_LE(point->arclength_bracket, options.location_tolerance);
    EXPECT_NEAR(point->state(0), 0.0, 1e-9);
    EXPECT_NEAR(point->parameter, 0.0, 1e-12);
  }
  EXPECT_EQ(branch.points.back().parameter, 1.5);
}

TEST(continuationStop, ParameterBoundStopsOnTheBound) {
  ContinuationOptions options;
  options.target_parameter = 3.0;
  options.parameter_max = 2.0;
  const Branch branch =
      continue_branch(cubic_problem(), Eigen::VectorXd::Constant(1, -1.5), -1.0, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kParameterLeftBounds)
      << branch.summary.BriefReport();
  EXPECT_EQ(to_string(branch.summary.stop_reason), "parameter left bounds");
  EXPECT_EQ(branch.points.back().parameter, 2.0);
  EXPECT_LE(branch.points.back().residual, 1e-12);
  EXPECT_NE(branch.summary.message.find("parameter_max = 2"), std::string::npos);
  EXPECT_EQ(branch.special_points.size(), 2u);  // both folds lie below p = 2
}

// A problem that cannot be evaluated beyond the bound (like a model rejecting c_h < 0):
// the branch still ends on the bound rather than halving its step towards it.
TEST(continuationStop, ParameterBoundReachedWhenBeyondItCannotBeEvaluated) {
  ContinuationProblem problem = cubic_problem();
  const auto cubic = problem.function;
  int beyond = 0;
  problem.function = [cubic, &beyond](const Eigen::VectorXd& x, double p, Eigen::VectorXd* f,
                                      Eigen::MatrixXd* jacobian) {
    if (p > 2.0) {
      ++beyond;
      return false;
    }
    return cubic(x, p, f, jacobian);
  };
  ContinuationOptions options;
  options.target_parameter = 3.0;
  options.parameter_max = 2.0;
  options.max_step = 0.5;
  const Branch branch = continue_branch(problem, Eigen::VectorXd::Constant(1, -1.5), -1.0, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kParameterLeftBounds)
      << branch.summary.BriefReport();
  EXPECT_GT(beyond, 0);  // the predictor did leave the range
  EXPECT_EQ(branch.points.back().parameter, 2.0);
  EXPECT_LE(branch.points.back().residual, 1e-12);
  const double u = branch.points.back().state(0);
  EXPECT_NEAR(u * u * u - u - 1.0, 0.0, 1e-12);
  EXPECT_NE(branch.summary.message.find("parameter_max = 2"), std::string::npos);
}

// The circle x^2 + s^2 = 1 where F is defined only for s >= 0 (s > 0 when excluded), like a
// model that rejects c_h < 0: from (1, 0) up through the fold at s = 1 and back down to
// s = 0 at x = -1, the end of the range.
ContinuationProblem half_circle(bool exclude_zero, int* beyond) {
  ContinuationProblem problem = testing::circle_problem();
  const ProblemFunction circle = problem.function;
  problem.function = [circle, exclude_zero, beyond](const Eigen::VectorXd& x, double s,
                                                    Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
    if (s < 0.0 || (exclude_zero && s == 0.0)) {
      ++*beyond;
      return false;
    }
    return circle(x, s, f, jacobian);
  };
  return problem;
}

TEST(continuationStop, ParameterRangeEndIsItsOwnStopWithoutRejectedSteps) {
  int beyond = 0;
  const ContinuationProblem problem = half_circle(false, &beyond);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, 1.0);
  // Without the range the step is halved against the edge until it is below min_step.
  const Branch blind = continue_branch(problem, x0, 0.0);
  EXPECT_EQ(blind.summary.stop_reason, ContinuationStopReason::kStepSizeBelowMinimum);
  EXPECT_GT(blind.summary.rejected_steps, 20);

  ContinuationOptions options;
  options.parameter_range.lower = 0.0;
  beyond = 0;
  const Branch branch = continue_branch(problem, x0, 0.0, options);
  const ContinuationSummary& summary = branch.summary;
  ASSERT_EQ(summary.stop_reason, ContinuationStopReason::kParameterRangeEnd)
      << summary.BriefReport();
  EXPECT_EQ(to_string(summary.stop_reason), "parameter range end");
  EXPECT_EQ(summary.rejected_steps, 0) << summary.BriefReport();
  EXPECT_GT(beyond, 0);  // the predictor did leave the range: found from there, not by halving
  EXPECT_EQ(branch.points.back().parameter, 0.0);
  EXPECT_NEAR(branch.points.back().state(0), -1.0, 1e-12);
  EXPECT_LE(branch.points.back().residual, 1e-12);
  EXPECT_NE(summary.message.find("reached the lower bound 0 of s (its range: >= 0)"),
            std::string::npos)
      << summary.message;
  const auto folds = of_type(branch, SpecialPointType::kFold);
  ASSERT_EQ(folds.size(), 1u);
  EXPECT_NEAR(folds[0]->parameter, 1.0, 1e-12);
}

// An upper end, with the predictor crossing it while F is still defined beyond.
TEST(continuationStop, ParameterRangeUpperEndOfTheCubic) {
  ContinuationOptions options;
  options.parameter_range.upper = 2.0;
  const Branch branch =
      continue_branch(cubic_problem(), Eigen::VectorXd::Constant(1, -1.5), -1.0, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kParameterRangeEnd)
      << branch.summary.BriefReport();
  EXPECT_EQ(branch.points.back().parameter, 2.0);
  EXPECT_NE(branch.summary.message.find("reached the upper bound 2 of p (its range: <= 2)"),
            std::string::npos)
      << branch.summary.message;
  EXPECT_EQ(branch.special_points.size(), 2u);
}

// An excluded end cannot be landed on: the branch goes at most halfway there per step and
// stops within min_step of it, without a rejected step.
TEST(continuationStop, ExcludedRangeEndIsApproachedToMinStep) {
  int beyond = 0;
  const ContinuationProblem problem = half_circle(true, &beyond);
  ContinuationOptions options;
  options.parameter_range.lower = 0.0;
  options.parameter_range.lower_inclusive = false;
  const Branch branch =
      continue_branch(problem, Eigen::VectorXd::Constant(1, std::sqrt(0.75)), 0.5, options);
  const ContinuationSummary& summary = branch.summary;
  ASSERT_EQ(summary.stop_reason, ContinuationStopReason::kParameterRangeEnd)
      << summary.BriefReport();
  EXPECT_EQ(summary.rejected_steps, 0);
  EXPECT_EQ(beyond, 0);  // never evaluated at or beyond the excluded end
  const double s = branch.points.back().parameter;
  EXPECT_GT(s, 0.0);
  EXPECT_LE(s, options.min_step);
  EXPECT_NEAR(branch.points.back().state(0), -1.0, 1e-12);
  EXPECT_NE(summary.message.find("approached the excluded lower bound 0 of s (its range: > 0) to "
                                 "within min_step 1e-08"),
            std::string::npos)
      << summary.message;
  // Halving the distance each step: about log2(1 / min_step) steps near the end, not more.
  EXPECT_LT(summary.steps, 100);
}

// parameter_min / max at least as tight as the range: the user's bound, as before.
TEST(continuationStop, UserBoundAsTightAsTheRangeIsTheUsersBound) {
  int beyond = 0;
  const ContinuationProblem problem = half_circle(false, &beyond);
  for (const double lower : {0.0, 0.25}) {
    ContinuationOptions options;
    options.parameter_range.lower = 0.0;
    options.parameter_min = lower;
    const Branch branch =
        continue_branch(problem, Eigen::VectorXd::Constant(1, std::sqrt(0.75)), 0.5, options);
    ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kParameterLeftBounds)
        << branch.summary.BriefReport();
    EXPECT_EQ(branch.points.back().parameter, lower);
    EXPECT_NE(branch.summary.message.find("s reached parameter_min = "), std::string::npos);
  }
}

// The L2 branch of the Sun-Jupiter PCR3BP with external drag turns back at its fold
// c_h* = 0.1756081433 and returns to c_h = 0, the end of the model's range of c_h: there it
// stops on the end, named, instead of halving its step against a model that rejects c_h < 0.
TEST(continuationStop, Pcr3bpL2BranchStopsOnTheEndOfTheRangeOfCh) {
  const ModelEntry& entry = find_model("pcr3bp");
  const auto values_at = [&entry](double c_h) {
    std::ostringstream text;
    text.precision(17);
    text << c_h;
    return entry.resolve({{"mu", "9.537e-4"}, {"drag", "external"}, {"c_h", text.str()}});
  };
  const SystemAtParameter system_at = [&entry, values_at](double c_h) {
    return entry.make_system(values_at(c_h));
  };
  const Equilibrium l2 =
      solve_equilibrium(*system_at(0.0), find_equilibrium(entry, values_at(0.0), "L2").guess);
  const auto spec = std::find_if(entry.parameters.begin(), entry.parameters.end(),
                                 [](const ParameterSpec& p) { return p.name == "c_h"; });
  ASSERT_NE(spec, entry.parameters.end());
  EquilibriumContinuationOptions options;
  options.parameter_name = "c_h";
  options.continuation.corrector.residual_tolerance = 1e-12;
  options.continuation.parameter_range = spec->range;
  const EquilibriumBranch family = continue_equilibrium(system_at, l2.state, 0.0, 0.2, options);
  const ContinuationSummary& summary = family.branch.summary;
  ASSERT_EQ(summary.stop_reason, ContinuationStopReason::kParameterRangeEnd)
      << summary.BriefReport();
  // The same branch as with parameter_min = 0 (whose rejected steps are on the way, near the
  // fold), and none of the cascade the model's range alone caused before.
  EquilibriumContinuationOptions with_min = options;
  with_min.continuation.parameter_range = ParameterRange();
  with_min.continuation.parameter_min = 0.0;
  const EquilibriumBranch bounded = continue_equilibrium(system_at, l2.state, 0.0, 0.2, with_min);
  ASSERT_EQ(bounded.branch.summary.stop_reason, ContinuationStopReason::kParameterLeftBounds);
  EXPECT_EQ(summary.rejected_steps, bounded.branch.summary.rejected_steps);
  ASSERT_EQ(family.branch.points.size(), bounded.branch.points.size());
  EXPECT_EQ(family.branch.points.back().state, bounded.branch.points.back().state);
  with_min.continuation.parameter_min = -std::numeric_limits<double>::infinity();
  const EquilibriumBranch blind = continue_equilibrium(system_at, l2.state, 0.0, 0.2, with_min);
  EXPECT_EQ(blind.branch.summary.stop_reason, ContinuationStopReason::kStepSizeBelowMinimum);
  EXPECT_GE(blind.branch.summary.rejected_steps, summary.rejected_steps + 20);
  EXPECT_EQ(family.branch.points.back().parameter, 0.0);
  EXPECT_LE(family.branch.points.back().residual, 1e-12);
  EXPECT_NE(summary.message.find("reached the lower bound 0 of c_h (its range: >= 0)"),
            std::string::npos)
      << summary.message;
  const auto folds = of_type(family.branch, SpecialPointType::kFold);
  ASSERT_EQ(folds.size(), 1u);
  EXPECT_NEAR(folds[0]->parameter, 0.1756081433, 1e-9);
  // Back at c_h = 0 on the other equilibrium: not L2.
  EXPECT_GT((family.branch.points.back().state - family.branch.points.front().state).norm(), 1e-3);
}

TEST(continuationProgress, ReportsEveryAcceptedStepOfMaxSteps) {
  ContinuationOptions options;
  options.target_parameter = 3.0;
  std::vector<std::pair<int, int>> reports;
  options.progress = [&reports](int done, int total) { reports.emplace_back(done, total); };
  const Branch branch =
      continue_branch(cubic_problem(), Eigen::VectorXd::Constant(1, -1.5), -1.0, options);
  ASSERT_EQ(reports.size(), static_cast<std::size_t>(branch.summary.steps));
  for (std::size_t i = 0; i < reports.size(); ++i) {
    EXPECT_EQ(reports[i].first, static_cast<int>(i) + 1);
    EXPECT_EQ(reports[i].second, options.max_steps);
  }
}

TEST(continuationStop, MaxSteps) {
  ContinuationOptions options;
  options.target_parameter = 3.0;
  options.max_steps = 5;
  const Branch branch =
      continue_branch(cubic_problem(), Eigen::VectorXd::Constant(1, -1.5), -1.0, options);
  EXPECT_EQ(branch.summary.stop_reason, ContinuationStopReason::kMaxSteps);
  EXPECT_EQ(to_string(branch.summary.stop_reason), "max steps");
  EXPECT_EQ(branch.summary.steps, 5);
  EXPECT_EQ(branch.points.size(), 6u);
}

// F cannot be evaluated beyond s = 0.3: the step is halved until it is below min_step.
TEST(continuationStop, StepSizeBelowMinimumWhenTheCorrectorKeepsFailing) {
  ContinuationProblem problem = cubic_problem();
  const ProblemFunction inner = problem.function;
  problem.function = [inner](const Eigen::VectorXd& x, double p, Eigen::VectorXd* f,
                             Eigen::MatrixXd* jacobian) {
    return p <= 0.3 && inner(x, p, f, jacobian);
  };
  ContinuationOptions options;
  options.target_parameter = 3.0;
  options.min_step = 1e-4;
  const Branch branch = continue_branch(problem, Eigen::VectorXd::Constant(1, -1.5), -1.0, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kStepSizeBelowMinimum)
      << branch.summary.BriefReport();
  EXPECT_EQ(to_string(branch.summary.stop_reason), "step size below minimum");
  EXPECT_GT(branch.summary.rejected_steps, 0);
  EXPECT_LE(branch.points.back().parameter, 0.3);
  EXPECT_GT(branch.points.back().parameter, 0.3 - 1e-3);
  EXPECT_NE(branch.summary.message.find("F could not be evaluated"), std::string::npos)
      << branch.summary.message;
}

TEST(continuationStop, StartWithoutASolutionIsACorrectorFailure) {
  ContinuationProblem problem;
  problem.function = with_central_difference_jacobian([](const Eigen::VectorXd& x, double s) {
    return Eigen::VectorXd::Constant(1, x(0) * x(0) + s * s + 1.0);
  });
  const Branch branch = continue_branch(problem, Eigen::VectorXd::Constant(1, 0.5), 0.0);
  EXPECT_EQ(branch.summary.stop_reason, ContinuationStopReason::kCorrectorFailed);
  EXPECT_EQ(to_string(branch.summary.stop_reason), "corrector failed");
  EXPECT_TRUE(branch.points.empty());
  EXPECT_NE(branch.summary.message.find("start point"), std::string::npos);
}

void expect_invalid(const std::function<void()>& run, const std::string& needle) {
  try {
    run();
    FAIL() << "expected std::invalid_argument mentioning " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(continuationOptions, BadInputThrowsNamingTheValue) {
  const ContinuationProblem problem = cubic_problem();
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(1, -1.5);
  auto run = [&](const ContinuationOptions& options, const Eigen::VectorXd& x, double s) {
    return [&problem, options, x, s] { continue_branch(problem, x, s, options); };
  };
  ContinuationOptions steps;
  steps.min_step = 0.5;
  steps.max_step = 0.1;
  expect_invalid(run(steps, x0, -1.0), "min_step (0.5) must not exceed max_step (0.1)");

  ContinuationOptions initial;
  initial.initial_step = 1.0;
  expect_invalid(run(initial, x0, -1.0), "initial_step (1)");

  ContinuationOptions target;
  target.target_parameter = -1.0;
  expect_invalid(run(target, x0, -1.0), "target_parameter (-1) equals the start parameter");

  ContinuationOptions infinite_target;
  infinite_target.target_parameter = std::numeric_limits<double>::infinity();
  expect_invalid(run(infinite_target, x0, -1.0), "target_parameter (inf) must be finite");

  expect_invalid(run({}, Eigen::VectorXd::Constant(1, std::nan("")), -1.0), "non-finite");
  expect_invalid(run({}, x0, std::numeric_limits<double>::infinity()), "s0 (inf)");
  expect_invalid(run({}, Eigen::VectorXd(), -1.0), "empty");

  ContinuationOptions bounds;
  bounds.parameter_min = 0.0;
  expect_invalid(run(bounds, x0, -1.0), "s0 (-1) lies outside");
  bounds.parameter_max = -1.0;
  expect_invalid(run(bounds, x0, -1.0), "parameter_min (0) must be < parameter_max (-1)");

  ContinuationOptions tolerance;
  tolerance.corrector.residual_tolerance = 0.0;
  expect_invalid(run(tolerance, x0, -1.0), "corrector.residual_tolerance (0)");

  ContinuationOptions range;
  range.parameter_range.lower = 0.0;
  expect_invalid(run(range, x0, -1.0), "s0 (-1) lies outside parameter_range (>= 0)");
  range.target_parameter = -2.0;
  expect_invalid(run(range, x0, 1.0), "target_parameter (-2) lies outside parameter_range (>= 0)");
  range.target_parameter.reset();
  range.parameter_range.upper = 0.0;
  expect_invalid(run(range, x0, 0.0), "parameter_range (in [0, 0]) must have finite ends");

  // Counts have an upper bound, checked before anything runs.
  ContinuationOptions many;
  many.max_steps = 2000000000;
  expect_invalid(run(many, x0, -1.0), "max_steps (2000000000) must lie in [1, 100000]");
  many = ContinuationOptions();
  many.max_location_iterations = 2000000000;
  expect_invalid(run(many, x0, -1.0),
                 "max_location_iterations (2000000000) must lie in [1, 10000]");

  // A smallest step the start point cannot resolve moves the predictor nowhere.
  ContinuationOptions fine;
  fine.min_step = 1e-300;
  fine.initial_step = 1e-300;
  expect_invalid(run(fine, x0, -1.0), "min_step (1e-300) is below the resolution");
  EXPECT_DOUBLE_EQ(step_resolution(x0, -1.0),
                   16.0 * std::numeric_limits<double>::epsilon() * std::hypot(1.5, 1.0));

  ContinuationOptions shrink;
  shrink.step_shrink = 1.0;
  std::string error;
  EXPECT_FALSE(shrink.IsValid(&error));
  EXPECT_NE(error.find("step_shrink (1)"), std::string::npos) << error;
  EXPECT_TRUE(ContinuationOptions{}.IsValid(&error));
}

TEST(continuationOptions, BadProblemsThrow) {
  ContinuationProblem empty;
  expect_invalid([&] { continue_branch(empty, Eigen::VectorXd::Constant(1, 0.0), 0.0); },
                 "no function");
  ContinuationProblem reserved = cubic_problem();
  reserved.parameter_name = "state";
  expect_invalid([&] { continue_branch(reserved, Eigen::VectorXd::Constant(1, -1.5), -1.0); },
                 "\"state\" is a reserved key");
  ContinuationProblem names = cubic_problem();
  names.state_names = {"u", "v"};
  expect_invalid([&] { continue_branch(names, Eigen::VectorXd::Constant(1, -1.5), -1.0); },
                 "2 state names for a state of size 1");
  // A residual of the wrong size is a bug in the problem, reported as such.
  ContinuationProblem wrong_size;
  wrong_size.function = with_central_difference_jacobian(
      [](const Eigen::VectorXd&, double) { return Eigen::VectorXd::Zero(2); });
  expect_invalid([&] { continue_branch(wrong_size, Eigen::VectorXd::Constant(1, 0.0), 0.0); },
                 "F returned 2 residuals for a state of size 1");
}

}  // namespace
}  // namespace escape
