// Convergence of the bisection boundary to the linear trace as h -> 0 with the section
// offset scaled like sqrt(h) (the study boundary_convergence does 6 energies): the relative
// Hausdorff distance decreases like size^p with p = 2 for the ball (lowest nonlinear terms
// of the vector field cubic) and p = 1 for the PCR3BP (quadratic terms).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>

#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/power_law_fit.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {
namespace {

struct ConvergenceCase {
  const char* name;
  const char* model;
  std::map<std::string, std::string> overrides;
  const char* equilibrium;
  EnergyMode mode;
  double h0, d0;
  double expected_order;
};

// d_rel at h, the section at d0 sqrt(h / h0); 16 rays at tolerance 1e-8.
double relative_distance(const ConvergenceCase& c, double h, double* size) {
  const ModelEntry& entry = find_model(c.model);
  const ParameterValues values = entry.resolve(c.overrides);
  const std::string section = "dx=" + format_number(c.d0 * std::sqrt(h / c.h0));
  const TransitProblem problem =
      make_transit_problem(entry, values, c.equilibrium, section, h, c.mode);
  EXPECT_TRUE(problem.reaches_section());
  const Ellipse2& reference = reference_ellipse(problem);
  BisectionOptions options;
  options.rays = 16;
  options.tolerance = 1e-8;
  const TransitBoundary boundary = bisection_boundary(problem, options);
  EXPECT_EQ(boundary.points_ok(), 16) << boundary.message;
  // The linear trace at the rays' angles (vertex for vertex).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
  Curve linear;
  for (const BoundaryPoint& ray : boundary.points) {
    linear.push_back(reference.center +
                     eig.operatorInverseSqrt() *
                         Eigen::Vector2d(std::cos(ray.angle), std::sin(ray.angle)));
  }
  *size = reference.semi_axes()[0];
  return compare_boundaries(boundary.curve(), linear, reference).relative_hausdorff;
}

class BoundaryConvergence : public ::testing::TestWithParam<ConvergenceCase> {};

// Three energies over two decades: d_rel decreases and its fitted order is within 0.15 of
// the expected one (the study measures 1.996 and 0.951 over 6 energies).
TEST_P(BoundaryConvergence, OrderInTheTraceSize) {
  const ConvergenceCase& c = GetParam();
  std::vector<double> sizes, distances;
  for (double f : {1.0, 0.1, 0.01}) {
    double size = 0.0;
    distances.push_back(relative_distance(c, f * c.h0, &size));
    sizes.push_back(size);
  }
  EXPECT_LT(distances[1], distances[0]);
  EXPECT_LT(distances[2], distances[1]);
  const PowerLawFit fit = fit_power_law(sizes, distances);
  EXPECT_NEAR(fit.order, c.expected_order, 0.15) << c.name;
  RecordProperty("order", format_number(fit.order));
}

INSTANTIATE_TEST_SUITE_P(Systems, BoundaryConvergence,
                         ::testing::Values(ConvergenceCase{"ball_stationary",
                                                           "ball",
                                                           {{"c_d", "2"}},
                                                           "saddle",
                                                           EnergyMode::kFull,
                                                           0.04,
                                                           -0.04,
                                                           2.0},
                                           ConvergenceCase{"pcr3bp_external_drag",
                                                           "pcr3bp",
                                                           {{"drag", "external"}, {"c_h", "0.05"}},
                                                           "L1",
                                                           EnergyMode::kQuadratic,
                                                           1e-4,
                                                           -0.003,
                                                           1.0}),
                         [](const ::testing::TestParamInfo<ConvergenceCase>& param_info) {
                           return std::string(param_info.param.name);
                         });

}  // namespace
}  // namespace escape
