#include "escape/core/configuration_region.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "escape/core/format.hpp"

namespace escape {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Blocks {
  Eigen::Matrix2d qq, qp, pp;
};

Blocks blocks(const Matrix4& S) {
  return {S.topLeftCorner<2, 2>(), S.topRightCorner<2, 2>(), S.bottomRightCorner<2, 2>()};
}

// The boundary momenta at x lie on p = K x + t e with alpha t^2 + (beta . x) t +
// x^T Gamma x / 2 - h = 0.
struct LineOnEnergy {
  Eigen::Matrix2d K;
  Eigen::Vector2d e;
  double alpha;
  Eigen::Vector2d beta;
  Eigen::Matrix2d Gamma;
};

LineOnEnergy line_on_energy(const LinearTransitionBoundary& boundary) {
  const State& l = boundary.functional();
  const Eigen::Vector2d lq = l.head<2>(), lp = l.tail<2>();
  if (lp.norm() < 1e-14 * l.norm()) {
    throw std::invalid_argument("the boundary functional does not involve the momenta");
  }
  const Blocks s = blocks(boundary.linearization().hessian);
  LineOnEnergy r;
  r.K = -lp * lq.transpose() / lp.squaredNorm();
  r.e = Eigen::Vector2d(-lp[1], lp[0]) / lp.norm();
  r.alpha = 0.5 * r.e.dot(s.pp * r.e);
  r.beta = s.qp * r.e + r.K.transpose() * s.pp * r.e;
  r.Gamma = s.qq + s.qp * r.K + r.K.transpose() * s.qp.transpose() + r.K.transpose() * s.pp * r.K;
  return r;
}

double wrap(double phi) {
  phi = std::fmod(phi, kTwoPi);
  return phi < 0 ? phi + kTwoPi : phi;
}

}  // namespace

ConfigurationRegion configuration_region(const LinearTransitionBoundary& boundary) {
  ConfigurationRegion region;
  if (boundary.kind() == BoundaryKind::kEllipsoid) {
    // A bounded ellipsoid projects onto a bounded ellipse, however thin (strong damping
    // flattens it): its shape is the inverse of the projected covariance, which avoids the
    // cancellation in the discriminant below.
    // Scaled to unit energy (the map grows like sqrt(h)), so that a huge h cannot overflow.
    const Eigen::Matrix<double, 2, 3> positions =
        boundary.ellipsoid_map().topRows<2>() / std::sqrt(boundary.energy());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> covariance(positions *
                                                                    positions.transpose());
    region.W = covariance.eigenvectors() * covariance.eigenvalues().cwiseInverse().asDiagonal() *
               covariance.eigenvectors().transpose() / boundary.energy();
    region.shape = RegionShape::kEllipse;
    region.ellipse.center.setZero();
    region.ellipse.shape = region.W;
    return region;
  }
  const LineOnEnergy r = line_on_energy(boundary);
  const Eigen::Matrix2d W =
      (2.0 * r.alpha * r.Gamma - r.beta * r.beta.transpose()) / (4.0 * r.alpha) / boundary.energy();
  region.W = 0.5 * (W + W.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(region.W);
  const double big = eig.eigenvalues()[1];
  const double small = eig.eigenvalues()[0];
  if (!(big > 0.0)) {
    throw std::invalid_argument(
        "configuration_region: the projection is not bounded in any direction");
  }
  if (small > 1e-9 * big) {
    region.shape = RegionShape::kEllipse;
    region.ellipse.center.setZero();
    region.ellipse.shape = region.W;
  } else if (small > -1e-9 * big) {
    region.shape = RegionShape::kStrip;
    region.strip_normal = eig.eigenvectors().col(1);
    region.strip_direction = Eigen::Vector2d(-region.strip_normal[1], region.strip_normal[0]);
    region.strip_half_width = 1.0 / std::sqrt(big);
  } else {
    throw std::invalid_argument(
        "configuration_region: the projection is bounded by a hyperbola "
        "(eigenvalues " +
        format_number(small) + ", " + format_number(big) + ")");
  }
  return region;
}

Eigen::Vector2d VelocityWedges::momentum_at(double phi) const {
  return momentum_center + momentum_axes * Eigen::Vector2d(std::cos(phi), std::sin(phi));
}

State VelocityWedges::state_at(double phi) const {
  State z;
  z << position, momentum_at(phi);
  return z;
}

bool VelocityWedge::arc_contains(double phi) const {
  const double d = wrap(phi - arc_start);
  return d > 0.0 && d < arc_length;
}

const VelocityWedge* VelocityWedges::wedge_at(double phi) const {
  for (const auto& w : wedges) {
    if (w.arc_contains(phi)) return &w;
  }
  return nullptr;
}

VelocityWedges velocity_wedges(const LinearTransitionBoundary& boundary, const Eigen::Vector2d& x) {
  const TwoDofLinearization& lin = boundary.linearization();
  const Blocks s = blocks(lin.hessian);
  const double h = boundary.energy();
  VelocityWedges result;
  result.position = x;

  // Momenta of energy h at x: (p - pc)^T Spp (p - pc) / 2 = R.
  const Eigen::LLT<Eigen::Matrix2d> pp(s.pp);
  if (pp.info() != Eigen::Success) {
    throw std::invalid_argument("velocity_wedges: the kinetic part of H2 is not positive definite");
  }
  result.momentum_center = -pp.solve(s.qp.transpose() * x);
  const double R =
      h - 0.5 * x.dot(s.qq * x) + 0.5 * result.momentum_center.dot(s.pp * result.momentum_center);
  if (!(R > 0.0)) {
    throw std::invalid_argument("velocity_wedges: position (" + format_number(x[0]) + ", " +
                                format_number(x[1]) +
                                ") is outside the energetically allowed region at this energy");
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(s.pp);
  result.momentum_axes = std::sqrt(2.0 * R) * eig.operatorInverseSqrt();

  // Where a functional f vanishes on the ellipse: f_p . L (cos, sin) = -(f_q . x + f_p . pc),
  // i.e. A cos + B sin = C.
  struct Cut {
    double phi;
    WedgeBoundary kind;
  };
  std::vector<Cut> cuts;
  auto add_cuts = [&](const State& f, WedgeBoundary kind) {
    const Eigen::Vector2d ab = result.momentum_axes.transpose() * f.tail<2>();
    const double c = -(f.head<2>().dot(x) + f.tail<2>().dot(result.momentum_center));
    const double rho = ab.norm();
    if (!(rho > std::abs(c))) return;  // the line misses the ellipse: the sign is fixed
    const double base = std::atan2(ab[1], ab[0]);
    const double spread = std::acos(c / rho);
    cuts.push_back({wrap(base + spread), kind});
    cuts.push_back({wrap(base - spread), kind});
  };
  const LinearClassifier& classifier = boundary.classifier();
  add_cuts(classifier.unstable_functional(), WedgeBoundary::kStable);
  add_cuts(classifier.stable_functional(), WedgeBoundary::kUnstable);
  if (cuts.empty()) return result;
  std::sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.phi < b.phi; });

  for (std::size_t k = 0; k < cuts.size(); ++k) {
    const Cut& first = cuts[k];
    const Cut& last = cuts[(k + 1) % cuts.size()];
    const double length = cuts.size() == 1 ? kTwoPi : wrap(last.phi - first.phi);
    if (!(length > 0.0)) continue;
    const LinearOutcome outcome = classifier.classify(result.state_at(first.phi + 0.5 * length));
    if (outcome != LinearOutcome::kTransitRight && outcome != LinearOutcome::kTransitLeft) continue;
    VelocityWedge wedge;
    wedge.arc_start = first.phi;
    wedge.arc_length = length;
    wedge.transit = outcome;
    const std::array<const Cut*, 2> ends = {&first, &last};
    for (int e = 0; e < 2; ++e) {
      wedge.boundary_kinds[e] = ends[e]->kind;
      wedge.boundary_momenta[e] = result.momentum_at(ends[e]->phi);
      State z;
      z << x, wedge.boundary_momenta[e];
      wedge.boundary_velocities[e] = (lin.A * z).head<2>();
      wedge.boundary_angles[e] =
          std::atan2(wedge.boundary_velocities[e][1], wedge.boundary_velocities[e][0]);
    }
    result.wedges.push_back(wedge);
  }
  return result;
}

std::vector<std::vector<Eigen::Vector2d>> ZeroVelocityCurve::branches(double extent,
                                                                      int points) const {
  if (points < 2) throw std::invalid_argument("ZeroVelocityCurve::branches: need >= 2 points");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(V);
  const double v0 = eig.eigenvalues()[0], v1 = eig.eigenvalues()[1];
  if (!(v0 < 0.0 && v1 > 0.0)) {
    throw std::invalid_argument("ZeroVelocityCurve: the amended potential is not a saddle");
  }
  std::vector<std::vector<Eigen::Vector2d>> out(2);
  for (int i = 0; i < points; ++i) {
    const double xi = -extent + 2.0 * extent * i / (points - 1);
    const double eta = std::sqrt((2.0 * energy - v0 * xi * xi) / v1);
    out[0].push_back(eig.eigenvectors() * Eigen::Vector2d(xi, eta));
    out[1].push_back(eig.eigenvectors() * Eigen::Vector2d(xi, -eta));
  }
  return out;
}

ZeroVelocityCurve zero_velocity_curve(const TwoDofLinearization& linearization, double energy) {
  const Blocks s = blocks(linearization.hessian);
  ZeroVelocityCurve curve;
  curve.V = s.qq - s.qp * s.pp.ldlt().solve(s.qp.transpose());
  curve.V = 0.5 * (curve.V + curve.V.transpose());
  curve.energy = energy;
  return curve;
}

std::vector<Eigen::Vector2d> periodic_orbit_projection(const LinearTransitionBoundary& boundary,
                                                       int points) {
  std::vector<Eigen::Vector2d> out;
  for (const State& z : boundary.critical_circle(points)) out.push_back(z.head<2>());
  return out;
}

// --- Any number N >= 2 of degrees of freedom.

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

// The region of a boundary that is bounded on its hyperplane {l . dz = 0} (a damped saddle:
// H2 positive definite there, the transition ellipsoid): the ellipsoid's own projection onto
// the positions. With B an orthonormal basis of the hyperplane, Q = B^T Hess B and P the
// position rows of B, the solid ellipsoid {y^T Q y / 2 <= h} projects onto {x^T C^-1 x <= 2h}
// with the covariance C = P Q^-1 P^T: the shape G = C^-1 of the discriminant, without its
// cancellation, so that a very thin region (strong damping) stays a bounded ellipsoid.
// Nothing when H2 is not positive definite on the hyperplane (the conservative tube).
std::optional<MatrixXd> bounded_covariance(const MatrixXd& hessian, const VectorXd& l, int n) {
  const Eigen::Index m = hessian.rows();
  const Eigen::HouseholderQR<MatrixXd> qr{MatrixXd(l)};
  const MatrixXd basis = (qr.householderQ() * MatrixXd::Identity(m, m)).rightCols(m - 1);
  MatrixXd q = basis.transpose() * hessian * basis;
  q = 0.5 * (q + q.transpose());
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(q);
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  if (!(eig.eigenvalues()[0] > kRankTolerance * largest)) return std::nullopt;
  const MatrixXd root =
      eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal();
  const MatrixXd projected = basis.topRows(n) * root;  // P Q^-1/2
  return MatrixXd(projected * projected.transpose());
}

}  // namespace

RegionOfTransition transit_region(const MatrixXd& hessian, const SaddleFunctionals& f,
                                  double energy) {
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
  RegionOfTransition r;
  if (const std::optional<MatrixXd> covariance = bounded_covariance(hessian, f.unstable, n)) {
    // Semi-axes sqrt(2h c_i) from the covariance's eigenvalues, largest first.
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(*covariance);
    if (!(eig.eigenvalues()[0] > 0.0)) {
      throw std::invalid_argument(std::string(who) +
                                  ": the projection of the bounded boundary is degenerate (its "
                                  "covariance has the eigenvalue " +
                                  format_number(eig.eigenvalues()[0]) + ")");
    }
    r.rank = n;
    r.range_basis = eig.eigenvectors().rowwise().reverse();
    r.null_basis.resize(n, 0);
    r.ellipsoid.center = VectorXd::Zero(n);
    r.ellipsoid.semi_axes = (2.0 * energy * eig.eigenvalues().reverse()).cwiseSqrt();
    r.ellipsoid.axes = r.range_basis;
    r.W = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
          eig.eigenvectors().transpose() / (2.0 * energy);
    r.W = 0.5 * (r.W + r.W.transpose());
    r.ellipsoid.shape = r.W;
    return r;
  }
  const MatrixXd schur = hqq - hqp * hpp.solve(MatrixXd(hqp.transpose()));
  const VectorXd g = lq - hqp * p_lp;
  MatrixXd G = schur + g * g.transpose() / denominator;
  G = 0.5 * (G + G.transpose());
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
