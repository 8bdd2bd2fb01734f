#include "escape/core/linearization.hpp"

#include <gtest/gtest.h>

#include "escape/core/model_system.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

// Appendix A.3: the linearization of the ball on a rotating surface with internal
// damping, in canonical coordinates (x, y, px, py).
TEST(TwoDofLinearization, MatchesTheAppendixMatricesForTheRotatingBall) {
  const double omega = 1.3, c_d = 0.4, I = 1.4;
  const BallParameters p = testing::ball(omega, c_d, I);
  const TwoDofLinearization lin = testing::linearize_ball(p);
  Matrix4 M, D;
  M << 0, omega, 1 / I, 0, -omega, 0, 0, 1 / I, -p.g * p.k1, 0, 0, omega, 0, -p.g * p.k2, -omega, 0;
  D << 0, 0, 0, 0, 0, 0, 0, 0, 0, -omega, -1 / I, 0, omega, 0, 0, -1 / I;
  D *= c_d;
  EXPECT_LT(testing::max_abs(lin.M - M), 1e-13);
  EXPECT_LT(testing::max_abs(lin.D - D), 1e-14);
  EXPECT_LT(testing::max_abs(lin.A - (M + D)), 1e-13);
  EXPECT_LT(lin.hamiltonian_defect, 1e-13);
}

TEST(TwoDofLinearization, ExternalDampingActsOnTheInertialVelocity) {
  // Q_ext = -c_d p / I exactly, so D has no position columns.
  const TwoDofLinearization lin =
      testing::linearize_ball(testing::ball(2.0, 0.5, 1.0, BallDamping::kExternal));
  Matrix4 D = Matrix4::Zero();
  D(2, 2) = D(3, 3) = -0.5;
  EXPECT_LT(testing::max_abs(lin.D - D), 1e-14);
}

TEST(TwoDofLinearization, QuadraticEnergyIsHalfTheHessianForm) {
  const TwoDofLinearization lin = testing::linearize_ball(testing::ball(0.0, 0.0, 1.0));
  const State dz(0.01, 0.02, 0.03, 0.04);
  const double expected =
      0.5 * (0.03 * 0.03 + 0.04 * 0.04) + 0.5 * 9.81 * (-5.91 * 0.01 * 0.01 + 3.94 * 0.02 * 0.02);
  EXPECT_NEAR(lin.quadratic_energy(dz), expected, 1e-15);
}

TEST(TwoDofLinearization, RejectsNonFiniteStates) {
  const auto system = make_two_dof_system(BallOnSurface());
  EXPECT_THROW(linearize(*system, State::Constant(std::nan(""))), std::invalid_argument);
}

}  // namespace
}  // namespace escape
