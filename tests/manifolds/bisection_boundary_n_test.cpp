#include "escape/manifolds/bisection_boundary_n.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "escape/core/model_registry.hpp"
#include "escape/manifolds/linear_comparison.hpp"

namespace escape {
namespace {

TransitProblemN rotating_saddle(const std::map<std::string, std::string>& settings, double h,
                                double d) {
  const ModelEntry& entry = find_model("rotating_saddle");
  return make_transit_problem_n(entry, entry.resolve(settings), "saddle", 0, d, h);
}

struct Case {
  const char* name;
  std::map<std::string, std::string> settings;
};

class BisectionNOnAQuadraticModel : public ::testing::TestWithParam<Case> {};

// rotating_saddle with a = 0 is exactly quadratic: its flow is the linear flow and its energy
// H2, so the bisection boundary is the linear trace (the tube without damping, the ellipsoid
// with it) to the bisection tolerance, on every ray of S^3.
TEST_P(BisectionNOnAQuadraticModel, EqualsTheLinearTrace) {
  const Case& k = GetParam();
  // A section transverse to the flow on the whole trace (at dx = -0.05 some trace points move
  // away from the saddle, and there the section's branch ends before the trace).
  const TransitProblemN problem = rotating_saddle(k.settings, 0.01, -0.2);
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
    RotatingSaddle, BisectionNOnAQuadraticModel,
    ::testing::Values(Case{"conservative", {{"a", "0"}}},
                      Case{"internal_damping", {{"a", "0"}, {"c", "0.1"}}},
                      Case{"external_damping",
                           {{"a", "0"}, {"c", "0.1"}, {"damping", "external"}}}),
    [](const ::testing::TestParamInfo<Case>& param_info) {
      return std::string(param_info.param.name);
    });

// With the quartic term the boundary leaves the linear trace, and the plain bisection finds
// the same points as the secant search.
TEST(BisectionN, SecantAndBisectionAgreeOnANonlinearModel) {
  const TransitProblemN problem = rotating_saddle({{"a", "1"}}, 0.05, -0.1);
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

TEST(BisectionN, RejectsBadInput) {
  const TransitProblemN problem = rotating_saddle({{"a", "0"}}, 0.01, -0.05);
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

}  // namespace
}  // namespace escape
