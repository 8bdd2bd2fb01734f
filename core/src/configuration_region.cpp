#include "escape/core/configuration_region.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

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
  const Linearization& lin = boundary.linearization();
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

ZeroVelocityCurve zero_velocity_curve(const Linearization& linearization, double energy) {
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

}  // namespace escape
