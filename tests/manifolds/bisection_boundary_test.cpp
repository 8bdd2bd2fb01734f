#include "escape/manifolds/bisection_boundary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "escape/core/format.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

struct Case {
  const char* name;
  double omega, c_d;
};

class BisectionOnTheLinearizedModel : public ::testing::TestWithParam<Case> {};

// The linearization run as a nonlinear model: bisection must reproduce the linear trace.
TEST_P(BisectionOnTheLinearizedModel, EqualsTheLinearTrace) {
  const Case k = GetParam();
  const testing::SaddleCase c(testing::ball(k.omega, k.c_d), 0.01, -0.02, true);
  const SectionTrace trace = c.linear_trace();
  ASSERT_FALSE(trace.empty);
  BisectionOptions options;
  options.rays = 24;
  options.tolerance = 1e-10;
  options.neck = testing::neck_options(0.1);
  const TransitBoundary boundary = bisection_boundary(c.problem(), options);
  EXPECT_EQ(boundary.points_ok(), 24) << boundary.message;
  EXPECT_EQ(boundary.summary.undecided, 0);
  EXPECT_EQ(boundary.stop, BoundaryStop::kComplete);
  for (const auto& p : normalize(boundary.curve(), trace.ellipse)) {
    EXPECT_NEAR(p.norm(), 1.0, 1e-8) << k.name;  // on the linear trace, relative to its size
  }
  RecordProperty("integrations", static_cast<int>(boundary.summary.integrations));
}

INSTANTIATE_TEST_SUITE_P(Ball, BisectionOnTheLinearizedModel,
                         ::testing::Values(Case{"stationary_conservative", 0.0, 0.0},
                                           Case{"stationary_dissipative", 0.0, 1.0},
                                           Case{"rotating_conservative", 1.0, 0.0},
                                           Case{"rotating_dissipative", 1.0, 1.0}),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return std::string(param_info.param.name);
                         });

// On the nonlinear ball the boundary approaches the linear trace as h -> 0 (section
// offset scaled like sqrt(h)).
TEST(Bisection, NonlinearBoundaryConvergesToTheLinearTrace) {
  double previous = INFINITY;
  for (double h : {0.04, 0.01, 0.0025}) {
    const double dx = -0.02 * std::sqrt(h / 0.01);
    const testing::SaddleCase c(testing::ball(1.0, 0.5), h, dx, false);
    const SectionTrace trace = c.linear_trace(512);
    BisectionOptions options;
    options.rays = 16;
    options.tolerance = 1e-8;
    options.neck = testing::neck_options(10 * std::abs(dx));
    const TransitBoundary boundary = bisection_boundary(c.problem(), options);
    ASSERT_EQ(boundary.points_ok(), 16) << boundary.message;
    const double d = hausdorff_distance(normalize(boundary.curve(), trace.ellipse),
                                        normalize(trace.points, trace.ellipse));
    EXPECT_LT(d, previous) << "h " << h;
    EXPECT_LT(d, 0.2);
    previous = d;
  }
}

// The Sun-Jupiter PCR3BP with external drag c_h = 0.05 at the shifted L1, quadratic energy
// h = 1e-4 on the section dx = -0.003, neck half width 5x the section's reach along xi
// (the paper's section 5.3 case, as in the benchmark and the convergence study).
struct Pcr3bpCase {
  std::shared_ptr<DynamicalSystem> system;
  Saddle saddle;
  SectionPlane plane;
  SectionTrace trace;
  double half_width = 0.0;
  static constexpr double kEnergy = 1e-4;

  Pcr3bpCase() {
    Pcr3bpParameters p;
    p.drag = Pcr3bpDrag::kExternal;
    p.c_h = 0.05;
    system = make_system(Pcr3bp(p));
    saddle = analyze_saddle(*system, Pcr3bp::lagrange_point(p.mu, 1));
    plane = make_section(0, -0.003, {"x", "y", "px", "py"});
    trace = LinearTransitionBoundary(saddle.linearization, saddle.normal_form, kEnergy)
                .trace(plane, 360);
    half_width = neck_containing(saddle, trace.states).half_width;
  }

  TransitProblem problem() const {
    return TransitProblem(system, saddle, plane, kEnergy, EnergyMode::kQuadratic);
  }
};

// Largest difference between the boundary radii of two runs, ray by ray: relative to the
// reference ellipse, since the rays are in its normalized coordinates.
double max_radius_difference(const TransitBoundary& a, const TransitBoundary& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    worst = std::max(worst, std::abs(a.points[k].radius - b.points[k].radius));
  }
  return worst;
}

// The secant search on the transit indicator finds the boundary of the plain bisection
// (the paper's method) to within the two tolerances, with far fewer integrations.
TEST(Bisection, SecantSearchEqualsPlainBisection) {
  struct Run {
    const char* name;
    TransitProblem problem;
    double half_width;
  };
  const testing::SaddleCase ball(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  const Pcr3bpCase pcr3bp;
  for (const Run& run : {Run{"rotating damped ball", ball.problem(), 0.2},
                         Run{"pcr3bp external drag", pcr3bp.problem(), pcr3bp.half_width}}) {
    BisectionOptions options;
    options.rays = 12;
    options.tolerance = 1e-10;
    options.neck = testing::neck_options(run.half_width);
    options.search = BoundarySearch::kBisection;
    const TransitBoundary plain = bisection_boundary(run.problem, options);
    options.search = BoundarySearch::kSecant;
    const TransitBoundary secant = bisection_boundary(run.problem, options);
    ASSERT_EQ(plain.points_ok(), 12) << run.name << ": " << plain.message;
    ASSERT_EQ(secant.points_ok(), 12) << run.name << ": " << secant.message;
    for (const BisectionRay& ray : secant.bisection->rays) {
      EXPECT_LE(ray.bracket, options.tolerance) << run.name;
      EXPECT_GT(ray.bracket, 0.0) << run.name;
    }
    const double difference = max_radius_difference(plain, secant);
    EXPECT_LT(difference, 1e-9) << run.name;
    EXPECT_LT(2 * secant.summary.integrations, plain.summary.integrations)
        << run.name << ": " << secant.message << " vs " << plain.message;
    std::cout << run.name << ": max difference " << difference << " (reference units); "
              << secant.message << "; " << plain.message << "\n";
  }
}

// The classifier's default integrator (native DOP853, rtol 1e-12) against CVODES Adams at
// a 10x tighter tolerance: the same boundary to within the bisection tolerance.
TEST(Bisection, Dop853ClassifierEqualsTightCvodesAdams) {
  const Pcr3bpCase c;
  NeckOptions tight = testing::neck_options(c.half_width);
  tight.flow.method = FlowMethod::kAdams;
  tight.flow.relative_tolerance = 1e-13;
  tight.flow.absolute_tolerance = 1e-15;
  BisectionOptions options;
  options.rays = 12;
  options.neck = testing::neck_options(c.half_width);
  const TransitBoundary a = bisection_boundary(c.problem(), options);
  options.neck = tight;
  const TransitBoundary b = bisection_boundary(c.problem(), options);
  ASSERT_EQ(a.points_ok(), 12) << a.message;
  ASSERT_EQ(b.points_ok(), 12) << b.message;
  const double difference = max_radius_difference(a, b);
  EXPECT_LT(difference, 1e-9);
  std::cout << "dop853 vs tight adams: max difference " << difference << "; " << a.message << "; "
            << b.message << "\n";
}

// An orbit still in the neck at the time limit is classified again with a longer limit
// instead of failing its ray; the boundary is the one found with a long limit at once.
TEST(Bisection, UndecidedOrbitsAreRetriedWithALongerTimeLimit) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  // Exit times near the boundary exceed a few 1 / lambda.
  NeckOptions short_limit = testing::neck_options(0.2);
  short_limit.time_limit = 4.0 / c.saddle.normal_form.lambda;
  BisectionOptions options;
  options.rays = 6;
  options.tolerance = 1e-9;
  options.undecided_retries = 2;
  options.neck = testing::neck_options(0.2);
  const TransitBoundary reference = bisection_boundary(c.problem(), options);
  options.neck = short_limit;
  const TransitBoundary retried = bisection_boundary(c.problem(), options);
  ASSERT_EQ(reference.points_ok(), 6) << reference.message;
  ASSERT_EQ(retried.points_ok(), 6) << retried.message;
  EXPECT_GT(retried.summary.retries, 0);
  EXPECT_EQ(retried.summary.undecided, 0);
  EXPECT_EQ(reference.summary.retries, 0);
  EXPECT_LT(max_radius_difference(reference, retried), 2e-9);
  // Without retries even the start point (its exit time exceeds 4 / lambda) is undecided.
  options.undecided_retries = 0;
  try {
    bisection_boundary(c.problem(), options);
    ADD_FAILURE() << "the undecided start point was not reported";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time limit"), std::string::npos) << e.what();
    // ... with what to change.
    EXPECT_NE(std::string(e.what()).find("raise the time limit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--neck-width, now 0.2"), std::string::npos) << e.what();
  }
  // A retried orbit that stays undecided says from which time limit the retries grew.
  options.undecided_retries = 1;
  options.neck.time_limit = 0.5 / c.saddle.normal_form.lambda;
  try {
    bisection_boundary(c.problem(), options);
    ADD_FAILURE() << "the undecided start point was not reported";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("after 1 retry, each with a 4x longer time limit than "
                                         "the last, from " +
                                         format_number(options.neck.time_limit)),
              std::string::npos)
        << e.what();
  }
}

TEST(Bisection, StartMustBeATransit) {
  const testing::SaddleCase c(testing::ball(0.0, 0.0), 0.01, -0.02, true);
  const TransitProblem problem = c.problem();
  const SectionTrace trace = c.linear_trace();
  BisectionOptions options;
  options.neck = testing::neck_options(0.1);
  options.center = trace.ellipse.center + 3.0 * (trace.ellipse.point(0.0) - trace.ellipse.center);
  EXPECT_THROW(bisection_boundary(problem, options), std::invalid_argument);
  options = BisectionOptions();
  options.rays = 2;
  EXPECT_THROW(bisection_boundary(problem, options), std::invalid_argument);
  options = BisectionOptions();
  options.bracket_step = 0.0;
  EXPECT_THROW(bisection_boundary(problem, options), std::invalid_argument);
  options = BisectionOptions();
  options.undecided_retries = -1;
  EXPECT_THROW(bisection_boundary(problem, options), std::invalid_argument);
  // A neck that does not contain the section.
  options = BisectionOptions();
  options.neck = testing::neck_options(1e-6);
  EXPECT_THROW(bisection_boundary(problem, options), std::invalid_argument);
  // No linear trace to start from: the section beyond the (damped) ellipsoid's reach.
  const testing::SaddleCase far(testing::ball(0.0, 0.5), 0.01, -5.0, true);
  EXPECT_FALSE(far.problem().reaches_section());
  EXPECT_THROW(bisection_boundary(far.problem()), std::invalid_argument);
}

// One ray by bisection_ray is the boundary's ray at the same angle, bit for bit; a ray that
// fails is reported in its point, and a non-finite angle is refused.
TEST(BisectionRay, IsTheBoundarysRayAtThatAngle) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  const TransitProblem problem = c.problem();
  BisectionOptions options;
  options.rays = 8;
  options.tolerance = 1e-10;
  const TransitBoundary boundary = bisection_boundary(problem, options);
  ASSERT_TRUE(boundary.closed()) << boundary.message;
  const BisectionRaySearch search(problem, options);
  EXPECT_EQ(search.neck_half_width(), boundary.bisection->neck_half_width);
  EXPECT_EQ(search.time_limit(), boundary.bisection->time_limit);
  for (int k : {0, 3, 5}) {
    const double angle = 2.0 * std::numbers::pi * k / options.rays;
    const BisectionRayPoint ray =
        k == 3 ? bisection_ray(problem, angle, options) : search.solve(angle);
    const BoundaryPoint& expected = boundary.points[static_cast<std::size_t>(k)];
    ASSERT_TRUE(ray.point.ok) << ray.point.failure;
    EXPECT_EQ(ray.point.angle, expected.angle);
    EXPECT_EQ(ray.point.radius, expected.radius) << "ray " << k;
    EXPECT_EQ(ray.point.point, expected.point);
    EXPECT_EQ(ray.point.state, expected.state);
    EXPECT_EQ(ray.point.integrations, expected.integrations);
    EXPECT_EQ(ray.ray.bracket, boundary.bisection->rays[static_cast<std::size_t>(k)].bracket);
    EXPECT_LE(ray.ray.bracket, options.tolerance);
  }
  // Between the rays: on the boundary too (within the distance the rays' radii differ).
  const BisectionRayPoint between = search.solve(0.5 * 2.0 * std::numbers::pi / options.rays);
  ASSERT_TRUE(between.point.ok) << between.point.failure;
  EXPECT_GT(between.point.radius, 0.9);
  EXPECT_LT(between.point.radius, 1.1);
  EXPECT_THROW(search.solve(std::nan("")), std::invalid_argument);
  EXPECT_THROW(search.solve(INFINITY), std::invalid_argument);

  // Orbits near the boundary linger in the neck longer than a time limit of 1: the start
  // point transits quickly, the ray fails with the reason.
  options.neck.time_limit = 1.0;
  const BisectionRayPoint failed = bisection_ray(problem, 0.0, options);
  EXPECT_FALSE(failed.point.ok);
  EXPECT_NE(failed.point.failure.find("time limit"), std::string::npos) << failed.point.failure;
  EXPECT_GT(failed.ray.undecided, 0);
}

}  // namespace
}  // namespace escape
