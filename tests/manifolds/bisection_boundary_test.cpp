#include "escape/manifolds/bisection_boundary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/linear_comparison.hpp"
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
  const TwoDofSectionTrace trace = c.linear_trace();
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
    const TwoDofSectionTrace trace = c.linear_trace(512);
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
  std::shared_ptr<TwoDofSystem> system;
  TwoDofSaddle saddle;
  Saddle general;
  SectionPlane plane;
  TwoDofSectionTrace trace;
  double half_width = 0.0;
  static constexpr double kEnergy = 1e-4;

  Pcr3bpCase() {
    Pcr3bpParameters p;
    p.drag = Pcr3bpDrag::kExternal;
    p.c_h = 0.05;
    system = make_two_dof_system(Pcr3bp(p));
    saddle = analyze_saddle(*system, Pcr3bp::lagrange_point(p.mu, 1));
    general = testing::general_of(*system, Pcr3bp::lagrange_point(p.mu, 1));
    plane = make_section(0, -0.003, {"x", "y", "px", "py"});
    trace = LinearTransitionBoundary(saddle.linearization, saddle.normal_form, kEnergy)
                .trace(plane, 360);
    half_width = neck_containing(general, trace.states).half_width;
  }

  TransitProblem problem() const {
    return TransitProblem(system, general, plane, kEnergy, EnergyMode::kQuadratic);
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
  const TwoDofSectionTrace trace = c.linear_trace();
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

// --- N degrees of freedom: the rays over the sphere S^(2N-3) of directions.

TransitProblem rotating_saddle(const std::map<std::string, std::string>& settings, double h,
                               double d) {
  const ModelEntry& entry = find_model("rotating_saddle");
  return make_transit_problem(entry, entry.resolve(settings), "saddle", 0, d, h);
}

struct RotatingCase {
  const char* name;
  std::map<std::string, std::string> settings;
};

class BisectionOnAQuadraticModelInThreeDof : public ::testing::TestWithParam<RotatingCase> {};

// rotating_saddle with a = 0 is exactly quadratic: its flow is the linear flow and its energy
// H2, so the bisection boundary is the linear trace (the tube without damping, the ellipsoid
// with it) to the bisection tolerance, on every ray of S^3.
TEST_P(BisectionOnAQuadraticModelInThreeDof, EqualsTheLinearTrace) {
  const RotatingCase& k = GetParam();
  // A section transverse to the flow on the whole trace (at dx = -0.05 some trace points move
  // away from the saddle, and there the section's branch ends before the trace).
  const TransitProblem problem = rotating_saddle(k.settings, 0.01, -0.2);
  ASSERT_TRUE(problem.reaches_section()) << problem.linear_trace().reason;
  ASSERT_EQ(problem.linear_trace().toward_saddle_fraction, 1.0);
  ASSERT_EQ(problem.linear_trace().ellipsoid.dimension(), 4);
  BisectionOptions options;
  options.rays = 24;
  options.tolerance = 1e-9;
  options.threads = 2;
  const TransitBoundary b = bisection_boundary(problem, options);
  EXPECT_EQ(b.stop, BoundaryStop::kComplete) << b.message;
  EXPECT_EQ(b.summary.rays_ok, 24);
  EXPECT_EQ(b.summary.undecided, 0);
  EXPECT_GT(b.summary.integrations, 24 * 3);
  ASSERT_EQ(b.points.size(), 24u);
  ASSERT_TRUE(b.bisection);
  ASSERT_EQ(b.bisection->rays.size(), 24u);
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const BoundaryPoint& p = b.points[i];
    ASSERT_TRUE(p.ok) << p.failure;
    EXPECT_NEAR(p.radius, 1.0, 2e-9) << k.name;
    EXPECT_LE(b.bisection->rays[i].bracket, 1e-9);
    EXPECT_NEAR(p.direction.norm(), 1.0, 1e-14);
    // The state is on the section and at the energy.
    EXPECT_NEAR(p.state[0], problem.saddle().state()[0] - 0.2, 1e-15);
    EXPECT_NEAR(problem.energy_section().energy_of(p.state), 0.01, 1e-12);
    EXPECT_NEAR(problem.linear_trace().ellipsoid.level(p.point), 1.0, 1e-8);
  }
  const LinearComparison c = compare_with_linear(b);
  EXPECT_EQ(c.points, 24);
  EXPECT_LT(c.max_relative_error, 2e-9);
  EXPECT_LE(c.rms_relative_error, c.max_relative_error);
  EXPECT_LT(c.hausdorff, 1e-8);
  EXPECT_NEAR(c.volume_ratio, 1.0, 1e-8);
  EXPECT_NEAR(c.volume_linear, problem.linear_trace().ellipsoid.volume(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    RotatingSaddle, BisectionOnAQuadraticModelInThreeDof,
    ::testing::Values(RotatingCase{"conservative", {{"a", "0"}}},
                      RotatingCase{"internal_damping", {{"a", "0"}, {"c", "0.1"}}},
                      RotatingCase{"external_damping",
                                   {{"a", "0"}, {"c", "0.1"}, {"damping", "external"}}}),
    [](const ::testing::TestParamInfo<RotatingCase>& param_info) {
      return std::string(param_info.param.name);
    });

// With the quartic term the boundary leaves the linear trace, and the plain bisection finds
// the same points as the secant search.
TEST(BisectionNDof, SecantAndBisectionAgreeOnANonlinearModel) {
  const TransitProblem problem = rotating_saddle({{"a", "1"}}, 0.05, -0.1);
  BisectionOptions options;
  options.rays = 6;
  options.tolerance = 1e-9;
  const TransitBoundary secant = bisection_boundary(problem, options);
  options.search = BoundarySearch::kBisection;
  const TransitBoundary bisection = bisection_boundary(problem, options);
  ASSERT_EQ(secant.stop, BoundaryStop::kComplete) << secant.message;
  ASSERT_EQ(bisection.stop, BoundaryStop::kComplete) << bisection.message;
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(secant.points[k].radius, bisection.points[k].radius, 2e-9);
  }
  EXPECT_LT(secant.summary.integrations, bisection.summary.integrations);
  EXPECT_GT(compare_with_linear(secant).max_relative_error, 1e-4);
}

TEST(BisectionNDof, RejectsBadInput) {
  const TransitProblem problem = rotating_saddle({{"a", "0"}}, 0.01, -0.05);
  BisectionOptions options;
  options.rays = 2;
  EXPECT_THROW(bisection_boundary(problem, options), std::invalid_argument);
  options.rays = 8;
  options.center = Eigen::Vector2d(0.0, 0.0);
  EXPECT_THROW(bisection_boundary(problem, options), std::invalid_argument);
  options.center.reset();
  options.neck.half_width = 1e-6;  // does not contain the section
  try {
    bisection_boundary(problem, options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not contain the section"), std::string::npos)
        << e.what();
  }
}

// A direction in the 2-DOF rays' frame is the ray at its angle, bit for bit; a 2-DOF model's
// N-DOF problem takes angles too (its rays in the trace's principal frame), and an angle on a
// section of more free coordinates is refused.
TEST(BisectionRay, DirectionsAndAnglesAreOneRay) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  const TransitProblem problem = c.problem();
  BisectionOptions options;
  options.rays = 8;
  const BisectionRaySearch search(problem, options);
  EXPECT_EQ(search.dimension(), 2);
  EXPECT_EQ(search.frame(), DirectionFrame::kSymmetric);
  const double angle = 2.0 * std::numbers::pi * 5 / options.rays;
  const BisectionRayPoint by_angle = search.solve(angle);
  const BisectionRayPoint by_direction =
      search.solve(Eigen::VectorXd(Eigen::Vector2d(std::cos(angle), std::sin(angle))));
  ASSERT_TRUE(by_angle.point.ok) << by_angle.point.failure;
  EXPECT_EQ(by_direction.point.radius, by_angle.point.radius);
  EXPECT_EQ(by_direction.point.state, by_angle.point.state);
  EXPECT_NEAR(by_direction.point.angle, angle, 1e-15);
  EXPECT_THROW(search.solve(Eigen::VectorXd::Ones(3)), std::invalid_argument);

  const ModelEntry& ball = find_model("ball");
  const TransitProblem as_n =
      make_transit_problem(ball, ball.resolve({}), "saddle", 0, -0.02, 0.01);
  const BisectionRaySearch n_search(as_n, options);
  EXPECT_EQ(n_search.dimension(), 2);
  EXPECT_EQ(n_search.frame(), DirectionFrame::kPrincipal);
  const BisectionRayPoint n_ray = n_search.solve(angle);
  ASSERT_TRUE(n_ray.point.ok) << n_ray.point.failure;
  EXPECT_EQ(n_ray.point.angle, angle);
  EXPECT_NEAR(n_ray.point.direction[0], std::cos(angle), 1e-15);

  const TransitProblem spatial = rotating_saddle({{"a", "0"}}, 0.01, -0.2);
  const BisectionRaySearch s_search(spatial, options);
  EXPECT_EQ(s_search.dimension(), 4);
  EXPECT_THROW(s_search.solve(0.5), std::invalid_argument);
  const BisectionRayPoint s_ray = s_search.solve(Eigen::VectorXd::Unit(4, 1) * 3.0);
  ASSERT_TRUE(s_ray.point.ok) << s_ray.point.failure;
  EXPECT_EQ(s_ray.point.direction, Eigen::VectorXd::Unit(4, 1));
  EXPECT_EQ(s_ray.point.angle, 0.0);
}

}  // namespace
}  // namespace escape
