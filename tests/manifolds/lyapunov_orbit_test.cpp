#include "escape/manifolds/lyapunov_orbit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <vector>

#include "escape/core/flow.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

struct System {
  std::unique_ptr<TwoDofSystem> system;
  TwoDofSaddle saddle;
};

System ball_system(double omega) {
  System s;
  s.system = make_two_dof_system(BallOnSurface(testing::ball(omega, 0.0)));
  s.saddle = analyze_saddle(*s.system, State::Zero());
  return s;
}

System pcr3bp_l1() {
  Pcr3bpParameters p;
  p.mu = kSunJupiterMu;
  System s;
  s.system = make_two_dof_system(Pcr3bp(p));
  s.saddle = analyze_saddle(*s.system, Pcr3bp::lagrange_point(p.mu, 1));
  return s;
}

struct Case {
  const char* name;
  int model;      // 0 stationary ball, 1 rotating ball, 2 PCR3BP L1
  double energy;  // the largest of the three energies h, h / 2, h / 4
};

System make(const Case& c) {
  return c.model == 2 ? pcr3bp_l1() : ball_system(c.model == 1 ? 1.0 : 0.0);
}

class LyapunovOrbitCase : public ::testing::TestWithParam<Case> {};

// T(h) = 2 pi / omega_p + c h + O(h^2): the slope (T - T0) / h converges as h halves, and
// every orbit is periodic with the multipliers of a Hamiltonian periodic orbit.
TEST_P(LyapunovOrbitCase, PeriodTendsToTheLinearPeriodWithAnOrderHTrend) {
  const Case k = GetParam();
  const System s = make(k);
  const double linear_period = 2.0 * std::numbers::pi / s.saddle.normal_form.omega_p;
  std::vector<double> slopes;
  for (double h : {k.energy, k.energy / 2, k.energy / 4}) {
    const LyapunovOrbit orbit = lyapunov_orbit(*s.system, s.saddle, h);
    ASSERT_TRUE(orbit.summary.converged()) << k.name << " " << orbit.summary.BriefReport();
    EXPECT_LE(orbit.summary.residual, 1e-11);
    EXPECT_NEAR(orbit.energy, h, 1e-11 * std::max(1.0, std::abs(orbit.hamiltonian)));
    EXPECT_LE(orbit.periodicity_residual, 1e-9) << k.name << " h " << h;
    // Multipliers: lambda_u > 1, 1, 1, 1 / lambda_u; their product is det Phi = 1.
    std::complex<double> product = 1.0;
    for (const auto& m : orbit.multipliers) product *= m;
    EXPECT_NEAR(std::abs(product - 1.0), 0.0, 1e-8) << k.name;
    EXPECT_GT(orbit.multipliers[0].real(), 10.0);
    EXPECT_NEAR(orbit.multipliers[0].imag(), 0.0, 1e-9);
    EXPECT_NEAR(orbit.multipliers[0].real() * orbit.multipliers[3].real(), 1.0, 1e-8);
    // The trivial pair is a Jordan block at 1: round-off of size e in Phi splits it by
    // ~sqrt(e * |Phi|).
    EXPECT_LE(std::abs(orbit.multipliers[1] - 1.0), 1e-4) << k.name << " " << orbit.multipliers[1];
    EXPECT_LE(std::abs(orbit.multipliers[2] - 1.0), 1e-4) << k.name << " " << orbit.multipliers[2];
    slopes.push_back((orbit.period - linear_period) / h);
    RecordProperty(std::string("period_h") + std::to_string(h), std::to_string(orbit.period));
  }
  // O(h): the slope settles (its change shrinks by about 2 per halving of h) and is not 0.
  const double d1 = std::abs(slopes[1] - slopes[0]);
  const double d2 = std::abs(slopes[2] - slopes[1]);
  EXPECT_LT(d2, 0.75 * d1) << k.name;
  EXPECT_LT(d2, 0.1 * std::abs(slopes[2])) << k.name;
  EXPECT_GT(std::abs(slopes[2]) * k.energy / 4, 1e-9 * linear_period);
}

INSTANTIATE_TEST_SUITE_P(Saddles, LyapunovOrbitCase,
                         ::testing::Values(Case{"ball_stationary", 0, 0.01},
                                           Case{"ball_rotating", 1, 0.01},
                                           Case{"pcr3bp_l1", 2, 4e-4}),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return std::string(param_info.param.name);
                         });

// An energy tolerance below what round-off allows is reported, not met by accident.
TEST(LyapunovOrbit, UnreachableEnergyToleranceIsNotConverged) {
  const System s = pcr3bp_l1();
  LyapunovOrbitOptions options;
  options.energy_tolerance = 1e-15;
  options.max_iterations = 3;
  const double h = 1e-14;
  const Eigen::Vector3d linear(0.0, 0.0, -std::sqrt(2.0 * h / s.saddle.normal_form.omega_p));
  const LyapunovOrbit orbit = lyapunov_orbit(*s.system, s.saddle, h, options, linear);
  EXPECT_FALSE(orbit.summary.converged()) << orbit.summary.BriefReport();
  EXPECT_GT(orbit.summary.energy_error, options.energy_tolerance);
  EXPECT_NE(orbit.summary.BriefReport().find("energy error"), std::string::npos);
}

TEST(LyapunovOrbit, RejectsBadInput) {
  const System s = ball_system(0.0);
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, 0.0), std::invalid_argument);
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, -1e-3), std::invalid_argument);
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, NAN), std::invalid_argument);
  LyapunovOrbitOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, 0.01, bad), std::invalid_argument);
  LyapunovOrbitOptions no_energy_tolerance;
  no_energy_tolerance.energy_tolerance = 0.0;
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, 0.01, no_energy_tolerance),
               std::invalid_argument);
  const auto damped = make_two_dof_system(BallOnSurface(testing::ball(0.0, 0.5)));
  const TwoDofSaddle saddle = analyze_saddle(*damped, State::Zero());
  try {
    lyapunov_orbit(*damped, saddle, 0.01);
    FAIL() << "a damped system was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not conservative"), std::string::npos) << e.what();
  }
  LyapunovOrbitOptions no_multiplier_tolerance;
  no_multiplier_tolerance.multiplier_tolerance = 0.0;
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, 0.01, no_multiplier_tolerance),
               std::invalid_argument);
}

// One Newton step from the linear guess does not reach the rotating ball's orbit at
// h = 0.02: the summary says so (an explicit guess switches off the continuation fallback).
TEST(LyapunovOrbit, ReportsAFailureInsteadOfThrowing) {
  const System s = ball_system(1.0);
  LyapunovOrbitOptions options;
  options.max_iterations = 1;
  const double h = 0.02;
  const Eigen::Vector3d linear(0.0, 0.0, -std::sqrt(2.0 * h / s.saddle.normal_form.omega_p));
  const LyapunovOrbit orbit = lyapunov_orbit(*s.system, s.saddle, h, options, linear);
  EXPECT_FALSE(orbit.summary.converged());
  EXPECT_EQ(orbit.summary.stop, LyapunovStop::kMaxIterations) << orbit.summary.BriefReport();
  EXPECT_EQ(orbit.summary.iterations, 1);
  EXPECT_GT(orbit.summary.residual, options.residual_tolerance);
}

}  // namespace
}  // namespace escape
