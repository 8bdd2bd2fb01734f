#include "escape/core/transition_boundary.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/linear_geometry_inputs.hpp"

namespace escape {
namespace {

// Sign of the velocity across the section that points towards the saddle.
double toward_saddle_sign(const SectionPlane& section) {
  return section.displacement > 0.0 ? -1.0 : 1.0;
}

}  // namespace

std::string to_string(BoundaryKind kind) {
  return kind == BoundaryKind::kTube ? "tube" : "ellipsoid";
}

LinearTransitionBoundary::LinearTransitionBoundary(const TwoDofLinearization& linearization,
                                                   const SaddleNormalForm& normal_form,
                                                   double energy, TubeBranch branch)
    : linearization_(linearization),
      normal_form_(normal_form),
      classifier_(normal_form),
      energy_(energy),
      branch_(branch) {
  require_energy_above_saddle(energy);
  const bool conservative = normal_form.damped.type == DampedSaddleType::kSaddleCenter;
  kind_ = conservative ? BoundaryKind::kTube : BoundaryKind::kEllipsoid;
  if (branch == TubeBranch::kUnstable && !conservative) {
    throw std::invalid_argument(
        "LinearTransitionBoundary: the unstable set of a damped saddle is one-dimensional; only "
        "the stable boundary (the transition ellipsoid) exists");
  }
  if (conservative) {
    functional_ = normal_form.C_inverse.row(branch == TubeBranch::kStable ? 0 : 2).transpose();
    return;
  }
  functional_ = classifier_.unstable_functional();
  // Orthonormal basis of the stable subspace {l . dz = 0} and H2 restricted to it.
  Eigen::JacobiSVD<Eigen::Matrix<double, 1, 4>> svd(functional_.transpose(), Eigen::ComputeFullV);
  const Eigen::Matrix<double, 4, 3> basis = svd.matrixV().rightCols<3>();
  const Eigen::Matrix3d q = 0.5 * basis.transpose() * linearization.hessian * basis;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(q);
  // Damping that dissipates makes H2 positive on the stable subspace; as it vanishes, the
  // smallest eigenvalue goes to 0 with it (the ellipsoid stretches along the stable
  // direction into the tube). Below round-off it is held at round-off: an ellipsoid too long
  // to tell from the tube. Only a clearly negative eigenvalue (a force that feeds energy in)
  // leaves no ellipsoid.
  const double roundoff =
      1e3 * std::numeric_limits<double>::epsilon() * eig.eigenvalues().cwiseAbs().maxCoeff();
  if (!(eig.eigenvalues()[0] > -roundoff)) {
    throw std::invalid_argument(
        "LinearTransitionBoundary: H2 is not positive on the stable subspace (smallest "
        "eigenvalue " +
        format_number(eig.eigenvalues()[0]) + "), so {H2 = h} is no ellipsoid");
  }
  const Eigen::Array3d curvatures = eig.eigenvalues().array().max(roundoff);
  ellipsoid_map_ = basis * eig.eigenvectors() * (energy / curvatures).sqrt().matrix().asDiagonal();
  require_finite_at_energy(ellipsoid_map_, "the transition ellipsoid's semi-axes", energy);
}

State LinearTransitionBoundary::surface_point(double a, double b) const {
  if (kind_ == BoundaryKind::kEllipsoid) {
    return ellipsoid_map_ *
           Eigen::Vector3d(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), std::cos(a));
  }
  const double r = std::sqrt(2.0 / normal_form_.omega_p) * std::sqrt(energy_);
  State z(0.0, r * std::cos(b), 0.0, r * std::sin(b));
  z[branch_ == TubeBranch::kStable ? 2 : 0] = a;
  return normal_form_.from_normal(z);
}

TwoDofSectionTrace LinearTransitionBoundary::trace(const SectionPlane& section, int points) const {
  require_sample_count(points);
  const State& l = functional_;
  const int i = section.coordinate, j = section.solved;
  if (std::abs(l[j]) < 1e-14 * l.norm()) {
    throw std::invalid_argument(
        "trace: the boundary does not constrain the momentum closed on "
        "section '" +
        section.spec + "'");
  }
  // On the section and on {l . dz = 0}: dz = d0 + G (u, v).
  State d0 = State::Zero();
  d0[i] = section.displacement;
  d0[j] = -l[i] * section.displacement / l[j];
  Eigen::Matrix<double, 4, 2> G = Eigen::Matrix<double, 4, 2>::Zero();
  G(section.u, 0) = 1.0;
  G(section.v, 1) = 1.0;
  G(j, 0) = -l[section.u] / l[j];
  G(j, 1) = -l[section.v] / l[j];
  const Matrix4& S = linearization_.hessian;
  const Eigen::Matrix2d Q = G.transpose() * S * G;
  const Eigen::Vector2d b = G.transpose() * S * d0;
  const double c0 = 0.5 * d0.dot(S * d0) - energy_;
  const Eigen::LDLT<Eigen::Matrix2d> q_factor(Q);
  const double least = c0 + energy_ - 0.5 * b.dot(q_factor.solve(b));  // min of H2 on the plane
  require_energy_resolved(energy_, least, quadratic_energy_roundoff(S, d0),
                          "'" + section.spec + "'");

  TwoDofSectionTrace trace;
  std::optional<Ellipse2> ellipse;
  try {
    ellipse = ellipse_from_quadratic(Q, b, c0);
  } catch (const std::domain_error& e) {
    throw std::invalid_argument("trace on section '" + section.spec + "': " + e.what());
  }
  if (!ellipse) {
    trace.reason = "no transit through section '" + section.spec + "' at energy " +
                   format_number(energy_) + " (the boundary does not reach it)";
    return trace;
  }
  trace.empty = false;
  trace.ellipse = *ellipse;
  // Everything the trace holds is finite, or the energy is out of the model's scale.
  require_finite_at_energy(ellipse->center, "the trace's center", energy_);
  require_finite_at_energy(ellipse->shape, "the trace's shape", energy_);
  require_finite_at_energy(ellipse->semi_axes(), "the trace's semi_axes", energy_);
  require_finite_at_energy(ellipse->area(), "the trace's area", energy_);
  trace.points = ellipse->sample(points);
  int toward = 0;
  const double sign = toward_saddle_sign(section);
  for (const auto& w : trace.points) {
    const State dz = d0 + G * w;
    require_finite_at_energy(dz, "a state of the trace", energy_);
    trace.states.push_back(dz);
    if (sign * (linearization_.A * dz)[i] > 0.0) ++toward;
  }
  trace.toward_saddle_fraction = static_cast<double>(toward) / points;
  return trace;
}

std::vector<State> LinearTransitionBoundary::critical_circle(int points) const {
  if (points < 3) throw std::invalid_argument("critical_circle: need at least 3 points");
  std::vector<State> circle;
  if (kind_ == BoundaryKind::kTube) {
    const double r = std::sqrt(2.0 / normal_form_.omega_p) * std::sqrt(energy_);
    for (int k = 0; k < points; ++k) {
      const double t = 2.0 * std::numbers::pi * k / points;
      circle.push_back(normal_form_.from_normal(State(0.0, r * std::cos(t), 0.0, r * std::sin(t))));
    }
    return circle;
  }
  // Damped: the focus-type asymptotic initial conditions have no saddle components,
  // k1 = k2 = 0, i.e. they lie in the plane of u3, u4. With coupling this differs from the
  // normal form's {q1 = p1 = 0}.
  const Matrix4& basis = normal_form_.damped.basis;
  for (int k = 0; k < points; ++k) {
    const double t = 2.0 * std::numbers::pi * k / points;
    const State direction = std::cos(t) * basis.col(2) + std::sin(t) * basis.col(3);
    circle.push_back(direction * std::sqrt(energy_ / linearization_.quadratic_energy(direction)));
  }
  return circle;
}

double LinearTransitionBoundary::critical_side(const State& dz) const {
  const State z = normal_form_.to_normal(dz);
  return z[0] - z[2];
}

std::optional<State> close_linear_energy(const TwoDofLinearization& lin,
                                         const SectionPlane& section, double u, double v,
                                         double energy) {
  // H2(d + x e_j) = a x^2 + b x + c with d the state at x = 0.
  const State d = section.displacement_at(u, v, 0.0);
  const int j = section.solved;
  const Matrix4& S = lin.hessian;
  const double a = 0.5 * S(j, j);
  const double b = (S * d)[j];
  const double c = 0.5 * d.dot(S * d) - energy;
  if (!(a > 0.0)) {
    throw std::invalid_argument("close_linear_energy: H2 is not convex in the closed momentum");
  }
  const double disc = b * b - 4 * a * c;
  if (disc < 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  const double sign = toward_saddle_sign(section);
  for (double x : {(-b + root) / (2 * a), (-b - root) / (2 * a)}) {
    const State dz = section.displacement_at(u, v, x);
    if (sign * (lin.A * dz)[section.coordinate] > 0.0) return dz;
  }
  return std::nullopt;  // both roots move away from the saddle
}

}  // namespace escape
