#include "escape/manifolds/linear_error.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

constexpr double kTolerance = 1e-10;

double max_sampled_distance(const TransitBoundary& b) {
  double worst = 0.0;
  for (const BoundaryPoint& p : b.points) {
    if (p.ok) worst = std::max(worst, std::abs(p.radius - 1.0));
  }
  return worst;
}

// A dense scan of rays equally spaced in angle: its largest and smallest |r - 1|, their
// angles, and the resolution by which the curve may pass beyond them between the rays:
// |r''| h^2 / 8 with |r''| h^2 from the scan's own second differences, plus the rays' noise.
struct DenseScan {
  double max = 0.0, max_angle = 0.0;
  double min = INFINITY, min_angle = 0.0;
  double resolution = 0.0;
  double spacing = 0.0;
};

DenseScan scan(const TransitBoundary& dense) {
  DenseScan out;
  const int n = static_cast<int>(dense.points.size());
  auto f = [&](int k) { return dense.points[static_cast<std::size_t>((k + n) % n)].radius - 1.0; };
  double second = 0.0;
  for (int k = 0; k < n; ++k) {
    second = std::max(second, std::abs(f(k - 1) - 2.0 * f(k) + f(k + 1)));
    const double d = std::abs(f(k));
    const double angle = dense.points[static_cast<std::size_t>(k)].angle;
    if (d > out.max) {
      out.max = d;
      out.max_angle = angle;
    }
    if (d < out.min) {
      out.min = d;
      out.min_angle = angle;
    }
  }
  out.resolution = second / 8.0 + 2.0 * kTolerance;
  out.spacing = 2 * std::numbers::pi / n;
  return out;
}

double min_sampled_distance(const TransitBoundary& b) {
  double best = INFINITY;
  for (const BoundaryPoint& p : b.points) {
    if (p.ok) best = std::min(best, std::abs(p.radius - 1.0));
  }
  return best;
}

// An extremum's numbers agree with its point: distance = |signed| = |r - 1|, the point on
// its ray at radius r in the reference's normalized coordinates.
void expect_consistent(const LinearErrorExtremum& e, const Ellipse2& reference) {
  ASSERT_TRUE(e.found) << e.message;
  EXPECT_EQ(e.signed_distance, e.point.radius - 1.0);
  EXPECT_EQ(e.distance, std::abs(e.signed_distance));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
  const Eigen::Vector2d w = eig.operatorSqrt() * (e.point.point - reference.center);
  EXPECT_NEAR(w.norm(), e.point.radius, 1e-12);
  EXPECT_NEAR(std::atan2(w[1], w[0]), std::remainder(e.point.angle, 2 * std::numbers::pi), 1e-9);
  EXPECT_GE(e.point.angle, 0.0);
  EXPECT_LT(e.point.angle, 2 * std::numbers::pi);
  EXPECT_EQ(e.section_distance, distance_to_ellipse(reference, e.point.point));
  EXPECT_GT(e.evaluations, 0);
  EXPECT_GE(e.candidates, 1);
}

// The linearization run as a nonlinear model: its boundary is the linear trace, so the
// error is zero to the rays' tolerance everywhere (the bisection tests' bound, 1e-8).
TEST(LinearError, IsZeroOnTheLinearizedModel) {
  for (const double c_d : {0.0, 1.0}) {
    const testing::SaddleCase c(testing::ball(1.0, c_d), 0.01, -0.02, true);
    const TransitProblem problem = c.problem();
    LinearErrorOptions options;
    options.bisection.rays = 24;
    options.bisection.tolerance = kTolerance;
    options.bisection.neck = testing::neck_options(0.1);
    const TransitBoundary samples = bisection_boundary(problem, options.bisection);
    ASSERT_TRUE(samples.closed()) << samples.message;
    const LinearErrorSummary error = locate_linear_error(problem, samples, options);
    expect_consistent(error.farthest, reference_ellipse(problem));
    expect_consistent(error.nearest, reference_ellipse(problem));
    EXPECT_TRUE(error.converged()) << error.BriefReport();
    EXPECT_LE(error.farthest.distance, 1e-8) << error.BriefReport();
    EXPECT_GE(error.farthest.distance, max_sampled_distance(samples) - kTolerance);
    EXPECT_LE(error.nearest.distance, error.farthest.distance);
    const double size = reference_ellipse(problem).semi_axes()[0];
    EXPECT_LE(error.farthest.section_distance, 1e-8 * size);
    EXPECT_EQ(error.algorithm, "LN_BOBYQA");
    EXPECT_EQ(error.samples, 24);
    EXPECT_EQ(error.filled, 24);  // 24 rays are 0.26 apart: one more in every gap
    EXPECT_EQ(error.evaluations,
              error.filled + error.farthest.evaluations + error.nearest.evaluations);
    std::cout << "linearized, c_d = " << c_d << ": " << error.BriefReport() << "\n";
  }
}

// The damped rotating ball of the paper's figures (omega = 1, c_d = 0.5, h = 0.01,
// dx = -0.02): the worst case from 32 sampled rays against a dense scan of 2048 rays.
class LinearErrorOnTheRotatingBall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    case_ = new testing::SaddleCase(testing::ball(1.0, 0.5), 0.01, -0.02, false);
    problem_ = new TransitProblem(case_->problem());
    BisectionOptions options;
    options.tolerance = kTolerance;
    options.rays = 32;
    samples_ = new TransitBoundary(bisection_boundary(*problem_, options));
  }
  static void TearDownTestSuite() {
    delete dense_;
    dense_ = nullptr;
    delete samples_;
    delete problem_;
    delete case_;
  }
  // The 2048 rays, solved by the tests that use them only (each test may run alone).
  static const TransitBoundary& dense_rays() {
    if (dense_ == nullptr) {
      BisectionOptions options;
      options.tolerance = kTolerance;
      options.rays = 2048;
      dense_ = new TransitBoundary(bisection_boundary(*problem_, options));
    }
    return *dense_;
  }
  static LinearErrorOptions options() {
    LinearErrorOptions o;
    o.bisection.tolerance = kTolerance;
    return o;
  }

  static testing::SaddleCase* case_;
  static TransitProblem* problem_;
  static TransitBoundary* samples_;
  static TransitBoundary* dense_;
};

testing::SaddleCase* LinearErrorOnTheRotatingBall::case_ = nullptr;
TransitProblem* LinearErrorOnTheRotatingBall::problem_ = nullptr;
TransitBoundary* LinearErrorOnTheRotatingBall::samples_ = nullptr;
TransitBoundary* LinearErrorOnTheRotatingBall::dense_ = nullptr;

// The located farthest point is at least as far as every sampled ray and every ray of the
// dense scan, and beyond the dense scan by no more than the scan's resolution: the bound
// |r''| h^2 / 8 of a curve between rays h = 2 pi / 2048 apart, |r''| h^2 from the scan's
// own second differences. Its angle is within one dense ray of the dense maximum.
TEST_F(LinearErrorOnTheRotatingBall, FarthestBoundsTheSamplesAndAgreesWithADenseScan) {
  ASSERT_TRUE(samples_->closed()) << samples_->message;
  ASSERT_TRUE(dense_rays().closed()) << dense_rays().message;
  const LinearErrorSummary error = locate_linear_error(*problem_, *samples_, options());
  std::cout << error.BriefReport() << "\n";
  expect_consistent(error.farthest, reference_ellipse(*problem_));
  EXPECT_TRUE(error.farthest.converged()) << to_string(error.farthest.stop);
  EXPECT_GE(error.farthest.distance, max_sampled_distance(*samples_) - kTolerance);
  EXPECT_NEAR(error.farthest.sampled_distance, max_sampled_distance(*samples_), 1e-13);

  const DenseScan dense = scan(dense_rays());
  EXPECT_GE(error.farthest.distance, dense.max - kTolerance);
  EXPECT_LE(error.farthest.distance - dense.max, dense.resolution);
  EXPECT_LE(std::abs(error.farthest.point.angle - dense.max_angle), dense.spacing);
  EXPECT_GT(error.farthest.signed_distance, 0.0);  // here the boundary bulges outwards
  // In the bracket of the best sample's neighbours.
  EXPECT_GE(error.farthest.point.angle, error.farthest.lower);
  EXPECT_LE(error.farthest.point.angle, error.farthest.upper);
  std::cout << "dense scan: max |r - 1| = " << dense.max << " at " << dense.max_angle
            << ", resolution " << dense.resolution
            << "; located - dense = " << error.farthest.distance - dense.max << "\n";

  // A fine scan about the located angle (41 rays over two dense spacings) finds nothing
  // farther, to the rays' noise: the maximum is located to the ray tolerance, finer than
  // the dense scan resolves it.
  BisectionOptions fine;
  fine.tolerance = kTolerance;
  const BisectionRaySearch rays(*problem_, fine);
  double fine_max = 0.0;
  for (int k = -20; k <= 20; ++k) {
    const BisectionRayPoint ray = rays.solve(error.farthest.point.angle + dense.spacing * k / 20.0);
    ASSERT_TRUE(ray.point.ok) << ray.point.failure;
    fine_max = std::max(fine_max, std::abs(ray.point.radius - 1.0));
  }
  EXPECT_LE(fine_max, error.farthest.distance + 2.0 * kTolerance);
  EXPECT_GE(fine_max, error.farthest.distance - 2.0 * kTolerance);  // k = 0: the same ray
  std::cout << "fine scan: max |r - 1| - located = " << fine_max - error.farthest.distance << "\n";

  // Cheaper than the 32 sampled rays themselves.
  EXPECT_LT(error.integrations, samples_->summary.integrations) << error.BriefReport();
}

// The boundary crosses the trace (r - 1 changes sign between rays): the nearest point is
// on the trace to the rays' tolerance, and no dense ray is nearer than it.
TEST_F(LinearErrorOnTheRotatingBall, NearestIsACrossingOfTheTrace) {
  const LinearErrorSummary error = locate_linear_error(*problem_, *samples_, options());
  expect_consistent(error.nearest, reference_ellipse(*problem_));
  EXPECT_TRUE(error.nearest.converged()) << to_string(error.nearest.stop);
  EXPECT_LE(error.nearest.distance, kTolerance) << error.BriefReport();
  EXPECT_EQ(error.nearest.candidates, 1);  // one crossing is enough
  EXPECT_LE(error.nearest.distance, scan(dense_rays()).min + kTolerance);
  EXPECT_LE(error.nearest.section_distance, 1e-8 * reference_ellipse(*problem_).semi_axes()[0]);
}

// With the energy measured by H2 (the quadratic mode) the boundary of the rotating ball lies
// inside the linear trace all round: the nearest point is a smooth minimum of |r - 1|, not
// a crossing, and both extrema agree with a dense scan of 2048 rays to its resolution.
TEST(LinearError, NearestWithoutACrossingAgreesWithADenseScan) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  const TransitProblem problem = c.problem(EnergyMode::kQuadratic);
  BisectionOptions options;
  options.tolerance = kTolerance;
  options.rays = 32;
  const TransitBoundary samples = bisection_boundary(problem, options);
  options.rays = 2048;
  const TransitBoundary dense_boundary = bisection_boundary(problem, options);
  ASSERT_TRUE(samples.closed()) << samples.message;
  ASSERT_TRUE(dense_boundary.closed()) << dense_boundary.message;
  const DenseScan dense = scan(dense_boundary);
  for (const BoundaryPoint& p : dense_boundary.points) ASSERT_LT(p.radius, 1.0) << p.angle;

  LinearErrorOptions o;
  o.bisection.tolerance = kTolerance;
  const LinearErrorSummary error = locate_linear_error(problem, samples, o);
  std::cout << error.BriefReport() << "\n";
  EXPECT_TRUE(error.converged()) << error.BriefReport();
  expect_consistent(error.nearest, reference_ellipse(problem));
  expect_consistent(error.farthest, reference_ellipse(problem));
  EXPECT_LT(error.nearest.signed_distance, 0.0);
  EXPECT_GT(error.nearest.distance, 1e-4);  // not on the trace
  EXPECT_LE(error.nearest.distance, min_sampled_distance(samples) + kTolerance);
  EXPECT_LE(error.nearest.distance, dense.min + kTolerance);
  EXPECT_LE(dense.min - error.nearest.distance, dense.resolution);
  EXPECT_LE(std::abs(error.nearest.point.angle - dense.min_angle), dense.spacing);
  EXPECT_GE(error.farthest.distance, max_sampled_distance(samples) - kTolerance);
  EXPECT_GE(error.farthest.distance, dense.max - kTolerance);
  EXPECT_LE(error.farthest.distance - dense.max, dense.resolution);
  EXPECT_LE(std::abs(error.farthest.point.angle - dense.max_angle), dense.spacing);
  std::cout << "dense scan: min |r - 1| = " << dense.min << " at " << dense.min_angle << ", max "
            << dense.max << " at " << dense.max_angle << ", resolution " << dense.resolution
            << "; located - dense: nearest " << error.nearest.distance - dense.min << ", farthest "
            << error.farthest.distance - dense.max << "\n";
}

// Coarse samples (8 rays, alone or with the gaps filled to 32 rays) and the boundary of
// another method (the stable manifold, 16 points) seed searches that end at the same
// farthest point: the truth is the bisection's.
TEST_F(LinearErrorOnTheRotatingBall, OtherSamplesFindTheSameFarthestPoint) {
  const LinearErrorSummary reference = locate_linear_error(*problem_, *samples_, options());
  EXPECT_EQ(reference.filled, 0);  // 32 rays are max_spacing apart
  BisectionOptions coarse;
  coarse.rays = 8;
  coarse.tolerance = kTolerance;
  const TransitBoundary coarse_boundary = bisection_boundary(*problem_, coarse);
  LinearErrorOptions alone = options();
  alone.max_spacing = 2 * std::numbers::pi;
  const LinearErrorSummary from_coarse = locate_linear_error(*problem_, coarse_boundary, alone);
  EXPECT_EQ(from_coarse.filled, 0);
  const LinearErrorSummary from_filled = locate_linear_error(*problem_, coarse_boundary, options());
  EXPECT_EQ(from_filled.filled, 24);
  ManifoldBoundaryOptions manifold;
  manifold.points = 16;
  const TransitBoundary manifold_boundary = stable_manifold_boundary(*problem_, manifold);
  ASSERT_TRUE(manifold_boundary.closed()) << manifold_boundary.message;
  const LinearErrorSummary from_manifold =
      locate_linear_error(*problem_, manifold_boundary, options());
  for (const LinearErrorSummary* e : {&from_coarse, &from_filled, &from_manifold}) {
    EXPECT_TRUE(e->farthest.converged()) << e->BriefReport();
    EXPECT_NEAR(e->farthest.distance, reference.farthest.distance, kTolerance) << e->BriefReport();
    EXPECT_NEAR(e->farthest.point.angle, reference.farthest.point.angle, 1e-4);
  }
  // Eight rays leave several sampled maxima within the margin: each is searched.
  EXPECT_GT(from_coarse.farthest.candidates, 1) << from_coarse.BriefReport();
  EXPECT_GT(from_coarse.margin, reference.margin);
}

// A gap in the samples over the farthest point (here rays that failed): the gap's own rays
// find it again, the samples alone cannot.
TEST_F(LinearErrorOnTheRotatingBall, GapsInTheSamplesAreFilled) {
  const LinearErrorSummary reference = locate_linear_error(*problem_, *samples_, options());
  TransitBoundary gap = *samples_;
  for (BoundaryPoint& p : gap.points) {
    if (p.angle > 2.5 && p.angle < 4.5) p.ok = false;  // the farthest point is at 3.78
  }
  const LinearErrorSummary filled = locate_linear_error(*problem_, gap, options());
  EXPECT_EQ(filled.samples, 22);
  EXPECT_EQ(filled.filled, 10);  // 2.16 rad between the rays left, 11 gaps of max_spacing
  EXPECT_NEAR(filled.farthest.distance, reference.farthest.distance, kTolerance)
      << filled.BriefReport();
  LinearErrorOptions alone = options();
  alone.max_spacing = 2 * std::numbers::pi;
  const LinearErrorSummary missed = locate_linear_error(*problem_, gap, alone);
  EXPECT_LT(missed.farthest.distance, reference.farthest.distance - 1e-4) << missed.BriefReport();
}

// A search cut short reports it: max_evaluations = 2 cannot converge.
TEST_F(LinearErrorOnTheRotatingBall, ASearchCutShortSaysSo) {
  LinearErrorOptions o = options();
  o.max_evaluations = 2;
  const LinearErrorSummary error = locate_linear_error(*problem_, *samples_, o);
  EXPECT_EQ(error.farthest.stop, ExtremumStop::kMaxEvaluations) << error.BriefReport();
  EXPECT_FALSE(error.converged());
  EXPECT_EQ(error.stop(), ExtremumStop::kMaxEvaluations);
  EXPECT_EQ(error.farthest.evaluations, 2 * error.farthest.candidates);
  EXPECT_TRUE(error.farthest.found);
  EXPECT_GE(error.farthest.distance, max_sampled_distance(*samples_) - kTolerance);
}

// A ray that fails ends its search with the ray's reason: with a time limit of 1 every
// orbit near the boundary is still in the neck (the start point transits quickly).
TEST_F(LinearErrorOnTheRotatingBall, AFailedRayEndsTheSearchWithItsReason) {
  LinearErrorOptions o = options();
  o.bisection.neck.time_limit = 1.0;
  const LinearErrorSummary error = locate_linear_error(*problem_, *samples_, o);
  EXPECT_FALSE(error.farthest.found);
  EXPECT_EQ(error.farthest.stop, ExtremumStop::kRayFailed);
  EXPECT_NE(error.farthest.message.find("time limit"), std::string::npos) << error.farthest.message;
  EXPECT_FALSE(error.converged());
}

TEST(LinearError, RejectsBadInput) {
  const testing::SaddleCase c(testing::ball(1.0, 0.5), 0.01, -0.02, false);
  const TransitProblem problem = c.problem();
  BisectionOptions few;
  few.rays = 6;
  few.tolerance = 1e-6;
  const TransitBoundary samples = bisection_boundary(problem, few);
  auto message = [&](const LinearErrorOptions& o, const TransitBoundary& b) {
    return testing::message_of([&] { locate_linear_error(problem, b, o); });
  };
  LinearErrorOptions o;
  o.angle_tolerance = 0.0;
  EXPECT_NE(message(o, samples).find("angle_tolerance must be a finite number > 0, got 0"),
            std::string::npos);
  o = {};
  o.angle_tolerance = NAN;
  EXPECT_NE(message(o, samples).find("angle_tolerance"), std::string::npos);
  o = {};
  o.max_evaluations = 1;
  EXPECT_NE(message(o, samples).find("max_evaluations must be >= 2, got 1"), std::string::npos);
  o = {};
  o.max_spacing = 0.0;
  EXPECT_NE(message(o, samples).find("max_spacing must be a finite number > 0, got 0"),
            std::string::npos);
  o = {};
  o.max_candidates = 0;
  EXPECT_NE(message(o, samples).find("max_candidates must be >= 1, got 0"), std::string::npos);
  o = {};
  o.bisection.tolerance = -1.0;
  EXPECT_NE(message(o, samples).find("tolerance -1 is not a usable boundary tolerance"),
            std::string::npos);
  o = {};
  o.bisection.center = reference_ellipse(problem).center;
  EXPECT_NE(message(o, samples).find("center must be unset"), std::string::npos);
  // Too few points to bracket anything.
  TransitBoundary two = samples;
  for (std::size_t k = 2; k < two.points.size(); ++k) two.points[k].ok = false;
  EXPECT_NE(message({}, two).find("at least 3 found boundary points"), std::string::npos);
  // No linear trace: the section beyond the damped ellipsoid's reach.
  const testing::SaddleCase far(testing::ball(0.0, 0.5), 0.01, -5.0, false);
  EXPECT_NE(testing::message_of([&] {
              locate_linear_error(far.problem(), samples);
            }).find("needs the linear trace"),
            std::string::npos);
}

TEST(LinearError, StopsHaveNames) {
  EXPECT_EQ(to_string(ExtremumStop::kAngleTolerance), "angle tolerance");
  EXPECT_EQ(to_string(ExtremumStop::kOnTheTrace), "on the trace");
  EXPECT_EQ(to_string(ExtremumStop::kMaxEvaluations), "max evaluations");
  EXPECT_EQ(to_string(ExtremumStop::kRayFailed), "ray failed");
  EXPECT_TRUE(converged(ExtremumStop::kBracketResolved));
  EXPECT_FALSE(converged(ExtremumStop::kRoundoffLimited));
  EXPECT_FALSE(converged(ExtremumStop::kOptimizerFailure));
}

// --- N degrees of freedom: the directions on the sphere S^(2N-3).

// An N-DOF extremum's numbers agree with its point: distance = |signed| = |r - 1|, the point
// on the ray of its direction at radius r in the trace's principal normalized coordinates.
void expect_consistent_n(const LinearErrorExtremum& e, const TransitProblem& problem) {
  ASSERT_TRUE(e.found) << e.message;
  const HyperEllipsoid& trace = problem.linear_trace().ellipsoid;
  EXPECT_EQ(e.signed_distance, e.point.radius - 1.0);
  EXPECT_EQ(e.distance, std::abs(e.signed_distance));
  EXPECT_NEAR(e.point.direction.norm(), 1.0, 1e-14);
  const Eigen::VectorXd x =
      trace.center +
      e.point.radius * (trace.axes * trace.semi_axes.asDiagonal() * e.point.direction);
  EXPECT_LT((x - e.point.point).norm(), 1e-14 * trace.semi_axes.maxCoeff());
  EXPECT_NEAR(e.section_distance,
              e.distance * (trace.axes * trace.semi_axes.asDiagonal() * e.point.direction).norm(),
              1e-15);
  EXPECT_EQ(e.point.state.size(), 2 * problem.saddle().degrees_of_freedom());
  EXPECT_GT(e.evaluations, 0);
  EXPECT_GE(e.candidates, 1);
}

TransitProblem sun_jupiter(const char* model, double h, double d) {
  const ModelEntry& entry = find_model(model);
  const ParameterValues values =
      entry.resolve({{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "1e-3"}});
  return make_transit_problem(entry, values, "L1", 0, d, h);
}

// rotating_saddle with a = 0 is exactly quadratic: its boundary is the linear trace on every
// ray of S^3, so the located error is zero to the rays' tolerance, conservative or damped,
// from the bisection's samples or the stable manifold's.
TEST(LinearErrorN, IsZeroOnTheQuadraticRotatingSaddle) {
  const ModelEntry& entry = find_model("rotating_saddle");
  for (const char* c : {"0", "0.1"}) {
    const TransitProblem problem =
        make_transit_problem(entry, entry.resolve({{"a", "0"}, {"c", c}}), "saddle", 0, -0.2, 0.01);
    ASSERT_EQ(problem.linear_trace().ellipsoid.dimension(), 4);
    LinearErrorOptions options;
    options.bisection.rays = 32;
    options.bisection.tolerance = kTolerance;
    options.bisection.threads = 2;
    std::vector<TransitBoundary> samples = {bisection_boundary(problem, options.bisection)};
    if (std::string(c) != "0") {
      ManifoldShootingOptions manifold;
      manifold.rays = 32;
      manifold.threads = 2;
      samples.push_back(stable_manifold_boundary(problem, manifold));
    }
    for (const TransitBoundary& b : samples) {
      ASSERT_EQ(b.stop, BoundaryStop::kComplete) << b.message;
      const LinearErrorSummary error = locate_linear_error(problem, b, options);
      expect_consistent_n(error.farthest, problem);
      expect_consistent_n(error.nearest, problem);
      EXPECT_TRUE(error.converged()) << error.BriefReport();
      EXPECT_LE(error.farthest.distance, 2 * kTolerance) << error.BriefReport();
      EXPECT_LE(error.nearest.distance, error.farthest.distance);
      EXPECT_EQ(error.dimension, 4);
      EXPECT_EQ(error.samples, 32);
      EXPECT_EQ(error.max_spacing, LinearErrorOptions::kSphereMaxSpacing);
      EXPECT_GT(error.filled, 0);  // 32 directions leave gaps of S^3 wider than 1 rad
      EXPECT_EQ(error.evaluations,
                error.filled + error.farthest.evaluations + error.nearest.evaluations);
      std::cout << "quadratic rotating saddle, c = " << c << ", " << to_string(b.method) << ": "
                << error.BriefReport() << "\n";
    }
  }
}

// Sun-Jupiter with internal drag at L1 (h = 1e-4, dx = -0.01): the spatial problem is
// symmetric in z, and its farthest point lies in the plane z = p_z = 0, so it is the planar
// problem's farthest point: the same |r - 1| as the PCR3BP's, located on the 2-DOF stack and
// on the N-DOF stack (n = 2, the circle), to the rays' tolerance. No ray of a dense set
// around the spatial farthest point is farther by more than the tolerance.
class LinearErrorOnTheSpatialCr3bp : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    problem_ = new TransitProblem(sun_jupiter("cr3bp", 1e-4, -0.01));
    LinearErrorOptions o = options();
    samples_ = new TransitBoundary(bisection_boundary(*problem_, o.bisection));
    error_ = new LinearErrorSummary(locate_linear_error(*problem_, *samples_, o));
    std::cout << "spatial cr3bp: " << error_->BriefReport() << "\n";
  }
  static void TearDownTestSuite() {
    delete error_;
    delete samples_;
    delete problem_;
  }
  static LinearErrorOptions options() {
    LinearErrorOptions o;
    o.bisection.rays = 64;
    o.bisection.tolerance = kTolerance;
    o.bisection.threads = 2;
    return o;
  }
  static TransitProblem* problem_;
  static TransitBoundary* samples_;
  static LinearErrorSummary* error_;
};

TransitProblem* LinearErrorOnTheSpatialCr3bp::problem_ = nullptr;
TransitBoundary* LinearErrorOnTheSpatialCr3bp::samples_ = nullptr;
LinearErrorSummary* LinearErrorOnTheSpatialCr3bp::error_ = nullptr;

TEST_F(LinearErrorOnTheSpatialCr3bp, FarthestBoundsTheSamplesAndADenseSetAroundIt) {
  const LinearErrorSummary& error = *error_;
  ASSERT_EQ(samples_->stop, BoundaryStop::kComplete) << samples_->message;
  expect_consistent_n(error.farthest, *problem_);
  expect_consistent_n(error.nearest, *problem_);
  EXPECT_TRUE(error.converged()) << error.BriefReport();
  EXPECT_EQ(error.dimension, 4);
  EXPECT_GE(error.farthest.distance, max_sampled_distance(*samples_) - kTolerance);
  EXPECT_GT(error.farthest.distance, max_sampled_distance(*samples_) + 1e-3);  // between rays
  EXPECT_LE(error.nearest.distance, min_sampled_distance(*samples_) + kTolerance);
  EXPECT_LE(error.nearest.distance, kTolerance);  // the boundary crosses the trace
  // Rays in 200 quasi-uniform directions within 0.05 rad of the farthest one.
  const BisectionRaySearch rays(*problem_, options().bisection);
  const Eigen::VectorXd u0 = error.farthest.point.direction;
  double dense = 0.0;
  int solved = 0;
  for (const Eigen::VectorXd& v : sphere_directions(4, 200)) {
    const Eigen::VectorXd tangent = v - v.dot(u0) * u0;
    const double angle = 0.05 * std::abs(v.dot(u0));  // spread over the cap
    const Eigen::VectorXd u = std::cos(angle) * u0 + std::sin(angle) * tangent.normalized();
    const BisectionRayPoint ray = rays.solve(u);
    ASSERT_TRUE(ray.point.ok) << ray.point.failure;
    dense = std::max(dense, std::abs(ray.point.radius - 1.0));
    ++solved;
  }
  EXPECT_EQ(solved, 200);
  EXPECT_LE(dense, error.farthest.distance + 2 * kTolerance);
  EXPECT_GE(dense, error.farthest.distance - 1e-4);  // the cap holds the maximum
}

TEST_F(LinearErrorOnTheSpatialCr3bp, FarthestIsThePlanarProblemsOnBothStacks) {
  const LinearErrorSummary& spatial = *error_;
  // The state's z and p_z (coordinates x, y, z, px, py, pz) vanish: a planar orbit.
  const Eigen::VectorXd& z = spatial.farthest.point.state;
  const double size = problem_->linear_trace().ellipsoid.semi_axes.maxCoeff();
  EXPECT_LT(std::abs(z[2]), 1e-5 * size) << z.transpose();
  EXPECT_LT(std::abs(z[5]), 1e-5 * size) << z.transpose();

  const TransitProblem planar_n = sun_jupiter("pcr3bp", 1e-4, -0.01);
  ASSERT_EQ(planar_n.linear_trace().ellipsoid.dimension(), 2);
  LinearErrorOptions o = options();
  o.bisection.rays = 32;
  const LinearErrorSummary on_n =
      locate_linear_error(planar_n, bisection_boundary(planar_n, o.bisection), o);
  const ModelEntry& pcr3bp = find_model("pcr3bp");
  const TransitProblem planar = make_transit_problem(
      pcr3bp, pcr3bp.resolve({{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "1e-3"}}),
      "L1", "dx=-0.01", 1e-4);
  const LinearErrorSummary on_2 =
      locate_linear_error(planar, bisection_boundary(planar, o.bisection), o);
  for (const LinearErrorSummary* e : {&on_n, &on_2}) {
    EXPECT_TRUE(e->converged()) << e->BriefReport();
    EXPECT_EQ(e->dimension, 2);
    EXPECT_NEAR(e->farthest.distance, spatial.farthest.distance, 2 * kTolerance)
        << e->BriefReport();
    const Eigen::VectorXd& u = e->farthest.point.direction;
    EXPECT_NEAR(
        std::remainder(e->farthest.point.angle - std::atan2(u[1], u[0]), 2 * std::numbers::pi), 0.0,
        1e-12);
  }
  expect_consistent_n(on_n.farthest, planar_n);
  // The same boundary point in the section's coordinates (x, px on both).
  EXPECT_LT((on_n.farthest.point.point - on_2.farthest.point.point).norm(), 1e-4 * size);
}

TEST_F(LinearErrorOnTheSpatialCr3bp, OtherSamplesFindTheSameFarthestPoint) {
  // The stable manifold's points, and a coarse boundary whose gaps are filled.
  ManifoldShootingOptions manifold;
  manifold.rays = 64;
  manifold.threads = 2;
  const TransitBoundary from_manifold = stable_manifold_boundary(*problem_, manifold);
  ASSERT_EQ(from_manifold.stop, BoundaryStop::kComplete) << from_manifold.message;
  const LinearErrorSummary a = locate_linear_error(*problem_, from_manifold, options());
  LinearErrorOptions coarse = options();
  coarse.bisection.rays = 12;
  const LinearErrorSummary b =
      locate_linear_error(*problem_, bisection_boundary(*problem_, coarse.bisection), options());
  EXPECT_GT(b.filled, 12);  // 12 directions leave most of S^3 farther than 0.5 rad
  for (const LinearErrorSummary* e : {&a, &b}) {
    EXPECT_NEAR(e->farthest.distance, error_->farthest.distance, 2 * kTolerance)
        << e->BriefReport();
  }
}

TEST_F(LinearErrorOnTheSpatialCr3bp, ASearchCutShortSaysSo) {
  LinearErrorOptions o = options();
  o.max_evaluations = 2;
  const LinearErrorSummary error = locate_linear_error(*problem_, *samples_, o);
  EXPECT_FALSE(error.converged());
  EXPECT_EQ(error.farthest.stop, ExtremumStop::kMaxEvaluations) << error.BriefReport();
  EXPECT_EQ(error.stop(), ExtremumStop::kMaxEvaluations);
  EXPECT_GE(error.farthest.distance, max_sampled_distance(*samples_) - kTolerance);
}

TEST_F(LinearErrorOnTheSpatialCr3bp, RejectsBadInput) {
  TransitBoundary four = *samples_;
  for (std::size_t k = 4; k < four.points.size(); ++k) four.points[k].ok = false;
  EXPECT_NE(testing::message_of([&] {
              locate_linear_error(*problem_, four, options());
            }).find("at least 5 found boundary points away from the centre, got 4"),
            std::string::npos);
  LinearErrorOptions o = options();
  o.max_spacing = -1.0;
  EXPECT_NE(testing::message_of([&] {
              locate_linear_error(*problem_, *samples_, o);
            }).find("max_spacing must be a finite number > 0, got -1"),
            std::string::npos);
  const BisectionRaySearch rays(*problem_, options().bisection);
  EXPECT_NE(testing::message_of([&] {
              rays.solve(Eigen::Vector2d(1.0, 0.0));
            }).find("the direction must be a finite nonzero 4-vector"),
            std::string::npos);
  EXPECT_NE(testing::message_of([&] {
              rays.solve(Eigen::VectorXd::Zero(4));
            }).find("the direction must be a finite nonzero 4-vector"),
            std::string::npos);
}

// The N-DOF ray search is the bisection's own: a boundary's direction solved again gives its
// point bit for bit.
TEST_F(LinearErrorOnTheSpatialCr3bp, TheRaySearchIsTheBoundarysRay) {
  const BisectionRaySearch rays(*problem_, options().bisection);
  for (std::size_t k : {0u, 17u, 63u}) {
    const BoundaryPoint& p = samples_->points[k];
    const BisectionRayPoint again = rays.solve(p.direction);
    EXPECT_EQ(again.point.radius, p.radius);
    EXPECT_EQ(again.point.point, p.point);
    EXPECT_EQ(again.point.integrations, p.integrations);
  }
}

}  // namespace
}  // namespace escape
