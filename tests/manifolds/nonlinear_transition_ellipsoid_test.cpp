#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>

#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/linear_comparison.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/neck_coordinate.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

constexpr double kH = 0.01;

// On the linearization run as a nonlinear model, W^s ∩ {E = h} is the linear ellipsoid
// E^s ∩ {H2 = h} and its trace the linear one. (The backward flight from exp(A tau) q
// returns onto q only up to the growth of the start's round-off in the fast stable
// direction, ~exp((beta2 - delta) tau) * 1e-12: a slide along the ellipsoid.)
TEST(TwoDofNonlinearTransitionEllipsoid, ReproducesTheLinearEllipsoidOnTheLinearizedModel) {
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, true);
  const TwoDofNonlinearTransitionEllipsoid ellipsoid(*c.system, c.general, kH);
  const TwoDofEllipsoidSurface surface = ellipsoid.surface(5, 6);
  ASSERT_EQ(surface.summary.points_ok, 30) << surface.summary.BriefReport();
  const State& n = c.saddle.normal_form.damped.unstable_left;
  double slide = 0.0;
  for (const TwoDofEllipsoidPoint& p : surface.points) {
    const State dz = p.state - c.saddle.state();
    EXPECT_NEAR(c.saddle.linearization.quadratic_energy(dz), kH, 1e-14);
    EXPECT_LT(std::abs(n.dot(dz)), 1e-10 * dz.norm()) << p.polar << " " << p.azimuth;
    slide = std::max(slide, (p.state - p.linear).norm() / dz.norm());
  }
  EXPECT_LT(slide, 1e-2);
  RecordProperty("max_relative_slide_along_the_ellipsoid", format_number(slide));
  std::cout << "linearized ball: points slide along the ellipsoid by up to " << slide
            << " (relative)\n";
  const TwoDofSectionTrace linear = c.linear_trace();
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
TEST(TwoDofNonlinearTransitionEllipsoid, SurfacePointsHaveEnergyHAndLieOnTheStableManifold) {
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, false);
  const TwoDofNonlinearTransitionEllipsoid ellipsoid(*c.system, c.general, kH);
  const TwoDofEllipsoidSurface surface = ellipsoid.surface(5, 6);
  ASSERT_EQ(surface.summary.points_ok, 30) << surface.summary.BriefReport();
  const State& eq = c.saddle.state();
  const TwoDofDampedSpectrum& damped = c.saddle.normal_form.damped;
  const State u1 = damped.basis.col(0).normalized();
  const State& n = damped.unstable_left;
  double max_xi = 0.0;
  const NeckCoordinate xi(c.general);
  for (const TwoDofEllipsoidPoint& p : surface.points)
    max_xi = std::max(max_xi, std::abs(xi(p.state)));
  const NeckClassifier neck(*c.system, c.general, testing::neck_options(5.0 * max_xi));
  double worst_return = 0.0;
  for (const TwoDofEllipsoidPoint& p : surface.points) {
    EXPECT_LE(std::abs(ellipsoid.energy_of(p.state) - kH), 1e-10) << p.polar << " " << p.azimuth;
    const double size = (p.state - eq).norm();
    // Forward over the flight time.
    const TwoDofFlowResult f = integrate(*c.system, p.state, 0.0, p.flight_time);
    ASSERT_TRUE(f.ok()) << f.message;
    const State end = f.z_final - eq;
    EXPECT_LT(end.norm(), 0.7 * size);
    EXPECT_LT(std::abs(n.dot(end)), 1e-5 * size);
    worst_return = std::max(worst_return, (f.z_final - p.start).norm() / size);
    const TwoDofFlowResult g = integrate(*c.system, p.state + 1e-5 * size * u1, 0.0, p.flight_time);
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
TEST(TwoDofNonlinearTransitionEllipsoid, TraceIsTheBisectionBoundary) {
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, false);
  const TwoDofNonlinearTransitionEllipsoid ellipsoid(*c.system, c.general, kH);
  const TransitBoundary trace = ellipsoid.trace(c.plane, 24);
  ASSERT_TRUE(trace.closed()) << trace.message;
  EXPECT_EQ(trace.ellipsoid->summary.toward_saddle_fraction, 1.0);
  for (const EllipsoidMeridian& p : trace.ellipsoid->meridians) {
    EXPECT_LE(std::abs(p.energy_residual), 1e-10);
    EXPECT_LE(std::abs(p.section_residual), 1e-15);
  }
  const TwoDofSectionTrace linear = c.linear_trace();
  const EnergySection section(*c.system, c.general, c.plane, kH, EnergyMode::kFull);
  const NeckClassifier neck(*c.system, c.general, testing::neck_options(0.2));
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
TEST(TwoDofNonlinearTransitionEllipsoid, ReachDecidesWhetherTheSectionIsCut) {
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, false);
  const TwoDofNonlinearTransitionEllipsoid ellipsoid(*c.system, c.general, kH);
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

TEST(TwoDofNonlinearTransitionEllipsoid, RejectsBadInput) {
  const testing::SaddleCase conservative(testing::ball(1.0, 0.0), kH, -0.02, false);
  EXPECT_THROW(TwoDofNonlinearTransitionEllipsoid(*conservative.system, conservative.general, kH),
               std::invalid_argument);
  const testing::SaddleCase c(testing::ball(1.0, 2.0), kH, -0.02, false);
  EXPECT_THROW(TwoDofNonlinearTransitionEllipsoid(*c.system, c.general, 0.0),
               std::invalid_argument);
  TwoDofNonlinearEllipsoidOptions options;
  options.threads = -1;
  EXPECT_THROW(TwoDofNonlinearTransitionEllipsoid(*c.system, c.general, kH, options),
               std::invalid_argument);
  // The 2-DOF construction needs the fixed-size system of a 2-DOF model, and says so.
  const ModelEntry& spatial = find_model("cr3bp");
  const ParameterValues values = spatial.resolve({{"drag", "internal"}, {"c_h", "0.001"}});
  const auto system3 = spatial.make_system(values);
  const Saddle saddle3 = analyze_saddle(*system3, find_equilibrium(spatial, values, "L1").guess);
  try {
    const TwoDofNonlinearTransitionEllipsoid e3(*system3, saddle3, kH);
    FAIL() << "a 3-DOF system was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 degrees of freedom"), std::string::npos) << e.what();
  }
  const TwoDofNonlinearTransitionEllipsoid ellipsoid(*c.system, c.general, kH);
  EXPECT_THROW(ellipsoid.surface(2, 8), std::invalid_argument);
  EXPECT_THROW(ellipsoid.trace(c.plane, 2), std::invalid_argument);
  EXPECT_THROW(ellipsoid.reach(0, 0), std::invalid_argument);
}

// --- N degrees of freedom.

struct CaseN {
  const char* name;
  const char* model;
  const char* equilibrium;
  std::map<std::string, std::string> settings;
  double energy;
  double displacement;
};

TransitProblem problem_of(const CaseN& k) {
  const ModelEntry& entry = find_model(k.model);
  return make_transit_problem(entry, entry.resolve(k.settings), k.equilibrium, 0, k.displacement,
                              k.energy);
}

// Whether the state of energy h on the section at radius r along the direction u (the
// trace's normalized coordinates) transits.
bool transits(const TransitProblem& problem, const NeckClassifier& neck,
              const Eigen::VectorXd& direction, double radius) {
  const HyperEllipsoid& e = problem.linear_trace().ellipsoid;
  const auto z = problem.energy_section().state(e.center + e.axes * e.semi_axes.asDiagonal() *
                                                               (radius * direction));
  if (!z) return false;
  const NeckOutcome o = neck.classify(*z).outcome;
  return o == NeckOutcome::kTransitRight || o == NeckOutcome::kTransitLeft;
}

// The bisection's radius along u (its criterion: transit inside, none outside), searched in
// [r / 2, 2 r] to `tolerance` in r by plain bisection.
double bisection_radius(const TransitProblem& problem, const NeckClassifier& neck,
                        const Eigen::VectorXd& direction, double guess, double tolerance) {
  double inside = 0.5 * guess, outside = 2.0 * guess;
  EXPECT_TRUE(transits(problem, neck, direction, inside));
  EXPECT_FALSE(transits(problem, neck, direction, outside));
  while (outside - inside > tolerance) {
    const double mid = 0.5 * (inside + outside);
    (transits(problem, neck, direction, mid) ? inside : outside) = mid;
  }
  return 0.5 * (inside + outside);
}

class EllipsoidNOnTheBisectionBoundary : public ::testing::TestWithParam<CaseN> {};

// On damped 3-DOF saddles every meridian cuts the section, at energy h and on the section to
// round-off, and each point's radius is the bisection's along its own direction (transit
// inside, none outside, searched to 1e-11) to 1e-9: the points lie on W^s.
TEST_P(EllipsoidNOnTheBisectionBoundary, AlongEachPointsDirection) {
  const CaseN& k = GetParam();
  const TransitProblem problem = problem_of(k);
  constexpr int kRays = 12;
  const TransitBoundary b = nonlinear_ellipsoid_boundary(problem, kRays);
  ASSERT_EQ(b.stop, BoundaryStop::kComplete) << b.message;
  EXPECT_EQ(b.method, BoundaryMethod::kEllipsoid);
  EXPECT_EQ(b.frame, DirectionFrame::kPrincipal);
  ASSERT_TRUE(b.ellipsoid);
  const EllipsoidTraceSummary& s = b.ellipsoid->summary;
  EXPECT_EQ(s.points_ok, kRays);
  EXPECT_EQ(s.toward_saddle_fraction, 1.0);
  EXPECT_LE(s.max_energy_residual, 1e-10 * k.energy);
  EXPECT_EQ(b.summary.integrations, s.integrations);
  NeckOptions neck_options = problem.neck();
  neck_options.time_limit = 600.0 / problem.saddle().normal_form.lambda;
  const NeckClassifier neck(problem.system(), problem.saddle(), neck_options);
  const std::vector<Eigen::VectorXd> asked = sphere_directions(4, kRays);
  double worst = 0.0;
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const BoundaryPoint& p = b.points[i];
    ASSERT_TRUE(p.ok) << p.failure;
    EXPECT_NEAR(p.state[0], problem.saddle().state()[0] + k.displacement, 1e-14);
    EXPECT_NEAR(problem.energy_section().energy_of(p.state), k.energy, 1e-10 * k.energy);
    EXPECT_NEAR(p.direction.norm(), 1.0, 1e-14);
    EXPECT_LT((b.linear_point(p.radius * p.direction) - p.point).norm(), 1e-14);
    // Near the ray it was asked for (the meridian's cut is not on it).
    EXPECT_GT(p.direction.dot(asked[i]), 0.5);
    EXPECT_EQ(b.ellipsoid->meridians[i].direction, asked[i]);
    const double r = bisection_radius(problem, neck, p.direction, p.radius, 1e-11);
    worst = std::max(worst, std::abs(r - p.radius));
    EXPECT_NEAR(p.radius, r, 1e-9) << "point " << i;
  }
  // Not the linear trace: there is a difference to resolve.
  EXPECT_GT(compare_with_linear(b).max_relative_error, 1e-3);
  RecordProperty("worst_radius_difference", format_number(worst));
  RecordProperty("flights_per_point", format_number(static_cast<double>(s.integrations) / kRays));
}

INSTANTIATE_TEST_SUITE_P(
    DampedSaddles, EllipsoidNOnTheBisectionBoundary,
    ::testing::Values(CaseN{"cr3bp_sun_jupiter_internal",
                            "cr3bp",
                            "L1",
                            {{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "0.1"}},
                            1e-4,
                            -0.01},
                      CaseN{"cr3bp_earth_moon_internal",
                            "cr3bp",
                            "L1",
                            {{"preset", "earth-moon"}, {"drag", "internal"}, {"c_h", "0.3"}},
                            1e-4,
                            -0.01},
                      CaseN{"rotating_saddle_quartic_internal",
                            "rotating_saddle",
                            "saddle",
                            {{"a", "1"}, {"c", "0.1"}},
                            0.01,
                            -0.2}),
    [](const ::testing::TestParamInfo<CaseN>& param_info) {
      return std::string(param_info.param.name);
    });

// The spatial CR3BP on meridians through directions of the planar subspace (z = pz = 0) stays
// in it (z = pz = 0 is invariant and the meridians are H2-orthogonal to the vertical modes),
// and its points are those of the planar PCR3BP's ellipsoid (the N-DOF method on the 2-DOF
// model) on the meridians through the same points of the linear trace.
TEST(NonlinearTransitionEllipsoid, SpatialCr3bpInThePlaneIsThePlanarEllipsoid) {
  const std::map<std::string, std::string> drag = {{"drag", "internal"}, {"c_h", "0.1"}};
  const ModelEntry& spatial_model = find_model("cr3bp");
  const ModelEntry& planar_model = find_model("pcr3bp");
  constexpr double kEnergy = 1e-4, kDisplacement = -0.01;
  const TransitProblem spatial = make_transit_problem(spatial_model, spatial_model.resolve(drag),
                                                      "L1", 0, kDisplacement, kEnergy);
  const TransitProblem planar = make_transit_problem(planar_model, planar_model.resolve(drag), "L1",
                                                     0, kDisplacement, kEnergy);
  // Free coordinates: spatial (y, z, py, pz), planar (y, py).
  const HyperEllipsoid& e3 = spatial.linear_trace().ellipsoid;
  const HyperEllipsoid& e2 = planar.linear_trace().ellipsoid;
  ASSERT_LT(std::abs(e3.center[1]) + std::abs(e3.center[3]), 1e-15);
  std::vector<Eigen::VectorXd> directions3, directions2;
  for (int k = 0; k < 8; ++k) {
    // The linear trace's point at angle t in the planar trace, in both problems.
    const double t = 2.0 * std::numbers::pi * (k + 0.3) / 8;
    const Eigen::VectorXd x2 = e2.point(Eigen::Vector2d(std::cos(t), std::sin(t)));
    Eigen::VectorXd x3(4);
    x3 << x2[0], 0.0, x2[1], 0.0;
    EXPECT_NEAR(e3.level(x3), 1.0, 1e-10);
    Eigen::VectorXd u3 =
        e3.semi_axes.cwiseInverse().asDiagonal() * e3.axes.transpose() * (x3 - e3.center);
    directions3.push_back(u3.normalized());
    directions2.push_back(Eigen::Vector2d(std::cos(t), std::sin(t)));
  }
  const TransitBoundary b3 = NonlinearTransitionEllipsoid(spatial).trace(directions3);
  const TransitBoundary b2 = NonlinearTransitionEllipsoid(planar).trace(directions2);
  ASSERT_EQ(b3.stop, BoundaryStop::kComplete) << b3.message;
  ASSERT_EQ(b2.stop, BoundaryStop::kComplete) << b2.message;
  double worst = 0.0;
  for (std::size_t k = 0; k < directions3.size(); ++k) {
    const Eigen::VectorXd& z3 = b3.points[k].state;
    const Eigen::VectorXd& z2 = b2.points[k].state;
    EXPECT_LT(std::abs(z3[2]) + std::abs(z3[5]), 1e-15) << k;
    const Eigen::Vector4d planar_part(z3[0], z3[1], z3[3], z3[4]);
    worst = std::max(worst, (planar_part - z2).norm() / e2.semi_axes.minCoeff());
    EXPECT_LT((planar_part - z2).norm(), 1e-9 * e2.semi_axes.minCoeff()) << k;
  }
  RecordProperty("worst_planar_difference_relative", format_number(worst));
  std::cout << "spatial in the plane vs planar: largest difference " << worst
            << " of the trace's smallest semi-axis\n";
}

TEST(NonlinearTransitionEllipsoid, RejectsBadInput) {
  const ModelEntry& cr3bp = find_model("cr3bp");
  const TransitProblem conservative =
      make_transit_problem(cr3bp, cr3bp.resolve({}), "L1", 0, -0.01, 1e-4);
  try {
    NonlinearTransitionEllipsoid{conservative};
    ADD_FAILURE() << "no exception for a conservative saddle";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs a damped saddle"), std::string::npos) << e.what();
  }
  const TransitProblem problem = make_transit_problem(
      cr3bp, cr3bp.resolve({{"drag", "internal"}, {"c_h", "0.1"}}), "L1", 0, -0.01, 1e-4);
  NonlinearEllipsoidOptions options;
  options.refine_rates = -1.0;
  EXPECT_THROW(NonlinearTransitionEllipsoid(problem, options), std::invalid_argument);
  options = {};
  options.flow.method = FlowMethod::kBdf;
  EXPECT_THROW(NonlinearTransitionEllipsoid(problem, options), std::invalid_argument);
  const NonlinearTransitionEllipsoid ellipsoid(problem);
  EXPECT_THROW(ellipsoid.trace({}), std::invalid_argument);
  EXPECT_THROW(ellipsoid.trace({Eigen::Vector2d(1.0, 0.0)}), std::invalid_argument);
  EXPECT_THROW(ellipsoid.trace({Eigen::Vector4d(1.0, 1.0, 0.0, 0.0)}), std::invalid_argument);
  EXPECT_THROW(ellipsoid.surface(0), std::invalid_argument);
  EXPECT_THROW(nonlinear_ellipsoid_boundary(problem, 0), std::invalid_argument);
}

// The surface's points have E = h and, refined onto W^s, fly forward back towards the saddle.
TEST(NonlinearTransitionEllipsoid, SurfacePointsHaveEnergyH) {
  const ModelEntry& entry = find_model("rotating_saddle");
  const TransitProblem problem =
      make_transit_problem(entry, entry.resolve({{"c", "0.1"}}), "saddle", 0, -0.2, 0.01);
  const NonlinearTransitionEllipsoid ellipsoid(problem);
  const EllipsoidSurface s = ellipsoid.surface(20);
  EXPECT_EQ(s.summary.points_ok, 20) << s.summary.BriefReport();
  EXPECT_EQ(ellipsoid.sphere_size(), 5);
  for (const EllipsoidPoint& p : s.points) {
    ASSERT_TRUE(p.ok) << p.failure;
    EXPECT_LE(std::abs(p.energy_residual), 1e-10 * 0.01);
    EXPECT_NEAR(p.sphere.norm(), 1.0, 1e-15);
    EXPECT_EQ(p.refinement_flights, 4);
    EXPECT_GT(p.flight_time, 0.0);
  }
}

}  // namespace
}  // namespace escape
