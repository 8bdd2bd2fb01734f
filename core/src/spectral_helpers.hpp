#pragma once
// Internal helpers shared by the 2-DOF normal form (fixed 4 x 4 matrices) and the N-DOF one
// (dynamic matrices): templates, so each keeps its own matrix type and arithmetic.

#include <Eigen/Core>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

namespace escape::spectral {

// Unit null vector of a (numerically) singular square matrix: the right singular vector of
// the smallest singular value.
template <class Matrix>
auto null_vector(const Matrix& m) {
  using Plain = typename Matrix::PlainObject;
  Eigen::JacobiSVD<Plain> svd(m, Eigen::ComputeFullV);
  return typename Plain::ColXpr::PlainObject(svd.matrixV().col(m.cols() - 1));
}

// Safety factor over the first-order round-off bound of an eigenvalue.
inline constexpr double kEigenvalueRoundoffFactor = 1e3;

// Size below which the computed real eigenvalue lam of A is indistinguishable from zero: a
// multiple of its round-off bound eps ||A|| kappa, kappa = 1 / |w . u| for the unit right and
// left eigenvectors u, w (the eigenvalue's condition number). Under strong damping the
// unstable rate beta1 ~ lambda^2 / c is many orders of magnitude below the largest |eig| ~ c
// and still well resolved, so a tolerance relative to max |eig| would call it zero.
template <class Matrix>
double real_eigenvalue_resolution(const Matrix& A, double lam) {
  using Plain = typename Matrix::PlainObject;
  const Plain shifted = A - lam * Plain::Identity(A.rows(), A.cols());
  const double overlap =
      std::abs(null_vector(Plain(shifted.transpose())).dot(null_vector(shifted)));
  const double roundoff = std::numeric_limits<double>::epsilon() * A.operatorNorm();
  return overlap > 0.0 ? kEigenvalueRoundoffFactor * roundoff / overlap
                       : std::numeric_limits<double>::infinity();
}

}  // namespace escape::spectral
