#include "escape/manifolds/boundary_comparison.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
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

// The distance to an ellipse: exact on the axes and for a circle, inside and outside, and
// the minimum over a fine sample of the curve elsewhere (rotated, off-centre).
TEST(BoundaryComparison, DistanceToAnEllipse) {
  Ellipse2 circle_ellipse;
  circle_ellipse.center = Eigen::Vector2d(1.0, -2.0);
  circle_ellipse.shape = Eigen::Matrix2d::Identity() / 4.0;  // radius 2
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(0.3, 0.4), Eigen::Vector2d(3.0, -4.0)}) {
    EXPECT_NEAR(distance_to_ellipse(circle_ellipse, circle_ellipse.center + d),
                std::abs(d.norm() - 2.0), 1e-15);
  }
  EXPECT_NEAR(distance_to_ellipse(circle_ellipse, circle_ellipse.center), 2.0, 1e-15);

  Ellipse2 e;  // semi-axes 3 and 1, major axis at 30 degrees
  e.center = Eigen::Vector2d(0.5, 0.25);
  const Eigen::Matrix2d rotation = Eigen::Rotation2Dd(std::numbers::pi / 6).toRotationMatrix();
  e.shape = rotation * Eigen::Vector2d(1.0 / 9.0, 1.0).asDiagonal() * rotation.transpose();
  const Eigen::Vector2d major = rotation.col(0), minor = rotation.col(1);
  EXPECT_NEAR(distance_to_ellipse(e, e.center), 1.0, 1e-14);  // the minor semi-axis
  EXPECT_NEAR(distance_to_ellipse(e, e.center + 5.0 * major), 2.0, 1e-14);
  EXPECT_NEAR(distance_to_ellipse(e, e.center + 0.25 * minor), 0.75, 1e-14);
  // On the major axis inside, near the centre: the nearest points are off the axis.
  // (x0, x1) = (e0^2 / (e0^2 - e1^2) y0, e1 sqrt(1 - (x0 / e0)^2)) for y0 < (e0^2 - e1^2) / e0.
  const double x0 = 9.0 / 8.0 * 0.5;
  EXPECT_NEAR(distance_to_ellipse(e, e.center + 0.5 * major),
              std::hypot(x0 - 0.5, std::sqrt(1.0 - x0 * x0 / 9.0)), 1e-14);
  EXPECT_LT(distance_to_ellipse(e, e.center + 0.5 * major), 1.0);
  // Just off the axis: the same to first order in the offset.
  EXPECT_NEAR(distance_to_ellipse(e, e.center + 0.5 * major + 1e-17 * minor),
              distance_to_ellipse(e, e.center + 0.5 * major), 1e-14);
  EXPECT_NEAR(distance_to_ellipse(e, e.point(0.7)), 0.0, 1e-14);

  const int n = 200000;
  for (const Eigen::Vector2d& x :
       {Eigen::Vector2d(2.0, 1.5), Eigen::Vector2d(0.7, 0.1), Eigen::Vector2d(-4.0, 0.3),
        Eigen::Vector2d(1.0, 0.9), Eigen::Vector2d(0.5 + 1e-3, 0.25)}) {
    double brute = INFINITY;
    for (int k = 0; k < n; ++k)
      brute = std::min(brute, (e.point(2 * std::numbers::pi * k / n) - x).norm());
    const double d = distance_to_ellipse(e, x);
    EXPECT_LE(d, brute + 1e-12) << x.transpose();
    EXPECT_GE(d, brute - 1e-8) << x.transpose();  // the sample's spacing, 7e-5, squared
  }
}

TEST(BoundaryComparison, MaxRadialDistanceIsTheLargestDeviationFromTheUnitCircle) {
  EXPECT_EQ(max_radial_distance({1.0, 1.02, 0.97, 1.01}), std::abs(0.97 - 1.0));
  EXPECT_EQ(max_radial_distance({1.0}), 0.0);
  EXPECT_THROW(max_radial_distance({}), std::invalid_argument);
}

}  // namespace
}  // namespace escape
