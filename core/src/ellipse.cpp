#include "escape/core/ellipse.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "escape/core/format.hpp"

namespace escape {

Eigen::Vector2d Ellipse2::semi_axes() const {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(shape);
  // Smallest eigenvalue of the shape matrix <-> major axis.
  return {1.0 / std::sqrt(eig.eigenvalues()[0]), 1.0 / std::sqrt(eig.eigenvalues()[1])};
}

double Ellipse2::angle() const {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(shape);
  const Eigen::Vector2d major = eig.eigenvectors().col(0);
  double a = std::atan2(major[1], major[0]);
  if (a <= -std::numbers::pi / 2) a += std::numbers::pi;
  if (a > std::numbers::pi / 2) a -= std::numbers::pi;
  return a;
}

double Ellipse2::area() const {
  // pi a b from the semi-axes, not pi / sqrt(det shape): the determinant under- or
  // overflows long before the area does (semi-axes of 1e100 give det = 1e-400).
  const Eigen::Vector2d axes = semi_axes();
  return std::numbers::pi * axes[0] * axes[1];
}

double Ellipse2::level(const Eigen::Vector2d& x) const {
  const Eigen::Vector2d d = x - center;
  return d.dot(shape * d);
}

Eigen::Vector2d Ellipse2::point(double theta) const {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(shape);
  const Eigen::Vector2d axes = semi_axes();
  return center + eig.eigenvectors().col(0) * axes[0] * std::cos(theta) +
         eig.eigenvectors().col(1) * axes[1] * std::sin(theta);
}

std::vector<Eigen::Vector2d> Ellipse2::sample(int count) const {
  if (count < 3) throw std::invalid_argument("Ellipse2::sample: need at least 3 points");
  std::vector<Eigen::Vector2d> points;
  points.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    points.push_back(point(2.0 * std::numbers::pi * i / count));
  }
  return points;
}

bool Ellipse2::inside(const Ellipse2& other, int count) const {
  for (const auto& p : sample(count)) {
    if (other.level(p) > 1.0) return false;
  }
  return other.level(center) < 1.0;
}

std::optional<Ellipse2> ellipse_from_quadratic(const Eigen::Matrix2d& Q, const Eigen::Vector2d& b,
                                               double c0) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (Q + Q.transpose()));
  const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
  if (!(eig.eigenvalues()[0] > 1e-12 * scale)) {
    throw std::domain_error("the quadratic curve is not an ellipse (eigenvalues of its matrix " +
                            format_number(eig.eigenvalues()[0]) + ", " +
                            format_number(eig.eigenvalues()[1]) + ")");
  }
  // x^T Q x / 2 + b.x + c0 = (x - xc)^T Q (x - xc) / 2 + c0 - xc^T Q xc / 2, xc = -Q^-1 b.
  const Eigen::Vector2d xc = -Q.ldlt().solve(b);
  const double rhs = 0.5 * xc.dot(Q * xc) - c0;
  if (!(rhs > 0.0)) return std::nullopt;
  Ellipse2 e;
  e.center = xc;
  e.shape = 0.5 * Q / rhs;
  return e;
}

}  // namespace escape
