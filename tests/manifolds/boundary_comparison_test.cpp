#include "escape/manifolds/boundary_comparison.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>
#include <vector>

namespace escape {
namespace {

Curve circle(double r, Eigen::Vector2d c, int n = 2000) {
  Curve out;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    out.push_back(c + r * Eigen::Vector2d(std::cos(t), std::sin(t)));
  }
  return out;
}

TEST(BoundaryComparison, CirclesHaveKnownDistancesAndAreas) {
  const Curve a = circle(1.0, Eigen::Vector2d::Zero());
  const Curve b = circle(1.1, Eigen::Vector2d::Zero());
  EXPECT_NEAR(hausdorff_distance(a, b), 0.1, 1e-5);
  EXPECT_NEAR(polygon_area(a), std::numbers::pi, 1e-5);
  EXPECT_NEAR(overlap_area(a, b), polygon_area(a), 1e-12);
  // Two unit circles a distance d = 1 apart overlap in 2 acos(d/2) - d/2 sqrt(4 - d^2).
  const Curve c = circle(1.0, Eigen::Vector2d(1.0, 0.0));
  EXPECT_NEAR(overlap_area(a, c), 2 * std::acos(0.5) - 0.5 * std::sqrt(3.0), 1e-5);
}

// r(theta) = 1 + 0.3 cos(3 theta) in normalized coordinates of an ellipse with semi-axes 2
// and 1 (Jacobian 2): area 2 pi (1 + 0.3^2 / 2), exact with 16 rays (a trigonometric
// polynomial of degree 6).
TEST(BoundaryComparison, RayAreaIsTheTrapezoidalRuleTimesTheJacobian) {
  Ellipse2 reference;
  reference.center = Eigen::Vector2d(3.0, -1.0);
  reference.shape = Eigen::Vector2d(0.25, 1.0).asDiagonal();
  std::vector<double> radii;
  for (int k = 0; k < 16; ++k)
    radii.push_back(1.0 + 0.3 * std::cos(3.0 * 2.0 * std::numbers::pi * k / 16));
  EXPECT_NEAR(ray_area(radii, reference), 2.0 * std::numbers::pi * (1.0 + 0.045), 1e-13);
  EXPECT_THROW(ray_area({}, reference), std::invalid_argument);
}

TEST(BoundaryComparison, RelativeMeasuresAreInReferenceUnits) {
  Ellipse2 reference;
  reference.center = Eigen::Vector2d(1.0, 2.0);
  reference.shape << 1.0 / 4.0, 0.0, 0.0, 100.0;  // semi-axes 2 and 0.1
  Curve unit, scaled;
  for (int k = 0; k < 1000; ++k) {
    unit.push_back(reference.point(2 * std::numbers::pi * k / 1000));
    const Eigen::Vector2d p = reference.point(2 * std::numbers::pi * k / 1000);
    scaled.push_back(reference.center + 1.01 * (p - reference.center));
  }
  const BoundaryComparison cmp = compare_boundaries(unit, scaled, reference);
  EXPECT_NEAR(cmp.relative_hausdorff, 0.01, 1e-4);
  EXPECT_NEAR(cmp.relative_area_first, 1.0, 1e-4);
  EXPECT_NEAR(cmp.relative_area_second, 1.0201, 1e-4);
  EXPECT_NEAR(cmp.relative_area_overlap, 1.0, 1e-4);
  EXPECT_THROW(compare_boundaries(Curve(2), scaled, reference), std::invalid_argument);
}

}  // namespace
}  // namespace escape
