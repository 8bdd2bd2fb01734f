// The linear transition tube and ellipsoid against the paper's closed forms (sections
// 3.1.3, 3.1.4, 4.1.3) and against their defining properties.

#include "escape/core/transition_boundary.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

#include "escape/core/linear_geometry_inputs.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

using testing::ball;

const std::vector<std::string> kNames = {"x", "y", "px", "py"};

struct Ball {
  BallParameters p;
  TwoDofLinearization lin;
  SaddleNormalForm nf;
  explicit Ball(const BallParameters& params)
      : p(params), lin(testing::linearize_ball(params)), nf(compute_normal_form(lin)) {}
};

TEST(TransitionBoundary, SurfacesLieOnTheEnergyAndAreAsymptotic) {
  for (double c_d : {0.0, 0.4}) {
    for (double omega : {0.0, 1.0}) {
      const Ball b(ball(omega, c_d));
      const double h = 0.02;
      const LinearTransitionBoundary boundary(b.lin, b.nf, h);
      EXPECT_EQ(boundary.kind(), c_d == 0 ? BoundaryKind::kTube : BoundaryKind::kEllipsoid);
      for (double s : {0.1, 0.9, 2.0}) {
        for (double t : {0.0, 1.0, 4.0}) {
          const State dz = boundary.surface_point(s, t);
          // Round-off relative to the size of the terms of H2 = dz^T S dz / 2.
          const double size = dz.squaredNorm() * b.lin.hessian.norm();
          EXPECT_NEAR(boundary.quadratic_energy(dz), h, 1e-14 * (h + size));
          EXPECT_NEAR(boundary.functional().dot(dz), 0.0, 1e-14 * (1 + dz.norm()));
          EXPECT_EQ(boundary.classifier().classify(dz), LinearOutcome::kAsymptotic);
        }
      }
    }
  }
}

// Eq. (B: transition ellipsoid) and (B: axis of ellipse), in re-scaled variables.
TEST(TransitionBoundary, StationaryEllipsoidMatchesTheClosedForm) {
  const double inertia = 1.4, c_d = 0.6, h = 0.03;
  const Ball b(ball(0.0, c_d, inertia));
  const LinearTransitionBoundary boundary(b.lin, b.nf, h);
  const double cx = -b.p.g * b.p.k1 / inertia, cy = -b.p.g * b.p.k2 / inertia;
  const double c_h = c_d / inertia, l = b.nf.lambda, w = b.nf.omega_p;
  const double hp = h / inertia;  // the paper's re-scaled energy
  const double s1 = std::sqrt(2 * l * ((cx - cy) * l * l - cx * cy + cy * cy));
  const double s2 = std::sqrt(w * ((cx - cy) * w * w + cx * cx - cx * cy));
  const double k_p = c_h / (2 * l + std::sqrt(c_h * c_h + 4 * l * l));
  const double a_e = std::sqrt(hp * std::pow((k_p - 1) * (l * l - cy), 2) / (k_p * s1 * s1 * l));
  const double b_e = std::sqrt(2 * hp * std::pow(w * w + cx, 2) / (s2 * s2 * w));
  const double c_e = std::sqrt(2 * hp * w * std::pow(w * w + cx, 2) / (s2 * s2));
  for (double polar : {0.2, 1.0, 2.5}) {
    for (double azimuth : {0.0, 1.3, 3.0, 5.5}) {
      const State dz = boundary.surface_point(polar, azimuth);
      const double q1 = dz[0], q2 = dz[1], p1 = dz[2] / inertia, p2 = dz[3] / inertia;
      EXPECT_NEAR(q1 * q1 / (a_e * a_e) + q2 * q2 / (b_e * b_e) + p2 * p2 / (c_e * c_e), 1.0,
                  1e-10);
      EXPECT_NEAR(p1, (k_p + 1) / (k_p - 1) * l * q1, 1e-10 * std::abs(l * q1) + 1e-15);
    }
  }
}

TEST(TransitionBoundary, TraceIsAClosedEllipseOfBoundaryStates) {
  const Ball b(ball(1.0, 0.5));
  const double h = 0.01;
  const LinearTransitionBoundary boundary(b.lin, b.nf, h);
  const SectionPlane section = make_section(0, -0.02, kNames);
  const TwoDofSectionTrace trace = boundary.trace(section, 64);
  ASSERT_FALSE(trace.empty);
  EXPECT_EQ(trace.points.size(), 64u);
  EXPECT_DOUBLE_EQ(trace.toward_saddle_fraction, 1.0);
  for (std::size_t k = 0; k < trace.states.size(); ++k) {
    const State& dz = trace.states[k];
    EXPECT_NEAR(dz[0], -0.02, 1e-15);
    EXPECT_NEAR(boundary.quadratic_energy(dz), h, 1e-13);
    EXPECT_NEAR(boundary.functional().dot(dz), 0.0, 1e-13);
    EXPECT_NEAR(dz[1], trace.points[k][0], 1e-15);
    EXPECT_NEAR(dz[3], trace.points[k][1], 1e-15);
    // Closing the energy from the trace's (u, v) recovers the trace state.
    const auto closed = close_linear_energy(b.lin, section, dz[1], dz[3], h);
    ASSERT_TRUE(closed.has_value());
    EXPECT_NEAR((*closed - dz).norm(), 0.0, 1e-12);
  }
  // Its centre is a right-going transit; far outside is not.
  const auto centre =
      close_linear_energy(b.lin, section, trace.ellipse.center[0], trace.ellipse.center[1], h);
  ASSERT_TRUE(centre.has_value());
  EXPECT_EQ(boundary.classifier().classify(*centre), LinearOutcome::kTransitRight);
  const Eigen::Vector2d outside = trace.ellipse.point(0.3) * 1.2 - 0.2 * trace.ellipse.center;
  const auto out = close_linear_energy(b.lin, section, outside[0], outside[1], h);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(boundary.classifier().classify(*out), LinearOutcome::kNonTransit);
}

TEST(TransitionBoundary, RotatingTraceShrinksWithDampingAndStaysInsideTheTube) {
  const double h = 0.01;
  const SectionPlane section = make_section(0, -0.02, kNames);
  const Ball conservative(ball(1.0, 0.0));
  const TwoDofSectionTrace tube =
      LinearTransitionBoundary(conservative.lin, conservative.nf, h).trace(section);
  ASSERT_FALSE(tube.empty);
  double previous_area = tube.ellipse.area();
  for (double c_d : {0.05, 0.2, 0.5, 1.0, 2.0, 4.0}) {
    const Ball damped(ball(1.0, c_d));
    const TwoDofSectionTrace trace =
        LinearTransitionBoundary(damped.lin, damped.nf, h).trace(section);
    ASSERT_FALSE(trace.empty) << c_d;
    EXPECT_LT(trace.ellipse.area(), previous_area) << c_d;
    EXPECT_TRUE(trace.ellipse.inside(tube.ellipse)) << c_d;
    previous_area = trace.ellipse.area();
  }
}

// Near the gyroscopic-stabilization limit (omega -> 5.25 for I = 7/5) the damped trace
// shifts as well as shrinks: it leaves the conservative tube's trace, and this section is
// no longer crossed towards the saddle all along the trace (docs/linear-geometry.md).
TEST(TransitionBoundary, NearTheGyroscopicLimitTheTraceShiftsOutOfTheTube) {
  const double h = 0.01;
  const SectionPlane section = make_section(0, -0.02, kNames);
  const Ball conservative(ball(5.0, 0.0));
  const TwoDofSectionTrace tube =
      LinearTransitionBoundary(conservative.lin, conservative.nf, h).trace(section);
  const Ball damped(ball(5.0, 0.5));
  const TwoDofSectionTrace trace =
      LinearTransitionBoundary(damped.lin, damped.nf, h).trace(section);
  ASSERT_FALSE(trace.empty);
  EXPECT_LT(trace.ellipse.area(), tube.ellipse.area());
  EXPECT_FALSE(trace.ellipse.inside(tube.ellipse));
  EXPECT_GT((trace.ellipse.center - tube.ellipse.center).norm(), 0.01);
  EXPECT_LT(tube.toward_saddle_fraction, 1.0);
}

TEST(TransitionBoundary, LargeDampingEmptiesTheTraceAsAResult) {
  const Ball damped(ball(1.0, 8.0));
  const TwoDofSectionTrace trace =
      LinearTransitionBoundary(damped.lin, damped.nf, 0.01).trace(make_section(0, -0.02, kNames));
  EXPECT_TRUE(trace.empty);
  EXPECT_NE(trace.reason.find("no transit"), std::string::npos) << trace.reason;
}

TEST(TransitionBoundary, CriticalCircleIsThePeriodicOrbitOfEnergyH) {
  const Ball b(ball(1.0, 0.0));
  const double h = 0.01;
  const LinearTransitionBoundary boundary(b.lin, b.nf, h);
  const Matrix4 step = (b.lin.A * 0.37).exp();
  for (const State& dz : boundary.critical_circle(16)) {
    EXPECT_NEAR(boundary.quadratic_energy(dz), h, 1e-14);
    EXPECT_NEAR(boundary.critical_side(dz), 0.0, 1e-14);
    // Invariant under the flow: its image is still on the circle.
    const State moved = b.nf.to_normal(step * dz);
    EXPECT_NEAR(moved[0], 0.0, 1e-12);
    EXPECT_NEAR(moved[2], 0.0, 1e-12);
  }
}

TEST(TransitionBoundary, LightDampingTendsToTheTube) {
  // As the damping vanishes the transition ellipsoid stretches into the tube: its trace on
  // a section tends to the tube's, however small the damping (no refusal below round-off).
  const SectionPlane section = parse_section("dx=-0.02", {"x", "y", "px", "py"}, State::Zero());
  const auto area = [&section](double c_d) {
    const BallParameters p = ball(1.0, c_d);
    const TwoDofLinearization lin = testing::linearize_ball(p);
    const SaddleNormalForm nf = compute_normal_form(lin);
    const LinearTransitionBoundary boundary(lin, nf, 0.01);
    const TwoDofSectionTrace trace = boundary.trace(section, 64);
    EXPECT_FALSE(trace.empty) << c_d;
    return trace.ellipse.area();
  };
  const double tube = area(0.0);
  for (double c_d : {1e-6, 1e-9, 1e-12, 1e-300}) {
    EXPECT_NEAR(area(c_d), tube, 1e-4 * tube + 10.0 * c_d) << c_d;
  }
  EXPECT_NEAR(area(1e-300), tube, 1e-12 * tube);
}

TEST(TransitionBoundary, AnEnergyBelowTheRoundOffOfTheSectionIsRefused) {
  // The tube's trace on dx = -0.02 at h: c0 = H2(d0) - h with H2(d0) = 0 up to round-off
  // (~1e-15 here). Below it the computed trace would be the round-off's.
  const Ball tube(ball(0.0, 0.0));
  const SectionPlane section = parse_section("dx=-0.02", kNames, State::Zero());
  for (double h : {1e-16, 1e-300, 1e-320}) {
    try {
      LinearTransitionBoundary(tube.lin, tube.nf, h).trace(section, 16);
      ADD_FAILURE() << "h = " << h << " was traced";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("below the round-off of H2"), std::string::npos)
          << e.what();
    }
  }
  const double area13 =
      LinearTransitionBoundary(tube.lin, tube.nf, 1e-13).trace(section, 16).ellipse.area();
  const double area3 =
      LinearTransitionBoundary(tube.lin, tube.nf, 1e-3).trace(section, 16).ellipse.area();
  EXPECT_NEAR(area13 / area3, 1e-10, 1e-12);  // proportional to h once resolved
  // A section the damped ellipsoid clearly misses is empty however small h is.
  const Ball damped(ball(0.0, 0.5));
  EXPECT_TRUE(LinearTransitionBoundary(damped.lin, damped.nf, 1e-320).trace(section, 16).empty);
}

TEST(TransitionBoundary, RejectsBadInput) {
  const Ball b(ball(1.0, 0.3));
  EXPECT_THROW(LinearTransitionBoundary(b.lin, b.nf, 0.0), std::invalid_argument);
  EXPECT_THROW(LinearTransitionBoundary(b.lin, b.nf, -1.0), std::invalid_argument);
  EXPECT_THROW(LinearTransitionBoundary(b.lin, b.nf, 0.01, TubeBranch::kUnstable),
               std::invalid_argument);
}

// An energy out of the model's scale is refused where the trace would hold inf or NaN (its
// area overflows at 1.7e308, its shape ~ 1 / h at 1e-320 through the saddle), naming it; a
// tiny energy whose trace is empty is that result; the point count is 3 .. 10^6.
TEST(TransitionBoundary, RefusesAnEnergyOutOfTheModelsScaleAndBadPointCounts) {
  const SectionPlane section = make_section(0, -0.02, kNames);
  // The tube's trace area overflows; the damped ellipsoid's semi-axes already do.
  for (const auto& [c_d, what] :
       {std::pair{0.0, "the trace's area"}, std::pair{0.5, "the transition ellipsoid's"}}) {
    const Ball b(ball(1.0, c_d));
    try {
      LinearTransitionBoundary(b.lin, b.nf, 1.7e308).trace(section);
      ADD_FAILURE() << "energy 1.7e308 accepted, c_d " << c_d;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("energy 1.7e+308: " + std::string(what), 0), 0u)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("is not a finite number"), std::string::npos);
    }
  }
  const Ball b(ball(1.0, 0.5));
  EXPECT_THROW(LinearTransitionBoundary(b.lin, b.nf, 1e-320).trace(make_section(0, 0.0, kNames)),
               std::invalid_argument);
  EXPECT_TRUE(LinearTransitionBoundary(b.lin, b.nf, 1e-320).trace(section).empty);
  const LinearTransitionBoundary boundary(b.lin, b.nf, 0.01);
  EXPECT_EQ(boundary.trace(section, 3).points.size(), 3u);
  for (const int points : {2, -1, kMaxSamplePoints + 1}) {
    EXPECT_THROW(boundary.trace(section, points), std::invalid_argument) << points;
  }
  EXPECT_THROW(LinearTransitionBoundary(b.lin, b.nf, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}

}  // namespace
}  // namespace escape

namespace escape {
namespace {

TEST(TransitionBoundaryCritical, DampedCriticalCircleIsFocusTypeAsymptotic) {
  for (double omega : {0.0, 1.0}) {
    const TwoDofLinearization lin = testing::linearize_ball(testing::ball(omega, 2.0));
    const SaddleNormalForm nf = compute_normal_form(lin);
    const LinearTransitionBoundary boundary(lin, nf, 0.01);
    const LinearClassifier& k = boundary.classifier();
    for (const State& dz : boundary.critical_circle(12)) {
      EXPECT_NEAR(boundary.quadratic_energy(dz), 0.01, 1e-14);
      EXPECT_NEAR(k.coefficients(dz).unstable, 0.0, 1e-13);
      EXPECT_NEAR(k.coefficients(dz).stable, 0.0, 1e-13);
    }
  }
}

}  // namespace
}  // namespace escape
