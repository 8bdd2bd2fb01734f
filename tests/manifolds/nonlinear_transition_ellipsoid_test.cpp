#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>
#include <numbers>

#include "escape/core/format.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/neck_coordinate.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

constexpr double kH = 0.01;

// On the linearization run as a nonlinear model, W^s ∩ {E = h} is the linear ellipsoid
// E^s ∩ {H2 = h} and its trace the linear one. (The backward flight from exp(A tau) q
// returns onto q only up to the growth of the start's round-off in the fast stable
// direction, ~exp((beta2 - delta) tau) * 1e-12: a slide along the ellipsoid.)
TEST(NonlinearTransitionEllipsoid, ReproducesTheLinearEllipsoidOnTheLinearizedModel) {
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, true);
  const NonlinearTransitionEllipsoid ellipsoid(*c.system, c.saddle, kH);
  const EllipsoidSurface surface = ellipsoid.surface(5, 6);
  ASSERT_EQ(surface.summary.points_ok, 30) << surface.summary.BriefReport();
  const State& n = c.saddle.normal_form.damped.unstable_left;
  double slide = 0.0;
  for (const EllipsoidPoint& p : surface.points) {
    const State dz = p.state - c.saddle.state();
    EXPECT_NEAR(c.saddle.linearization.quadratic_energy(dz), kH, 1e-14);
    EXPECT_LT(std::abs(n.dot(dz)), 1e-10 * dz.norm()) << p.polar << " " << p.azimuth;
    slide = std::max(slide, (p.state - p.linear).norm() / dz.norm());
  }
  EXPECT_LT(slide, 1e-2);
  RecordProperty("max_relative_slide_along_the_ellipsoid", format_number(slide));
  std::cout << "linearized ball: points slide along the ellipsoid by up to " << slide
            << " (relative)\n";
  const SectionTrace linear = c.linear_trace();
  const TransitBoundary trace = ellipsoid.trace(c.plane, 16);
  ASSERT_TRUE(trace.closed()) << trace.message;
  for (const auto& p : normalize(trace.curve(), linear.ellipse)) EXPECT_NEAR(p.norm(), 1.0, 1e-10);
  EXPECT_EQ(trace.ellipsoid->summary.toward_saddle_fraction, 1.0);
  // The same through the transit problem, on the rays of its reference (the linear trace).
  const TransitBoundary boundary = nonlinear_ellipsoid_boundary(c.problem(), 16);
  ASSERT_TRUE(boundary.closed()) << boundary.message;
  EXPECT_EQ(boundary.method, BoundaryMethod::kEllipsoid);
  for (const BoundaryPoint& p : boundary.points) EXPECT_NEAR(p.radius, 1.0, 1e-10);
}

// Every point of the nonlinear ball's surface has E = h and lies on W^s: forward in time
// it returns to its start point near the saddle (distance shrinking, unstable component
// staying at round-off), and the orbits pushed off it by +-1e-7 of its distance along the
// unstable eigenvector leave the neck on opposite sides (W^s separates them), while a push
// of 1e-5 sends the forward orbit away from the saddle.
TEST(NonlinearTransitionEllipsoid, SurfacePointsHaveEnergyHAndLieOnTheStableManifold) {
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, false);
  const NonlinearTransitionEllipsoid ellipsoid(*c.system, c.saddle, kH);
  const EllipsoidSurface surface = ellipsoid.surface(5, 6);
  ASSERT_EQ(surface.summary.points_ok, 30) << surface.summary.BriefReport();
  const State& eq = c.saddle.state();
  const DampedSpectrum& damped = c.saddle.normal_form.damped;
  const State u1 = damped.basis.col(0).normalized();
  const State& n = damped.unstable_left;
  double max_xi = 0.0;
  const NeckCoordinate xi(c.saddle);
  for (const EllipsoidPoint& p : surface.points) max_xi = std::max(max_xi, std::abs(xi(p.state)));
  const NeckClassifier neck(*c.system, c.saddle, testing::neck_options(5.0 * max_xi));
  double worst_return = 0.0;
  for (const EllipsoidPoint& p : surface.points) {
    EXPECT_LE(std::abs(ellipsoid.energy_of(p.state) - kH), 1e-10) << p.polar << " " << p.azimuth;
    const double size = (p.state - eq).norm();
    // Forward over the flight time.
    const FlowResult f = integrate(*c.system, p.state, 0.0, p.flight_time);
    ASSERT_TRUE(f.ok()) << f.message;
    const State end = f.z_final - eq;
    EXPECT_LT(end.norm(), 0.7 * size);
    EXPECT_LT(std::abs(n.dot(end)), 1e-5 * size);
    worst_return = std::max(worst_return, (f.z_final - p.start).norm() / size);
    const FlowResult g = integrate(*c.system, p.state + 1e-5 * size * u1, 0.0, p.flight_time);
    ASSERT_TRUE(g.ok()) << g.message;
    EXPECT_GT(std::abs(n.dot(g.z_final - eq)), 1e-3 * size);
    // Either side of W^s.
    const NeckResult plus = neck.classify(p.state + 1e-7 * size * u1);
    const NeckResult minus = neck.classify(p.state - 1e-7 * size * u1);
    ASSERT_NE(plus.outcome, NeckOutcome::kUndecided) << plus.message;
    ASSERT_NE(minus.outcome, NeckOutcome::kUndecided) << minus.message;
    EXPECT_EQ(plus.exit_side, 1) << p.polar << " " << p.azimuth;
    EXPECT_EQ(minus.exit_side, -1) << p.polar << " " << p.azimuth;
  }
  RecordProperty("max_relative_return_distance", format_number(worst_return));
  std::cout << surface.summary.BriefReport() << "; forward return to the start within "
            << worst_return << " (relative)\n";
}

// The trace is the boundary of transit orbits that bisection finds by classifying orbits:
// along the ray from the linear trace's centre through each trace point, the orbit of
// energy h on the section just inside (1e-9 of the trace's size) transits and the one just
// outside does not: the criterion by which bisection_boundary locates it.
TEST(NonlinearTransitionEllipsoid, TraceIsTheBisectionBoundary) {
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, false);
  const NonlinearTransitionEllipsoid ellipsoid(*c.system, c.saddle, kH);
  const TransitBoundary trace = ellipsoid.trace(c.plane, 24);
  ASSERT_TRUE(trace.closed()) << trace.message;
  EXPECT_EQ(trace.ellipsoid->summary.toward_saddle_fraction, 1.0);
  for (const EllipsoidMeridian& p : trace.ellipsoid->meridians) {
    EXPECT_LE(std::abs(p.energy_residual), 1e-10);
    EXPECT_LE(std::abs(p.section_residual), 1e-15);
  }
  const SectionTrace linear = c.linear_trace();
  const EnergySection section(*c.system, c.saddle, c.plane, kH, EnergyMode::kFull);
  const NeckClassifier neck(*c.system, c.saddle, testing::neck_options(0.2));
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(linear.ellipse.shape);
  const Eigen::Vector2d& centre = linear.ellipse.center;
  constexpr double kDelta = 1e-9;
  for (const BoundaryPoint& p : trace.points) {
    const Eigen::Vector2d w =
        eig.operatorSqrt() * (Eigen::Vector2d(p.point[0], p.point[1]) - centre);
    auto at = [&](double factor) {
      const Eigen::Vector2d uv = centre + eig.operatorInverseSqrt() * (factor * w);
      const auto z = section.state(uv[0], uv[1]);
      return z ? neck.classify(*z).outcome : NeckOutcome::kNonTransit;
    };
    EXPECT_EQ(at(1.0 - kDelta / w.norm()), NeckOutcome::kTransitRight) << p.angle;
    EXPECT_EQ(at(1.0 + kDelta / w.norm()), NeckOutcome::kNonTransit) << p.angle;
  }
  // The nonlinear boundary is a different curve from the linear trace at this energy.
  double off_linear = 0.0;
  for (const auto& w : normalize(trace.curve(), linear.ellipse)) {
    off_linear = std::max(off_linear, std::abs(w.norm() - 1.0));
  }
  EXPECT_GT(off_linear, 1e-3);
  std::cout << trace.message << "; largest radial offset from the linear trace " << off_linear
            << "\n";
}

// The section {x = c} is cut exactly when c lies beyond the surface's reach in x.
TEST(NonlinearTransitionEllipsoid, ReachDecidesWhetherTheSectionIsCut) {
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, false);
  const NonlinearTransitionEllipsoid ellipsoid(*c.system, c.saddle, kH);
  const EllipsoidReach reach = ellipsoid.reach(0, -1);
  ASSERT_TRUE(reach.converged) << reach.failure;
  EXPECT_LE(std::abs(ellipsoid.energy_of(reach.state) - kH), 1e-10);
  EXPECT_LT(reach.value, 0.0);
  EXPECT_NEAR(reach.value, reach.state[0] - c.saddle.state()[0], 1e-15);
  const std::vector<std::string> names = {"x", "y", "px", "py"};
  const TransitBoundary inside = ellipsoid.trace(make_section(0, 0.999 * reach.value, names), 8);
  EXPECT_TRUE(inside.closed()) << inside.message;
  const TransitBoundary beyond = ellipsoid.trace(make_section(0, 1.001 * reach.value, names), 8);
  EXPECT_EQ(beyond.stop, BoundaryStop::kEmpty) << beyond.message;
  std::cout << "reach in x: " << reach.value << " (linear " << reach.linear_value << "), "
            << reach.iterations << " Newton steps, " << reach.integrations << " flights\n";
}

// Radii on equally spaced rays, interpolated: exact for a trigonometric polynomial curve.
TEST(RadialDeviation, MeasuresAlongTheRayBetweenTheRays) {
  Ellipse2 reference;  // unit circle at the origin: normalized = (u, v)
  std::vector<double> radii;
  for (int k = 0; k < 16; ++k)
    radii.push_back(1.0 + 0.1 * std::cos(2.0 * std::numbers::pi * k / 16));
  const double t = 0.3;  // between rays
  const Eigen::Vector2d on(std::cos(t) * (1.0 + 0.1 * std::cos(t)),
                           std::sin(t) * (1.0 + 0.1 * std::cos(t)));
  EXPECT_LT(radial_deviation({on}, radii, reference), 1e-14);
  EXPECT_NEAR(radial_deviation({1.01 * on}, radii, reference), 0.01 * on.norm(), 1e-14);
  EXPECT_THROW(radial_deviation({on}, {1.0, 1.0}, reference), std::invalid_argument);
}

TEST(NonlinearTransitionEllipsoid, RejectsBadInput) {
  const testing::SaddleCase conservative(testing::ball(1.0, 0.0), kH, -0.02, false);
  EXPECT_THROW(NonlinearTransitionEllipsoid(*conservative.system, conservative.saddle, kH),
               std::invalid_argument);
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, false);
  EXPECT_THROW(NonlinearTransitionEllipsoid(*c.system, c.saddle, 0.0), std::invalid_argument);
  NonlinearEllipsoidOptions options;
  options.threads = -1;
  EXPECT_THROW(NonlinearTransitionEllipsoid(*c.system, c.saddle, kH, options),
               std::invalid_argument);
  const NonlinearTransitionEllipsoid ellipsoid(*c.system, c.saddle, kH);
  EXPECT_THROW(ellipsoid.surface(2, 8), std::invalid_argument);
  EXPECT_THROW(ellipsoid.trace(c.plane, 2), std::invalid_argument);
  EXPECT_THROW(ellipsoid.reach(0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace escape
