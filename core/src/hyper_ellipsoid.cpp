#include "escape/core/hyper_ellipsoid.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "escape/core/format.hpp"

namespace escape {
namespace {

// The k-th element of the van der Corput sequence in base `base`.
double radical_inverse(int k, int base) {
  double result = 0.0, f = 1.0 / base;
  for (int i = k; i > 0; i /= base, f /= base) result += f * (i % base);
  return result;
}

constexpr int kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37,
                           41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89};

}  // namespace

double HyperEllipsoid::volume() const {
  const double n = static_cast<double>(dimension());
  return std::pow(std::numbers::pi, n / 2.0) / std::tgamma(n / 2.0 + 1.0) * semi_axes.prod();
}

double HyperEllipsoid::level(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd d = x - center;
  return d.dot(shape * d);
}

Eigen::VectorXd HyperEllipsoid::point(const Eigen::VectorXd& unit) const {
  return center + axes * semi_axes.cwiseProduct(unit);
}

std::vector<Eigen::VectorXd> sphere_directions(int n, int count) {
  if (n < 2)
    throw std::invalid_argument("sphere_directions: n must be >= 2, got " + format_number(n));
  if (count < 1) {
    throw std::invalid_argument("sphere_directions: count must be >= 1, got " +
                                format_number(count));
  }
  if (n > static_cast<int>(std::size(kPrimes))) {
    throw std::invalid_argument("sphere_directions: n must be <= " +
                                format_number(static_cast<double>(std::size(kPrimes))) + ", got " +
                                format_number(n));
  }
  std::vector<Eigen::VectorXd> out;
  out.reserve(count);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd y(n);
    if (n == 2) {
      const double t = 2.0 * std::numbers::pi * k / count;
      y << std::cos(t), std::sin(t);
    } else {
      // Halton point (offset by one half-cell from the origin) through the inverse normal
      // CDF: a Gaussian vector, whose direction is uniform on the sphere.
      for (int i = 0; i < n; ++i) {
        const double u = radical_inverse(k + 1, kPrimes[i]);
        y[i] = std::sqrt(2.0) * boost::math::erf_inv(2.0 * u - 1.0);
      }
      y.normalize();
    }
    out.push_back(y);
  }
  return out;
}

std::vector<Eigen::VectorXd> HyperEllipsoid::sample(int count) const {
  std::vector<Eigen::VectorXd> out;
  for (const Eigen::VectorXd& y : sphere_directions(dimension(), count)) out.push_back(point(y));
  return out;
}

std::optional<HyperEllipsoid> hyper_ellipsoid_from_quadratic(const Eigen::MatrixXd& Q,
                                                             const Eigen::VectorXd& b, double c0) {
  if (Q.rows() != Q.cols() || Q.rows() != b.size() || b.size() < 1) {
    throw std::invalid_argument("hyper_ellipsoid_from_quadratic: Q must be n x n and b of size n");
  }
  const Eigen::MatrixXd symmetric = 0.5 * (Q + Q.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(symmetric);
  const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
  if (!(eig.eigenvalues()[0] > 1e-12 * scale)) {
    throw std::domain_error(
        "the quadratic surface is not an ellipsoid (smallest eigenvalue of its matrix " +
        format_number(eig.eigenvalues()[0]) + ", largest " + format_number(scale) + ")");
  }
  // x^T Q x / 2 + b.x + c0 = (x - xc)^T Q (x - xc) / 2 + c0 - xc^T Q xc / 2, xc = -Q^-1 b.
  const Eigen::VectorXd xc = -symmetric.ldlt().solve(b);
  const double rhs = 0.5 * xc.dot(symmetric * xc) - c0;
  if (!(rhs > 0.0)) return std::nullopt;
  HyperEllipsoid e;
  e.center = xc;
  e.shape = 0.5 * symmetric / rhs;
  // Semi-axis sqrt(2 rhs / q_i), largest first (the eigenvalues come ascending).
  const Eigen::Index n = b.size();
  e.semi_axes.resize(n);
  e.axes.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    e.semi_axes[i] = std::sqrt(2.0 * rhs / eig.eigenvalues()[i]);
    e.axes.col(i) = eig.eigenvectors().col(i);
  }
  return e;
}

}  // namespace escape
