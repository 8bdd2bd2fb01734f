// The N-DOF region of transition and velocity cone: in 2 DOF the ellipse and the strip of
// configuration_region.hpp; in 3 DOF (conservative: a cylinder, damped: an ellipsoid) the
// region agrees with the cone's own test of whether the boundary has momenta at a position,
// and the cone's outcomes agree with the classifier and with the exact linear flow.

#include "escape/core/configuration_region_n.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "escape/core/configuration_region.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/transition_boundary.hpp"
#include "mechanical_saddle.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(TransitRegionN, InTwoDofIsTheEllipseOrTheStrip) {
  for (const auto& [c_d, shape] : std::vector<std::pair<const char*, RegionShape>>{
           {"0.5", RegionShape::kEllipse}, {"0", RegionShape::kStrip}}) {
    const ModelEntry& entry = find_model("ball");
    const ParameterValues values = entry.resolve({{"c_d", c_d}});
    const auto system = entry.make_system(values);
    const Saddle saddle =
        analyze_saddle(*system, State(find_equilibrium(entry, values, "saddle").guess));
    const double h = 0.01;
    const ConfigurationRegion two =
        configuration_region(LinearTransitionBoundary(saddle.linearization, saddle.normal_form, h));
    ASSERT_EQ(two.shape, shape);
    const Linearization& lin = saddle.linearization;
    const TransitRegionN n =
        transit_region(lin.hessian, saddle_functionals(symplectic_normal_form(lin.M, lin.D)), h);
    EXPECT_LT((n.W - MatrixXd(two.W)).cwiseAbs().maxCoeff(), 1e-10 * two.W.cwiseAbs().maxCoeff());
    EXPECT_EQ(n.bounded(), shape == RegionShape::kEllipse);
    EXPECT_EQ(n.rank, shape == RegionShape::kEllipse ? 2 : 1);
  }
}

void check_region_and_cone(double c, unsigned seed) {
  const int n = 3;
  const testing::MechanicalSaddle s = testing::mechanical_saddle(n, c, seed);
  const SymplecticNormalForm nf = symplectic_normal_form(s.M, s.D);
  const SaddleFunctionals f = saddle_functionals(nf);
  const double h = 0.01;
  const TransitRegionN region = transit_region(s.hessian, f, h);
  EXPECT_EQ(region.rank, c == 0.0 ? n - 1 : n);
  const MatrixXd A = s.M + s.D;
  const double rate = nf.damped.damped ? nf.damped.beta1 : nf.lambda;
  const MatrixXd propagator = (A * (40.0 / rate)).exp();

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  const std::vector<VectorXd> directions = sphere_directions(n, 400);
  int inside = 0, outside = 0, flow_checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const VectorXd x = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double level = x.dot(region.W * x);
    if (std::abs(level - 1.0) < 1e-9) continue;
    const VelocityCone cone = velocity_cone(s.hessian, A, f, x, h);
    // The boundary has momenta at x (k1 = 0 meets the momentum ellipsoid) iff x is inside.
    const bool has_boundary = !cone.stable_boundary(8).empty();
    EXPECT_EQ(has_boundary, level < 1.0) << "level " << level;
    (level < 1.0 ? inside : outside) += 1;
    if (cone.empty()) continue;
    for (const VectorXd& y : directions) {
      VectorXd dz(2 * n);
      dz << x, cone.momentum(y);
      EXPECT_NEAR(0.5 * dz.dot(s.hessian * dz), h, 1e-12);
      const LinearOutcome outcome = cone.outcome(y);
      EXPECT_EQ(outcome, LinearClassifier(f, 0.0).classify(dz));
      // k1's sign is where the exact linear flow goes.
      if (outcome == LinearOutcome::kTransitRight || outcome == LinearOutcome::kTransitLeft) {
        const int side = (propagator * dz)[0] > 0.0 ? 1 : -1;
        EXPECT_EQ(side, outcome == LinearOutcome::kTransitRight ? 1 : -1);
        ++flow_checked;
      }
    }
    for (const VectorXd& y : cone.stable_boundary(16)) {
      EXPECT_NEAR(y.norm(), 1.0, 1e-12);
      EXPECT_NEAR(cone.unstable_normal.dot(y) + cone.unstable_offset, 0.0, 1e-12);
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
  EXPECT_GT(flow_checked, 1000);
}

TEST(TransitRegionN, AgreesWithTheVelocityConeAndTheLinearFlowInThreeDof) {
  check_region_and_cone(0.0, 5u);  // conservative: a cylinder over an ellipse
  check_region_and_cone(0.2, 6u);  // damped: an ellipsoid
}

TEST(TransitRegionN, RefusesBadInput) {
  const testing::MechanicalSaddle s = testing::mechanical_saddle(3, 0.2, 7u);
  const SaddleFunctionals f = saddle_functionals(symplectic_normal_form(s.M, s.D));
  EXPECT_THROW(transit_region(s.hessian, f, 0.0), std::invalid_argument);
  EXPECT_THROW(transit_region(MatrixXd::Zero(4, 4), f, 0.01), std::invalid_argument);
  MatrixXd not_convex = s.hessian;
  not_convex(5, 5) = -1.0;
  EXPECT_THROW(transit_region(not_convex, f, 0.01), std::invalid_argument);
  EXPECT_THROW(velocity_cone(s.hessian, s.M + s.D, f, VectorXd::Zero(2), 0.01),
               std::invalid_argument);
  EXPECT_THROW(LinearClassifier(f).classify(VectorXd::Zero(4)), std::invalid_argument);
  // A position where no momentum has energy h: an empty cone.
  const VelocityCone none = velocity_cone(s.hessian, s.M + s.D, f, Eigen::Vector3d(0, 5, 0), 0.01);
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(none.stable_boundary(8).empty());
}

}  // namespace
}  // namespace escape
