#include "stable_subspace_chart.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "escape/core/format.hpp"
#include "quadratic_graph.hpp"

namespace escape {

StableSubspaceChart::StableSubspaceChart(const TwoDofSaddle& saddle, double energy,
                                         double forward_time)
    : equilibrium_(saddle.state()),
      a_(saddle.linearization.A),
      beta1_(saddle.normal_form.damped.beta1),
      energy_(energy),
      tau_(forward_time) {
  const TwoDofDampedSpectrum& damped = saddle.normal_form.damped;
  if (damped.type != DampedSaddleType::kSaddleFocus &&
      damped.type != DampedSaddleType::kOverdamped) {
    throw std::invalid_argument(
        "needs a damped saddle (" + damped.description +
        "); without damping the stable set of energy h is the tube of the Lyapunov orbit");
  }
  if (!(energy > 0.0) || !std::isfinite(energy)) {
    throw std::invalid_argument("the energy above the saddle must be > 0, got " +
                                format_number(energy));
  }
  if (!(forward_time > 0.0) || !std::isfinite(forward_time)) {
    throw std::invalid_argument("the forward time of the start surface must be > 0, got " +
                                format_number(forward_time));
  }
  const Basis stable = damped.basis.rightCols<kStateDimension - 1>();
  Eigen::HouseholderQR<Basis> qr(stable);
  basis_ = qr.householderQ() * Basis::Identity();
  const Eigen::Matrix3d q = 0.5 * basis_.transpose() * saddle.linearization.hessian * basis_;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(q);
  // As the damping vanishes, the smallest eigenvalue goes to 0 with it: the ellipsoid
  // stretches into the tube, and W^s ∩ {E = h} is no longer resolved by the flights that
  // follow the energy's decay.
  const double roundoff =
      1e3 * std::numeric_limits<double>::epsilon() * eig.eigenvalues().cwiseAbs().maxCoeff();
  if (std::abs(eig.eigenvalues()[0]) <= roundoff) {
    throw std::invalid_argument(
        "the damping is too weak for this method (" + damped.description +
        "): H2 on the stable subspace vanishes to round-off (smallest eigenvalue " +
        format_number(eig.eigenvalues()[0]) +
        "), so the transition ellipsoid cannot be told from the tube; the bisection method "
        "needs no damping");
  }
  if (!(eig.eigenvalues()[0] > 0.0)) {
    throw std::invalid_argument("H2 is not positive on the stable subspace (smallest eigenvalue " +
                                format_number(eig.eigenvalues()[0]) +
                                "), so {H2 = h} is no ellipsoid there");
  }
  scaling_ = std::sqrt(energy) * eig.operatorInverseSqrt();
  unscaling_ = eig.operatorSqrt() / std::sqrt(energy);
  to_linear_ = basis_ * scaling_;
  to_start_ = (saddle.linearization.A * tau_).exp() * to_linear_;
  unstable_ = damped.basis.col(0);
  unstable_left_ = damped.unstable_left;
  // y from dz: drop the unstable component (n . dz) u1, then invert q = to_linear y.
  const Matrix4 drop_unstable = Matrix4::Identity() - unstable_ * unstable_left_.transpose();
  from_linear_ =
      (to_linear_.transpose() * to_linear_).inverse() * to_linear_.transpose() * drop_unstable;
}

Eigen::Vector3d StableSubspaceChart::sphere_coordinates(const State& dz) const {
  return from_linear_ * dz;
}

StableSubspaceChart::Frame StableSubspaceChart::frame(int coordinate) const {
  if (coordinate < 0 || coordinate >= kStateDimension) {
    throw std::invalid_argument("StableSubspaceChart: coordinate must be 0.." +
                                format_number(kStateDimension - 1) + ", got " +
                                format_number(coordinate));
  }
  // z_i - z*_i = g . y on L(h): the pole g / |g| is where L(h) reaches furthest along z_i.
  const Eigen::Vector3d g = to_linear_.row(coordinate).transpose();
  Frame f;
  f.pole_extent = g.norm();
  f.pole = g / f.pole_extent;
  f.e1 = f.pole.unitOrthogonal();
  f.e2 = f.pole.cross(f.e1);
  return f;
}

Eigen::Matrix3d StableSubspaceChart::quadratic_graph(const TwoDofSystem& system) const {
  const Eigen::Matrix3d as = basis_.transpose() * a_ * basis_;
  return detail::quadratic_graph<3>(system, equilibrium_, basis_, unstable_left_, as, beta1_);
}

}  // namespace escape
