#include "escape/core/critical_sphere.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/hyper_ellipsoid.hpp"

namespace escape {

std::vector<Eigen::VectorXd> critical_sphere(const Eigen::MatrixXd& hessian,
                                             const SaddleFunctionals& f, double energy, int count) {
  const Eigen::Index n = hessian.rows();
  if (hessian.cols() != n || n < 4 || n % 2 != 0 || f.unstable.size() != n ||
      f.stable.size() != n) {
    throw std::invalid_argument(
        "critical_sphere: the Hessian must be square of even size >= 4 and the functionals of "
        "its size, got " +
        format_number(static_cast<double>(n)) + " and " +
        format_number(static_cast<double>(f.unstable.size())));
  }
  if (!(energy > 0.0) || !std::isfinite(energy)) {
    throw std::invalid_argument("critical_sphere: the energy h must be > 0 and finite, got " +
                                format_number(energy));
  }
  if (count < 1) {
    throw std::invalid_argument("critical_sphere: count must be >= 1, got " + format_number(count));
  }
  // An orthonormal basis B of {k1 = k2 = 0}: the null space of the two functionals.
  Eigen::MatrixXd rows(2, n);
  rows.row(0) = f.unstable.transpose();
  rows.row(1) = f.stable.transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(rows, Eigen::ComputeFullV);
  const Eigen::MatrixXd basis = svd.matrixV().rightCols(n - 2);
  // H2 on it: y^T (B^T Hess B) y / 2 = h.
  const Eigen::MatrixXd q = basis.transpose() * hessian * basis;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (q + q.transpose()));
  if (!(eig.eigenvalues()[0] > 1e-12 * eig.eigenvalues().cwiseAbs().maxCoeff())) {
    throw std::invalid_argument(
        "critical_sphere: H2 is not positive definite on {k1 = k2 = 0} (smallest eigenvalue " +
        format_number(eig.eigenvalues()[0]) + "), so S_h is no sphere");
  }
  const Eigen::MatrixXd map =
      basis * eig.eigenvectors() *
      (2.0 * energy / eig.eigenvalues().array()).sqrt().matrix().asDiagonal();
  std::vector<Eigen::VectorXd> out;
  for (const Eigen::VectorXd& y : sphere_directions(static_cast<int>(n - 2), count)) {
    out.push_back(map * y);
  }
  return out;
}

double critical_side(const SymplecticNormalForm& nf, const Eigen::VectorXd& dz) {
  if (dz.size() != nf.C_inverse.cols()) {
    throw std::invalid_argument(
        "critical_side: a state of " + format_number(static_cast<double>(nf.C_inverse.cols())) +
        " entries expected, got " + format_number(static_cast<double>(dz.size())));
  }
  return (nf.C_inverse.row(0) - nf.C_inverse.row(nf.degrees_of_freedom)).dot(dz);
}

}  // namespace escape
