#include "escape/manifolds/stable_manifold_boundary.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "escape/core/model_registry.hpp"
#include "escape/core/section.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

using testing::Case;
using testing::make_case;
using testing::ModelCase;
using testing::neck_for;

class StableManifoldBoundary : public ::testing::TestWithParam<Case> {};

// The manifold boundary and the bisection boundary agree ray by ray (and so in the relative
// Hausdorff distance) to 1e-6.
TEST_P(StableManifoldBoundary, AgreesWithBisection) {
  const Case k = GetParam();
  const ModelCase c = make_case(k);
  const TwoDofSectionTrace trace = c.linear_trace();
  ASSERT_FALSE(trace.empty) << trace.reason;

  constexpr int kRays = 12;
  ManifoldBoundaryOptions options;
  options.points = kRays;
  options.forward_time = k.forward_rates / c.saddle.normal_form.damped.beta1;
  const TransitBoundary manifold = stable_manifold_boundary(c.problem(), options);
  ASSERT_TRUE(manifold.manifold->summary.closed)
      << manifold.message << " " << manifold.points[0].failure;

  BisectionOptions bisection;
  bisection.rays = kRays;
  bisection.neck = neck_for(c, trace);
  const TransitBoundary reference = bisection_boundary(c.problem(), bisection);
  ASSERT_EQ(reference.points_ok(), kRays);
  const Curve a = normalize(manifold.curve(), trace.ellipse);
  const Curve b = normalize(reference.curve(), trace.ellipse);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  const double hausdorff =
      compare_boundaries(manifold.curve(), reference.curve(), trace.ellipse).relative_hausdorff;
  EXPECT_LT(worst, 1e-6) << k.name << ": " << manifold.message;
  EXPECT_LT(hausdorff, 1e-6);
  RecordProperty("max_relative_distance", std::to_string(worst));
  RecordProperty("relative_hausdorff", std::to_string(hausdorff));
  std::cout << k.name << ": relative Hausdorff manifold-bisection " << hausdorff
            << " (max ray distance " << worst << "); " << manifold.message << "; "
            << reference.message << "\n";
}

constexpr EnergyMode kFull = EnergyMode::kFull;
const std::map<std::string, std::string> kStationary = {{"omega", "0"}, {"c_d", "0.5"}};
const std::map<std::string, std::string> kRotating = {{"omega", "1"}, {"c_d", "0.5"}};
const std::map<std::string, std::string> kShip = {{"c_1", "0.5"}, {"c_2", "0.5"}};
// The clamped steel arch (SI units: X, Y in m) at its saddle S1, damped.
const std::map<std::string, std::string> kArch = {{"c_d", "0.5"}};
// Sun-Jupiter with external drag at the shifted L1, in the paper's quadratic-energy mode.
const std::map<std::string, std::string> kPcr3bp = {
    {"mu", "9.537e-4"}, {"drag", "external"}, {"c_h", "0.05"}};
constexpr EnergyMode kQuadratic = EnergyMode::kQuadratic;

INSTANTIATE_TEST_SUITE_P(
    Models, StableManifoldBoundary,
    ::testing::Values(
        Case{"ball_stationary_h01", "ball", kStationary, "saddle", 0, -0.02, 0.01, kFull},
        Case{"ball_stationary_h04", "ball", kStationary, "saddle", 0, -0.04, 0.04, kFull},
        Case{"ball_stationary_strong_damping",
             "ball",
             {{"omega", "0"}, {"c_d", "2"}},
             "saddle",
             0,
             -0.02,
             0.01,
             kFull},
        Case{"ball_rotating_h01", "ball", kRotating, "saddle", 0, -0.02, 0.01, kFull},
        Case{"ball_rotating_h02", "ball", kRotating, "saddle", 0, -0.028, 0.02, kFull},
        Case{"ship_h0025", "ship", kShip, "saddle+", 0, -0.05, 0.0025, kFull},
        Case{"ship_h005", "ship", kShip, "saddle+", 0, -0.07, 0.005, kFull},
        Case{"arch_S1_h1e6", "arch", kArch, "S1", 0, -1e-4, 1e-6, kFull},
        Case{"arch_S1_h1e5", "arch", kArch, "S1", 0, -1e-4, 1e-5, kFull},
        Case{"pcr3bp_L1_h1e4", "pcr3bp", kPcr3bp, "L1", 0, -0.006, 1e-4, kQuadratic},
        Case{"pcr3bp_L1_h4e4", "pcr3bp", kPcr3bp, "L1", 0, -0.012, 4e-4, kQuadratic}),
    [](const ::testing::TestParamInfo<Case>& param_info) {
      return std::string(param_info.param.name);
    });

// The quadratic term of W^s in the start surface matters where the nonlinearity has even
// terms (the ship; the ball's are odd): without it the curve is off by O(eps^2). (Without
// the forward refinement, which would make both accurate.)
TEST(StableManifoldBoundaryStart, QuadraticStartSurfaceIsMoreAccurateOnTheShip) {
  const ModelCase c =
      make_case(Case{"ship", "ship", kShip, "saddle+", 0, -0.05, 0.0025, EnergyMode::kFull});
  const TwoDofSectionTrace trace = c.linear_trace();
  constexpr int kRays = 8;
  BisectionOptions bisection;
  bisection.rays = kRays;
  bisection.neck = neck_for(c, trace);
  const Curve reference =
      normalize(bisection_boundary(c.problem(), bisection).curve(), trace.ellipse);
  double error[2] = {0.0, 0.0};
  for (int order = 1; order <= 2; ++order) {
    ManifoldBoundaryOptions options;
    options.points = kRays;
    options.start_surface = StartSurface::kQuadraticGraph;
    options.start_order = order;
    options.refine_start = StartRefinement::kOff;
    const TransitBoundary m = stable_manifold_boundary(c.problem(), options);
    ASSERT_TRUE(m.manifold->summary.closed) << m.message;
    const Curve a = normalize(m.curve(), trace.ellipse);
    ASSERT_EQ(a.size(), reference.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      error[order - 1] = std::max(error[order - 1], (a[i] - reference[i]).norm());
    }
  }
  std::cout << "ship: distance to bisection " << error[0] << " (linear start surface), " << error[1]
            << " (quadratic)\n";
  EXPECT_GT(error[0], 1e-7);
  EXPECT_LT(error[1], 1e-6);
  EXPECT_LT(error[1], 1e-2 * error[0]);
}

// The PCR3BP's weakly damped focus brings the backward flights back to the section after
// ~1.4 of tau = 5.3: the start surface's error is barely contracted, and only the forward
// refinement of the start points onto W^s makes the curve agree with bisection. The refined
// curve does not depend on the refinement's flight time.
TEST(StableManifoldBoundaryStart, RefinementOntoTheManifoldMakesThePcr3bpAccurate) {
  const ModelCase c =
      make_case(Case{"pcr3bp", "pcr3bp", kPcr3bp, "L1", 0, -0.006, 1e-4, kQuadratic});
  const TwoDofSectionTrace trace = c.linear_trace();
  constexpr int kRays = 8;
  BisectionOptions bisection;
  bisection.rays = kRays;
  bisection.neck = neck_for(c, trace);
  const Curve reference =
      normalize(bisection_boundary(c.problem(), bisection).curve(), trace.ellipse);
  auto run = [&](StartRefinement refine, double rates, bool* refined) {
    ManifoldBoundaryOptions options;
    options.points = kRays;
    options.start_surface = StartSurface::kQuadraticGraph;
    options.refine_start = refine;
    options.refine_rates = rates;
    const TransitBoundary m = stable_manifold_boundary(c.problem(), options);
    EXPECT_TRUE(m.manifold->summary.closed) << m.message;
    *refined = m.manifold->summary.refined;
    if (m.manifold->summary.refined) {
      EXPECT_GT(m.manifold->summary.refinement_integrations, 0);
    }
    return normalize(m.curve(), trace.ellipse);
  };
  auto distance = [](const Curve& a, const Curve& b) {
    double worst = b.size() == a.size() ? 0.0 : 1.0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      worst = std::max(worst, (a[i] - b[i]).norm());
    }
    return worst;
  };
  bool refined = false;
  const Curve off = run(StartRefinement::kOff, 12.0, &refined);
  EXPECT_FALSE(refined);
  const Curve automatic = run(StartRefinement::kAuto, 12.0, &refined);
  EXPECT_TRUE(refined);  // beta1 T ~ 3.7 < 10
  const Curve longer = run(StartRefinement::kOn, 18.0, &refined);
  std::cout << "pcr3bp: distance to bisection " << distance(off, reference) << " (no refinement), "
            << distance(automatic, reference) << " (refined, 12 / beta1), "
            << distance(longer, reference) << " (18 / beta1)\n";
  EXPECT_GT(distance(off, reference), 1e-5);
  EXPECT_LT(distance(automatic, reference), 1e-8);
  EXPECT_LT(distance(longer, automatic), 1e-8);
}

// The rays run in parallel once the trace exists; the points do not depend on the threads.
TEST(StableManifoldBoundaryStart, RaysInParallelGiveTheSamePoints) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  const TwoDofSectionTrace trace = c.linear_trace();
  ManifoldBoundaryOptions options;
  options.points = 16;
  options.start_surface = StartSurface::kQuadraticGraph;  // the flights run in parallel
  options.threads = 1;
  const TransitBoundary one = stable_manifold_boundary(c.problem(), options);
  options.threads = 2;
  const TransitBoundary two = stable_manifold_boundary(c.problem(), options);
  ASSERT_TRUE(one.manifold->summary.closed && two.manifold->summary.closed);
  EXPECT_EQ(one.manifold->summary.threads, 1);
  EXPECT_EQ(two.manifold->summary.threads, 2);
  EXPECT_EQ(one.manifold->summary.integrations, two.manifold->summary.integrations);
  EXPECT_EQ(one.manifold->summary.refinement_integrations,
            two.manifold->summary.refinement_integrations);
  for (std::size_t i = 0; i < one.points.size(); ++i) {
    EXPECT_EQ(one.points[i].point, two.points[i].point) << i;
  }
  options.threads = -1;
  EXPECT_THROW(stable_manifold_boundary(c.problem(), options), std::invalid_argument);
}

// Ending a ray's Newton iteration with a linear step (no verifying shot) gives the same
// points as verifying every one to the tolerance, with fewer shots.
TEST(StableManifoldBoundaryStart, LinearFinalStepGivesTheVerifiedPoints) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  const TwoDofSectionTrace trace = c.linear_trace();
  ManifoldBoundaryOptions options;
  options.points = 16;
  options.start_surface = StartSurface::kQuadraticGraph;  // the flights' Newton iteration
  const TransitBoundary fast = stable_manifold_boundary(c.problem(), options);
  options.linear_final_step = false;
  const TransitBoundary verified = stable_manifold_boundary(c.problem(), options);
  ASSERT_TRUE(fast.manifold->summary.closed && verified.manifold->summary.closed);
  EXPECT_GT(fast.manifold->summary.linear_final_steps, 0);
  EXPECT_EQ(verified.manifold->summary.linear_final_steps, 0);
  EXPECT_LT(fast.manifold->summary.integrations, verified.manifold->summary.integrations);
  const Curve a = normalize(fast.curve(), trace.ellipse);
  const Curve b = normalize(verified.curve(), trace.ellipse);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LT((a[i] - b[i]).norm(), 1e-9) << i;
}

// Moving the start surface 4 times closer to the saddle along the fastest direction does
// not move the curve (to 1e-8; the rotating ball's start points fly back to the section in
// less than tau, and are refined onto W^s).
void expect_independent_of_the_start_surface(double omega, double tolerance) {
  const testing::SaddleCase c(testing::ball(omega, 0.5), 0.01, -0.02, false);
  const TwoDofSectionTrace trace = c.linear_trace();
  ManifoldBoundaryOptions options;
  options.points = 8;
  options.start_surface = StartSurface::kQuadraticGraph;  // the flights' start surface
  const TransitBoundary near = stable_manifold_boundary(c.problem(), options);
  options.forward_time =
      near.manifold->summary.forward_time + std::log(4.0) / c.saddle.normal_form.damped.beta2;
  const TransitBoundary nearer = stable_manifold_boundary(c.problem(), options);
  ASSERT_TRUE(near.manifold->summary.closed && nearer.manifold->summary.closed)
      << near.message << "; " << nearer.message;
  const Curve a = normalize(near.curve(), trace.ellipse);
  const Curve b = normalize(nearer.curve(), trace.ellipse);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  EXPECT_LT(worst, tolerance);
  std::cout << "omega " << omega << ": start surface 4x closer moves the curve by " << worst
            << "\n";
}

TEST(StableManifoldBoundaryStart, IndependentOfTheStartSurface) {
  expect_independent_of_the_start_surface(0.0, 1e-8);
}

TEST(StableManifoldBoundaryStart, IndependentOfTheStartSurfaceOnTheRotatingBall) {
  expect_independent_of_the_start_surface(1.0, 1e-8);
}

// The coupled (rotating) case on the linearized model, where the method is exact.
TEST(StableManifoldBoundaryStart, ReproducesTheLinearTraceOnTheLinearizedRotatingBall) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, true);
  const TwoDofSectionTrace trace = c.linear_trace();
  ManifoldBoundaryOptions options;
  options.points = 16;
  const TransitBoundary m = stable_manifold_boundary(c.problem(), options);
  ASSERT_TRUE(m.manifold->summary.closed) << m.message;
  for (const auto& p : normalize(m.curve(), trace.ellipse)) EXPECT_NEAR(p.norm(), 1.0, 1e-9);
}

TEST(StableManifoldBoundaryStart, ConservativeSaddleIsRejected) {
  const testing::SaddleCase c(testing::ball(1.0, 0.0), 0.01, -0.02, false);
  EXPECT_THROW(stable_manifold_boundary(c.problem()), std::invalid_argument);
}

}  // namespace
}  // namespace escape

namespace escape {
namespace {

double max_distance(const Curve& a, const Curve& b) {
  double worst = a.size() == b.size() ? 0.0 : 1.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    worst = std::max(worst, (a[i] - b[i]).norm());
  }
  return worst;
}

// The boundary solved on the parameterization of W^s (no flights where its error estimate
// trusts it, which covers the whole section on these cases) is the flights' boundary.
TEST(StableManifoldBoundaryParameterization, SolvesTheBenchmarkCasesWithoutFlights) {
  const std::vector<Case> cases = {
      {"ball_stationary", "ball", kStationary, "saddle", 0, -0.02, 0.01, kFull},
      {"ball_rotating", "ball", kRotating, "saddle", 0, -0.02, 0.01, kFull},
      {"ship", "ship", kShip, "saddle+", 0, -0.05, 0.0025, kFull},
      {"pcr3bp", "pcr3bp", kPcr3bp, "L1", 0, -0.006, 1e-4, kQuadratic}};
  for (const Case& k : cases) {
    const ModelCase c = make_case(k);
    const TwoDofSectionTrace trace = c.linear_trace();
    ManifoldBoundaryOptions options;
    options.points = 32;
    const TransitBoundary chart = stable_manifold_boundary(c.problem(), options);
    options.start_surface = StartSurface::kQuadraticGraph;
    const TransitBoundary flights = stable_manifold_boundary(c.problem(), options);
    ASSERT_TRUE(chart.manifold->summary.closed) << chart.message;
    ASSERT_TRUE(flights.manifold->summary.closed) << flights.message;
    const ManifoldBoundarySummary& s = chart.manifold->summary;
    EXPECT_EQ(s.chart_points, options.points) << k.name << ": " << chart.message;
    EXPECT_EQ(s.integrations + s.refinement_integrations, 0) << k.name;
    EXPECT_EQ(flights.manifold->summary.chart_points, 0);
    BisectionOptions bisection;
    bisection.rays = options.points;
    bisection.neck = neck_for(c, trace);
    const TransitBoundary reference = bisection_boundary(c.problem(), bisection);
    ASSERT_EQ(reference.points_ok(), options.points);
    const Curve a = normalize(chart.curve(), trace.ellipse);
    const double to_flights = max_distance(a, normalize(flights.curve(), trace.ellipse));
    const double to_bisection = max_distance(a, normalize(reference.curve(), trace.ellipse));
    const double flights_to_bisection = max_distance(normalize(flights.curve(), trace.ellipse),
                                                     normalize(reference.curve(), trace.ellipse));
    std::cout << k.name << ": parameterization - bisection " << to_bisection << ", - flights "
              << to_flights << " (flights - bisection " << flights_to_bisection << "); "
              << chart.message << "\n";
    // Within the bisection's tolerance of it (1e-10 of the reference); the flights' own
    // error (the quadratic graph's, contracted) is up to 5e-10 on the rotating ball.
    EXPECT_LT(to_bisection, 1e-10) << k.name;
    EXPECT_LT(to_flights, 1e-9) << k.name;
  }
}

// Where K is not trusted on the section (the stationary ball at h = 0.04, order 20), the
// rays are flown from K as the start surface, without the refinement flights, and agree
// with bisection as the chart's points do elsewhere.
TEST(StableManifoldBoundaryParameterization, FliesFromKWhereItIsNotTrustedOnTheSection) {
  const ModelCase c =
      make_case({"ball_stationary_h04", "ball", kStationary, "saddle", 0, -0.04, 0.04, kFull});
  const TwoDofSectionTrace trace = c.linear_trace();
  ManifoldBoundaryOptions options;
  options.points = 16;
  const TransitBoundary m = stable_manifold_boundary(c.problem(), options);
  ASSERT_TRUE(m.manifold->summary.closed) << m.message << " " << m.points[0].failure;
  const ManifoldBoundarySummary& s = m.manifold->summary;
  EXPECT_LT(s.chart_points, options.points) << m.message;
  EXPECT_GT(s.chart_error, parameterization_trust_distance(c.problem(), options));
  EXPECT_TRUE(s.start_on_parameterization) << m.message;
  EXPECT_FALSE(s.refined);
  EXPECT_EQ(s.refinement_integrations, 0);
  EXPECT_GT(s.integrations, 0);
  BisectionOptions bisection;
  bisection.rays = options.points;
  bisection.neck = neck_for(c, trace);
  const TransitBoundary reference = bisection_boundary(c.problem(), bisection);
  const double distance = max_distance(normalize(m.curve(), trace.ellipse),
                                       normalize(reference.curve(), trace.ellipse));
  std::cout << "flown from K - bisection " << distance << "; " << m.message << "\n";
  EXPECT_LT(distance, 1e-10);
}

TEST(StableManifoldBoundaryParameterization, InvalidOptionsAreRejected) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  ManifoldBoundaryOptions options;
  options.parameterization_order = 0;
  EXPECT_THROW(stable_manifold_boundary(c.problem(), options), std::invalid_argument);
  options.parameterization_order = 20;
  options.parameterization_trust = 0.0;
  EXPECT_THROW(stable_manifold_boundary(c.problem(), options), std::invalid_argument);
}

}  // namespace
}  // namespace escape
