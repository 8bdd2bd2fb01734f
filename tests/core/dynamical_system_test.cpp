#include "escape/core/dynamical_system.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "escape/core/model_system.hpp"
#include "escape/core/models/arch.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/models/linearized_model.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/core/models/ship.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

struct Case {
  std::string name;
  std::shared_ptr<const TwoDofSystem> system;
  State center;  // states center + scale .* (pattern) are checked
  State scale;
};

Pcr3bpParameters pcr3bp(Pcr3bpDrag drag, double c_h) {
  Pcr3bpParameters p;
  p.drag = drag;
  p.c_h = c_h;
  return p;
}

std::vector<Case> cases() {
  std::vector<Case> list;
  const State ball_scale(0.05, 0.05, 0.3, 0.3);
  list.push_back({"ball rotating, internal damping",
                  make_two_dof_system(BallOnSurface(testing::ball(1.0, 0.4))), State::Zero(),
                  ball_scale});
  list.push_back(
      {"ball rotating, external damping",
       make_two_dof_system(BallOnSurface(testing::ball(0.7, 0.3, 1.0, BallDamping::kExternal))),
       State::Zero(), ball_scale});
  list.push_back({"ball conservative", make_two_dof_system(BallOnSurface(testing::ball(0.0, 0.0))),
                  State::Zero(), ball_scale});
  list.push_back(
      {"ball linearized",
       make_two_dof_system(LinearizedModel(testing::linearize_ball(testing::ball(1.0, 0.4)))),
       State::Zero(), ball_scale});
  ShipParameters ship;
  ship.c_1 = 0.2;
  ship.c_2 = 0.3;
  list.push_back({"ship damped", make_two_dof_system(ShipRollPitch(ship)),
                  State(1.0, 0.5, 0.0, 0.0), State(0.3, 0.2, 0.3, 0.3)});
  ArchParameters arch;
  arch.gamma_1 = 2e-4;
  arch.c_d = 0.05;
  list.push_back({"arch damped, imperfect", make_two_dof_system(ShallowArch(arch)), State::Zero(),
                  State(2e-3, 1e-3, 0.01, 0.01)});
  const State l1 = Pcr3bp::lagrange_point(kSunJupiterMu, 1);
  const State pcr3bp_scale(0.02, 0.02, 0.02, 0.02);
  list.push_back(
      {"pcr3bp", make_two_dof_system(Pcr3bp(pcr3bp(Pcr3bpDrag::kNone, 0.0))), l1, pcr3bp_scale});
  list.push_back({"pcr3bp internal drag",
                  make_two_dof_system(Pcr3bp(pcr3bp(Pcr3bpDrag::kInternal, 0.05))), l1,
                  pcr3bp_scale});
  list.push_back({"pcr3bp external drag",
                  make_two_dof_system(Pcr3bp(pcr3bp(Pcr3bpDrag::kExternal, 0.05))), l1,
                  pcr3bp_scale});
  return list;
}

TEST(TwoDofSystem, VectorFieldWithJacobianAgreesWithTheSeparateEvaluations) {
  const std::vector<State> pattern = {State::Zero(), State(0.3, -0.7, 0.5, 0.2),
                                      State(-1.0, 0.4, -0.6, 0.9), State(0.8, 0.9, -1.0, -0.4)};
  for (const Case& c : cases()) {
    const testing::NestedDualSystem reference(*c.system);
    for (const State& u : pattern) {
      const State z = c.center + c.scale.cwiseProduct(u);
      const TwoDofFieldAndJacobian fj = c.system->vector_field_with_jacobian(z);
      const State f = c.system->vector_field(z);
      const Matrix4 jac = c.system->vector_field_jacobian(z);
      for (int i = 0; i < kStateDimension; ++i) EXPECT_EQ(fj.f[i], f[i]) << c.name << " " << i;
      EXPECT_LE(testing::max_abs(fj.jacobian - jac), 1e-13 * testing::max_abs(jac))
          << c.name << "\n"
          << fj.jacobian << "\n\n"
          << jac;
      // The default of TwoDofSystem is exactly the separate evaluations.
      const TwoDofFieldAndJacobian separate = reference.vector_field_with_jacobian(z);
      EXPECT_EQ(separate.f, f) << c.name;
      EXPECT_EQ(separate.jacobian, jac) << c.name;
    }
  }
}

// The 2-DOF energy rate (fixed-size, no allocation) is the N-DOF interface's default
// evaluation, dH/dp . Q from the gradient and the force, bit for bit; it vanishes without
// damping, and a state of the wrong size is refused.
TEST(TwoDofSystem, EnergyRateIsTheGradientDottedWithTheForce) {
  const std::vector<State> pattern = {State(0.3, -0.7, 0.5, 0.2), State(-1.0, 0.4, -0.6, 0.9)};
  for (const Case& c : cases()) {
    const DynamicalSystem& n = *c.system;
    for (const State& u : pattern) {
      const Eigen::VectorXd z = c.center + c.scale.cwiseProduct(u);
      const EnergyRate r = n.energy_rate(z);
      const Eigen::VectorXd gradient = n.hamiltonian_gradient(z);
      const Eigen::VectorXd velocity = gradient.tail(2);
      const Eigen::VectorXd force = n.generalized_force(z);
      EXPECT_EQ(r.rate, velocity.dot(force)) << c.name;
      EXPECT_EQ(r.velocity_norm, velocity.norm()) << c.name;
      EXPECT_EQ(r.force_norm, force.norm()) << c.name;
      if (c.system->is_conservative()) {
        EXPECT_EQ(r.rate, 0.0) << c.name;
      }
    }
  }
  EXPECT_THROW(cases().front().system->energy_rate(Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

TEST(TwoDofSystem, VectorFieldWithJacobianReportsACollisionLikeTheVectorField) {
  const auto system = make_two_dof_system(Pcr3bp(pcr3bp(Pcr3bpDrag::kNone, 0.0)));
  const State at_jupiter(1.0 - kSunJupiterMu, 0.0, 0.0, 1.0 - kSunJupiterMu);
  EXPECT_THROW(system->vector_field(at_jupiter), CollisionError);
  EXPECT_THROW(system->vector_field_with_jacobian(at_jupiter), CollisionError);
}

}  // namespace
}  // namespace escape
