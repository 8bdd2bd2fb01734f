#pragma once
// Internal to the stable-manifold methods (2 DOF: stable_subspace_chart.cpp; N DOF:
// stable_manifold_shooting.cpp): the matrix G of the quadratic graph of W^s over the stable
// subspace E^s of a damped saddle, n . dz = c^T G c / 2 + O(|c|^3) with dz = B c + (n . dz) u1
// (B an orthonormal basis of E^s, n the left eigenvector of beta1 with n . u1 = 1). Invariance
// at second order is the Sylvester equation
//   A_s^T G + G A_s - beta1 G = F,   A_s = B^T A B,   F_ij = n . F2(b_i, b_j),
// F2 the second derivative of the vector field (central differences of its exact Jacobian).
// M is the dimension of E^s (3 in 2 DOF) or Eigen::Dynamic.

#include <Eigen/Core>
#include <Eigen/LU>

namespace escape::detail {

template <int M, class System, class StateVector, class Basis, class Left>
Eigen::Matrix<double, M, M> quadratic_graph(const System& system, const StateVector& equilibrium,
                                            const Basis& basis, const Left& left,
                                            const Eigen::Matrix<double, M, M>& as, double beta1) {
  using Square = Eigen::Matrix<double, M, M>;
  constexpr int K = M == Eigen::Dynamic ? Eigen::Dynamic : M * M;
  const Eigen::Index m = basis.cols();
  const double step = 1e-5 * (1.0 + equilibrium.norm());
  Square f(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const StateVector plus = equilibrium + step * basis.col(j);
    const StateVector minus = equilibrium - step * basis.col(j);
    const auto dj =
        ((system.vector_field_jacobian(plus) - system.vector_field_jacobian(minus)) / (2.0 * step))
            .eval();
    for (Eigen::Index i = 0; i < m; ++i) f(i, j) = left.dot(dj * basis.col(i));
  }
  f = (0.5 * (f + f.transpose())).eval();
  // vec(A_s^T G + G A_s) = (I (x) A_s^T + A_s^T (x) I) vec(G), column-major vec. Solvable:
  // every lambda_i + lambda_j - beta1 (stable lambdas) has a negative real part.
  Eigen::Matrix<double, K, K> k = -beta1 * Eigen::Matrix<double, K, K>::Identity(m * m, m * m);
  for (Eigen::Index a = 0; a < m; ++a) {
    for (Eigen::Index b = 0; b < m; ++b) {
      k.block(m * a, m * b, m, m) += as(b, a) * Square::Identity(m, m);
      if (a == b) k.block(m * a, m * b, m, m) += as.transpose();
    }
  }
  const Eigen::Matrix<double, K, 1> g =
      k.fullPivLu().solve(Eigen::Map<const Eigen::Matrix<double, K, 1>>(f.data(), m * m));
  const Square out = Eigen::Map<const Square>(g.data(), m, m);
  return 0.5 * (out + out.transpose());
}

}  // namespace escape::detail
