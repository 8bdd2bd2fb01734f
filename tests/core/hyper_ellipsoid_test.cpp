// Ellipsoids in R^n: the 2-dimensional case equals the ellipse of ellipse.hpp; semi-axes,
// axes and volume of a known quadratic in 4 dimensions; sampled points on the surface; the
// quasi-uniform directions; bad input.

#include "escape/core/hyper_ellipsoid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "escape/core/ellipse.hpp"

namespace escape {
namespace {

TEST(HyperEllipsoid, InTwoDimensionsIsTheEllipse) {
  Eigen::Matrix2d Q;
  Q << 3.0, 0.7, 0.7, 1.2;
  const Eigen::Vector2d b(0.3, -0.4);
  const double c0 = -0.9;
  const auto e = hyper_ellipsoid_from_quadratic(Q, b, c0);
  const auto f = ellipse_from_quadratic(Q, b, c0);
  ASSERT_TRUE(e && f);
  EXPECT_LT((e->center - f->center).norm(), 1e-14);
  EXPECT_LT((e->shape - f->shape).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(e->semi_axes[0], f->semi_axes()[0], 1e-14);
  EXPECT_NEAR(e->semi_axes[1], f->semi_axes()[1], 1e-14);
  EXPECT_NEAR(e->volume(), f->area(), 1e-14);
  const auto points = e->sample(64);
  const auto ellipse_points = f->sample(64);
  for (const Eigen::VectorXd& p : points) EXPECT_NEAR(e->level(p), 1.0, 1e-13);
  // The same parametrization by angle (up to the sign of each axis).
  EXPECT_NEAR((points[0] - e->center).norm(), (ellipse_points[0] - f->center).norm(), 1e-13);
}

TEST(HyperEllipsoid, SemiAxesAxesAndVolumeOfAKnownQuadratic) {
  // x^T Q x / 2 <= 1 with Q = R diag(q) R^T: semi-axes sqrt(2 / q), along the columns of R.
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(4, 4);
  const double t = 0.4;
  R.block<2, 2>(1, 1) << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  const Eigen::Vector4d q(4.0, 1.0, 0.25, 9.0);
  const Eigen::MatrixXd Q = R * q.asDiagonal() * R.transpose();
  const Eigen::VectorXd center = Eigen::Vector4d(0.1, -0.2, 0.3, 0.0);
  const Eigen::VectorXd b = -Q * center;  // so that the centre is `center`
  const double c0 = 0.5 * center.dot(Q * center) - 1.0;
  const auto e = hyper_ellipsoid_from_quadratic(Q, b, c0);
  ASSERT_TRUE(e);
  EXPECT_LT((e->center - center).norm(), 1e-14);
  const Eigen::Vector4d expected(std::sqrt(2.0 / 0.25), std::sqrt(2.0 / 1.0), std::sqrt(2.0 / 4.0),
                                 std::sqrt(2.0 / 9.0));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(e->semi_axes[i], expected[i], 1e-13);
  // The largest axis is R's third column, up to sign.
  EXPECT_NEAR(std::abs(e->axes.col(0).dot(R.col(2))), 1.0, 1e-13);
  // Volume of the 4-ball pi^2 / 2 times the product of the semi-axes.
  EXPECT_NEAR(e->volume(), std::numbers::pi * std::numbers::pi / 2.0 * expected.prod(), 1e-12);
  for (const Eigen::VectorXd& p : e->sample(200)) EXPECT_NEAR(e->level(p), 1.0, 1e-13);
  // Empty and non-ellipsoidal regions.
  EXPECT_FALSE(hyper_ellipsoid_from_quadratic(Q, Eigen::VectorXd::Zero(4), 1.0));
  Eigen::MatrixXd saddle = Q;
  saddle(3, 3) = -1.0;
  EXPECT_THROW(hyper_ellipsoid_from_quadratic(saddle, b, c0), std::domain_error);
  EXPECT_THROW(hyper_ellipsoid_from_quadratic(Q, Eigen::VectorXd::Zero(3), c0),
               std::invalid_argument);
}

TEST(SphereDirections, AreUnitQuasiUniformAndDeterministic) {
  for (int n : {2, 3, 4, 6}) {
    const auto d = sphere_directions(n, 2000);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd second = Eigen::MatrixXd::Zero(n, n);
    for (const Eigen::VectorXd& y : d) {
      EXPECT_NEAR(y.norm(), 1.0, 1e-14);
      mean += y / 2000.0;
      second += y * y.transpose() / 2000.0;
    }
    // Uniform on the sphere: mean 0, second moment I / n.
    EXPECT_LT(mean.norm(), 0.03) << "n = " << n;
    EXPECT_LT((second - Eigen::MatrixXd::Identity(n, n) / n).cwiseAbs().maxCoeff(), 0.03)
        << "n = " << n;
    EXPECT_EQ(sphere_directions(n, 2000)[7], d[7]);
  }
  EXPECT_THROW(sphere_directions(1, 10), std::invalid_argument);
  EXPECT_THROW(sphere_directions(3, 0), std::invalid_argument);
}

}  // namespace
}  // namespace escape
