#pragma once
// Internal helpers shared by the 2-DOF normal form (fixed 4 x 4 matrices) and the N-DOF one
// (dynamic matrices): templates, so each keeps its own matrix type and arithmetic.

#include <Eigen/Core>
#include <Eigen/SVD>
#include <cmath>
#include <complex>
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

// The real part of a complex eigenvalue mu of A = J S + D (S = Hess H, symmetric; D the
// damping) from the identity Re(mu) v^H S v = Re(v^H S D v) for its eigenvector v: v^H S J S v
// is imaginary, so the Hamiltonian part adds nothing to the real part and the real part comes
// from D alone, with the relative precision of D. The eigensolver's real part carries round-off
// of size eps ||A||, which hides (or flips the sign of) the decay rate of a lightly damped
// centre. `resolution` is the size below which the value is round-off (infinite when v^H S v
// vanishes: a degenerate mode, no such identity).
struct DampedRealPart {
  double value = 0.0;
  double resolution = std::numeric_limits<double>::infinity();
};

template <class Matrix>
DampedRealPart real_part_from_damping(const Matrix& A, const Matrix& S, const Matrix& D,
                                      std::complex<double> mu) {
  using Complex = std::complex<double>;
  using ComplexMatrix =
      Eigen::Matrix<Complex, Matrix::RowsAtCompileTime, Matrix::ColsAtCompileTime>;
  const ComplexMatrix shifted =
      A.template cast<Complex>() - mu * ComplexMatrix::Identity(A.rows(), A.cols());
  const auto v = null_vector(shifted);
  const auto Sv = (S.template cast<Complex>() * v).eval();
  const double energy = v.dot(Sv).real();                                // v^H S v (unit v)
  const double damping = Sv.dot(D.template cast<Complex>() * v).real();  // v^H S D v
  DampedRealPart out;
  const double eps = std::numeric_limits<double>::epsilon();
  const double s_norm = S.operatorNorm();
  if (!(std::abs(energy) > kEigenvalueRoundoffFactor * eps * s_norm)) return out;
  out.value = damping / energy;
  out.resolution = kEigenvalueRoundoffFactor * eps * D.operatorNorm() * s_norm / std::abs(energy);
  return out;
}

}  // namespace escape::spectral
