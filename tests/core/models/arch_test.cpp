// The shallow-arch model (section 3.2, appendix A.1) checked a second way: the mode shapes
// and the Galerkin projection of the beam equation (eq. S:PDE) are re-implemented here
// with composite Simpson quadrature and compared with the library's Boost quadrature and
// autodiffed vector field; the appendix's linearization, non-dimensional matrices, lambda,
// omega_p and C are compared with the library's normal form. Printed formulas found wrong
// are recorded in docs/paper-typos.md ("Shallow arch").

#include "escape/core/models/arch.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <random>

#include "../test_support.hpp"
#include "escape/core/dynamical_system.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/errors.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"

namespace escape {
namespace {

using testing::max_abs;
constexpr double kPi = std::numbers::pi;

// ---- Independent mode shapes: phi(x), phi', phi'', phi''''. --------------------------

struct ModeValues {
  double w, w1, w2, w4;
};

// tan(beta) = beta by Newton from 4.5 (independent of the library's Boost bracket).
double beta_root() {
  double b = 4.5;
  for (int i = 0; i < 50; ++i) {
    const double f = std::sin(b) - b * std::cos(b);
    const double df = b * std::sin(b);
    b -= f / df;
  }
  return b;
}

ModeValues mode(ArchEnds ends, int i, double x, double L) {
  if (ends == ArchEnds::kSimplySupported) {
    const double a = i * kPi / L;
    return {std::sin(a * x), a * std::cos(a * x), -a * a * std::sin(a * x),
            std::pow(a, 4) * std::sin(a * x)};
  }
  if (i == 1) {
    const double a = 2 * kPi / L;
    return {1 - std::cos(a * x), a * std::sin(a * x), a * a * std::cos(a * x),
            -std::pow(a, 4) * std::cos(a * x)};
  }
  const double k = 2 * beta_root() / L;
  const double c = std::cos(k * x), s = std::sin(k * x);
  return {1 - 2 * x / L - c + 2 * s / (k * L), -2 / L + k * s + 2 * c / L,
          k * k * c - 2 * k * s / L, -std::pow(k, 4) * c + 2 * std::pow(k, 3) * s / L};
}

// Composite Simpson on [0, L].
template <class F>
double simpson(F f, double L, int n = 4000) {
  const double h = L / n;
  double sum = f(0.0) + f(L);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return sum * h / 3.0;
}

ArchParameters imperfect(ArchEnds ends = ArchEnds::kClamped, double c_d = 0.0) {
  ArchParameters p;
  p.ends = ends;
  p.gamma_1 = 5e-5;
  p.gamma_2 = 2e-5;
  p.c_d = c_d;
  return p;
}

// Accelerations (Xddot, Yddot) from the Galerkin projection of eq. (S:PDE) onto phi_1,
// phi_2, with the full 2x2 mass matrix (no orthogonality assumed).
Eigen::Vector2d pde_accelerations(const ArchParameters& p, const Eigen::Vector2d& q,
                                  const Eigen::Vector2d& v) {
  const double L = p.L, A = p.area(), I = p.second_moment(), EA = p.E * A;
  const double g1 = p.gamma_1, g2 = p.gamma_2;
  // Axial stretching integral int (w'^2 - w0'^2).
  const double stretch = simpson(
      [&](double x) {
        const ModeValues a = mode(p.ends, 1, x, L), b = mode(p.ends, 2, x, L);
        const double w1 = q[0] * a.w1 + q[1] * b.w1, w01 = g1 * a.w1 + g2 * b.w1;
        return w1 * w1 - w01 * w01;
      },
      L);
  const double axial = p.N_T - EA / (2 * L) * stretch;
  Eigen::Matrix2d mass;
  Eigen::Vector2d rhs;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      mass(i, j) =
          p.rho * A *
          simpson(
              [&](double x) { return mode(p.ends, i + 1, x, L).w * mode(p.ends, j + 1, x, L).w; },
              L);
    }
    rhs[i] = -simpson(
        [&](double x) {
          const ModeValues a = mode(p.ends, 1, x, L), b = mode(p.ends, 2, x, L);
          const double phi = (i == 0 ? a : b).w;
          const double wt = v[0] * a.w + v[1] * b.w;
          const double w4 = (q[0] - g1) * a.w4 + (q[1] - g2) * b.w4;
          const double w2 = q[0] * a.w2 + q[1] * b.w2;
          return phi * (p.c_d * wt + p.E * I * w4 + axial * w2);
        },
        L);
  }
  return mass.lu().solve(rhs);
}

// Eq. (odes) written out with the library's Galerkin coefficients.
Eigen::Vector2d odes_accelerations(const ArchParameters& p, const ArchCoefficients& c,
                                   const Eigen::Vector2d& q, const Eigen::Vector2d& v) {
  const double X = q[0], Y = q[1], g1 = p.gamma_1, g2 = p.gamma_2, n = p.N_T;
  const double e = p.E * p.area() / (2 * p.L);
  const double fx = c.K1 * (X - g1) - n * c.G1 * X - e * c.G1 * c.G1 * (g1 * g1 * X - X * X * X) -
                    e * c.G1 * c.G2 * (g2 * g2 * X - X * Y * Y);
  const double fy = c.K2 * (Y - g2) - n * c.G2 * Y - e * c.G2 * c.G2 * (g2 * g2 * Y - Y * Y * Y) -
                    e * c.G1 * c.G2 * (g1 * g1 * Y - X * X * Y);
  return {-(c.C1 * v[0] + fx) / c.M1, -(c.C2 * v[1] + fy) / c.M2};
}

TEST(ArchModeShapes, SatisfyTheBoundaryConditions) {
  const double L = 0.3;
  EXPECT_NEAR(clamped_antisymmetric_root(), 4.493409457909064, 1e-14);
  EXPECT_NEAR(std::tan(clamped_antisymmetric_root()), clamped_antisymmetric_root(), 1e-11);
  for (ArchEnds ends : {ArchEnds::kClamped, ArchEnds::kSimplySupported}) {
    for (int i : {1, 2}) {
      for (double x : {0.0, L}) {
        EXPECT_NEAR(arch_mode_shape(ends, i, 0, x, L), 0.0, 1e-13);
        const int d = ends == ArchEnds::kClamped ? 1 : 2;  // w' = 0 or w'' = 0
        EXPECT_NEAR(arch_mode_shape(ends, i, d, x, L), 0.0, 1e-10) << to_string(ends) << i;
      }
      // The library's shapes and derivatives equal the test's own.
      for (double x : {0.01, 0.07, 0.15, 0.22, 0.29}) {
        const ModeValues m = mode(ends, i, x, L);
        const double scale = std::pow(30.0 / L, 4);
        EXPECT_NEAR(arch_mode_shape(ends, i, 0, x, L), m.w, 1e-14);
        EXPECT_NEAR(arch_mode_shape(ends, i, 1, x, L), m.w1, 1e-12);
        EXPECT_NEAR(arch_mode_shape(ends, i, 2, x, L), m.w2, 1e-10);
        EXPECT_NEAR(arch_mode_shape(ends, i, 4, x, L), m.w4, 1e-14 * scale);
        // phi''' by a central difference of phi''.
        const double h = 1e-6;
        const double third =
            (arch_mode_shape(ends, i, 2, x + h, L) - arch_mode_shape(ends, i, 2, x - h, L)) /
            (2 * h);
        EXPECT_NEAR(arch_mode_shape(ends, i, 3, x, L), third, 1e-6 * std::pow(30.0 / L, 3));
      }
    }
  }
  EXPECT_THROW(arch_mode_shape(ArchEnds::kClamped, 3, 0, 0.1, L), std::invalid_argument);
}

TEST(ArchGalerkin, CoefficientsMatchClosedFormsAndIndependentQuadrature) {
  for (ArchEnds ends : {ArchEnds::kClamped, ArchEnds::kSimplySupported}) {
    ArchParameters p;
    p.ends = ends;
    p.c_d = 0.02;
    const ArchCoefficients c = arch_coefficients(p);
    const double L = p.L, rA = p.rho * p.area(), EI = p.E * p.second_moment();
    if (ends == ArchEnds::kSimplySupported) {
      for (int i : {1, 2}) {
        const double a = i * kPi / L;
        EXPECT_NEAR(i == 1 ? c.M1 : c.M2, rA * L / 2, 1e-14 * rA * L);
        EXPECT_NEAR(i == 1 ? c.G1 : c.G2, a * a * L / 2, 1e-12 * a * a * L);
        EXPECT_NEAR(i == 1 ? c.K1 : c.K2, EI * std::pow(a, 4) * L / 2,
                    1e-12 * EI * std::pow(a, 4) * L);
      }
      EXPECT_NEAR(c.P2() / c.P1(), 4.0, 1e-12);
    } else {
      EXPECT_NEAR(c.M1, 1.5 * rA * L, 1e-14 * rA * L);
      EXPECT_NEAR(c.G1, 2 * kPi * kPi / L, 1e-12 * c.G1);
      EXPECT_NEAR(c.K1, 8 * std::pow(kPi, 4) * EI / std::pow(L, 3), 1e-12 * c.K1);
      // Rayleigh quotients of exact buckling modes are the Euler loads.
      EXPECT_NEAR(c.P1(), 4 * kPi * kPi * EI / (L * L), 1e-12 * c.P1());
      const double k = 2 * beta_root() / L;
      EXPECT_NEAR(c.P2(), EI * k * k, 1e-12 * c.P2());
    }
    // Every coefficient against Simpson on the test's own mode shapes.
    for (int i : {1, 2}) {
      auto sq = [&](auto member) {
        return simpson([&](double x) { return std::pow(member(mode(ends, i, x, L)), 2); }, L);
      };
      const double mass = sq([](const ModeValues& m) { return m.w; });
      const double geo = sq([](const ModeValues& m) { return m.w1; });
      const double stiff = sq([](const ModeValues& m) { return m.w2; });
      EXPECT_NEAR(i == 1 ? c.M1 : c.M2, rA * mass, 1e-11 * rA * mass);
      EXPECT_NEAR(i == 1 ? c.C1 : c.C2, p.c_d * mass, 1e-11 * p.c_d * mass);
      EXPECT_NEAR(i == 1 ? c.G1 : c.G2, geo, 1e-11 * geo);
      EXPECT_NEAR(i == 1 ? c.K1 : c.K2, EI * stiff, 1e-11 * EI * stiff);
    }
    EXPECT_NEAR(c.C_H, c.C1 / c.M1, 1e-14 * c.C_H);
    EXPECT_NEAR(c.C_H, c.C2 / c.M2, 1e-14 * c.C_H);
    EXPECT_NEAR(c.e, p.E * p.area() / (2 * L), 1e-6);
    // Orthogonality that eq. (odes) relies on.
    EXPECT_LT(std::abs(c.mass_cross), 1e-13);
    EXPECT_LT(std::abs(c.geometric_cross), 1e-11 * c.G1);
    EXPECT_LT(std::abs(c.stiffness_cross), 1e-11 * std::sqrt(c.K1 * c.K2) / EI);
  }
}

TEST(ArchModel, HamiltonianIsTheAppendixEnergy) {
  const ArchParameters p = imperfect();
  const ShallowArch arch(p);
  const auto system = make_two_dof_system(arch);
  const ArchCoefficients& c = arch.coefficients();
  const double e = p.E * p.area() / (2 * p.L), g1 = p.gamma_1, g2 = p.gamma_2;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 30; ++k) {
    const double X = 1e-3 * u(rng), Y = 1e-3 * u(rng), pX = 5e-3 * u(rng), pY = 5e-3 * u(rng);
    const double U = -c.K1 * g1 * X - c.K2 * g2 * Y + 0.5 * c.K1 * X * X + 0.5 * c.K2 * Y * Y -
                     0.5 * p.N_T * (c.G1 * X * X + c.G2 * Y * Y) -
                     e * c.G1 * c.G1 * (0.5 * g1 * g1 * X * X - 0.25 * std::pow(X, 4)) -
                     e * c.G2 * c.G2 * (0.5 * g2 * g2 * Y * Y - 0.25 * std::pow(Y, 4)) -
                     e * c.G1 * c.G2 / 2 * (g2 * g2 * X * X + g1 * g1 * Y * Y - X * X * Y * Y);
    const double H = pX * pX / (2 * c.M1) + pY * pY / (2 * c.M2) + U;
    EXPECT_NEAR(system->hamiltonian(State(X, Y, pX, pY)), H, 1e-15 + 1e-13 * std::abs(H));
  }
}

TEST(ArchModel, VectorFieldIsTheGalerkinProjectionOfTheBeamEquation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (ArchEnds ends : {ArchEnds::kClamped, ArchEnds::kSimplySupported}) {
    for (double c_d : {0.0, 0.05}) {
      for (bool perfect : {true, false}) {
        ArchParameters p = imperfect(ends, c_d);
        if (perfect) p.gamma_1 = p.gamma_2 = 0.0;
        const ShallowArch arch(p);
        const auto system = make_two_dof_system(arch);
        const ArchCoefficients& c = arch.coefficients();
        for (int k = 0; k < 6; ++k) {
          const Eigen::Vector2d q(1e-3 * u(rng), 1e-3 * u(rng));
          const Eigen::Vector2d v(0.2 * u(rng), 0.2 * u(rng));
          const State z(q[0], q[1], c.M1 * v[0], c.M2 * v[1]);
          const State f = system->vector_field(z);
          EXPECT_NEAR((f.head<2>() - v).norm(), 0.0, 1e-15);
          const Eigen::Vector2d acc(f[2] / c.M1, f[3] / c.M2);
          const Eigen::Vector2d pde = pde_accelerations(p, q, v);
          const Eigen::Vector2d odes = odes_accelerations(p, c, q, v);
          EXPECT_LT((acc - pde).norm(), 1e-9 * (1 + pde.norm()))
              << to_string(ends) << " c_d " << c_d << " perfect " << perfect;
          EXPECT_LT((acc - odes).norm(), 1e-11 * (1 + odes.norm()));
        }
      }
    }
  }
}

TEST(ArchModel, SymmetricLandscapeHasTheClosedFormEquilibria) {
  for (ArchEnds ends : {ArchEnds::kClamped, ArchEnds::kSimplySupported}) {
    ArchParameters p;
    p.ends = ends;
    const ShallowArch arch(p);
    const auto system = make_two_dof_system(arch);
    const ArchCoefficients& c = arch.coefficients();
    const auto points = arch_equilibria(p);
    ASSERT_EQ(points.size(), 5u);
    const double xw = std::sqrt((p.N_T - c.P1()) / (c.e * c.G1));
    const double ys = std::sqrt((p.N_T - c.P2()) / (c.e * c.G2));
    for (const auto& e : points) {
      const TwoDofEquilibrium eq = solve_equilibrium(*system, e.state);
      EXPECT_LT((eq.state - e.state).cwiseAbs().maxCoeff(), 1e-15) << e.name;
    }
    EXPECT_NEAR(points[0].state[0], xw, 1e-15);   // W1
    EXPECT_NEAR(points[1].state[0], -xw, 1e-15);  // W2
    EXPECT_NEAR(points[2].state[1], ys, 1e-15);   // S1
    EXPECT_NEAR(points[3].state[1], -ys, 1e-15);  // S2
    EXPECT_EQ(points[4].name, "H");

    // At S1 = (0, Y_s) the modes decouple: lambda^2 = A31 / M1, omega_p^2 = -A42 / M2.
    const SaddleNormalForm nf = compute_normal_form(linearize(*system, points[2].state));
    const double a31 = -c.K1 + p.N_T * c.G1 - c.e * c.G1 * c.G2 * ys * ys;
    const double a42 = -c.K2 + p.N_T * c.G2 - 3 * c.e * c.G2 * c.G2 * ys * ys;
    EXPECT_NEAR(nf.lambda, std::sqrt(a31 / c.M1), 1e-9 * nf.lambda);
    EXPECT_NEAR(nf.omega_p, std::sqrt(-a42 / c.M2), 1e-9 * nf.omega_p);
    const Matrix4 J = symplectic_matrix();
    EXPECT_LT(max_abs(nf.C.transpose() * J * nf.C - J), 1e-12);
  }
}

// The appendix's non-dimensionalization: zbar = T z, tau = omega0 t, with
// T = diag(1/L, 1/L_y, 1/(omega0 L M1), 1/(omega0 L_y M2)). T scales the symplectic form
// by kappa = 1/(L^2 omega0 M1), so the paper's C is T C / sqrt(kappa).
struct ArchScaling {
  double omega0, kappa, cx, cy, ch;
  Matrix4 T;
};

ArchScaling appendix_scaling(const ArchParameters& p, const ArchCoefficients& c, double a31,
                             double a32, double a42) {
  ArchScaling s;
  // The appendix assumes A32 < 0; for A32 > 0 the same form follows with y -> -y (L_y < 0).
  const double sign = a32 < 0 ? 1.0 : -1.0;
  s.omega0 = std::sqrt(std::abs(a32)) / std::pow(c.M1 * c.M2, 0.25);
  const double Lx = p.L, Ly = sign * p.L * std::sqrt(c.M1 / c.M2);
  s.T = Eigen::Vector4d(1 / Lx, 1 / Ly, 1 / (s.omega0 * Lx * c.M1), 1 / (s.omega0 * Ly * c.M2))
            .asDiagonal();
  s.kappa = 1 / (Lx * Lx * s.omega0 * c.M1);
  s.cx = a31 / (c.M1 * s.omega0 * s.omega0);
  s.cy = a42 / (c.M2 * s.omega0 * s.omega0);
  s.ch = c.C_H / s.omega0;
  return s;
}

TEST(ArchModel, ImperfectSaddlesMatchTheAppendixNormalForm) {
  const ArchParameters p = imperfect(ArchEnds::kClamped, 0.03);
  const ShallowArch arch(p);
  const auto system = make_two_dof_system(arch);
  const ArchCoefficients& c = arch.coefficients();
  const double EA = p.E * p.area(), L = p.L, g1 = p.gamma_1, g2 = p.gamma_2;
  const auto points = arch_equilibria(p);
  ASSERT_EQ(points.size(), 5u);
  int with_negative_a32 = 0;
  for (int which : {2, 3}) {  // S1, S2
    SCOPED_TRACE(points[which].name);
    const State z = solve_equilibrium(*system, points[which].state).state;
    const double Xe = z[0], Ye = z[1];
    EXPECT_GT(std::abs(Xe), 1e-6);  // the imperfection moved it off X = 0
    // Eq. (lin paras) against the autodiffed Hessian.
    const double a31 = -c.K1 + p.N_T * c.G1 + EA * c.G1 * c.G1 * (g1 * g1 - 3 * Xe * Xe) / (2 * L) +
                       EA * c.G1 * c.G2 * (g2 * g2 - Ye * Ye) / (2 * L);
    const double a32 = -EA * c.G1 * c.G2 * Xe * Ye / L;
    const double a42 = -c.K2 + p.N_T * c.G2 + EA * c.G2 * c.G2 * (g2 * g2 - 3 * Ye * Ye) / (2 * L) +
                       EA * c.G1 * c.G2 * (g1 * g1 - Xe * Xe) / (2 * L);
    const TwoDofLinearization lin = linearize(*system, z);
    EXPECT_NEAR(-lin.hessian(0, 0), a31, 1e-9 * std::abs(a31));
    EXPECT_NEAR(-lin.hessian(0, 1), a32, 1e-9 * std::abs(a31));
    EXPECT_NEAR(-lin.hessian(1, 1), a42, 1e-9 * std::abs(a42));
    if (a32 < 0) ++with_negative_a32;

    const ArchScaling s = appendix_scaling(p, c, a31, a32, a42);
    // Eq. (A_and_D_matrix): the non-dimensional M and D.
    Matrix4 M_paper;
    M_paper << 0, 0, 1, 0, 0, 0, 0, 1, s.cx, -1, 0, 0, -1, s.cy, 0, 0;
    const Matrix4 M_bar = s.T * lin.M * s.T.inverse() / s.omega0;
    const Matrix4 D_bar = s.T * lin.D * s.T.inverse() / s.omega0;
    EXPECT_LT(max_abs(M_bar - M_paper), 1e-9 * (1 + std::abs(s.cx)));
    EXPECT_LT(max_abs(D_bar - Matrix4(Eigen::Vector4d(0, 0, -s.ch, -s.ch).asDiagonal())),
              1e-12 * s.ch);

    const SaddleNormalForm nf = compute_normal_form(lin);
    const double cx = s.cx, cy = s.cy, root = std::sqrt((cx - cy) * (cx - cy) + 4);
    const double l = std::sqrt((cx + cy + root) / 2);
    // The printed omega_p is sqrt(-(c_x + c_y sqrt(...))/2); derived: c_x + c_y - sqrt(...).
    const double w = std::sqrt(-(cx + cy - root) / 2);
    const double w_printed = std::sqrt(-(cx + cy * root) / 2);
    EXPECT_NEAR(nf.lambda / s.omega0, l, 1e-9 * l);
    EXPECT_NEAR(nf.omega_p / s.omega0, w, 1e-9 * w);
    EXPECT_FALSE(std::abs(w_printed - w) < 1e-3 * w) << "printed omega_p " << w_printed;

    // Eq. (arch_sym matrix) with s_1 = sqrt(d_lambda) and s_2 = sqrt(d_omega_p); the
    // printed s_2 = d_omega_p (no square root) does not make C symplectic.
    const double d_l = l * (4 - 2 * (cx - cy) * (l * l - cx));
    const double d_w = w / 2 * (4 + 2 * (cx - cy) * (w * w + cx));
    auto paper_C = [&](double s1, double s2) {
      Matrix4 C;
      C << 1 / s1, 1 / s2, -1 / s1, 0,                                 //
          (cx - l * l) / s1, (w * w + cx) / s2, (l * l - cx) / s1, 0,  //
          l / s1, 0, l / s1, w / s2,                                   //
          (cx * l - l * l * l) / s1, 0, (cx * l - l * l * l) / s1, (cx * w + w * w * w) / s2;
      return C;
    };
    const Matrix4 J = symplectic_matrix();
    const Matrix4 C = paper_C(std::sqrt(d_l), std::sqrt(d_w));
    const Matrix4 C_printed = paper_C(std::sqrt(d_l), d_w);
    EXPECT_LT(max_abs(C.transpose() * J * C - J), 1e-12);
    EXPECT_GT(max_abs(C_printed.transpose() * J * C_printed - J), 1e-3);
    // Ours: C^T J C = J, and T C / sqrt(kappa) is the appendix's C. For A32 > 0 (y -> -y)
    // our phase convention (Y-component of the centre vector positive) negates the
    // appendix's (q2, p2) columns.
    EXPECT_LT(max_abs(nf.C.transpose() * J * nf.C - J), 1e-12);
    const Matrix4 F =
        a32 < 0 ? Matrix4::Identity() : Matrix4(Eigen::Vector4d(1, -1, 1, -1).asDiagonal());
    EXPECT_LT(max_abs(s.T * nf.C * F / std::sqrt(s.kappa) - C), 1e-9);
    // Equal damping in both modes: the standard uncoupled Delta (eq. standard_damping_matrix).
    Matrix4 standard;
    standard << 0.5, 0, 0.5, 0, 0, 0, 0, 0, 0.5, 0, 0.5, 0, 0, 0, 0, 1;
    EXPECT_LT(max_abs(nf.Delta / s.omega0 + s.ch * standard), 1e-12 * s.ch);
    EXPECT_FALSE(nf.coupled);
    EXPECT_EQ(nf.damped.type, DampedSaddleType::kSaddleFocus) << nf.damped.description;
  }
  EXPECT_EQ(with_negative_a32, 1);  // one saddle in the appendix's form, one mirrored
}

TEST(ArchModel, ContinuedGuessesReachTheImperfectEquilibria) {
  for (ArchEnds ends : {ArchEnds::kClamped, ArchEnds::kSimplySupported}) {
    const ArchParameters p = imperfect(ends);
    const auto system = make_two_dof_system(ShallowArch(p));
    const auto points = arch_equilibria(p);
    ASSERT_EQ(points.size(), 5u);
    const char* names[] = {"W1", "W2", "S1", "S2", "H"};
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(points[i].name, names[i]);
      EXPECT_LT(system->vector_field(points[i].state).cwiseAbs().maxCoeff(), 1e-9)
          << points[i].name;
      EXPECT_EQ(points[i].description.find("failed"), std::string::npos);
    }
    EXPECT_GT(points[0].state[0], 0.0);
    EXPECT_LT(points[1].state[0], 0.0);
    EXPECT_GT(points[2].state[1], 0.0);
    EXPECT_LT(points[3].state[1], 0.0);
    // The wells: linearly stable; the saddles: index-1; the hilltop: saddle x saddle.
    for (int i : {0, 1}) {
      EXPECT_THROW(compute_normal_form(linearize(*system, points[i].state)), SpectrumError);
    }
    for (int i : {2, 3}) {
      EXPECT_NO_THROW(compute_normal_form(linearize(*system, points[i].state)));
    }
  }
}

TEST(ArchModel, RegistryEntryBuildsTheModel) {
  const ModelEntry& arch = find_model("arch");
  EXPECT_EQ(arch.coordinate_names, (std::vector<std::string>{"X", "Y", "pX", "pY"}));
  const auto values = resolve_parameters(
      arch.name, arch.parameters, {{"gamma_1", "5e-5"}, {"gamma_2", "2e-5"}, {"c_d", "0.03"}});
  const auto system = arch.make_two_dof_system(values);
  EXPECT_FALSE(system->is_conservative());
  const NamedEquilibrium s2 = find_equilibrium(arch, values, "S2");
  const TwoDofEquilibrium eq = solve_equilibrium(*system, State(s2.guess));
  EXPECT_LT((eq.state - s2.guess).norm(), 1e-12);
  const auto ss = resolve_parameters(arch.name, arch.parameters, {{"ends", "simply-supported"}});
  EXPECT_EQ(parameters_from<ShallowArch>(ss).ends, ArchEnds::kSimplySupported);
  EXPECT_EQ(arch.equilibria(ss).size(), 5u);
  // Below the second Euler load there are no saddles: W1, W2, H remain.
  const auto low = resolve_parameters(arch.name, arch.parameters, {{"N_T", "100"}});
  int existing = 0;
  for (const NamedEquilibrium& e : arch.equilibria(low)) existing += e.exists ? 1 : 0;
  EXPECT_EQ(existing, 3);
  EXPECT_EQ(arch_equilibria(parameters_from<ShallowArch>(low)).size(), 3u);
}

TEST(ArchModel, BadParametersAreRejectedNamingTheValue) {
  auto message = [](ArchParameters p) {
    try {
      ShallowArch model(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ArchParameters p;
  p.E = 0.0;
  EXPECT_NE(message(p).find("E must be > 0"), std::string::npos) << message(p);
  p = ArchParameters();
  p.d = -1e-3;
  EXPECT_NE(message(p).find("d must be > 0"), std::string::npos) << message(p);
  p = ArchParameters();
  p.c_d = -0.1;
  EXPECT_NE(message(p).find("c_d"), std::string::npos) << message(p);
  p = ArchParameters();
  p.gamma_1 = std::nan("");
  EXPECT_NE(message(p).find("gamma_1"), std::string::npos) << message(p);
}

}  // namespace
}  // namespace escape
