// The minimum escape speed: against a dense scan of threshold speeds (720 directions), the
// threshold's sharpness at the minimizing kick (x (1 +- 1e-5)), the closed form of a linear
// saddle with and without damping, the scan's resolution, and the stops and errors (no
// escape up to the bound, undecided orbits, bad input).

#include "escape/manifolds/minimum_escape_speed.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/models/linearized_model.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "kick_test_support.hpp"

namespace escape {
namespace {

using testing::GeneralSaddle;
using testing::vec;

const testing::Settings kShip = {{"c_1", "0.1"}, {"c_2", "0.1"}};

// NLopt's optimum is no more than 1e-6 above the smallest threshold of 720 directions, and
// the minimizing kick is sharp: x (1 + 1e-5) escapes, x (1 - 1e-5) does not.
void check_against_scan(const KickProblem& problem) {
  const MinimumEscapeSpeed m = minimum_escape_speed(problem);
  ASSERT_EQ(m.stop, MinimumStop::kConverged) << m.message;
  const ThresholdScan scan = scan_threshold_speeds(problem, circle_directions(720), {}, 2);
  ASSERT_EQ(scan.failed, 0);
  ASSERT_GE(scan.minimum, 0);
  EXPECT_LE(m.speed, scan.best().speed * (1.0 + 1e-6));
  // ... and not far below it either: the scan's spacing (0.5 degree) bounds the gap.
  EXPECT_GE(m.speed, scan.best().speed * (1.0 - 1e-4));
  EXPECT_LT((m.direction - scan.best().direction).norm(), 2.0 * std::numbers::pi / 720.0 * 4.0);

  ASSERT_EQ(m.velocity.size(), 2);
  EXPECT_NEAR(m.velocity.norm(), m.speed, 1e-15 * m.speed);
  EXPECT_NEAR(m.direction.norm(), 1.0, 1e-15);
  // The state is (q0, p) with dH/dp = the velocity.
  EXPECT_EQ(m.state.head<2>(), Eigen::Vector2d(problem.configuration()));
  const Eigen::VectorXd gradient = problem.system().hamiltonian_gradient(m.state);
  EXPECT_LT((gradient.tail<2>() - Eigen::Vector2d(m.velocity)).norm(), 1e-12 * m.speed);
  EXPECT_GT(m.transit_time, 0.0);
  ASSERT_EQ(m.stages.size(), 2u);
  EXPECT_EQ(m.stages[0].algorithm, "GN_DIRECT_L");
  EXPECT_EQ(m.stages[1].algorithm, "LN_BOBYQA");
  EXPECT_EQ(m.evaluations, m.stages[0].evaluations + m.stages[1].evaluations);
  EXPECT_EQ(m.stages[0].stop, OptimizerStop::kMaxEvaluationsReached);

  const EscapeResult above = problem.classify((1.0 + 1e-5) * m.velocity);
  const EscapeResult below = problem.classify((1.0 - 1e-5) * m.velocity);
  EXPECT_EQ(above.outcome, EscapeOutcome::kEscaped) << to_string(above.reason);
  EXPECT_EQ(below.outcome, EscapeOutcome::kCaptured) << to_string(below.reason);
}

TEST(MinimumEscapeSpeed, DampedBallAgreesWithADenseScan) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  check_against_scan(KickProblem(c.system, c.saddle, vec(-0.02, 0.0)));
}

TEST(MinimumEscapeSpeed, DampedShipAgreesWithADenseScan) {
  const GeneralSaddle c = testing::general_saddle("ship", kShip, "saddle+");
  check_against_scan(KickProblem(c.system, c.saddle, vec(0.0, 0.0)));
}

// The damped arch kicked at the bottom of its well W1, across the saddle S1.
TEST(MinimumEscapeSpeed, DampedArchAgreesWithADenseScan) {
  const testing::Settings settings = {{"c_d", "5"}};
  const GeneralSaddle c = testing::general_saddle("arch", settings, "S1");
  const ModelEntry& entry = find_model("arch");
  const ParameterValues values = entry.resolve(settings);
  const Equilibrium well =
      solve_equilibrium(*c.system, find_equilibrium(entry, values, "W1").guess);
  check_against_scan(KickProblem(c.system, c.saddle, Eigen::VectorXd(well.state.head<2>())));
}

// The scan's resolution: with a 5x finer scan step the thresholds along 72 directions are
// the same (the first escape window is found by the default step there).
TEST(ThresholdSpeed, FinerScanFindsTheSameThresholds) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  ThresholdOptions fine;
  fine.relative_step = 0.01;
  const auto directions = circle_directions(72);
  const auto coarse_speeds = threshold_speeds(problem, directions, {}, 2);
  const auto fine_speeds = threshold_speeds(problem, directions, fine, 2);
  int converged = 0;
  for (std::size_t k = 0; k < directions.size(); ++k) {
    ASSERT_EQ(coarse_speeds[k].stop, fine_speeds[k].stop) << k;
    if (!coarse_speeds[k].converged()) continue;
    ++converged;
    EXPECT_NEAR(coarse_speeds[k].speed, fine_speeds[k].speed, 1e-9 * coarse_speeds[k].speed) << k;
  }
  EXPECT_GT(converged, 20);
}

TEST(ThresholdSpeed, BracketsTheThresholdAboveTheEnergeticBound) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  const ThresholdSpeed t = threshold_speed(problem, vec(2.0, 0.0));  // normalized
  ASSERT_EQ(t.stop, ThresholdStop::kConverged) << t.message;
  EXPECT_EQ(t.direction, vec(1.0, 0.0));
  EXPECT_GT(t.speed, t.energetic_bound);
  EXPECT_LT(t.lower, t.speed);
  EXPECT_LE(t.speed - t.lower, 1e-10 * t.speed);
  EXPECT_TRUE(problem.classify(t.speed * t.direction).escaped());
  EXPECT_FALSE(problem.classify(t.lower * t.direction).escaped());
  // Below the energetic bound the start is below the saddle's energy.
  EXPECT_LT(problem.energy(t.energetic_bound * t.direction), 0.0);
  EXPECT_GE(problem.energy(t.energetic_bound * (1.0 + 1e-12) * t.direction), 0.0);
}

TEST(ThresholdSpeed, ScanSummarizesTheDirections) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  const ThresholdScan scan = scan_threshold_speeds(problem, circle_directions(8), {}, 2);
  ASSERT_EQ(scan.speeds.size(), 8u);
  EXPECT_EQ(scan.converged + scan.no_escape + scan.failed, 8);
  // Towards the saddle (+x) escapes; away from it (-x) nothing does up to the bound.
  EXPECT_EQ(scan.speeds[0].stop, ThresholdStop::kConverged);
  EXPECT_EQ(scan.speeds[4].stop, ThresholdStop::kNoEscapeUpToBound);
  for (const ThresholdSpeed& t : scan.speeds) {
    if (t.converged()) {
      EXPECT_GE(t.speed, scan.best().speed);
    }
  }
  EXPECT_THROW((void)ThresholdScan{}.best(), std::logic_error);
  EXPECT_THROW((void)circle_directions(0), std::invalid_argument);
}

// The linear saddle, closed form (docs/escape.md): with n the left eigenvector of A for beta1
// (without damping: the row of q1 in C^-1), an orbit escapes to the right iff n . dz0 > 0,
// and n . dz0 = b + a . v is affine in the velocity v with a = (d2H/dp2)^-1 n_p,
// b = n . (q0 - q*, p(0) - p*). The smallest escaping kick is the foot of the perpendicular
// from 0 to the hyperplane a . v = -b: v* = -b a / |a|^2, |v*| = |b| / |a|.
struct LinearCase {
  std::shared_ptr<DynamicalSystem> system;
  Saddle saddle;
  Eigen::Vector2d closed_form;

  LinearCase(double c_d, const Eigen::Vector2d& q0) {
    BallParameters p;
    p.omega = 1.0;
    p.c_d = c_d;
    const auto ball = make_two_dof_system(BallOnSurface(p));
    system = make_system(LinearizedModel(linearize(*ball, State::Zero())));
    saddle = analyze_saddle(*system, Eigen::VectorXd::Zero(4));
    const State n = c_d > 0.0 ? State(saddle.normal_form.damped.unstable_left)
                              : State(saddle.normal_form.C_inverse.row(0).transpose());
    const Matrix4 S = saddle.linearization.hessian;
    const Eigen::Matrix2d mass = S.bottomRightCorner<2, 2>();
    const Eigen::Vector2d a = mass.inverse() * n.tail<2>();
    State rest;  // dz at rest: dH/dp = S_pq dq + S_pp dp = 0
    rest << q0, -mass.inverse() * S.bottomLeftCorner<2, 2>() * q0;
    const double b = n.dot(rest);
    closed_form = -b * a / a.squaredNorm();
  }
};

// The minimum at tight tolerances, against the closed form to 1e-10.
void check_closed_form(const LinearCase& c, const Eigen::Vector2d& q0, const KickOptions& kick) {
  const KickProblem problem(c.system, c.saddle, q0, kick);
  MinimumEscapeOptions options;
  options.threshold.tolerance = 1e-13;
  options.angle_tolerance = 1e-9;
  options.speed_tolerance = 1e-15;
  const MinimumEscapeSpeed m = minimum_escape_speed(problem, options);
  ASSERT_EQ(m.stop, MinimumStop::kConverged) << m.message;
  EXPECT_NEAR(m.speed, c.closed_form.norm(), 1e-10 * c.closed_form.norm());
  EXPECT_LT((m.direction - c.closed_form.normalized()).norm(), 1e-4);
}

TEST(MinimumEscapeSpeed, LinearConservativeSaddleMatchesTheClosedForm) {
  const Eigen::Vector2d q0(-0.02, 0.003);
  const LinearCase c(0.0, q0);
  ASSERT_TRUE(c.system->is_conservative());
  KickOptions kick;
  kick.escape.criterion = EscapeCriterion::kFirstPassage;
  kick.half_width = 0.05;  // beyond q0's |xi|
  check_closed_form(c, q0, kick);
}

TEST(MinimumEscapeSpeed, LinearDampedSaddleMatchesTheClosedForm) {
  const Eigen::Vector2d q0(-0.02, 0.003);
  const LinearCase c(0.5, q0);
  ASSERT_FALSE(c.system->is_conservative());
  check_closed_form(c, q0, {});  // before capture, the defaults
}

// The conservative linear saddle escapes from rest where q1 > 0 at rest although xi < 0
// (xi ~ q1 - p1): speed 0, no kick, reported as such.
TEST(MinimumEscapeSpeed, EscapeFromRestIsSpeedZero) {
  const LinearCase probe(0.0, Eigen::Vector2d(-0.02, 0.0));
  const NeckCoordinate xi(probe.saddle);
  const Matrix4 S = probe.saddle.linearization.hessian;
  const Eigen::Matrix2d mass = S.bottomRightCorner<2, 2>();
  int found = 0;
  for (int k = 0; k < 360 && found == 0; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 360.0;
    const Eigen::Vector2d q0 = 0.02 * Eigen::Vector2d(std::cos(a), std::sin(a));
    Eigen::VectorXd rest(4);
    rest << q0, -mass.inverse() * S.bottomLeftCorner<2, 2>() * q0;
    const double q1 = probe.saddle.normal_form.C_inverse.row(0).dot(rest);
    if (!(xi(rest) < -1e-3 && q1 > 1e-3)) continue;
    ++found;
    KickOptions kick;
    kick.escape.criterion = EscapeCriterion::kFirstPassage;
    const KickProblem problem(probe.system, probe.saddle, q0, kick);
    const MinimumEscapeSpeed m = minimum_escape_speed(problem);
    EXPECT_EQ(m.stop, MinimumStop::kEscapesAtRest) << m.message;
    EXPECT_TRUE(m.converged());
    EXPECT_EQ(m.speed, 0.0);
    EXPECT_EQ(m.velocity, Eigen::VectorXd::Zero(2));
    EXPECT_EQ(m.state, problem.rest_state());
    EXPECT_GE(problem.rest_energy(), 0.0);
  }
  EXPECT_EQ(found, 1);
}

// A start from which nothing escapes up to the scan's bound is a stop with a message, not
// a number: the damped ball's threshold is ~1.04 x its energetic bound.
TEST(MinimumEscapeSpeed, NoEscapeUpToTheBoundIsReported) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  MinimumEscapeOptions options;
  options.threshold.bound_factor = 1.02;
  const MinimumEscapeSpeed m = minimum_escape_speed(problem, options);
  EXPECT_EQ(m.stop, MinimumStop::kNoEscapeUpToBound);
  EXPECT_FALSE(m.converged());
  EXPECT_NE(m.message.find("no direction escapes up to the scan's bound (1.02"), std::string::npos)
      << m.message;
  EXPECT_EQ(m.speed, 0.0);
}

// External damping in the rotating frame can add energy: the energy cannot decide, and the
// search stops on the first undecided orbit, naming its direction and reason.
TEST(MinimumEscapeSpeed, UndecidedOrbitStopsTheSearch) {
  const GeneralSaddle c = testing::general_saddle(
      "ball", {{"omega", "1"}, {"c_d", "0.5"}, {"damping", "external"}}, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  const MinimumEscapeSpeed m = minimum_escape_speed(problem);
  EXPECT_EQ(m.stop, MinimumStop::kUndecided);
  EXPECT_NE(m.message.find("energy gain"), std::string::npos) << m.message;
  EXPECT_NE(m.message.find("along ("), std::string::npos) << m.message;
}

// The message of the std::invalid_argument that minimum_escape_speed throws for `options`.
std::string invalid_options_message(const KickProblem& problem,
                                    const MinimumEscapeOptions& options) {
  try {
    (void)minimum_escape_speed(problem, options);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string("no exception");
}

TEST(MinimumEscapeSpeed, RejectsInvalidOptions) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  auto message = [&](const MinimumEscapeOptions& options) {
    return invalid_options_message(problem, options);
  };
  MinimumEscapeOptions o;
  o.threshold.tolerance = 0.0;
  EXPECT_NE(message(o).find("tolerance must be > 0 and below relative_step, got 0"),
            std::string::npos)
      << message(o);
  o = {};
  o.threshold.tolerance = -1e-3;
  EXPECT_NE(message(o).find("got -0.001"), std::string::npos) << message(o);
  o = {};
  o.global_evaluations = 2;
  EXPECT_NE(message(o).find("global_evaluations must be >= 3, got 2"), std::string::npos);
  o = {};
  o.threshold.bound_factor = 1.0;
  EXPECT_NE(message(o).find("bound_factor must be a finite number > 1, got 1"), std::string::npos);
}

// Every count has an upper bound, checked before any orbit is integrated: the stages'
// evaluations, the root finder's iterations, and the scan's speeds per direction that a fine
// step (or a far bound) implies; a tolerance below 4 eps cannot be met by any bracket.
TEST(MinimumEscapeSpeed, CountsAndTolerancesThatCannotBeMetAreRefused) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  auto message = [&](const MinimumEscapeOptions& options) {
    return invalid_options_message(problem, options);
  };
  MinimumEscapeOptions o;
  o.global_evaluations = 2000000000;
  EXPECT_NE(message(o).find("global_evaluations must be at most 100000, got 2000000000"),
            std::string::npos)
      << message(o);
  o = {};
  o.local_evaluations = 2000000000;
  EXPECT_NE(message(o).find("local_evaluations must be at most 100000, got 2000000000"),
            std::string::npos)
      << message(o);
  o = {};
  o.threshold.max_root_iterations = 2000000000;
  EXPECT_NE(message(o).find("max_root_iterations must lie in [1, 100000], got 2000000000"),
            std::string::npos)
      << message(o);
  o = {};
  o.threshold.relative_step = 1e-9;
  o.threshold.tolerance = 1e-12;
  o.global_tolerance = 1e-12;
  const std::string fine = message(o);
  EXPECT_NE(fine.find("relative_step 1e-09 with bound_factor 4 makes up to 1386294363 scan "
                      "speeds along a direction, more than 10000; relative_step must be at least "
                      "0.000138652"),
            std::string::npos)
      << fine;
  o = {};
  o.threshold.bound_factor = 1e300;
  EXPECT_NE(message(o).find("makes up to 14160 scan speeds"), std::string::npos) << message(o);
  o = {};
  o.threshold.tolerance = 1e-300;
  o.global_tolerance = 1e-6;
  EXPECT_NE(message(o).find("tolerance 1e-300 cannot be met in double precision: it must be at "
                            "least 8.881784197001252e-16"),
            std::string::npos)
      << message(o);
  // At the limit the options are valid.
  ThresholdOptions limit;
  limit.relative_step = smallest_relative_step(limit.bound_factor, false);
  std::string error;
  EXPECT_TRUE(limit.IsValid(&error)) << error;
  EXPECT_LE(limit.max_scan_points(false), ThresholdOptions::kMaxScanPointsLimit);
  limit.relative_step *= 1.0 - 1e-9;
  EXPECT_FALSE(limit.IsValid(&error));
}

// From rest (q0 at or above the saddle's energy) the scan first walks up to the neck's speed
// scale in linear steps: a step that is fine away from rest can be too fine there.
TEST(MinimumEscapeSpeed, ScanFromRestHasItsOwnLength) {
  ThresholdOptions options;
  options.relative_step = 2e-4;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  EXPECT_EQ(options.max_scan_points(false), 1.0 + std::ceil(std::log(4.0) / std::log1p(2e-4)));
  EXPECT_EQ(options.max_scan_points(true), options.max_scan_points(false) + 5000.0);
  EXPECT_FALSE(options.IsValid(&error, true));
  EXPECT_NE(error.find("scan speeds along a direction from rest"), std::string::npos) << error;
  EXPECT_GT(smallest_relative_step(4.0, true), smallest_relative_step(4.0, false));
}

// The search reports each threshold speed it computes, out of the most it may compute.
TEST(MinimumEscapeSpeed, ReportsProgressPerThresholdSpeed) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  MinimumEscapeOptions options;
  std::vector<std::pair<int, int>> reports;
  options.progress = [&reports](int done, int total) { reports.emplace_back(done, total); };
  const MinimumEscapeSpeed m = minimum_escape_speed(problem, options);
  ASSERT_TRUE(m.converged()) << m.message;
  ASSERT_EQ(reports.size(), static_cast<std::size_t>(m.evaluations));
  for (std::size_t i = 0; i < reports.size(); ++i) {
    EXPECT_EQ(reports[i].first, static_cast<int>(i) + 1);
    EXPECT_EQ(reports[i].second, options.global_evaluations + options.local_evaluations);
  }
}

TEST(DirectionFromAngles, IsTheHypersphericalChartInAnyDimension) {
  EXPECT_LT((direction_from_angles({0.3}) - vec(std::cos(0.3), std::sin(0.3))).norm(), 1e-16);
  for (const std::vector<double>& angles :
       {std::vector<double>{-2.5}, {0.4, -1.2}, {2.9, 0.1, 3.0}, {1.0, 2.0, 0.5, -0.7}}) {
    const Eigen::VectorXd d = direction_from_angles(angles);
    ASSERT_EQ(d.size(), static_cast<Eigen::Index>(angles.size()) + 1);
    EXPECT_NEAR(d.norm(), 1.0, 1e-15);
    const std::vector<double> back = angles_of(3.0 * d);
    ASSERT_EQ(back.size(), angles.size());
    for (std::size_t k = 0; k < angles.size(); ++k) EXPECT_NEAR(back[k], angles[k], 1e-14);
  }
  EXPECT_THROW((void)direction_from_angles({}), std::invalid_argument);
  EXPECT_THROW((void)direction_from_angles({std::nan("")}), std::invalid_argument);
  EXPECT_THROW((void)angles_of(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW((void)angles_of(Eigen::VectorXd::Ones(1)), std::invalid_argument);
}

}  // namespace
}  // namespace escape
