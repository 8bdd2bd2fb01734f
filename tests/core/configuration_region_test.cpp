// Position-space geometry against the paper's closed forms: strips (3.1.2, 4.1.2), ellipse
// of transition (3.1.3), periodic-orbit projection (4.1.2), wedges of velocity, and the
// zero-velocity curve.

#include "escape/core/configuration_region.hpp"

#include <gtest/gtest.h>

#include <map>
#include <numbers>
#include <random>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/transition_boundary.hpp"
#include "mechanical_saddle.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

using testing::ball;

struct Ball {
  BallParameters p;
  TwoDofLinearization lin;
  SaddleNormalForm nf;
  double cx, cy;
  explicit Ball(const BallParameters& params)
      : p(params),
        lin(testing::linearize_ball(params)),
        nf(compute_normal_form(lin)),
        cx(-params.g * params.k1 / params.I),
        cy(-params.g * params.k2 / params.I) {}
};

TEST(ConfigurationRegion, StationaryStripAndWedgeMatchTheClosedForm) {
  const Ball b(ball(0.0, 0.0, 1.4));
  const double h = 0.014, hp = h / b.p.I;  // hp: the paper's re-scaled energy
  const LinearTransitionBoundary tube(b.lin, b.nf, h);
  const ConfigurationRegion strip = configuration_region(tube);
  ASSERT_EQ(strip.shape, RegionShape::kStrip);
  const double w = b.nf.omega_p,
               s2 = std::sqrt(w * ((b.cx - b.cy) * w * w + b.cx * b.cx - b.cx * b.cy));
  EXPECT_NEAR(strip.strip_half_width, (w * w + b.cx) / s2 * std::sqrt(2 * hp / w), 1e-12);
  EXPECT_NEAR(std::abs(strip.strip_direction[0]), 1.0, 1e-12);  // along x
  // On lines x = -+c away from the saddle, p1 keeps its sign and the wedge is bounded by
  // the two stable asymptotic orbits: pbar1 = -qbar1 sqrt(c_x), pbar2 = +-sqrt(2h + c_y qbar2^2).
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(-0.03, 0.005), Eigen::Vector2d(0.03, -0.01)}) {
    // Entering the neck: the transit towards the saddle. (The mirror wedge of orbits that
    // already crossed and are leaving is bounded by the unstable tube.)
    const LinearOutcome entering =
        x[0] < 0 ? LinearOutcome::kTransitRight : LinearOutcome::kTransitLeft;
    const VelocityWedges wedges = velocity_wedges(tube, x);
    const VelocityWedge* found = nullptr;
    for (const auto& candidate : wedges.wedges) {
      if (candidate.transit == entering) {
        EXPECT_EQ(found, nullptr);
        found = &candidate;
      } else {
        EXPECT_EQ(candidate.boundary_kinds[0], WedgeBoundary::kUnstable);
        EXPECT_EQ(candidate.boundary_kinds[1], WedgeBoundary::kUnstable);
      }
    }
    ASSERT_NE(found, nullptr) << x.transpose();
    const VelocityWedge& wedge = *found;
    for (int e = 0; e < 2; ++e) {
      EXPECT_EQ(wedge.boundary_kinds[e], WedgeBoundary::kStable);
      const Eigen::Vector2d& p = wedge.boundary_momenta[e];
      EXPECT_NEAR(p[0] / b.p.I, -x[0] * std::sqrt(b.cx), 1e-12);
      EXPECT_NEAR(std::abs(p[1] / b.p.I), std::sqrt(2 * hp + b.cy * x[1] * x[1]), 1e-12);
    }
  }
  EXPECT_TRUE(velocity_wedges(tube, Eigen::Vector2d(-0.03, 1.3 * strip.strip_half_width)).empty());
}

TEST(ConfigurationRegion, StationaryEllipseOfTransitionMatchesTheClosedForm) {
  const double inertia = 1.4, c_d = 0.6, h = 0.03, hp = h / inertia;
  const Ball b(ball(0.0, c_d, inertia));
  const LinearTransitionBoundary ellipsoid(b.lin, b.nf, h);
  const ConfigurationRegion region = configuration_region(ellipsoid);
  ASSERT_EQ(region.shape, RegionShape::kEllipse);
  const double c_h = c_d / inertia, l = b.nf.lambda, w = b.nf.omega_p;
  const double s1 = std::sqrt(2 * l * ((b.cx - b.cy) * l * l - b.cx * b.cy + b.cy * b.cy));
  const double s2 = std::sqrt(w * ((b.cx - b.cy) * w * w + b.cx * b.cx - b.cx * b.cy));
  const double k_p = c_h / (2 * l + std::sqrt(c_h * c_h + 4 * l * l));
  const double a_e = std::sqrt(hp * std::pow((k_p - 1) * (l * l - b.cy), 2) / (k_p * s1 * s1 * l));
  const double b_e = std::sqrt(2 * hp * std::pow(w * w + b.cx, 2) / (s2 * s2 * w));
  EXPECT_NEAR(region.W(0, 0), 1 / (a_e * a_e), 1e-10 / (a_e * a_e));
  EXPECT_NEAR(region.W(1, 1), 1 / (b_e * b_e), 1e-10 / (b_e * b_e));
  EXPECT_NEAR(region.W(0, 1), 0.0, 1e-10 / (a_e * b_e));
  // The ellipse lies in the conservative strip of the same energy and touches it at
  // qbar1 = 0 (b_e equals the strip's half-width).
  const Ball conservative(ball(0.0, 0.0, inertia));
  const ConfigurationRegion strip =
      configuration_region(LinearTransitionBoundary(conservative.lin, conservative.nf, h));
  EXPECT_NEAR(b_e, strip.strip_half_width, 1e-12);
}

// Eq. (R: strip1), (R: strip2) and the periodic-orbit ellipse of section 4.1.2.
TEST(ConfigurationRegion, RotatingStripsAndPeriodicOrbitMatchTheClosedForms) {
  for (double omega : {0.5, 1.0, 3.0}) {
    const Ball b(ball(omega, 0.0, 1.4));
    const double h = 0.02, hp = h / b.p.I;
    const double l = b.nf.lambda, wp = b.nf.omega_p, w2 = omega * omega;
    const double s2 = std::sqrt(wp * ((b.cx - b.cy + 4 * w2) * wp * wp + b.cx * b.cx - b.cx * b.cy -
                                      3 * b.cx * w2 - b.cy * w2 - 4 * w2 * w2));
    const double A = l * l - b.cy - w2;
    const double slope = 2 * l * omega / A;
    const double intercept = std::sqrt(std::pow(4 * l * wp * w2 / (s2 * A), 2) +
                                       std::pow((wp * wp + b.cx + w2) / s2, 2)) *
                             std::sqrt(2 * hp / wp);
    for (TubeBranch branch : {TubeBranch::kStable, TubeBranch::kUnstable}) {
      const ConfigurationRegion strip =
          configuration_region(LinearTransitionBoundary(b.lin, b.nf, h, branch));
      ASSERT_EQ(strip.shape, RegionShape::kStrip);
      const double expected_slope = branch == TubeBranch::kStable ? slope : -slope;
      EXPECT_NEAR(strip.strip_direction[1] / strip.strip_direction[0], expected_slope, 1e-10);
      // Half-width measured along qbar2 is the intercept of the bounding lines.
      EXPECT_NEAR(strip.strip_half_width / std::abs(strip.strip_normal[1]), intercept,
                  1e-10 * intercept);
    }
    const LinearTransitionBoundary tube(b.lin, b.nf, h);
    const double r = std::sqrt(2 * hp / wp);
    const double ax = 2 * omega * wp / s2 * r, ay = (wp * wp + b.cx + w2) / s2 * r;
    for (const auto& x : periodic_orbit_projection(tube, 32)) {
      EXPECT_NEAR(x[0] * x[0] / (ax * ax) + x[1] * x[1] / (ay * ay), 1.0, 1e-10);
    }
  }
}

// Every velocity strictly inside a wedge gives a transit, every one outside a non-transit,
// judged by the exact linear flow.
TEST(ConfigurationRegion, WedgesSeparateTransitFromNonTransit) {
  for (double omega : {0.0, 1.0}) {
    for (double c_d : {0.0, 0.5}) {
      const Ball b(ball(omega, c_d));
      const double h = 0.01;
      const LinearTransitionBoundary boundary(b.lin, b.nf, h);
      const TwoDofDampedSpectrum& s = b.nf.damped;
      const Matrix4 future = (b.lin.A * (30.0 / (s.beta1 + s.delta))).exp();
      const Matrix4 past = (b.lin.A * (-30.0 / (s.beta2 - s.delta))).exp();
      auto transits = [&](const State& dz) {
        const double before = (past * dz)[0], after = (future * dz)[0];
        return (before < 0) != (after < 0) && (before < 0) == (after > 0);
      };
      const ConfigurationRegion region = configuration_region(boundary);
      std::mt19937 rng(5);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      int wedges = 0;
      for (int trial = 0; trial < 200; ++trial) {
        const Eigen::Vector2d x(0.03 * u(rng), 0.03 * u(rng));
        VelocityWedges at;
        try {
          at = velocity_wedges(boundary, x);
        } catch (const std::invalid_argument&) {
          continue;  // energetically forbidden position
        }
        if (!region.contains(x)) {
          // Outside the strip / ellipse no wedge is bounded by two stable asymptotics.
          for (const auto& w : at.wedges) {
            EXPECT_FALSE(w.boundary_kinds[0] == WedgeBoundary::kStable &&
                         w.boundary_kinds[1] == WedgeBoundary::kStable);
          }
        }
        if (at.empty()) continue;
        ++wedges;
        for (int k = 0; k < 48; ++k) {
          const double phi = 2 * std::numbers::pi * (k + 0.5) / 48.0;
          const State dz = at.state_at(phi);
          EXPECT_NEAR(b.lin.quadratic_energy(dz), h, 1e-12);
          bool near_edge = false;
          for (const auto& w : at.wedges) {
            for (double edge : {w.arc_start, w.arc_start + w.arc_length}) {
              near_edge |= std::abs(std::remainder(phi - edge, 2 * std::numbers::pi)) < 1e-6;
            }
          }
          if (near_edge) continue;
          EXPECT_EQ(transits(dz), at.wedge_at(phi) != nullptr)
              << "omega " << omega << " c_d " << c_d << " x " << x.transpose() << " phi " << phi;
        }
      }
      EXPECT_GT(wedges, 20);
    }
  }
}

TEST(ConfigurationRegion, ZeroVelocityCurveBoundsTheMotion) {
  const Ball b(ball(1.0, 0.0));
  const double h = 0.01;
  const ZeroVelocityCurve zvc = zero_velocity_curve(b.lin, h);
  for (const auto& branch : zvc.branches(0.05, 11)) {
    for (const auto& x : branch) {
      EXPECT_NEAR(0.5 * x.dot(zvc.V * x), h, 1e-14);
      // On the curve the only momentum of energy h gives zero velocity.
      const Eigen::Matrix2d spp = b.lin.hessian.bottomRightCorner<2, 2>();
      const Eigen::Vector2d p = -spp.inverse() * b.lin.hessian.bottomLeftCorner<2, 2>() * x;
      State z;
      z << x, p;
      EXPECT_NEAR(b.lin.quadratic_energy(z), h, 1e-13);
      EXPECT_NEAR((b.lin.M * z).head<2>().norm(), 0.0, 1e-13);
    }
  }
}

// --- Any number N >= 2 of degrees of freedom.
// The N-DOF region of transition and velocity cone: in 2 DOF the ellipse and the strip of
// configuration_region.hpp; in 3 DOF (conservative: a cylinder, damped: an ellipsoid) the
// region agrees with the cone's own test of whether the boundary has momenta at a position,
// and the cone's outcomes agree with the classifier and with the exact linear flow.

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The ball's region at h = 0.01 both ways: the 2-DOF ellipse or strip (configuration_region)
// and the N-DOF region (transit_region).
struct BallRegions {
  ConfigurationRegion two;
  RegionOfTransition n;
};

BallRegions ball_regions(const char* c_d) {
  const ModelEntry& entry = find_model("ball");
  const ParameterValues values = entry.resolve({{"c_d", c_d}});
  const auto system = entry.make_two_dof_system(values);
  const TwoDofSaddle saddle =
      analyze_saddle(*system, State(find_equilibrium(entry, values, "saddle").guess));
  const double h = 0.01;
  const TwoDofLinearization& lin = saddle.linearization;
  return {configuration_region(LinearTransitionBoundary(lin, saddle.normal_form, h)),
          transit_region(lin.hessian, saddle_functionals(symplectic_normal_form(lin.M, lin.D)), h)};
}

TEST(RegionOfTransition, InTwoDofIsTheEllipseOrTheStrip) {
  for (const auto& [c_d, shape] : std::vector<std::pair<const char*, RegionShape>>{
           {"0.5", RegionShape::kEllipse}, {"0", RegionShape::kStrip}}) {
    const auto [two, n] = ball_regions(c_d);
    ASSERT_EQ(two.shape, shape);
    EXPECT_LT((n.W - MatrixXd(two.W)).cwiseAbs().maxCoeff(), 1e-10 * two.W.cwiseAbs().maxCoeff());
    EXPECT_EQ(n.bounded(), shape == RegionShape::kEllipse);
    EXPECT_EQ(n.rank, shape == RegionShape::kEllipse ? 2 : 1);
  }
}

// c_d = 1e6 (a saddle x node): the ellipsoid is flattened onto dx = -1e-6 dpx and its
// projection is an ellipse with semi-axes ~1e-2 and ~1e-7, whose shape's eigenvalues are
// 1e10 apart. The region is the ellipsoid's own projection in any N, so it stays bounded
// and agrees with the 2-DOF ellipse of transition.
TEST(RegionOfTransition, AVeryThinDampedRegionStaysTheEllipseOfTransition) {
  for (const char* c_d : {"0.5", "1e3", "1e6"}) {
    const auto [two, n] = ball_regions(c_d);
    ASSERT_EQ(two.shape, RegionShape::kEllipse) << c_d;
    ASSERT_TRUE(n.bounded()) << c_d;
    const Eigen::Vector2d axes = two.ellipse.semi_axes();
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(n.ellipsoid.semi_axes[k], axes[k], 1e-9 * axes[k]) << c_d << " axis " << k;
    }
    EXPECT_NEAR(n.ellipsoid.volume(), two.ellipse.area(), 1e-9 * two.ellipse.area()) << c_d;
    // The major axis is the 2-DOF one (up to its sign).
    const Eigen::Vector2d major(std::cos(two.ellipse.angle()), std::sin(two.ellipse.angle()));
    EXPECT_NEAR(std::abs(major.dot(n.ellipsoid.axes.col(0))), 1.0, 1e-9) << c_d;
    if (std::string(c_d) == "1e6") {
      EXPECT_LT(axes[1], 1e-6);
      EXPECT_GT(axes[0], 1e-2);
    }
  }
}

void check_region_and_cone(double c, unsigned seed) {
  const int n = 3;
  const testing::MechanicalSaddle s = testing::mechanical_saddle(n, c, seed);
  const SymplecticNormalForm nf = symplectic_normal_form(s.M, s.D);
  const SaddleFunctionals f = saddle_functionals(nf);
  const double h = 0.01;
  const RegionOfTransition region = transit_region(s.hessian, f, h);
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

TEST(RegionOfTransition, AgreesWithTheVelocityConeAndTheLinearFlowInThreeDof) {
  check_region_and_cone(0.0, 5u);  // conservative: a cylinder over an ellipse
  check_region_and_cone(0.2, 6u);  // damped: an ellipsoid
}

TEST(RegionOfTransition, RefusesBadInput) {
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
