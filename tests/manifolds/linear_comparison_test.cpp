#include "escape/manifolds/linear_comparison.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/power_law_fit.hpp"

namespace escape {
namespace {

using Eigen::VectorXd;

// A boundary r(u) = 1.1 on an ellipsoid of semi-axes (3, 2, 1, 0.5): the radial errors are
// 0.1 |E u|, the relative ones 0.1, the volume 1.1^4 times the ellipsoid's.
TEST(LinearComparison, MeasuresAScaledEllipsoid) {
  TransitBoundary b;
  b.reference.center = VectorXd{{1.0, -1.0, 0.5, 0.0}};
  b.reference.semi_axes = VectorXd{{3.0, 2.0, 1.0, 0.5}};
  b.reference.axes = Eigen::MatrixXd::Identity(4, 4);
  b.reference.shape = b.reference.semi_axes.array().square().inverse().matrix().asDiagonal();
  double max_norm = 0.0;
  for (const VectorXd& u : sphere_directions(4, 200)) {
    BoundaryPoint p;
    p.ok = true;
    p.direction = u;
    p.radius = 1.1;
    p.point = b.reference.center + 1.1 * (b.linear_point(u) - b.reference.center);
    max_norm = std::max(max_norm, (b.linear_point(u) - b.reference.center).norm());
    b.points.push_back(p);
  }
  BoundaryPoint failed;  // failed rays are left out
  failed.direction = VectorXd::Unit(4, 0);
  b.points.push_back(failed);
  const LinearComparison c = compare_with_linear(b);
  EXPECT_EQ(c.points, 200);
  EXPECT_NEAR(c.max_relative_error, 0.1, 1e-14);
  EXPECT_NEAR(c.rms_relative_error, 0.1, 1e-14);
  EXPECT_NEAR(c.max_radial_error, 0.1 * max_norm, 1e-13);
  EXPECT_LT(c.rms_radial_error, c.max_radial_error);
  EXPECT_GT(c.hausdorff, 0.0);
  EXPECT_LE(c.hausdorff, c.max_radial_error + 1e-14);
  EXPECT_NEAR(c.volume_ratio, std::pow(1.1, 4), 1e-13);
  EXPECT_NEAR(c.volume_linear, b.reference.volume(), 0.0);
  EXPECT_NEAR(c.volume_nonlinear, c.volume_linear * c.volume_ratio, 1e-12);

  TransitBoundary none;
  none.points.push_back(failed);
  EXPECT_THROW(compare_with_linear(none), std::invalid_argument);
}

// On the spatial CR3BP at L1 the lowest nonlinear term of the potential is cubic: on a
// section whose offset scales like the amplitude sqrt(h), the boundary's relative distance
// from the linear trace shrinks like sqrt(h).
TEST(LinearComparison, Cr3bpL1ErrorShrinksLikeTheSquareRootOfTheEnergy) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve();
  std::vector<double> energies, errors;
  for (const double h : {2.5e-5, 1e-4, 4e-4}) {
    const double d = -0.01 * std::sqrt(h / 1e-4);
    const TransitProblem problem = make_transit_problem(entry, values, "L1", 0, d, h);
    ASSERT_EQ(problem.linear_trace().toward_saddle_fraction, 1.0);
    BisectionOptions options;
    options.rays = 16;
    options.tolerance = 1e-9;
    const TransitBoundary b = bisection_boundary(problem, options);
    ASSERT_EQ(b.stop, BoundaryStop::kComplete) << b.message;
    const LinearComparison c = compare_with_linear(b);
    energies.push_back(h);
    errors.push_back(c.max_relative_error);
    EXPECT_GT(c.max_relative_error, 100 * options.tolerance);
  }
  const PowerLawFit fit = fit_power_law(energies, errors);
  RecordProperty("order", std::to_string(fit.order));
  EXPECT_NEAR(fit.order, 0.5, 0.1);
  EXPECT_LT(errors[0], errors[1]);
  EXPECT_LT(errors[1], errors[2]);
}

}  // namespace
}  // namespace escape
