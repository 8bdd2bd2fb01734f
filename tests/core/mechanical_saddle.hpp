#pragma once
// A synthetic N-DOF index-1 saddle for the tests of the N-DOF linear theory.

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "escape/core/symplectic_normal_form.hpp"

namespace escape::testing {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A mechanical saddle H = |p|^2 / 2 + q^T K q / 2, K = R diag(-lambda^2, omega_k^2) R^T with
// R a rotation near the identity (position 0 stays the neck's direction), and damping
// Q = -diag(c_i) p unequal across the coordinates (so that it couples the saddle plane to
// the centre planes; c = 0: conservative).
struct MechanicalSaddle {
  MatrixXd hessian, M, D;
};

inline MechanicalSaddle mechanical_saddle(int n, double c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  MatrixXd generator = MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      generator(i, j) = u(rng);
      generator(j, i) = -generator(i, j);
    }
  }
  const MatrixXd R = generator.exp();  // a rotation
  VectorXd k(n);
  k[0] = -1.2 * 1.2;
  for (int i = 1; i < n; ++i) k[i] = std::pow(0.9 + 0.6 * (i - 1), 2);
  MechanicalSaddle s;
  s.hessian = MatrixXd::Zero(2 * n, 2 * n);
  s.hessian.topLeftCorner(n, n) = R * k.asDiagonal() * R.transpose();
  s.hessian.bottomRightCorner(n, n) = MatrixXd::Identity(n, n);
  s.M = symplectic_matrix(n) * s.hessian;
  s.D = MatrixXd::Zero(2 * n, 2 * n);
  for (int i = 0; i < n; ++i) s.D(n + i, n + i) = -c * (1.0 + 0.5 * i);
  return s;
}

}  // namespace escape::testing
