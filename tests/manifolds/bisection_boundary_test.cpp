#include "escape/manifolds/bisection_boundary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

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
  const NeckClassifier neck(*c.system, c.saddle, testing::neck_options(0.1));
  const EnergySection section(*c.system, c.saddle, c.plane, 0.01, EnergyMode::kFull);
  const SectionTrace trace = c.linear_trace();
  ASSERT_FALSE(trace.empty);
  BisectionOptions options;
  options.rays = 24;
  options.tolerance = 1e-10;
  const BisectionBoundary boundary = bisection_boundary(section, neck, trace.ellipse, options);
  EXPECT_EQ(boundary.summary.rays_ok, 24) << boundary.summary.BriefReport();
  EXPECT_EQ(boundary.summary.undecided, 0);
  for (const auto& p : normalize(boundary.points(), trace.ellipse)) {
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
    const NeckClassifier neck(*c.system, c.saddle, testing::neck_options(10 * std::abs(dx)));
    const EnergySection section(*c.system, c.saddle, c.plane, h, EnergyMode::kFull);
    const SectionTrace trace = c.linear_trace(512);
    BisectionOptions options;
    options.rays = 16;
    options.tolerance = 1e-8;
    const BisectionBoundary boundary = bisection_boundary(section, neck, trace.ellipse, options);
    ASSERT_EQ(boundary.summary.rays_ok, 16) << boundary.summary.BriefReport();
    const double d = hausdorff_distance(normalize(boundary.points(), trace.ellipse),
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
  std::unique_ptr<DynamicalSystem> system;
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
    const NeckClassifier probe(*system, saddle, testing::neck_options(1.0));
    for (const State& dz : trace.states) {
      half_width = std::max(half_width, 5.0 * std::abs(probe.neck_coordinate(saddle.state() + dz)));
    }
  }
};

// Largest difference between the boundary radii of two runs, ray by ray: relative to the
// reference ellipse, since the rays are in its normalized coordinates.
double max_radius_difference(const BisectionBoundary& a, const BisectionBoundary& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.rays.size(); ++k) {
    worst = std::max(worst, std::abs(a.rays[k].radius - b.rays[k].radius));
  }
  return worst;
}

// The secant search on the transit indicator finds the boundary of the plain bisection
// (the paper's method) to within the two tolerances, with far fewer integrations.
TEST(Bisection, SecantSearchEqualsPlainBisection) {
  struct Run {
    const char* name;
    const EnergySection* section;
    const NeckClassifier* neck;
    const Ellipse2* reference;
  };
  const testing::SaddleCase ball(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  const NeckClassifier ball_neck(*ball.system, ball.saddle, testing::neck_options(0.2));
  const EnergySection ball_section(*ball.system, ball.saddle, ball.plane, 0.01, EnergyMode::kFull);
  const SectionTrace ball_trace = ball.linear_trace();
  const Pcr3bpCase pcr3bp;
  const NeckClassifier pcr3bp_neck(*pcr3bp.system, pcr3bp.saddle,
                                   testing::neck_options(pcr3bp.half_width));
  const EnergySection pcr3bp_section(*pcr3bp.system, pcr3bp.saddle, pcr3bp.plane,
                                     Pcr3bpCase::kEnergy, EnergyMode::kQuadratic);
  for (const Run& run :
       {Run{"rotating damped ball", &ball_section, &ball_neck, &ball_trace.ellipse},
        Run{"pcr3bp external drag", &pcr3bp_section, &pcr3bp_neck, &pcr3bp.trace.ellipse}}) {
    BisectionOptions options;
    options.rays = 12;
    options.tolerance = 1e-10;
    options.search = BoundarySearch::kBisection;
    const BisectionBoundary plain =
        bisection_boundary(*run.section, *run.neck, *run.reference, options);
    options.search = BoundarySearch::kSecant;
    const BisectionBoundary secant =
        bisection_boundary(*run.section, *run.neck, *run.reference, options);
    ASSERT_EQ(plain.summary.rays_ok, 12) << run.name << ": " << plain.summary.BriefReport();
    ASSERT_EQ(secant.summary.rays_ok, 12) << run.name << ": " << secant.summary.BriefReport();
    for (const BisectionRay& ray : secant.rays) {
      EXPECT_LE(ray.bracket, options.tolerance) << run.name;
      EXPECT_GT(ray.bracket, 0.0) << run.name;
    }
    const double difference = max_radius_difference(plain, secant);
    EXPECT_LT(difference, 1e-9) << run.name;
    EXPECT_LT(2 * secant.summary.integrations, plain.summary.integrations)
        << run.name << ": " << secant.summary.BriefReport() << " vs "
        << plain.summary.BriefReport();
    std::cout << run.name << ": max difference " << difference << " (reference units); "
              << secant.summary.BriefReport() << "; " << plain.summary.BriefReport() << "\n";
  }
}

// The classifier's default integrator (native DOP853, rtol 1e-12) against CVODES Adams at
// a 10x tighter tolerance: the same boundary to within the bisection tolerance.
TEST(Bisection, Dop853ClassifierEqualsTightCvodesAdams) {
  const Pcr3bpCase c;
  const EnergySection section(*c.system, c.saddle, c.plane, Pcr3bpCase::kEnergy,
                              EnergyMode::kQuadratic);
  const NeckClassifier fast(*c.system, c.saddle, testing::neck_options(c.half_width));
  NeckOptions tight = testing::neck_options(c.half_width);
  tight.flow.method = FlowMethod::kAdams;
  tight.flow.relative_tolerance = 1e-13;
  tight.flow.absolute_tolerance = 1e-15;
  const NeckClassifier accurate(*c.system, c.saddle, tight);
  BisectionOptions options;
  options.rays = 12;
  const BisectionBoundary a = bisection_boundary(section, fast, c.trace.ellipse, options);
  const BisectionBoundary b = bisection_boundary(section, accurate, c.trace.ellipse, options);
  ASSERT_EQ(a.summary.rays_ok, 12) << a.summary.BriefReport();
  ASSERT_EQ(b.summary.rays_ok, 12) << b.summary.BriefReport();
  const double difference = max_radius_difference(a, b);
  EXPECT_LT(difference, 1e-9);
  std::cout << "dop853 vs tight adams: max difference " << difference << "; "
            << a.summary.BriefReport() << "; " << b.summary.BriefReport() << "\n";
}

// An orbit still in the neck at the time limit is classified again with a longer limit
// instead of failing its ray; the boundary is the one found with a long limit at once.
TEST(Bisection, UndecidedOrbitsAreRetriedWithALongerTimeLimit) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  const EnergySection section(*c.system, c.saddle, c.plane, 0.01, EnergyMode::kFull);
  const SectionTrace trace = c.linear_trace();
  const NeckClassifier patient(*c.system, c.saddle, testing::neck_options(0.2));
  // Exit times near the boundary exceed a few 1 / lambda.
  NeckOptions short_limit = testing::neck_options(0.2);
  short_limit.time_limit = 4.0 / c.saddle.normal_form.lambda;
  const NeckClassifier hasty(*c.system, c.saddle, short_limit);
  BisectionOptions options;
  options.rays = 6;
  options.tolerance = 1e-9;
  options.undecided_retries = 2;
  const BisectionBoundary reference = bisection_boundary(section, patient, trace.ellipse, options);
  const BisectionBoundary retried = bisection_boundary(section, hasty, trace.ellipse, options);
  ASSERT_EQ(reference.summary.rays_ok, 6) << reference.summary.BriefReport();
  ASSERT_EQ(retried.summary.rays_ok, 6) << retried.summary.BriefReport();
  EXPECT_GT(retried.summary.retries, 0);
  EXPECT_EQ(retried.summary.undecided, 0);
  EXPECT_EQ(reference.summary.retries, 0);
  EXPECT_LT(max_radius_difference(reference, retried), 2e-9);
  // Without retries even the start point (its exit time exceeds 4 / lambda) is undecided.
  options.undecided_retries = 0;
  try {
    bisection_boundary(section, hasty, trace.ellipse, options);
    ADD_FAILURE() << "the undecided start point was not reported";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time limit"), std::string::npos) << e.what();
  }
}

TEST(Bisection, StartMustBeATransit) {
  const testing::SaddleCase c(testing::ball(0.0, 0.0), 0.01, -0.02, true);
  const NeckClassifier neck(*c.system, c.saddle, testing::neck_options(0.1));
  const EnergySection section(*c.system, c.saddle, c.plane, 0.01, EnergyMode::kFull);
  const SectionTrace trace = c.linear_trace();
  BisectionOptions options;
  options.center = trace.ellipse.center + 3.0 * (trace.ellipse.point(0.0) - trace.ellipse.center);
  EXPECT_THROW(bisection_boundary(section, neck, trace.ellipse, options), std::invalid_argument);
  options = BisectionOptions();
  options.rays = 2;
  EXPECT_THROW(bisection_boundary(section, neck, trace.ellipse, options), std::invalid_argument);
  options = BisectionOptions();
  options.bracket_step = 0.0;
  EXPECT_THROW(bisection_boundary(section, neck, trace.ellipse, options), std::invalid_argument);
  options = BisectionOptions();
  options.undecided_retries = -1;
  EXPECT_THROW(bisection_boundary(section, neck, trace.ellipse, options), std::invalid_argument);
}

}  // namespace
}  // namespace escape
