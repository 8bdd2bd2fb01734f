// The ship roll-pitch model (sections 3.3, 4.2, appendix A.2) checked a second way: the
// dimensional equations (eq. S: dimensional ODE) rescaled by the appendix's variables, the
// non-dimensional Lagrange and Hamilton equations written out, and the appendix's
// linearization, symplectic C, coupling coefficients K_1..K_4 and Delta = Delta_1 +
// delta c_h Delta_tilde against the library's normal form.

#include "escape/core/models/ship.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "../test_support.hpp"
#include "escape/core/dynamical_system.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"

namespace escape {
namespace {

using testing::max_abs;

ShipParameters ship(double R, double c1 = 0.0, double c2 = 0.0) {
  ShipParameters p;
  p.R = R;
  p.c_1 = c1;
  p.c_2 = c2;
  return p;
}

TEST(ShipModel, HamiltonianAndVectorFieldAreTheAppendixEquations) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (double R : {0.8, 1.81, 2.0}) {
    for (auto [c1, c2] : {std::pair{0.0, 0.0}, std::pair{0.1, 0.1}, std::pair{0.05, 0.3}}) {
      const ShipParameters p = ship(R, c1, c2);
      const auto system = make_two_dof_system(ShipRollPitch(p));
      for (int k = 0; k < 20; ++k) {
        const double X = u(rng), Y = u(rng), pX = u(rng), pY = u(rng);
        const State z(X, Y, pX, pY);
        // Eq. (S:Nonlienar Hamiltonian).
        const double H =
            0.5 * pX * pX + 0.5 * (R * R / 2) * pY * pY + (0.5 * X * X + Y * Y - X * X * Y);
        EXPECT_NEAR(system->hamiltonian(z), H, 1e-14 * (1 + std::abs(H)));
        // Eq. (S: nonlinear Hamiltonian ODE) with F_X = -c1 Xdot, F_Y = -c2 Ydot.
        const double Xd = pX, Yd = R * R / 2 * pY;
        const State expected(Xd, Yd, -X + 2 * X * Y - c1 * Xd,
                             X * X - 2 * Y - 2 * c2 * Yd / (R * R));
        EXPECT_LT((system->vector_field(z) - expected).cwiseAbs().maxCoeff(), 1e-14);
        // Eq. (S:non-d-eqns): Xddot = -X + 2XY + F_X, Yddot = -R^2 Y + R^2 X^2/2 + F_Y.
        const State f = system->vector_field(z);
        const Eigen::Vector2d qdd = (system->vector_field_jacobian(z) * f).head<2>();
        EXPECT_NEAR(qdd[0], -X + 2 * X * Y - c1 * Xd, 1e-13);
        EXPECT_NEAR(qdd[1], -R * R * Y + R * R * X * X / 2 - c2 * Yd, 1e-13);
      }
    }
  }
}

TEST(ShipModel, RescalesTheDimensionalRollPitchEquations) {
  // Eq. (S: dimensional ODE) with made-up ship data, torques -c1 phidot, -c2 thetadot.
  const double Ixx = 2.3, Iyy = 5.1, w_phi = 0.7, w_theta = 1.3, K1 = 0.4, c1 = 0.09, c2 = 0.21;
  const double phi_e = w_phi * w_theta / (std::sqrt(2.0) * K1) * std::sqrt(Iyy / Ixx);
  const double theta_e = w_phi * w_phi / (2 * K1);
  const ShipParameters p = ship(w_theta / w_phi, c1 / (Ixx * w_phi), c2 / (Iyy * w_phi));
  const auto system = make_two_dof_system(ShipRollPitch(p));
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const double phi = phi_e * u(rng), theta = theta_e * u(rng);
    const double phid = u(rng), thetad = u(rng);
    const double phidd = -w_phi * w_phi * phi + 2 * K1 * phi * theta - c1 * phid / Ixx;
    const double thetadd =
        -w_theta * w_theta * theta + K1 * Ixx / Iyy * phi * phi - c2 * thetad / Iyy;
    // X = phi / phi_e, Y = theta / (2 theta_e), tbar = w_phi t.
    const double X = phi / phi_e, Y = theta / (2 * theta_e);
    const double Xd = phid / (phi_e * w_phi), Yd = thetad / (2 * theta_e * w_phi);
    const State z(X, Y, Xd, 2 * Yd / (p.R * p.R));
    const State f = system->vector_field(z);
    const Eigen::Vector2d qdd = (system->vector_field_jacobian(z) * f).head<2>();
    EXPECT_NEAR(qdd[0] * phi_e * w_phi * w_phi, phidd, 1e-12 * (1 + std::abs(phidd)));
    EXPECT_NEAR(qdd[1] * 2 * theta_e * w_phi * w_phi, thetadd, 1e-12 * (1 + std::abs(thetadd)));
  }
}

TEST(ShipModel, SaddlesAndTheirLinearization) {
  const ModelEntry& entry = find_model("ship");
  const auto values = resolve_parameters(entry.name, entry.parameters,
                                         {{"R", "1.3"}, {"c_1", "0.1"}, {"c_2", "0.25"}});
  const auto system = entry.make_two_dof_system(values);
  for (const char* name : {"saddle+", "saddle-"}) {
    const NamedEquilibrium saddle = find_equilibrium(entry, values, name);
    const State z = solve_equilibrium(*system, State(saddle.guess)).state;
    const double sign = name[6] == '+' ? 1.0 : -1.0;
    EXPECT_LT((z - State(sign, 0.5, 0, 0)).norm(), 1e-15) << name;
    // The appendix's linearization at (1, 1/2) (and its mirror image at (-1, 1/2)).
    const TwoDofLinearization lin = linearize(*system, z);
    Matrix4 A;
    A << 0, 0, 1, 0, 0, 0, 0, 1.3 * 1.3 / 2, 0, 2 * sign, -0.1, 0, 2 * sign, -2, 0, -0.25;
    EXPECT_LT(max_abs(lin.A - A), 1e-14) << name;
    const SaddleNormalForm nf = compute_normal_form(lin);
    const Matrix4 J = symplectic_matrix();
    EXPECT_LT(max_abs(nf.C.transpose() * J * nf.C - J), 1e-12) << name;
    EXPECT_TRUE(nf.coupled);  // unequal damping
  }
  const NamedEquilibrium upright = find_equilibrium(entry, values, "upright");
  EXPECT_LT(system->vector_field(upright.guess).norm(), 1e-15);
}

// The appendix's variables: qbar1 = x, qbar2 = 2y / omega0^2, pbar1 = p_x / omega0, pbar2 =
// omega0 p_y / 2, tau = omega0 tbar, omega0 = 2^(1/4) sqrt(R). T scales the symplectic form
// by kappa = 1 / omega0, so the paper's C is sqrt(omega0) T C.
struct ShipScaling {
  double omega0, cy;
  Matrix4 T;
};

ShipScaling appendix_scaling(double R) {
  ShipScaling s;
  s.omega0 = std::pow(2.0, 0.25) * std::sqrt(R);
  s.cy = -s.omega0 * s.omega0 / 2;
  s.T = Eigen::Vector4d(1, 2 / (s.omega0 * s.omega0), 1 / s.omega0, s.omega0 / 2).asDiagonal();
  return s;
}

// Our phase convention makes the Y-component of the centre eigenvector positive; the
// appendix's u_omega = (1, -omega_p^2, 0, 0) has it negative: F negates those columns.
const Matrix4 kFlipCentre = Eigen::Vector4d(1, -1, 1, -1).asDiagonal();

TEST(ShipModel, ConservativeSaddleMatchesTheAppendixC) {
  for (double R : {0.7, 1.0, 1.81, 2.5}) {
    const auto system = make_two_dof_system(ShipRollPitch(ship(R)));
    const TwoDofLinearization lin = linearize(*system, State(1, 0.5, 0, 0));
    const ShipScaling s = appendix_scaling(R);
    // Eq. (eq_ship_matrix): M in the appendix's variables.
    Matrix4 M_paper;
    M_paper << 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1, s.cy, 0, 0;
    EXPECT_LT(max_abs(s.T * lin.M * s.T.inverse() / s.omega0 - M_paper), 1e-14);

    const SaddleNormalForm nf = compute_normal_form(lin);
    const double cy = s.cy;
    const double a1 = (cy + std::sqrt(cy * cy + 4)) / 2, a2 = (cy - std::sqrt(cy * cy + 4)) / 2;
    const double l = std::sqrt(a1), w = std::sqrt(-a2);
    EXPECT_NEAR(nf.lambda / s.omega0, l, 1e-12 * l) << R;
    EXPECT_NEAR(nf.omega_p / s.omega0, w, 1e-12 * w) << R;
    // Eq. (ship sym matrix) with eq. (Ship_coefficient).
    const double s1 = std::sqrt(2 * l * (2 + cy * l * l)), s2 = std::sqrt(w * (2 - cy * w * w));
    Matrix4 C;
    C << 1 / s1, 1 / s2, -1 / s1, 0,              //
        l * l / s1, -w * w / s2, -l * l / s1, 0,  //
        l / s1, 0, l / s1, w / s2,                //
        l * l * l / s1, 0, l * l * l / s1, -w * w * w / s2;
    const Matrix4 J = symplectic_matrix();
    EXPECT_LT(max_abs(C.transpose() * J * C - J), 1e-12);
    EXPECT_LT(max_abs(nf.C.transpose() * J * nf.C - J), 1e-12);
    EXPECT_LT(max_abs(std::sqrt(s.omega0) * s.T * nf.C * kFlipCentre - C), 1e-12) << R;
  }
}

TEST(ShipModel, UnequalDampingMatchesTheAppendixCouplingCoefficients) {
  for (double R : {1.0, 1.81}) {
    for (auto [c1, c2] :
         {std::pair{0.1, 0.1}, std::pair{0.1, 0.3}, std::pair{0.2, 0.05}, std::pair{0.0, 0.2}}) {
      SCOPED_TRACE("R " + std::to_string(R) + " c1 " + std::to_string(c1) + " c2 " +
                   std::to_string(c2));
      const auto system = make_two_dof_system(ShipRollPitch(ship(R, c1, c2)));
      const TwoDofLinearization lin = linearize(*system, State(1, 0.5, 0, 0));
      const SaddleNormalForm nf = compute_normal_form(lin);
      const ShipScaling s = appendix_scaling(R);
      const double ch1 = c1 / s.omega0, ch2 = c2 / s.omega0;
      // D in the appendix's variables: diag(0, 0, -c_h1, -c_h2).
      EXPECT_LT(max_abs(s.T * lin.D * s.T.inverse() / s.omega0 -
                        Matrix4(Eigen::Vector4d(0, 0, -ch1, -ch2).asDiagonal())),
                1e-15);
      // Delta in the appendix's variables and orientation.
      const Matrix4 Delta = kFlipCentre * nf.Delta * kFlipCentre / s.omega0;

      const double cy = s.cy, root = std::sqrt(cy * cy + 4);
      const double a1 = (cy + root) / 2, a2 = (cy - root) / 2, w = std::sqrt(-a2);
      const double dch = ch2 - ch1;
      // Delta = Delta_1 + delta c_h Delta_tilde (eq. tilde_Delta), alpha1 - alpha2 = root.
      Matrix4 standard;
      standard << 0.5, 0, 0.5, 0, 0, 0, 0, 0, 0.5, 0, 0.5, 0, 0, 0, 0, 1;
      const double t1 = -a1 / 2, t2 = w / std::sqrt(2.0), t3 = 1 / (std::sqrt(2.0) * w), t4 = a2;
      Matrix4 tilde;
      tilde << t1, 0, t1, t2, 0, 0, 0, 0, t1, 0, t1, t2, t3, 0, t3, t4;
      tilde /= (a1 - a2);
      EXPECT_NEAR(a1 - a2, root, 1e-14);
      EXPECT_LT(max_abs(Delta - (-ch1 * standard + dch * tilde)), 1e-13);
      // The same Delta as c_h1 times the K matrix (K_1..K_4 with rho = c_h2 / c_h1).
      if (ch1 > 0) {
        const double rho = ch2 / ch1;
        const double K1 = (a2 - a1 * rho) / (2 * (a1 - a2));
        const double K2 = w * (rho - 1) / (std::sqrt(2.0) * (a1 - a2));
        const double K3 = (rho - 1) / (std::sqrt(2.0) * w * (a1 - a2));
        const double K4 = (a2 * rho - a1) / (a1 - a2);
        Matrix4 K;
        K << K1, 0, K1, K2, 0, 0, 0, 0, K1, 0, K1, K2, K3, 0, K3, K4;
        EXPECT_LT(max_abs(Delta - ch1 * K), 1e-13);
      }
      // Uncoupled exactly when the damping coefficients are equal.
      EXPECT_EQ(nf.coupled, c1 != c2);
      if (c1 == c2) {
        EXPECT_LT(nf.coupling_size, 1e-14);
      }
    }
  }
}

TEST(ShipModel, BadParametersAreRejectedNamingTheValue) {
  auto message = [](ShipParameters p) {
    try {
      ShipRollPitch model(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(ship(0.0)).find("R"), std::string::npos);
  EXPECT_NE(message(ship(1.0, -0.1)).find("c_1"), std::string::npos);
  EXPECT_NE(message(ship(1.0, 0.1, -1.0)).find("c_2 must be >= 0, got -1"), std::string::npos)
      << message(ship(1.0, 0.1, -1.0));
  EXPECT_NE(message(ship(std::nan(""))).find("R"), std::string::npos);
  EXPECT_TRUE(make_two_dof_system(ShipRollPitch(ship(1.0)))->is_conservative());
  EXPECT_FALSE(make_two_dof_system(ShipRollPitch(ship(1.0, 0.0, 0.1)))->is_conservative());
}

}  // namespace
}  // namespace escape
