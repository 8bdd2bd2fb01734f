#include "escape/manifolds/stable_manifold_shooting.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/linear_comparison.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {
namespace {

struct Case {
  const char* name;
  const char* model;
  const char* equilibrium;
  std::map<std::string, std::string> settings;
  double energy;
  double displacement;
};

TransitProblem problem_of(const Case& k) {
  const ModelEntry& entry = find_model(k.model);
  return make_transit_problem(entry, entry.resolve(k.settings), k.equilibrium, 0, k.displacement,
                              k.energy);
}

class ManifoldShootingAgreesWithBisection : public ::testing::TestWithParam<Case> {};

// The stable manifold and the bisection answer the same question on the same rays: their
// radii agree to 1e-6 relative on every damped N-DOF case.
TEST_P(ManifoldShootingAgreesWithBisection, OnEveryRay) {
  const Case& k = GetParam();
  const TransitProblem problem = problem_of(k);
  ASSERT_TRUE(problem.reaches_section()) << problem.linear_trace().reason;
  constexpr int kRays = 24;
  BisectionOptions bo;
  bo.rays = kRays;
  bo.tolerance = 1e-10;
  const TransitBoundary bisection = bisection_boundary(problem, bo);
  ASSERT_EQ(bisection.stop, BoundaryStop::kComplete) << bisection.message;
  ManifoldShootingOptions mo;
  mo.rays = kRays;
  mo.chunks = 4;
  const TransitBoundary manifold = stable_manifold_boundary(problem, mo);
  ASSERT_EQ(manifold.method, BoundaryMethod::kManifold);
  ASSERT_TRUE(manifold.manifold_shooting);
  EXPECT_EQ(manifold.stop, BoundaryStop::kComplete) << manifold.message;
  double worst = 0.0;
  for (int i = 0; i < kRays; ++i) {
    const BoundaryPoint& m = manifold.points[static_cast<std::size_t>(i)];
    const BoundaryPoint& b = bisection.points[static_cast<std::size_t>(i)];
    ASSERT_TRUE(m.ok) << "ray " << i << ": " << m.failure;
    EXPECT_LT((m.direction - b.direction).norm(), 1e-15);
    worst = std::max(worst, std::abs(m.radius - b.radius) / b.radius);
    EXPECT_NEAR(m.radius, b.radius, 1e-6 * b.radius) << "ray " << i;
    EXPECT_NEAR(m.state[0], problem.saddle().state()[0] + k.displacement, 1e-12);
    // On the section, at the energy, and on the ray.
    EXPECT_NEAR(problem.energy_section().energy_of(m.state), k.energy, 1.01e-10 * k.energy);
    const Eigen::VectorXd off_ray =
        m.point - (manifold.reference.center + manifold.reference.axes *
                                                   manifold.reference.semi_axes.asDiagonal() *
                                                   (m.radius * m.direction));
    EXPECT_LT(off_ray.norm(), 1e-9 * manifold.reference.semi_axes[0]) << "ray " << i;
    const ManifoldShot& d = manifold.manifold_shooting->rays[static_cast<std::size_t>(i)];
    EXPECT_LE(std::abs(d.energy_residual), 1e-10);
    EXPECT_LE(d.ray_residual, 1e-10);
    EXPECT_TRUE(d.refined);
    EXPECT_GE(d.shots, 1);
  }
  const ManifoldShootingSummary& s = manifold.manifold_shooting->summary;
  EXPECT_EQ(s.rays_ok, kRays);
  EXPECT_EQ(s.refined_rays, kRays);
  EXPECT_GE(s.shots, kRays);
  EXPECT_GT(s.refinement_integrations, s.shots);
  EXPECT_GT(s.min_flight_time, 0.0);
  EXPECT_EQ(manifold.summary.rays_ok, kRays);
  EXPECT_EQ(manifold.summary.integrations, s.shots + s.refinement_integrations);
  // Where the boundary leaves the linear trace, the two methods see the same nonlinearity.
  EXPECT_NEAR(compare_with_linear(manifold).max_relative_error,
              compare_with_linear(bisection).max_relative_error, 1e-6);
  RecordProperty("worst_relative_difference", format_number(worst));
  RecordProperty("shots_per_direction", std::to_string(static_cast<double>(s.shots) / kRays));
}

INSTANTIATE_TEST_SUITE_P(
    DampedSaddles, ManifoldShootingAgreesWithBisection,
    ::testing::Values(Case{"rotating_saddle_quadratic_internal",
                           "rotating_saddle",
                           "saddle",
                           {{"a", "0"}, {"c", "0.1"}},
                           0.01,
                           -0.2},
                      Case{"rotating_saddle_quadratic_external",
                           "rotating_saddle",
                           "saddle",
                           {{"a", "0"}, {"c", "0.1"}, {"damping", "external"}},
                           0.01,
                           -0.2},
                      Case{"rotating_saddle_quartic_internal",
                           "rotating_saddle",
                           "saddle",
                           {{"a", "1"}, {"c", "0.1"}},
                           0.01,
                           -0.2},
                      Case{"rotating_saddle_quartic_higher_energy",
                           "rotating_saddle",
                           "saddle",
                           {{"a", "1"}, {"c", "0.1"}},
                           0.05,
                           -0.2},
                      Case{"rotating_saddle_quartic_external",
                           "rotating_saddle",
                           "saddle",
                           {{"a", "1"}, {"c", "0.3"}, {"damping", "external"}},
                           0.02,
                           -0.1},
                      Case{"cr3bp_sun_jupiter_internal",
                           "cr3bp",
                           "L1",
                           {{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "1e-3"}},
                           1e-4,
                           -0.01},
                      Case{"cr3bp_sun_jupiter_internal_low_energy",
                           "cr3bp",
                           "L1",
                           {{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "1e-3"}},
                           2.5e-5,
                           -0.0025},
                      Case{"cr3bp_sun_jupiter_internal_high_energy",
                           "cr3bp",
                           "L1",
                           {{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "1e-3"}},
                           1e-3,
                           -0.0158},
                      Case{"cr3bp_sun_jupiter_external",
                           "cr3bp",
                           "L1",
                           {{"preset", "sun-jupiter"}, {"drag", "external"}, {"c_h", "1e-3"}},
                           1e-4,
                           -0.005},
                      Case{"cr3bp_earth_moon_internal",
                           "cr3bp",
                           "L1",
                           {{"drag", "internal"}, {"c_h", "0.01"}},
                           1e-4,
                           -0.01}),
    [](const ::testing::TestParamInfo<Case>& param_info) {
      return std::string(param_info.param.name);
    });

// Two independent implementations: the N-DOF stable manifold on a 2-DOF model (through the
// N-DOF layer) encloses the area of the 2-DOF method's boundary (stable_manifold_boundary.hpp),
// both from radii on equally spaced directions (spectrally accurate means of r^2).
TEST(ManifoldShooting, OnTwoDofModelsGivesTheAreaOfTheTwoDofMethod) {
  struct TwoDof {
    const char* model;
    const char* equilibrium;
    std::map<std::string, std::string> settings;
    double displacement;
    double energy;
    EnergyMode mode;
  };
  for (const TwoDof& k :
       {TwoDof{"ball", "saddle", {{"omega", "1"}, {"c_d", "0.5"}}, -0.02, 0.01, EnergyMode::kFull},
        TwoDof{"pcr3bp",
               "L1",
               {{"mu", "9.537e-4"}, {"drag", "external"}, {"c_h", "0.05"}},
               -0.006,
               1e-4,
               EnergyMode::kQuadratic}}) {
    SCOPED_TRACE(k.model);
    const ModelEntry& entry = find_model(k.model);
    const ParameterValues values = entry.resolve(k.settings);
    constexpr int kRays = 64;
    const TransitProblem two = make_transit_problem(
        entry, values, k.equilibrium, "dx=" + format_number(k.displacement), k.energy, k.mode);
    ManifoldBoundaryOptions options2;
    options2.points = kRays;
    const TransitBoundary b2 = stable_manifold_boundary(two, options2);
    ASSERT_EQ(b2.stop, BoundaryStop::kComplete) << b2.message;
    const TransitProblem n =
        make_transit_problem(entry, values, k.equilibrium, 0, k.displacement, k.energy, k.mode);
    ManifoldShootingOptions options;
    options.rays = kRays;
    const TransitBoundary bn = stable_manifold_boundary(n, options);
    ASSERT_EQ(bn.stop, BoundaryStop::kComplete) << bn.message;
    const double area2 = ray_area(b2.radii(), b2.reference_ellipse());
    const double arean = compare_with_linear(bn).volume_nonlinear;
    EXPECT_NEAR(arean, area2, 1e-8 * area2);
    EXPECT_NEAR(bn.reference.volume(), b2.reference_ellipse().area(), 1e-12 * area2);
    RecordProperty(std::string(k.model) + "_relative_area_difference",
                   format_number(std::abs(arean - area2) / area2));
  }
}

// The exactly quadratic model: W^s is E^s, so the boundary is the linear ellipsoid's trace.
TEST(ManifoldShooting, EqualsTheLinearTraceOnAQuadraticModel) {
  const TransitProblem problem = problem_of(
      {"quadratic", "rotating_saddle", "saddle", {{"a", "0"}, {"c", "0.1"}}, 0.01, -0.2});
  ManifoldShootingOptions options;
  options.rays = 32;
  const TransitBoundary b = stable_manifold_boundary(problem, options);
  ASSERT_EQ(b.stop, BoundaryStop::kComplete) << b.message;
  for (const BoundaryPoint& p : b.points) {
    EXPECT_NEAR(p.radius, 1.0, 1e-9);
    EXPECT_NEAR(problem.linear_trace().ellipsoid.level(p.point), 1.0, 2e-9);
  }
  const LinearComparison c = compare_with_linear(b);
  EXPECT_LT(c.max_relative_error, 1e-9);
  EXPECT_NEAR(c.volume_ratio, 1.0, 1e-8);
}

// The pieces of the directions' tour do not depend on the threads: the points are the same
// bit for bit on one thread and on two.
TEST(ManifoldShooting, OneAndTwoThreadsGiveTheSamePoints) {
  const TransitProblem problem =
      problem_of({"cr3bp",
                  "cr3bp",
                  "L1",
                  {{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "1e-3"}},
                  1e-4,
                  -0.01});
  ManifoldShootingOptions options;
  options.rays = 16;
  options.chunks = 4;
  options.threads = 1;
  const TransitBoundary one = stable_manifold_boundary(problem, options);
  options.threads = 2;
  const TransitBoundary two = stable_manifold_boundary(problem, options);
  ASSERT_EQ(one.stop, BoundaryStop::kComplete) << one.message;
  ASSERT_EQ(two.stop, BoundaryStop::kComplete) << two.message;
  EXPECT_EQ(one.manifold_shooting->summary.threads, 1);
  EXPECT_EQ(two.manifold_shooting->summary.threads, 2);
  for (std::size_t k = 0; k < one.points.size(); ++k) {
    EXPECT_EQ(one.points[k].radius, two.points[k].radius);
    EXPECT_EQ(one.points[k].state, two.points[k].state);
    EXPECT_EQ(one.manifold_shooting->rays[k].neighbour, two.manifold_shooting->rays[k].neighbour);
  }
  EXPECT_EQ(one.manifold_shooting->summary.shots, two.manifold_shooting->summary.shots);
}

TEST(ManifoldShooting, RefusesAConservativeSaddleAndBadOptions) {
  const TransitProblem conservative =
      problem_of({"conservative", "rotating_saddle", "saddle", {{"a", "1"}}, 0.01, -0.2});
  try {
    stable_manifold_boundary(conservative);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs a damped saddle"), std::string::npos) << e.what();
  }
  const TransitProblem damped =
      problem_of({"damped", "rotating_saddle", "saddle", {{"a", "1"}, {"c", "0.1"}}, 0.01, -0.2});
  auto rejects = [&](auto change, const char* text) {
    ManifoldShootingOptions options;
    change(options);
    try {
      stable_manifold_boundary(damped, options);
      ADD_FAILURE() << "no exception for " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  rejects([](ManifoldShootingOptions& o) { o.rays = 0; }, "rays must be >= 1, got 0");
  rejects([](ManifoldShootingOptions& o) { o.tolerance = 0.0; }, "must be in [1e-14, 0.01)");
  rejects([](ManifoldShootingOptions& o) { o.rays = 2000000; }, "above the maximum 1000000");
  rejects([](ManifoldShootingOptions& o) { o.chunks = 0; }, "chunks must be >= 1");
  rejects([](ManifoldShootingOptions& o) { o.forward_time = -1.0; }, "forward_time");
  rejects([](ManifoldShootingOptions& o) { o.flow.method = FlowMethod::kBdf; }, "bdf");
}

}  // namespace
}  // namespace escape
