// The ball model checked against the paper's own formulas, computed a second way:
// the appendix Hamiltonian (written out for I = 1) and the Euler-Lagrange equations of
// motion (appendix A.3), which the Hamiltonian vector field must reproduce.

#include "escape/core/models/ball_on_surface.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/model_system.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

using testing::ball;

// Appendix A.3 Hamiltonian, unit inertia factor.
double paper_hamiltonian(const BallParameters& c, const State& z) {
  const double x = z[0], y = z[1], px = z[2], py = z[3], w = c.omega;
  const double hx = c.k1 * x, hy = c.k2 * y;
  const double bracket = px * px * (1 + hy * hy) - 2 * px * py * hx * hy + py * py * (1 + hx * hx) +
                         2 * px * w * (y + x * hx * hy + y * hy * hy) -
                         2 * py * w * (x + y * hx * hy + x * hx * hx) -
                         (y * hx - x * hy) * (y * hx - x * hy) * w * w;
  return bracket / (2 * (1 + hx * hx + hy * hy)) + c.g * 0.5 * (c.k1 * x * x + c.k2 * y * y);
}

// Accelerations from the paper's Euler-Lagrange equations (appendix A.3), with the
// external-damping terms of eq. (inter-exter damping) when asked for.
Eigen::Vector2d paper_accelerations(const BallParameters& c, const Eigen::Vector2d& q,
                                    const Eigen::Vector2d& v) {
  const double x = q[0], y = q[1], xd = v[0], yd = v[1], I = c.I, w = c.omega;
  const double k1 = c.k1, k2 = c.k2, cd = c.c_d;
  Eigen::Matrix2d mass;
  mass << I * (1 + k1 * k1 * x * x), I * k1 * k2 * x * y, I * k1 * k2 * x * y,
      I * (1 + k2 * k2 * y * y);
  Eigen::Vector2d rest;
  rest[0] = I * k1 * k1 * x * xd * xd - 2 * I * w * yd + I * k1 * k2 * x * yd * yd - I * w * w * x +
            c.g * k1 * x + cd * ((1 + k1 * k1 * x * x) * xd + k1 * k2 * x * y * yd);
  rest[1] = 2 * I * w * xd + I * k1 * k2 * y * xd * xd + I * k2 * k2 * y * yd * yd - I * w * w * y +
            c.g * k2 * y + cd * ((1 + k2 * k2 * y * y) * yd + k1 * k2 * x * y * xd);
  if (c.damping == BallDamping::kExternal) {
    rest[0] += -cd * w * y;
    rest[1] += cd * w * x;
  }
  return mass.lu().solve(-rest);
}

// Legendre transform p = I (G v + a) of the paper, with G = I + grad h grad h^T.
Eigen::Vector2d paper_momenta(const BallParameters& c, const Eigen::Vector2d& q,
                              const Eigen::Vector2d& v) {
  const double hx = c.k1 * q[0], hy = c.k2 * q[1];
  return c.I * Eigen::Vector2d(v[0] - q[1] * c.omega + hx * hx * v[0] + hx * hy * v[1],
                               v[1] + q[0] * c.omega + hx * hy * v[0] + hy * hy * v[1]);
}

TEST(BallOnSurface, HamiltonianEqualsTheAppendixFormula) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (double omega : {0.0, 1.0, 2.5}) {
    const BallParameters p = ball(omega, 0.0, 1.0);
    const BallOnSurface model(p);
    const auto system = make_two_dof_system(model);
    for (int i = 0; i < 50; ++i) {
      const State z(u(rng), u(rng), 3 * u(rng), 3 * u(rng));
      EXPECT_NEAR(system->hamiltonian(z), paper_hamiltonian(p, z), 1e-13);
    }
  }
}

TEST(BallOnSurface, VectorFieldReproducesTheLagrangeEquations) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (double omega : {0.0, 1.0, 3.0}) {
    for (double c_d : {0.0, 0.3}) {
      for (BallDamping kind : {BallDamping::kInternal, BallDamping::kExternal}) {
        for (double inertia : {1.0, 1.4}) {
          const BallParameters p = ball(omega, c_d, inertia, kind);
          const auto system = make_two_dof_system(BallOnSurface(p));
          for (int i = 0; i < 20; ++i) {
            const Eigen::Vector2d q(u(rng), u(rng));
            const Eigen::Vector2d v(2 * u(rng), 2 * u(rng));
            State z;
            z << q, paper_momenta(p, q, v);
            const State f = system->vector_field(z);
            EXPECT_NEAR((f.head<2>() - v).norm(), 0.0, 1e-13);  // qdot = dH/dp
            // qddot = d/dt (dH/dp) = (d f_q / dz) zdot.
            const Eigen::Vector2d qdd = (system->vector_field_jacobian(z) * f).head<2>();
            const Eigen::Vector2d expected = paper_accelerations(p, q, v);
            EXPECT_NEAR((qdd - expected).norm(), 0.0, 1e-11 * (1 + expected.norm()))
                << "omega " << omega << " c_d " << c_d << " I " << inertia;
          }
        }
      }
    }
  }
}

TEST(BallOnSurface, ConservativeExactlyWhenUndamped) {
  EXPECT_TRUE(make_two_dof_system(BallOnSurface(ball(1.0, 0.0)))->is_conservative());
  EXPECT_FALSE(make_two_dof_system(BallOnSurface(ball(1.0, 0.1)))->is_conservative());
}

TEST(BallOnSurface, BadParametersAreRejectedNamingTheValue) {
  auto message = [](BallParameters p) {
    try {
      BallOnSurface model(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  BallParameters p;
  p.I = 0.0;
  EXPECT_NE(message(p).find("I must be > 0"), std::string::npos) << message(p);
  p = BallParameters();
  p.I = -1.0;
  EXPECT_NE(message(p).find("-1"), std::string::npos) << message(p);
  p = BallParameters();
  p.k1 = 5.91;  // a bowl: no saddle
  EXPECT_NE(message(p).find("no saddle"), std::string::npos) << message(p);
  p = BallParameters();
  p.c_d = -0.1;
  EXPECT_NE(message(p).find("c_d"), std::string::npos) << message(p);
  p = BallParameters();
  p.omega = std::nan("");
  EXPECT_NE(message(p).find("omega"), std::string::npos) << message(p);
}

}  // namespace
}  // namespace escape
