#include "escape/core/structural.hpp"

#include <gtest/gtest.h>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/models/linearized_model.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/core/types.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

using autodiff::Structural;

TEST(Structural, ConstantsFoldAndAZeroFactorAnnihilatesAnUnknown) {
  const Structural x = Structural::unknown();
  EXPECT_TRUE((Structural(2.0) * 3.0).is_constant());
  EXPECT_EQ((Structural(2.0) * 3.0).value(), 6.0);
  EXPECT_TRUE((Structural(0.0) * x).is_zero());
  EXPECT_TRUE((x * -0.0).is_zero());
  EXPECT_TRUE((0.0 / x).is_zero());
  EXPECT_FALSE((x + 0.0).is_constant());
  EXPECT_FALSE((x - x).is_constant()) << "no algebra on unknowns: x - x is not proven zero";
  EXPECT_FALSE(sqrt(x).is_constant());
  EXPECT_TRUE(cos(Structural(0.0)).is_constant());
  EXPECT_EQ(cos(Structural(0.0)).value(), 1.0);
  EXPECT_FALSE((x / 0.0).is_constant());
  EXPECT_THROW((void)(x < 1.0), autodiff::UndecidableComparison);
  EXPECT_TRUE(Structural(1.0) < 2.0);
}

// Q = -c p unless the state is far out: a force that branches on the state.
struct BranchingForce {
  double c = 0.0;
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    return 0.5 * p.dot(p) + 0.5 * q.dot(q);
  }
  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& q, const Vector2T<T>& p) const {
    if (q[0] > 1.0) return T(-1.0) * p;
    return T(-c) * p;
  }
};

// A force that is zero only where p = 0 (not identically).
struct QuadraticDrag {
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    return 0.5 * p.dot(p) + 0.5 * q.dot(q);
  }
  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& /*q*/, const Vector2T<T>& p) const {
    return Vector2T<T>(-p[0] * p[0], -p[1] * p[1]);
  }
};

struct NoForce {
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    return 0.5 * p.dot(p) + 0.5 * q.dot(q);
  }
};

TEST(Structural, ConservativeIsDerivedFromTheForce) {
  EXPECT_TRUE(force_vanishes(NoForce{}));
  EXPECT_TRUE(force_vanishes(BallOnSurface(testing::ball(1.0, 0.0))));
  EXPECT_FALSE(force_vanishes(BallOnSurface(testing::ball(1.0, 1e-300))));
  EXPECT_FALSE(force_vanishes(QuadraticDrag{}));
  // Undecidable (a branch on the state): counted as present, never dropped.
  EXPECT_FALSE(force_vanishes(BranchingForce{}));
  Pcr3bpParameters p;
  p.drag = Pcr3bpDrag::kInternal;
  EXPECT_TRUE(force_vanishes(Pcr3bp(p)));
  p.c_h = 0.05;
  EXPECT_FALSE(force_vanishes(Pcr3bp(p)));
  const TwoDofLinearization damped = testing::linearize_ball(testing::ball(1.0, 0.4));
  EXPECT_FALSE(force_vanishes(LinearizedModel(damped)));
  EXPECT_TRUE(force_vanishes(LinearizedModel(testing::linearize_ball(testing::ball(1.0, 0.0)))));
}

// The variational equations of a system whose force is present are exact: dQ/dz is never
// dropped, whatever the parameters look like.
TEST(Structural, TheForceJacobianIsKeptWhereverTheForceIsPresent) {
  const auto system = make_two_dof_system(QuadraticDrag{});
  EXPECT_FALSE(system->is_conservative());
  const State z(0.1, -0.2, 0.3, -0.4);
  Matrix4 expected = Matrix4::Zero();
  expected(2, 2) = -2.0 * z[2];
  expected(3, 3) = -2.0 * z[3];
  EXPECT_LT((system->force_jacobian(z) - expected).norm(), 1e-15);
  EXPECT_LT(
      (system->vector_field_with_jacobian(z).jacobian - system->vector_field_jacobian(z)).norm(),
      1e-14);
}

}  // namespace
}  // namespace escape
