// The N-DOF critical sphere and critical surface: in 2 DOF the critical circle and side of
// LinearTransitionBoundary; in 3 and 4 DOF the sphere's states have no saddle component,
// energy h, and the exact linear flow keeps them (bounded without damping, decaying with).

#include "escape/core/critical_sphere.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/transition_boundary.hpp"
#include "mechanical_saddle.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(CriticalSphere, InTwoDofIsTheCriticalCircleAndSide) {
  for (const char* c_d : {"0", "0.5"}) {
    const ModelEntry& entry = find_model("ball");
    const ParameterValues values = entry.resolve({{"omega", "1"}, {"c_d", c_d}});
    const auto system = entry.make_two_dof_system(values);
    const TwoDofSaddle saddle =
        analyze_saddle(*system, State(find_equilibrium(entry, values, "saddle").guess));
    const double h = 0.01;
    const LinearTransitionBoundary boundary(saddle.linearization, saddle.normal_form, h);
    const TwoDofLinearization& lin = saddle.linearization;
    const SymplecticNormalForm nf = symplectic_normal_form(lin.M, lin.D);
    const SaddleFunctionals f = saddle_functionals(nf);
    const std::vector<VectorXd> ours = critical_sphere(lin.hessian, f, h, 64);
    ASSERT_EQ(ours.size(), 64u);
    for (const VectorXd& dz : ours) {
      EXPECT_NEAR(0.5 * dz.dot(lin.hessian * dz), h, 1e-14);
      EXPECT_LT(std::abs(f.unstable.dot(dz)), 1e-13);
      EXPECT_LT(std::abs(f.stable.dot(dz)), 1e-13);
    }
    // The 2-DOF circle satisfies the same constraints: the same closed curve.
    for (const State& z : boundary.critical_circle(32)) {
      const VectorXd dz = z;
      EXPECT_NEAR(0.5 * dz.dot(lin.hessian * dz), h, 1e-13);
      EXPECT_LT(std::abs(f.unstable.dot(dz)), 1e-12);
      EXPECT_LT(std::abs(f.stable.dot(dz)), 1e-12);
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    for (int k = 0; k < 20; ++k) {
      const State dz(u(rng), u(rng), u(rng), u(rng));
      EXPECT_NEAR(critical_side(nf, VectorXd(dz)), boundary.critical_side(dz), 1e-12);
    }
  }
}

TEST(CriticalSphere, TheLinearFlowKeepsItsStatesNearTheSaddle) {
  for (const auto& [n, c] : {std::pair{3, 0.0}, std::pair{3, 0.2}, std::pair{4, 0.15}}) {
    const testing::MechanicalSaddle s = testing::mechanical_saddle(n, c, 11u);
    const SymplecticNormalForm nf = symplectic_normal_form(s.M, s.D);
    const SaddleFunctionals f = saddle_functionals(nf);
    const double h = 0.01;
    const double rate = nf.damped.damped ? nf.damped.beta1 : nf.lambda;
    const MatrixXd propagator = (MatrixXd(s.M + s.D) * (20.0 / rate)).exp();
    for (const VectorXd& dz : critical_sphere(s.hessian, f, h, 200)) {
      EXPECT_NEAR(0.5 * dz.dot(s.hessian * dz), h, 1e-14);
      const double ratio = (propagator * dz).norm() / dz.norm();
      // Without a saddle component nothing grows like exp(20): bounded without damping,
      // decaying with it.
      if (c == 0.0) {
        EXPECT_LT(ratio, 10.0);
      } else {
        EXPECT_LT(ratio, 1.0);
      }
    }
  }
}

TEST(CriticalSphere, RefusesBadInput) {
  const testing::MechanicalSaddle s = testing::mechanical_saddle(3, 0.2, 12u);
  const SymplecticNormalForm nf = symplectic_normal_form(s.M, s.D);
  const SaddleFunctionals f = saddle_functionals(nf);
  EXPECT_THROW(critical_sphere(s.hessian, f, 0.0, 8), std::invalid_argument);
  EXPECT_THROW(critical_sphere(s.hessian, f, 0.01, 0), std::invalid_argument);
  EXPECT_THROW(critical_sphere(MatrixXd::Zero(4, 4), f, 0.01, 8), std::invalid_argument);
  EXPECT_THROW(critical_side(nf, VectorXd::Zero(4)), std::invalid_argument);
}

}  // namespace
}  // namespace escape
