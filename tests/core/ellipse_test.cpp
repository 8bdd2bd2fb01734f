#include "escape/core/ellipse.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace escape {
namespace {

TEST(Ellipse, FromQuadraticRecoversARotatedEllipse) {
  // (x - c)^T R diag(1/a^2, 1/b^2) R^T (x - c) <= 1 with a = 3, b = 1, angle 0.4.
  const double a = 3, b = 1, t = 0.4;
  Eigen::Matrix2d R;
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  const Eigen::Matrix2d shape =
      R * Eigen::Vector2d(1 / (a * a), 1 / (b * b)).asDiagonal() * R.transpose();
  const Eigen::Vector2d c(0.5, -2.0);
  // x^T (2 shape) x / 2 - 2 c^T shape x + c^T shape c - 1 <= 0
  const auto e = ellipse_from_quadratic(2 * shape, -2 * shape * c, c.dot(shape * c) - 1);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR((e->center - c).norm(), 0.0, 1e-14);
  EXPECT_NEAR(e->semi_axes()[0], a, 1e-13);
  EXPECT_NEAR(e->semi_axes()[1], b, 1e-13);
  EXPECT_NEAR(e->angle(), t, 1e-13);
  EXPECT_NEAR(e->area(), std::numbers::pi * a * b, 1e-12);
  for (const auto& p : e->sample(16)) EXPECT_NEAR(e->level(p), 1.0, 1e-13);
}

TEST(Ellipse, AreaOfAHugeOrTinyEllipseIsFinite) {
  // Semi-axes 2e100 and 1e100 (det shape = 2.5e-401 underflows), and 2e-100, 1e-100.
  for (const double scale : {1e100, 1e-100}) {
    Ellipse2 e;
    e.shape = Eigen::Vector2d(0.25, 1.0).asDiagonal();
    e.shape /= scale * scale;
    EXPECT_NEAR(e.area() / (2.0 * std::numbers::pi * scale * scale), 1.0, 1e-14) << scale;
  }
}

TEST(Ellipse, EmptyRegionAndNonEllipses) {
  EXPECT_FALSE(ellipse_from_quadratic(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), 1.0));
  Eigen::Matrix2d hyperbola;
  hyperbola << 1, 0, 0, -1;
  EXPECT_THROW(ellipse_from_quadratic(hyperbola, Eigen::Vector2d::Zero(), -1.0), std::domain_error);
}

TEST(Ellipse, Inclusion) {
  Ellipse2 small, big;
  small.shape = Eigen::Matrix2d::Identity() * 4;  // radius 0.5
  big.shape = Eigen::Matrix2d::Identity();
  EXPECT_TRUE(small.inside(big));
  EXPECT_FALSE(big.inside(small));
}

}  // namespace
}  // namespace escape
