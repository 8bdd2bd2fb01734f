// The PCR3BP with drag (section 4.3, appendix A.4) checked a second way: Hamilton's and
// Lagrange's equations written out with hand-derived potential derivatives, mu_bar at L1
// and L2, the appendix's C (conservative and effective), the effective quadratic
// Hamiltonian coefficients b_1, b_2, b_3(c_h) at the shifted equilibrium, and the rates
// dH2eff/dt for internal and external drag along the linear flow.

#include "escape/core/models/pcr3bp.hpp"

#include <gtest/gtest.h>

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

Pcr3bpParameters pcr3bp(double mu, Pcr3bpDrag drag = Pcr3bpDrag::kNone, double c_h = 0.0) {
  Pcr3bpParameters p;
  p.mu = mu;
  p.drag = drag;
  p.c_h = c_h;
  return p;
}

// Hand-derived derivatives of U = -(x^2 + y^2)/2 - (1 - mu)/r1 - mu/r2 - mu (1 - mu)/2.
struct PotentialDerivatives {
  double U, Ux, Uy, Uxx, Uxy, Uyy;
};

PotentialDerivatives potential(double mu, double x, double y) {
  const double d1 = x + mu, d2 = x - 1 + mu;
  const double r1 = std::hypot(d1, y), r2 = std::hypot(d2, y);
  const double a = (1 - mu) / std::pow(r1, 3), b = mu / std::pow(r2, 3);
  const double a5 = 3 * (1 - mu) / std::pow(r1, 5), b5 = 3 * mu / std::pow(r2, 5);
  PotentialDerivatives u;
  u.U = -(x * x + y * y) / 2 - (1 - mu) / r1 - mu / r2 - mu * (1 - mu) / 2;
  u.Ux = -x + a * d1 + b * d2;
  u.Uy = -y + a * y + b * y;
  u.Uxx = -1 + a + b - a5 * d1 * d1 - b5 * d2 * d2;
  u.Uxy = -a5 * d1 * y - b5 * d2 * y;
  u.Uyy = -1 + a + b - a5 * y * y - b5 * y * y;
  return u;
}

Eigen::Vector2d drag_force(const Pcr3bpParameters& p, const State& z) {
  const double x = z[0], y = z[1], px = z[2], py = z[3];
  switch (p.drag) {
    case Pcr3bpDrag::kInternal:  // -c_h (xdot, ydot)
      return -p.c_h * Eigen::Vector2d(px + y, py - x);
    case Pcr3bpDrag::kExternal:  // -c_h (xdot - y, ydot + x)
      return -p.c_h * Eigen::Vector2d((px + y) - y, (py - x) + x);
    case Pcr3bpDrag::kNone:
      break;
  }
  return Eigen::Vector2d::Zero();
}

TEST(Pcr3bpModel, HamiltonAndLagrangeEquationsWrittenOut) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.4, 1.4);
  for (double mu : {kSunJupiterMu, kEarthMoonMu, 0.3, 0.5}) {
    for (Pcr3bpDrag drag : {Pcr3bpDrag::kNone, Pcr3bpDrag::kInternal, Pcr3bpDrag::kExternal}) {
      const Pcr3bpParameters p = pcr3bp(mu, drag, drag == Pcr3bpDrag::kNone ? 0.0 : 0.07);
      const auto system = make_two_dof_system(Pcr3bp(p));
      for (int k = 0; k < 20; ++k) {
        const State z(u(rng), u(rng), u(rng), u(rng));
        const PotentialDerivatives d = potential(mu, z[0], z[1]);
        const double x = z[0], y = z[1], px = z[2], py = z[3];
        // Eq. (T: full Hamiltonian).
        const double H = 0.5 * ((px + y) * (px + y) + (py - x) * (py - x)) + d.U;
        EXPECT_NEAR(system->hamiltonian(z), H, 1e-13 * (1 + std::abs(H)));
        // Eq. (T: Nonlinear Hamiltonian ODEs).
        const Eigen::Vector2d Q = drag_force(p, z);
        const State expected(px + y, py - x, py - x - d.Ux + Q[0], -px - y - d.Uy + Q[1]);
        const State f = system->vector_field(z);
        EXPECT_LT((f - expected).cwiseAbs().maxCoeff(), 1e-12 * (1 + expected.norm()));
        // Lagrange: xddot - 2 ydot = -U_x + Q_x, yddot + 2 xdot = -U_y + Q_y.
        const Eigen::Vector2d qdd = (system->vector_field_jacobian(z) * f).head<2>();
        EXPECT_NEAR(qdd[0] - 2 * f[1], -d.Ux + Q[0], 1e-11 * (1 + std::abs(d.Ux)));
        EXPECT_NEAR(qdd[1] + 2 * f[0], -d.Uy + Q[1], 1e-11 * (1 + std::abs(d.Uy)));
      }
    }
  }
}

TEST(Pcr3bpModel, CollinearPointsAndMuBar) {
  // Earth-Moon (mu = 0.01215): the standard values of L1, L2, L3.
  // (the usual 0.836915, 1.155682, -1.005063 are for mu = 0.012150585).
  EXPECT_NEAR(Pcr3bp::collinear_point(kEarthMoonMu, 1), 0.836915, 1e-5);
  EXPECT_NEAR(Pcr3bp::collinear_point(kEarthMoonMu, 2), 1.155682, 1e-5);
  EXPECT_NEAR(Pcr3bp::collinear_point(kEarthMoonMu, 3), -1.005063, 1e-5);
  EXPECT_NEAR(Pcr3bp::collinear_point(0.5, 1), 0.0, 1e-15);
  for (double mu : {kSunJupiterMu, kEarthMoonMu, 0.2}) {
    const auto system = make_two_dof_system(Pcr3bp(pcr3bp(mu)));
    for (int i = 1; i <= 5; ++i) {
      const State z = Pcr3bp::lagrange_point(mu, i);
      EXPECT_LT(system->vector_field(z).cwiseAbs().maxCoeff(), 1e-14) << "L" << i;
      EXPECT_EQ(z[2], -z[1]);
      EXPECT_EQ(z[3], z[0]);
    }
    for (int i : {1, 2}) {
      const double xe = Pcr3bp::collinear_point(mu, i);
      const double mu_bar =
          mu * std::pow(std::abs(xe - 1 + mu), -3) + (1 - mu) * std::pow(std::abs(xe + mu), -3);
      EXPECT_NEAR(Pcr3bp::mu_bar(mu, xe), mu_bar, 1e-12 * mu_bar);
      EXPECT_GT(mu_bar, 1.0);
      // Eq. (H2_pcr3bp): Hess H = [[-2 mu_bar, 0, 0, -1], [0, mu_bar, 1, 0], ...].
      const TwoDofLinearization lin = linearize(*system, Pcr3bp::lagrange_point(mu, i));
      Matrix4 hessian;
      hessian << -2 * mu_bar, 0, 0, -1, 0, mu_bar, 1, 0, 0, 1, 1, 0, -1, 0, 0, 1;
      EXPECT_LT(max_abs(lin.hessian - hessian), 1e-10 * mu_bar) << "mu " << mu << " L" << i;
      // Eq. (pcr3bp_linear_cons).
      Matrix4 M;
      M << 0, 1, 1, 0, -1, 0, 0, 1, 2 * mu_bar, 0, 0, 1, 0, -mu_bar, -1, 0;
      EXPECT_LT(max_abs(lin.M - M), 1e-10 * mu_bar);
    }
  }
}

// Appendix A.4, eq. (C matrix PCR3BP), with its rows 2 corrected in the saddle columns
// (printed -(lambda^2 + 1 + 2 mu_bar); derived lambda^2 - 1 - 2 mu_bar) and d_omega_p
// corrected (printed -4 - mu_bar + 6 mu_bar^2; derived -4 - 5 mu_bar + 6 mu_bar^2).
Matrix4 conservative_C(double mb, double l, double w, bool as_printed = false) {
  const double dl = 2 * l * ((4 + 3 * mb) * l * l + 4 + 5 * mb - 6 * mb * mb);
  const double dw = as_printed ? w * ((4 + 3 * mb) * w * w - 4 - mb + 6 * mb * mb)
                               : w * ((4 + 3 * mb) * w * w - 4 - 5 * mb + 6 * mb * mb);
  const double s1 = std::sqrt(dl), s2 = std::sqrt(dw);
  const double y_saddle = as_printed ? -(l * l + 1 + 2 * mb) : l * l - 1 - 2 * mb;
  const double c = l * l * l + (1 - 2 * mb) * l;
  Matrix4 C;
  C << 2 * l / s1, 0, -2 * l / s1, 2 * w / s2,                                              //
      y_saddle / s1, -(w * w + 1 + 2 * mb) / s2, y_saddle / s1, 0,                          //
      (l * l + 1 + 2 * mb) / s1, (-w * w + 1 + 2 * mb) / s2, (l * l + 1 + 2 * mb) / s1, 0,  //
      c / s1, 0, -c / s1, (-w * w * w + (1 - 2 * mb) * w) / s2;
  return C;
}

// Eq. (effective sympectic matrix), with the same row-2 correction.
Matrix4 effective_C(double b1, double b2, double b3, double l, double w) {
  const double dl =
      2 * l * ((4 + b1 - b3) * l * l + 4 + 3 * b1 + b3 - 2 * b2 * b2 - b1 * b1 + b1 * b3);
  const double dw = w * ((4 + b1 - b3) * w * w - 4 - 3 * b1 - b3 + 2 * b2 * b2 + b1 * b1 - b1 * b3);
  const double s1 = std::sqrt(dl), s2 = std::sqrt(dw);
  Matrix4 C;
  C << (b2 + 2 * l) / s1, b2 / s2, (b2 - 2 * l) / s1, 2 * w / s2,                            //
      (l * l - 1 - b1) / s1, -(w * w + 1 + b1) / s2, (l * l - 1 - b1) / s1, 0,               //
      (l * l + 1 + b1 + b2 * l) / s1, (-w * w + 1 + b1) / s2,                                //
      (l * l - b2 * l + 1 + b1) / s1, b2 * w / s2,                                           //
      (l * l * l + (1 - b1) * l + b2) / s1, b2 / s2, -(l * l * l + (1 - b1) * l - b2) / s1,  //
      (-w * w * w + (1 - b1) * w) / s2;
  return C;
}

// Our phase convention makes the y-component of the centre eigenvector positive; the
// appendix's u_omega has it negative (-(omega^2 + 1 + 2 mu_bar)): F negates those columns.
const Matrix4 kFlipCentre = Eigen::Vector4d(1, -1, 1, -1).asDiagonal();

TEST(Pcr3bpModel, CollinearSaddlesMatchTheAppendixC) {
  const Matrix4 J = symplectic_matrix();
  for (double mu : {kSunJupiterMu, kEarthMoonMu, 0.1}) {
    const auto system = make_two_dof_system(Pcr3bp(pcr3bp(mu)));
    for (int i : {1, 2, 3}) {
      SCOPED_TRACE("mu " + std::to_string(mu) + " L" + std::to_string(i));
      const State z = Pcr3bp::lagrange_point(mu, i);
      const SaddleNormalForm nf = compute_normal_form(linearize(*system, z));
      EXPECT_LT(max_abs(nf.C.transpose() * J * nf.C - J), 1e-12);
      if (i == 3) continue;  // the appendix covers L1 and L2
      const double mb = Pcr3bp::mu_bar(mu, z[0]);
      const double root = std::sqrt(9 * mb * mb - 8 * mb);
      const double l = std::sqrt(0.5 * (mb - 2 + root)), w = std::sqrt(-0.5 * (mb - 2 - root));
      EXPECT_NEAR(nf.lambda, l, 1e-10 * l);
      EXPECT_NEAR(nf.omega_p, w, 1e-10 * w);
      // The unnormalized eigenvectors: the printed d_lambda = u+^T J u- is right, the
      // printed d_omega_p (-4 - mu_bar + 6 mu_bar^2) is not u^T J v (-4 - 5 mu_bar + ...).
      const State u_plus(2 * l, l * l - 1 - 2 * mb, l * l + 1 + 2 * mb,
                         l * l * l + (1 - 2 * mb) * l);
      const State u_minus(-2 * l, l * l - 1 - 2 * mb, l * l + 1 + 2 * mb,
                          -(l * l * l + (1 - 2 * mb) * l));
      const State u(0, -(w * w + 1 + 2 * mb), -w * w + 1 + 2 * mb, 0);
      const State v(2 * w, 0, 0, -w * w * w + (1 - 2 * mb) * w);
      const TwoDofLinearization lin = linearize(*system, z);
      EXPECT_LT((lin.M * u_plus - l * u_plus).norm(), 1e-9 * u_plus.norm());
      EXPECT_LT((lin.M * u_minus + l * u_minus).norm(), 1e-9 * u_minus.norm());
      EXPECT_LT((lin.M * u + w * v).norm(), 1e-9 * u.norm());  // M (u + i v) = i w (u + i v)
      EXPECT_LT((lin.M * v - w * u).norm(), 1e-9 * v.norm());
      const double d_l = 2 * l * ((4 + 3 * mb) * l * l + 4 + 5 * mb - 6 * mb * mb);
      const double d_w = w * ((4 + 3 * mb) * w * w - 4 - 5 * mb + 6 * mb * mb);
      const double d_w_printed = w * ((4 + 3 * mb) * w * w - 4 - mb + 6 * mb * mb);
      EXPECT_NEAR(u_plus.dot(J * u_minus), d_l, 1e-10 * d_l);
      EXPECT_NEAR(u.dot(J * v), d_w, 1e-10 * d_w);
      EXPECT_NEAR(d_w_printed - d_w, 4 * mb * w, 1e-9 * d_w);  // off by 4 mu_bar omega_p
      const Matrix4 C = conservative_C(mb, l, w);
      EXPECT_LT(max_abs(C.transpose() * J * C - J), 1e-12);
      EXPECT_LT(max_abs(nf.C * kFlipCentre - C), 1e-9);
      // As printed, the matrix is neither an eigenbasis nor symplectic.
      const Matrix4 printed = conservative_C(mb, l, w, true);
      EXPECT_GT(max_abs(printed.transpose() * J * printed - J), 1e-2);
    }
  }
}

TEST(Pcr3bpModel, ExternalDragShiftsTheCollinearPointsAndGivesTheEffectiveHamiltonian) {
  const double mu = kSunJupiterMu;
  const Matrix4 J = symplectic_matrix();
  for (int i : {1, 2}) {
    double previous_y = 0.0;
    const State undamped = Pcr3bp::lagrange_point(mu, i);
    const double mb = Pcr3bp::mu_bar(mu, undamped[0]);
    for (double c_h : {0.0, 0.01, 0.02, 0.05}) {
      SCOPED_TRACE("L" + std::to_string(i) + " c_h " + std::to_string(c_h));
      const Pcr3bpParameters p = pcr3bp(mu, Pcr3bpDrag::kExternal, c_h);
      const auto system = make_two_dof_system(Pcr3bp(p));
      const State z = solve_equilibrium(*system, undamped).state;
      const double xe = z[0], ye = z[1];
      // Shifted equilibrium (x_e, y_e, -y_e, x_e): x_e nearly fixed, y_e < 0 decreasing.
      EXPECT_NEAR(z[2], -ye, 1e-14);
      EXPECT_NEAR(z[3], xe, 1e-14);
      EXPECT_NEAR(xe, undamped[0], 0.1 * c_h + 1e-15);
      if (c_h > 0) {
        EXPECT_LT(ye, previous_y);
        // First order in c_h: -U_y = c_h x with U_yy = mu_bar - 1 on the axis.
        EXPECT_NEAR(ye, -c_h * undamped[0] / (mb - 1), 0.01 * std::abs(ye));
      } else {
        EXPECT_NEAR(ye, 0.0, 1e-14);
      }
      previous_y = ye;
      // b_1, b_2, b_3 (appendix A.4) from the hand-derived U'' at (x_e, y_e) and from the
      // autodiffed linearization: M is eq. (T: Linearization in dissipative) with c_h = 0.
      const PotentialDerivatives d = potential(mu, xe, ye);
      const double b1 = -d.Uxx - 1, b2 = -d.Uxy, b3 = -d.Uyy - 1;
      const TwoDofLinearization lin = linearize(*system, z);
      Matrix4 M;
      M << 0, 1, 1, 0, -1, 0, 0, 1, b1, b2, 0, 1, b2, b3, -1, 0;
      EXPECT_LT(max_abs(lin.M - M), 1e-10 * mb);
      // The library's closed form against the autodiffed M (rows p_x, p_y: b1 x + b2 y, ...).
      const Pcr3bpQuadraticCoefficients b = Pcr3bp::quadratic_coefficients(mu, xe, ye);
      EXPECT_NEAR(b.b1, lin.M(2, 0), 1e-12 * mb);
      EXPECT_NEAR(b.b2, lin.M(2, 1), 1e-12 * mb);
      EXPECT_NEAR(b.b2, lin.M(3, 0), 1e-12 * mb);
      EXPECT_NEAR(b.b3, lin.M(3, 1), 1e-12 * mb);
      EXPECT_LT(max_abs(lin.D - Matrix4(Eigen::Vector4d(0, 0, -c_h, -c_h).asDiagonal())), 1e-15);
      if (c_h == 0.0) {
        EXPECT_NEAR(b1, 2 * mb, 1e-10 * mb);
        EXPECT_NEAR(b2, 0.0, 1e-12);
        EXPECT_NEAR(b3, -mb, 1e-10 * mb);
      } else {
        EXPECT_GT(std::abs(b2), 1e-4 * c_h);
      }
      // The non-quartic condition and the effective lambda, omega_p.
      const double tr = b1 + b3, det = b1 * b3 - b2 * b2;
      const double disc = (tr - 2) * (tr - 2) - 4 * (1 + tr + det);
      ASSERT_GT(disc, 0.0);
      const double l = std::sqrt(0.5 * (tr - 2 + std::sqrt(disc)));
      const double w = std::sqrt(-0.5 * (tr - 2 - std::sqrt(disc)));
      const SaddleNormalForm nf = compute_normal_form(lin);
      EXPECT_NEAR(nf.lambda, l, 1e-10 * l);
      EXPECT_NEAR(nf.omega_p, w, 1e-10 * w);
      // The effective C: symplectic, equal to the conservative C at c_h = 0, and ours up to
      // the centre-column sign and a symplectic scaling (q1, p1) -> (r q1, p1 / r) of the
      // saddle plane. The library scales u+ and u- to equal length (normal_form.hpp), the
      // appendix uses its unnormalized eigenvectors; the two agree when b_2 = 0 (r = 1).
      const Matrix4 C = effective_C(b1, b2, b3, l, w);
      EXPECT_LT(max_abs(C.transpose() * J * C - J), 1e-11);
      const double r = nf.C(0, 0) / C(0, 0);
      const Matrix4 boost = Eigen::Vector4d(r, 1, 1 / r, 1).asDiagonal();
      EXPECT_LT(max_abs(nf.C * kFlipCentre - C * boost), 1e-9);
      EXPECT_NEAR(r, 1.0, c_h == 0.0 ? 1e-10 : 1.0);
      if (c_h > 0) {
        EXPECT_GT(std::abs(r - 1), 1e-3);  // a real difference of convention, not round-off
      }
      EXPECT_LT(max_abs(nf.C.transpose() * J * nf.C - J), 1e-12);
      if (c_h == 0.0) {
        EXPECT_LT(max_abs(C - conservative_C(mb, l, w)), 1e-9);
      }
      EXPECT_EQ(nf.damped.type,
                c_h > 0 ? DampedSaddleType::kSaddleFocus : DampedSaddleType::kSaddleCenter);
    }
  }
}

TEST(Pcr3bpModel, QuadraticCoefficientsWithoutDragAndBadInput) {
  for (double mu : {kSunJupiterMu, kEarthMoonMu}) {
    for (int i : {1, 2, 3}) {
      const double xe = Pcr3bp::collinear_point(mu, i);
      const double mb = Pcr3bp::mu_bar(mu, xe);
      const Pcr3bpQuadraticCoefficients b = Pcr3bp::quadratic_coefficients(mu, xe, 0.0);
      EXPECT_NEAR(b.b1, 2 * mb, 1e-12 * mb);
      EXPECT_EQ(b.b2, 0.0);
      EXPECT_NEAR(b.b3, -mb, 1e-12 * mb);
    }
  }
  EXPECT_THROW(Pcr3bp::quadratic_coefficients(kSunJupiterMu, 1 - kSunJupiterMu, 0.0),
               CollisionError);
  EXPECT_THROW(Pcr3bp::quadratic_coefficients(0.0, 0.9, 0.0), std::invalid_argument);
  EXPECT_THROW(Pcr3bp::quadratic_coefficients(kSunJupiterMu, NAN, 0.0), std::invalid_argument);
}

TEST(Pcr3bpModel, EffectiveEnergyRatesAlongTheLinearFlow) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double c_h = 0.05;
  for (Pcr3bpDrag drag : {Pcr3bpDrag::kInternal, Pcr3bpDrag::kExternal}) {
    const auto system = make_two_dof_system(Pcr3bp(pcr3bp(kSunJupiterMu, drag, c_h)));
    const State z_e = solve_equilibrium(*system, Pcr3bp::lagrange_point(kSunJupiterMu, 1)).state;
    if (drag == Pcr3bpDrag::kInternal) {
      // Internal drag: no shift.
      EXPECT_LT((z_e - Pcr3bp::lagrange_point(kSunJupiterMu, 1)).norm(), 1e-14);
    }
    const TwoDofLinearization lin = linearize(*system, z_e);
    for (int k = 0; k < 50; ++k) {
      const State dz = 1e-2 * State(u(rng), u(rng), u(rng), u(rng));
      // d/dt H2eff(dz) along dz' = A dz.
      const double rate = dz.dot(lin.hessian * (lin.A * dz));
      const double x = dz[0], y = dz[1], px = dz[2], py = dz[3];
      const double expected =
          drag == Pcr3bpDrag::kInternal
              ? -c_h * (px + y) * (px + y) - c_h * (py - x) * (py - x)     // eq. (T: internal)
              : -c_h * (px * px + py * py) - c_h * y * px + c_h * x * py;  // eq. (T: external)
      EXPECT_NEAR(rate, expected, 1e-12 * (1 + std::abs(expected)));
      if (drag == Pcr3bpDrag::kInternal) {
        EXPECT_LE(rate, 1e-18);
      }
    }
  }
}

TEST(Pcr3bpModel, CollisionsThrowInsteadOfReturningNaN) {
  const Pcr3bp model(pcr3bp(kEarthMoonMu, Pcr3bpDrag::kExternal, 0.1));
  const auto system = make_two_dof_system(model);
  const State at_m1(-kEarthMoonMu, 0.0, 0.0, 0.0);
  const State at_m2(1 - kEarthMoonMu, 0.0, 0.3, 0.0);
  for (const State& z : {at_m1, at_m2}) {
    EXPECT_THROW(system->hamiltonian(z), CollisionError);
    EXPECT_THROW(system->vector_field(z), CollisionError);
    EXPECT_THROW(system->hamiltonian_hessian(z), CollisionError);
    EXPECT_THROW(linearize(*system, z), CollisionError);
    EXPECT_THROW(solve_equilibrium(*system, z), CollisionError);
  }
  try {
    system->hamiltonian(at_m2);
    FAIL();
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("collision with primary m2"), std::string::npos)
        << e.what();
  }
  // Close, but not at, a primary: large and finite, derivatives included.
  const State near(1 - kEarthMoonMu + 1e-9, 0.0, 0.0, 0.0);
  EXPECT_TRUE(std::isfinite(system->hamiltonian(near)));
  EXPECT_TRUE(system->vector_field(near).allFinite());
  EXPECT_TRUE(system->hamiltonian_hessian(near).allFinite());
}

TEST(Pcr3bpModel, L1AndL2AreAbsentForAMuTooSmallToResolveThem) {
  // L1 and L2 lie about (mu/3)^(1/3) from m2: at mu = 1e-320 that is 1.5e-107, far below what
  // the model resolves. They are absent (with the reason); L3..L5 stay.
  const ModelEntry& entry = find_model("pcr3bp");
  const ParameterValues values = entry.resolve({{"mu", "1e-320"}});
  for (const char* name : {"L1", "L2"}) {
    try {
      find_equilibrium(entry, values, name);
      ADD_FAILURE() << name << " was found";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("mu = 1e-320 is too small for " + std::string(name)), std::string::npos)
          << what;
      EXPECT_EQ(what.find("not bracketed"), std::string::npos) << what;
    }
  }
  EXPECT_TRUE(find_equilibrium(entry, values, "L3").guess.allFinite());
  EXPECT_THROW(Pcr3bp::collinear_point(1e-320, 1), std::invalid_argument);
  // Small but resolved: L1 sits (mu/3)^(1/3) from m2, to first order.
  for (double mu : {1e-12, 1e-20, 1e-26}) {
    const double x = Pcr3bp::collinear_point(mu, 1);
    EXPECT_NEAR((1.0 - mu - x) / std::cbrt(mu / 3.0), 1.0, 1e-3) << mu;
  }
  // The same in the spatial problem.
  const ModelEntry& spatial = find_model("cr3bp");
  EXPECT_THROW(find_equilibrium(spatial, spatial.resolve({{"mu", "1e-320"}}), "L2"),
               std::invalid_argument);
}

TEST(Pcr3bpModel, ParametersPresetsAndValidation) {
  const ModelEntry& entry = find_model("pcr3bp");
  EXPECT_EQ(entry.coordinate_names, (std::vector<std::string>{"x", "y", "px", "py"}));
  auto params = [&](std::map<std::string, std::string> overrides) {
    return parameters_from<Pcr3bp>(resolve_parameters(entry.name, entry.parameters, overrides));
  };
  EXPECT_EQ(params({}).mu, kSunJupiterMu);
  EXPECT_EQ(params({{"preset", "earth-moon"}}).mu, kEarthMoonMu);
  EXPECT_EQ(params({{"preset", "sun-jupiter"}}).mu, kSunJupiterMu);
  EXPECT_EQ(params({{"mu", "0.1"}}).mu, 0.1);
  EXPECT_EQ(params({{"preset", "earth-moon"}, {"mu", "0.01215"}}).mu, kEarthMoonMu);
  EXPECT_THROW(params({{"preset", "earth-moon"}, {"mu", "0.2"}}), std::invalid_argument);
  EXPECT_EQ(params({{"drag", "external"}, {"c_h", "0.05"}}).drag, Pcr3bpDrag::kExternal);

  auto message = [](Pcr3bpParameters p) {
    try {
      Pcr3bp model(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(pcr3bp(0.0)).find("mu must be in (0, 0.5]"), std::string::npos);
  EXPECT_NE(message(pcr3bp(0.6)).find("0.6"), std::string::npos);
  EXPECT_EQ(message(pcr3bp(0.5)), "");
  EXPECT_NE(message(pcr3bp(0.01, Pcr3bpDrag::kExternal, -0.1)).find("c_h"), std::string::npos);
  EXPECT_NE(message(pcr3bp(0.01, Pcr3bpDrag::kNone, 0.1)).find("drag = none"), std::string::npos);
  EXPECT_TRUE(
      make_two_dof_system(Pcr3bp(pcr3bp(0.01, Pcr3bpDrag::kExternal, 0.0)))->is_conservative());
  EXPECT_FALSE(
      make_two_dof_system(Pcr3bp(pcr3bp(0.01, Pcr3bpDrag::kInternal, 0.1)))->is_conservative());

  // Named equilibria: L1..L5, the collinear ones moved by the solver under external drag.
  const auto values =
      resolve_parameters(entry.name, entry.parameters, {{"drag", "external"}, {"c_h", "0.05"}});
  const auto system = entry.make_two_dof_system(values);
  const NamedEquilibrium l1 = find_equilibrium(entry, values, "L1");
  EXPECT_EQ(l1.guess[1], 0.0);
  const State shifted = solve_equilibrium(*system, State(l1.guess)).state;
  EXPECT_LT(shifted[1], -1e-4);
  EXPECT_EQ(entry.equilibria(values).size(), 5u);
}

}  // namespace
}  // namespace escape
