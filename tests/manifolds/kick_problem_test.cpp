// The kick problem and its parts: the momentum of a velocity, the side and far section of a
// configuration, the energetic bound, the escape classifier's decisions, and the errors of
// bad input (each naming the value).

#include "escape/manifolds/kick_problem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "escape/core/saddle.hpp"
#include "escape/manifolds/momentum_from_velocity.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "kick_test_support.hpp"

namespace escape {
namespace {

using testing::GeneralSaddle;
using testing::vec;

template <class F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no std::invalid_argument";
}

// The rotating ball has gyroscopic terms (p = I (v + a)): one Newton step is exact.
TEST(MomentumFromVelocity, ReproducesTheVelocity) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const Eigen::VectorXd q = vec(-0.02, 0.01);
  const Eigen::VectorXd v = vec(0.13, -0.04);
  const MomentumSummary m = momentum_from_velocity(*c.system, q, v);
  ASSERT_TRUE(m.converged()) << to_string(m.stop);
  EXPECT_LE(m.iterations, 2);
  EXPECT_EQ(m.state.head<2>(), Eigen::Vector2d(q));
  EXPECT_LT((c.system->hamiltonian_gradient(m.state).tail<2>() - Eigen::Vector2d(v)).norm(), 1e-14);
  EXPECT_EQ(m.momentum, Eigen::VectorXd(m.state.tail<2>()));
}

TEST(MomentumFromVelocity, RejectsBadVectors) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  EXPECT_NE(invalid_argument_message([&] {
              (void)momentum_from_velocity(*c.system, Eigen::VectorXd::Zero(3), vec(0, 0));
            }).find("q has 3 entries, expected 2"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] {
              (void)momentum_from_velocity(*c.system, vec(0, 0), vec(std::nan(""), 1.0));
            }).find("the velocity (nan, 1) is not finite"),
            std::string::npos);
}

TEST(KickProblem, SideAndFarSectionFromTheConfiguration) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  EXPECT_EQ(problem.degrees_of_freedom(), 2);
  EXPECT_LT(problem.rest_xi(), 0.0);
  EXPECT_EQ(problem.target_side(), 1);  // escape to the right, away from q0's side
  EXPECT_EQ(problem.half_width(), std::abs(problem.rest_xi()));
  EXPECT_LT(problem.rest_energy(), 0.0);
  // The rest state has zero velocity.
  EXPECT_LT(c.system->hamiltonian_gradient(problem.rest_state()).tail<2>().norm(), 1e-15);
  // Energetic bound: H - H(z*) = 0 there.
  const Eigen::VectorXd d = vec(0.6, 0.8);
  const double v_e = problem.energetic_bound(d);
  EXPECT_GT(v_e, 0.0);
  EXPECT_NEAR(problem.energy(v_e * d), 0.0, 1e-14);
}

TEST(KickProblem, ClassifiesKicks) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  // At rest: below the saddle's energy on q0's side.
  const EscapeResult rest = problem.classify(vec(0.0, 0.0));
  EXPECT_EQ(rest.outcome, EscapeOutcome::kCaptured);
  EXPECT_EQ(rest.reason, EscapeReason::kBelowSaddleEnergy);
  EXPECT_LT(problem.classifier().indicator(rest), 0.0);
  // A strong kick towards the saddle crosses it.
  const EscapeResult strong = problem.classify(vec(0.3, 0.0));
  EXPECT_TRUE(strong.escaped()) << to_string(strong.reason);
  EXPECT_GT(strong.transit_time, 0.0);
  EXPECT_LE(strong.transit_time, strong.time);
  EXPECT_GT(problem.classifier().indicator(strong), 0.0);
  // The same speed away from it does not.
  const EscapeResult away = problem.classify(vec(-0.3, 0.0));
  EXPECT_EQ(away.outcome, EscapeOutcome::kCaptured);
}

TEST(KickProblem, RejectsBadInput) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(c.system, c.saddle,
                                vec(std::numeric_limits<double>::infinity(), 0));
            }).find("the configuration (inf, 0) is not finite"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(c.system, c.saddle, Eigen::VectorXd::Zero(1));
            }).find("the configuration has 1 entries, expected 2"),
            std::string::npos);
  // On the dividing surface there is no side.
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(c.system, c.saddle, vec(0.0, 0.0));
            }).find("lies on the saddle's dividing surface"),
            std::string::npos);
  KickOptions bad;
  bad.half_width = -1.0;
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(c.system, c.saddle, vec(-0.02, 0.0), bad);
            }).find("half_width must be >= 0 (0: automatic), got -1"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(nullptr, c.saddle, vec(-0.02, 0.0));
            }).find("no system"),
            std::string::npos);
  Saddle not_a_saddle = c.saddle;
  not_a_saddle.normal_form.damped.saddle = false;
  not_a_saddle.normal_form.damped.description = "two unstable eigenvalues";
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(c.system, not_a_saddle, vec(-0.02, 0.0));
            }).find("the damped linearization is not a saddle: two unstable eigenvalues"),
            std::string::npos);
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  EXPECT_NE(invalid_argument_message([&] {
              (void)problem.classify(Eigen::VectorXd::Zero(3));
            }).find("the velocity has 3 entries, expected 2"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] {
              (void)problem.energetic_bound(vec(0.0, 0.0));
            }).find("the direction (0, 0) is zero"),
            std::string::npos);
}

// The counts of work per kick have upper bounds: retries of an undecided orbit (each 4x
// longer than the last) and Newton iterations of the momentum.
TEST(KickProblem, CountsHaveUpperBounds) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  KickOptions retries;
  retries.escape.undecided_retries = 2000000000;
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(c.system, c.saddle, vec(-0.02, 0.0), retries);
            }).find("escape.undecided_retries must be at most 10"),
            std::string::npos);
  KickOptions newton;
  newton.momentum.max_iterations = 2000000000;
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(c.system, c.saddle, vec(-0.02, 0.0), newton);
            }).find("momentum.max_iterations must be at most 1000, got 2000000000"),
            std::string::npos);
  KickOptions limits;
  limits.escape.undecided_retries = KickOptions::kMaxUndecidedRetries;
  limits.momentum.max_iterations = KickOptions::kMaxMomentumIterations;
  std::string error;
  EXPECT_TRUE(limits.IsValid(&error)) << error;
}

// Without damping the energy never captures an orbit above the saddle's: the default
// criterion cannot decide and is refused; first passage is accepted.
TEST(KickProblem, ConservativeModelNeedsFirstPassage) {
  const GeneralSaddle c = testing::general_saddle("ball", {{"omega", "1"}}, "saddle");
  ASSERT_TRUE(c.system->is_conservative());
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(c.system, c.saddle, vec(-0.02, 0.0));
            }).find("the system is conservative"),
            std::string::npos);
  KickOptions first_passage;
  first_passage.escape.criterion = EscapeCriterion::kFirstPassage;
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0), first_passage);
  EXPECT_TRUE(problem.classify(vec(0.3, 0.0)).escaped());
  const EscapeResult back = problem.classify(vec(-0.3, 0.0));
  EXPECT_EQ(back.reason, EscapeReason::kReturned);
}

// In the rotating frame xi depends on the momentum: a kick along the momentum part of xi's
// functional moves the start past a narrow far section, which is named, not integrated.
TEST(KickProblem, NamesAKickThatStartsBeyondTheFarSection) {
  const GeneralSaddle c =
      testing::general_saddle("ball", {{"omega", "1"}, {"c_d", "0.1"}}, "saddle");
  KickOptions narrow;
  narrow.half_width = 0.001;
  const KickProblem problem(c.system, c.saddle, vec(-0.0005, 0.0), narrow);
  const Eigen::VectorXd along = NeckCoordinate(c.saddle).functional().tail<2>().normalized();
  EXPECT_NE(invalid_argument_message([&] {
              (void)problem.classify(1.0 * along);
            }).find("starts beyond the far section"),
            std::string::npos);
}

TEST(EscapeClassifier, RejectsAStartBeyondTheFarSection) {
  const GeneralSaddle c = testing::general_saddle("ball", testing::kDampedBall, "saddle");
  const KickProblem problem(c.system, c.saddle, vec(-0.02, 0.0));
  Eigen::VectorXd beyond = Eigen::VectorXd::Zero(4);
  beyond[0] = 0.05;
  EXPECT_NE(invalid_argument_message([&] {
              (void)problem.classifier().classify(beyond);
            }).find("starts beyond the far section"),
            std::string::npos);
}

// In 3 DOF (the spatial CR3BP, gyroscopic: p = v + Omega x q) the vectors have 3 entries and
// the states 6: the kick's momentum reproduces the velocity, the energetic bound is where the
// start's energy reaches the saddle's, and vectors of the 2-DOF size are named.
TEST(KickProblem, WorksIn3Dof) {
  const GeneralSaddle c =
      testing::general_saddle("cr3bp", {{"drag", "internal"}, {"c_h", "0.01"}}, "L1");
  const Eigen::VectorXd q0{{0.92, 0.0, 0.001}};
  const KickProblem problem(c.system, c.saddle, q0);
  EXPECT_EQ(problem.degrees_of_freedom(), 3);
  ASSERT_EQ(problem.rest_state().size(), 6);
  EXPECT_LT(c.system->hamiltonian_gradient(problem.rest_state()).tail(3).norm(), 1e-15);
  EXPECT_EQ(problem.target_side(), 1);  // q0 is on the Sun's side of L1
  const Eigen::VectorXd v{{0.02, 0.01, -0.005}};
  const Eigen::VectorXd z = problem.state(v);
  ASSERT_EQ(z.size(), 6);
  EXPECT_EQ(Eigen::VectorXd(z.head(3)), q0);
  EXPECT_LT((c.system->hamiltonian_gradient(z).tail(3) - v).norm(), 1e-14);
  const double bound = problem.energetic_bound(v);
  EXPECT_GT(bound, 0.0);
  EXPECT_NEAR(problem.energy(bound * v.normalized()), 0.0, 1e-12 * -problem.rest_energy());
  EXPECT_NE(invalid_argument_message([&] {
              (void)problem.state(vec(0.01, 0.0));
            }).find("the velocity has 2 entries, expected 3 (one per degree of freedom)"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] {
              (void)KickProblem(c.system, c.saddle, vec(0.92, 0.0));
            }).find("the configuration has 2 entries, expected 3"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] {
              (void)problem.classifier().classify(Eigen::VectorXd::Zero(4));
            }).find("the state has 4 entries, expected 6"),
            std::string::npos);
}

}  // namespace
}  // namespace escape
