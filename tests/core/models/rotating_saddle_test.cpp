// The rotating three-dimensional saddle (models/rotating_saddle.hpp; docs/theory.md, section
// 2.2): the model's linearization at the origin is the closed form below, and its normal form
// a unit mass in the potential V = r^T K r / 2 + ..., K = diag(-k1, k2, k3), seen in a frame
// rotating with angular velocity Omega along an axis that is not principal. Its linear
// frequencies are the roots mu = lambda^2 of the cubic
//   mu^3 + (tr K_eff + 4 |Omega|^2) mu^2 + (c2(K_eff) + 4 Omega^T K_eff Omega) mu + det K_eff,
// K_eff = K - (|Omega|^2 I - Omega Omega^T), c2 the sum of the principal 2x2 minors; the N-DOF
// normal form must find them, and the damping must couple the saddle plane to both centre
// planes unless Omega is principal.

#include "escape/core/models/rotating_saddle.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;

Matrix3d cross_matrix(const Vector3d& w) {
  Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

struct ClosedFormRotatingSaddle {
  Vector3d k = Vector3d(1.0, 2.0, 3.0);  // k1, k2, k3 [1/s^2]
  Vector3d omega = 0.5 * Vector3d(std::sin(0.6) * std::cos(0.8), std::sin(0.6) * std::sin(0.8),
                                  std::cos(0.6));  // [rad/s], not along a principal axis
  double c = 0.0;                                  // damping [1/s]
  bool internal = true;  // damping of the velocity relative to the frame, or of the inertial one

  Matrix3d K() const { return Vector3d(-k.x(), k.y(), k.z()).asDiagonal(); }
  // H2 = r^T K r / 2 + p^T p / 2 - p^T W r, W = [Omega]x: Hess = [[K, W], [-W, I]].
  MatrixXd hessian() const {
    const Matrix3d W = cross_matrix(omega);
    MatrixXd h(6, 6);
    h << K(), W, -W, Matrix3d::Identity();
    return h;
  }
  // Q = -c rdot = -c (p - W r) (internal) or -c p (external), on the momenta.
  MatrixXd damping() const {
    MatrixXd d = MatrixXd::Zero(6, 6);
    d.bottomRightCorner(3, 3) = -c * Matrix3d::Identity();
    if (internal) d.bottomLeftCorner(3, 3) = c * cross_matrix(omega);
    return d;
  }
};

// The roots of mu^3 + a mu^2 + b mu + c0 from its companion matrix.
std::vector<double> cubic_roots(double a, double b, double c0) {
  Matrix3d companion;
  companion << 0.0, 0.0, -c0, 1.0, 0.0, -b, 0.0, 1.0, -a;
  const Eigen::Vector3cd roots = Eigen::EigenSolver<Matrix3d>(companion, false).eigenvalues();
  std::vector<double> out;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(roots[i].imag()), 1e-12) << "complex root";
    out.push_back(roots[i].real());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(RotatingSaddle, NormalFormFrequenciesAreTheRootsOfTheCharacteristicCubic) {
  for (const double rate : {0.0, 0.5, 1.2}) {
    ClosedFormRotatingSaddle s;
    s.omega = s.omega.normalized() * rate;
    if (rate == 0.0) s.omega.setZero();
    const double w2 = s.omega.squaredNorm();
    const Matrix3d keff = s.K() - (w2 * Matrix3d::Identity() - s.omega * s.omega.transpose());
    const double c2 = keff(0, 0) * keff(1, 1) - keff(0, 1) * keff(1, 0) + keff(0, 0) * keff(2, 2) -
                      keff(0, 2) * keff(2, 0) + keff(1, 1) * keff(2, 2) - keff(1, 2) * keff(2, 1);
    const std::vector<double> mu = cubic_roots(
        keff.trace() + 4.0 * w2, c2 + 4.0 * s.omega.dot(keff * s.omega), keff.determinant());
    // Saddle x centre x centre: one positive root, two negative.
    ASSERT_LT(mu[1], 0.0);
    ASSERT_GT(mu[2], 0.0);
    const MatrixXd hessian = s.hessian();
    const SymplecticNormalForm nf =
        symplectic_normal_form(symplectic_matrix(3) * hessian, MatrixXd::Zero(6, 6));
    SCOPED_TRACE("|Omega| = " + format_number(rate));
    EXPECT_NEAR(nf.lambda, std::sqrt(mu[2]), 1e-12);
    ASSERT_EQ(nf.omegas.size(), 2u);
    EXPECT_NEAR(nf.omegas[0], std::sqrt(-mu[1]), 1e-12);
    EXPECT_NEAR(nf.omegas[1], std::sqrt(-mu[0]), 1e-12);
    EXPECT_EQ(nf.krein_signs, (std::vector<int>{1, 1}));
    EXPECT_LT(nf.symplectic_error, 1e-13);
    EXPECT_LT(nf.normal_form_error, 1e-12);
    if (rate == 0.0) {  // no rotation: the principal frequencies
      EXPECT_NEAR(nf.lambda, 1.0, 1e-14);
      EXPECT_NEAR(nf.omegas[0], std::sqrt(2.0), 1e-14);
      EXPECT_NEAR(nf.omegas[1], std::sqrt(3.0), 1e-14);
    }
  }
}

TEST(RotatingSaddle, DampingCouplesTheSaddleToBothCentresUnlessTheAxisIsPrincipal) {
  ClosedFormRotatingSaddle tilted;
  tilted.c = 0.1;
  const MatrixXd M = symplectic_matrix(3) * tilted.hessian();
  const SymplecticNormalForm nf = symplectic_normal_form(M, tilted.damping());
  EXPECT_EQ(nf.coupled_centers, (std::vector<int>{1, 2}));  // no mode decouples
  EXPECT_EQ(nf.damped.description, "saddle x focus^2");
  // External damping is uniform in the inertial frame: with the rotation about the
  // principal axis z, the z mode stays apart (its block of Delta vanishes) and only the
  // x-y mode couples to the saddle.
  ClosedFormRotatingSaddle principal;
  principal.omega = Vector3d(0.0, 0.0, 0.5);
  principal.c = 0.1;
  principal.internal = false;
  const SymplecticNormalForm p =
      symplectic_normal_form(symplectic_matrix(3) * principal.hessian(), principal.damping());
  ASSERT_EQ(p.coupled_centers.size(), 1u);
  // The decoupled centre is the z oscillation, frequency sqrt(k3 - ...) with no x-y part.
  const int coupled = p.coupled_centers[0];
  const int apart = 3 - coupled;
  EXPECT_NEAR(p.omegas[apart - 1], std::sqrt(3.0), 1e-12);  // z: k3 = 3, Omega along z
  EXPECT_LT(p.coupling[apart], 1e-12);
}

// The model at the closed form's parameters: its Hessian and damping at the origin are the
// closed form's, whatever the quartic coefficient (it is of fourth order), and its normal form
// has the cubic's frequencies.
TEST(RotatingSaddle, TheModelsLinearizationIsTheClosedForm) {
  const ModelEntry& entry = find_model("rotating_saddle");
  for (const std::string damping : {"internal", "external"}) {
    for (const double rate : {0.0, 0.5, 1.2}) {
      SCOPED_TRACE(damping + " |Omega| = " + format_number(rate));
      const ParameterValues values = entry.resolve(
          {{"omega", format_number(rate)}, {"c", "0.1"}, {"a", "2.5"}, {"damping", damping}});
      const Saddle saddle = analyze_saddle(*entry.make_system(values),
                                           find_equilibrium(entry, values, "saddle").guess);
      ClosedFormRotatingSaddle s;
      s.omega = s.omega.normalized() * rate;
      s.c = 0.1;
      s.internal = damping == "internal";
      EXPECT_LT(saddle.state().cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT((saddle.linearization.hessian - s.hessian()).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT((saddle.linearization.D - s.damping()).cwiseAbs().maxCoeff(), 1e-15);
      const SymplecticNormalForm closed =
          symplectic_normal_form(symplectic_matrix(3) * s.hessian(), s.damping());
      EXPECT_NEAR(saddle.normal_form.lambda, closed.lambda, 1e-14);
      EXPECT_NEAR(saddle.normal_form.omegas[0], closed.omegas[0], 1e-14);
      EXPECT_NEAR(saddle.normal_form.omegas[1], closed.omegas[1], 1e-14);
      EXPECT_NEAR(saddle.normal_form.damped.beta1, closed.damped.beta1, 1e-14);
      // The tilted axis couples both centres to the saddle through the damping.
      if (rate > 0.0) {
        EXPECT_EQ(saddle.normal_form.coupled_centers, (std::vector<int>{1, 2}));
      }
    }
  }
}

TEST(RotatingSaddle, TheQuarticClosesThePotentialIntoTwoWells) {
  const ModelEntry& entry = find_model("rotating_saddle");
  const ParameterValues values = entry.resolve({{"omega", "0"}, {"a", "4"}});
  const auto system = entry.make_system(values);
  // Without rotation the wells are at x = +-sqrt(k1 / a) = +-0.5, where grad V = 0.
  Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
  z[0] = 0.5;
  EXPECT_LT(system->vector_field(z).cwiseAbs().maxCoeff(), 1e-15);
  z[0] = 0.4;
  EXPECT_GT(system->vector_field(z).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_THROW(entry.resolve({{"k1", "0"}}), std::invalid_argument);
  EXPECT_THROW(entry.resolve({{"theta", "4"}}), std::invalid_argument);
}

}  // namespace
}  // namespace escape
