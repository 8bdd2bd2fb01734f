#include "escape/core/configuration_region_n.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>
#include <string>

#include "escape/core/format.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A positive semi-definite W is judged against this fraction of its largest eigenvalue.
constexpr double kRankTolerance = 1e-10;

int check_sizes(const MatrixXd& hessian, const SaddleFunctionals& f, double energy,
                const char* who) {
  if (hessian.rows() != hessian.cols() || hessian.rows() % 2 != 0 || hessian.rows() < 4 ||
      f.unstable.size() != hessian.rows() || f.stable.size() != hessian.rows()) {
    throw std::invalid_argument(std::string(who) +
                                ": the Hessian must be square of even size >= 4 and the "
                                "functionals of its size, got " +
                                format_number(static_cast<double>(hessian.rows())) + " and " +
                                format_number(static_cast<double>(f.unstable.size())));
  }
  if (!(energy > 0.0) || !std::isfinite(energy)) {
    throw std::invalid_argument(std::string(who) + ": the energy h must be > 0 and finite, got " +
                                format_number(energy));
  }
  return static_cast<int>(hessian.rows() / 2);
}

Eigen::LLT<MatrixXd> momentum_hessian(const MatrixXd& hessian, int n, const char* who) {
  Eigen::LLT<MatrixXd> llt(hessian.bottomRightCorner(n, n));
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument(std::string(who) +
                                ": H2 is not convex in the momenta (d2H/dp2 is not positive "
                                "definite)");
  }
  return llt;
}

}  // namespace

TransitRegionN transit_region(const MatrixXd& hessian, const SaddleFunctionals& f, double energy) {
  const char* who = "transit_region";
  const int n = check_sizes(hessian, f, energy, who);
  const Eigen::LLT<MatrixXd> hpp = momentum_hessian(hessian, n, who);
  const MatrixXd hqq = hessian.topLeftCorner(n, n), hqp = hessian.topRightCorner(n, n);
  const VectorXd lq = f.unstable.head(n), lp = f.unstable.tail(n);
  const VectorXd p_lp = hpp.solve(lp);
  const double denominator = lp.dot(p_lp);
  if (!(denominator > 0.0)) {
    throw std::invalid_argument(std::string(who) +
                                ": the transit functional has no momentum part, so the boundary "
                                "does not project onto a region");
  }
  const MatrixXd schur = hqq - hqp * hpp.solve(MatrixXd(hqp.transpose()));
  const VectorXd g = lq - hqp * p_lp;
  MatrixXd G = schur + g * g.transpose() / denominator;
  G = 0.5 * (G + G.transpose());
  TransitRegionN r;
  r.W = G / (2.0 * energy);
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(G);
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  if (eig.eigenvalues()[0] < -kRankTolerance * largest) {
    throw std::invalid_argument(std::string(who) +
                                ": the projection is neither an ellipsoid nor a cylinder (W has "
                                "the negative eigenvalue " +
                                format_number(eig.eigenvalues()[0] / (2.0 * energy)) + ")");
  }
  std::vector<int> range, null;
  for (int i = 0; i < n; ++i) {
    (eig.eigenvalues()[i] > kRankTolerance * largest ? range : null).push_back(i);
  }
  r.rank = static_cast<int>(range.size());
  r.range_basis.resize(n, r.rank);
  r.null_basis.resize(n, n - r.rank);
  VectorXd q(r.rank);
  for (int k = 0; k < r.rank; ++k) {
    r.range_basis.col(k) = eig.eigenvectors().col(range[k]);
    q[k] = eig.eigenvalues()[range[k]];
  }
  for (int k = 0; k < n - r.rank; ++k) r.null_basis.col(k) = eig.eigenvectors().col(null[k]);
  // x^T G x / 2 <= h, in the range's coordinates (the full space when bounded).
  const MatrixXd Q = r.bounded() ? G : MatrixXd(q.asDiagonal());
  r.ellipsoid = *hyper_ellipsoid_from_quadratic(Q, VectorXd::Zero(r.rank), -energy);
  return r;
}

VectorXd VelocityCone::momentum(const VectorXd& y) const {
  return momentum_center + momentum_axes * y;
}

VectorXd VelocityCone::velocity(const VectorXd& y) const {
  VectorXd dz(2 * position.size());
  dz << position, momentum(y);
  return velocity_map * dz;
}

LinearOutcome VelocityCone::outcome(const VectorXd& y) const {
  const double k1 = unstable_normal.dot(y) + unstable_offset;
  const double k2 = stable_normal.dot(y) + stable_offset;
  if (k1 == 0.0 || k2 == 0.0) return LinearOutcome::kAsymptotic;
  if (k1 > 0.0 && k2 > 0.0) return LinearOutcome::kTransitRight;
  if (k1 < 0.0 && k2 < 0.0) return LinearOutcome::kTransitLeft;
  return LinearOutcome::kNonTransit;
}

std::vector<VectorXd> VelocityCone::stable_boundary(int count) const {
  std::vector<VectorXd> out;
  if (empty()) return out;
  const double a2 = unstable_normal.squaredNorm();
  const double beta = unstable_offset;
  if (!(a2 > beta * beta)) return out;  // the plane k1 = 0 misses the unit sphere
  const Eigen::Index n = unstable_normal.size();
  const VectorXd foot = -beta * unstable_normal / a2;
  const double radius = std::sqrt(1.0 - beta * beta / a2);
  // An orthonormal basis of the plane's directions: the complement of the normal.
  Eigen::HouseholderQR<MatrixXd> qr(unstable_normal);
  const MatrixXd complement = MatrixXd(qr.householderQ()).rightCols(n - 1);
  if (n - 1 == 1) {
    out.push_back(foot + radius * complement.col(0));
    out.push_back(foot - radius * complement.col(0));
    return out;
  }
  for (const VectorXd& z : sphere_directions(static_cast<int>(n - 1), count)) {
    out.push_back(foot + radius * complement * z);
  }
  return out;
}

VelocityCone velocity_cone(const MatrixXd& hessian, const MatrixXd& A, const SaddleFunctionals& f,
                           const VectorXd& x, double energy) {
  const char* who = "velocity_cone";
  const int n = check_sizes(hessian, f, energy, who);
  if (x.size() != n || A.rows() != 2 * n || A.cols() != 2 * n) {
    throw std::invalid_argument(std::string(who) + ": a position of " + format_number(n) +
                                " entries and A of size " + format_number(2 * n) + " expected");
  }
  const Eigen::LLT<MatrixXd> hpp = momentum_hessian(hessian, n, who);
  VelocityCone c;
  c.position = x;
  c.velocity_map = A.topRows(n);
  const MatrixXd hpq = hessian.bottomLeftCorner(n, n);
  c.momentum_center = -hpp.solve(hpq * x);
  // H2(x, p) = (p - c)^T H_pp (p - c) / 2 + H2(x, c).
  VectorXd dz(2 * n);
  dz << x, c.momentum_center;
  const double rest = energy - 0.5 * dz.dot(hessian * dz);
  if (rest < 0.0) {
    c.momentum_axes.resize(0, 0);
    return c;
  }
  // p = c + sqrt(2 rest) L^-T y with H_pp = L L^T.
  const MatrixXd L = hpp.matrixL();
  c.momentum_axes = std::sqrt(2.0 * rest) *
                    L.transpose().triangularView<Eigen::Upper>().solve(MatrixXd::Identity(n, n));
  const auto affine = [&](const VectorXd& l, VectorXd& normal, double& offset) {
    normal = c.momentum_axes.transpose() * l.tail(n);
    offset = l.head(n).dot(x) + l.tail(n).dot(c.momentum_center);
  };
  affine(f.unstable, c.unstable_normal, c.unstable_offset);
  affine(f.stable, c.stable_normal, c.stable_offset);
  return c;
}

}  // namespace escape
