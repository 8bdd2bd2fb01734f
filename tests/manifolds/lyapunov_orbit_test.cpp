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
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/manifolds/centre_mode_family.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

// The fixed-size 2-DOF system (the kernel on 4-vectors) with its saddle.
struct System {
  std::unique_ptr<TwoDofSystem> system;
  Saddle saddle;
};

template <class Model>
System two_dof(const Model& model, const State& guess) {
  System s;
  s.system = make_two_dof_system(model);
  s.saddle = testing::general_of(*s.system, guess);
  return s;
}

System ball_system(double omega) {
  return two_dof(BallOnSurface(testing::ball(omega, 0.0)), State::Zero());
}

Pcr3bpParameters sun_jupiter() {
  Pcr3bpParameters p;
  p.mu = kSunJupiterMu;
  return p;
}

System pcr3bp_l1() {
  return two_dof(Pcr3bp(sun_jupiter()), Pcr3bp::lagrange_point(kSunJupiterMu, 1));
}

double omega_p(const Saddle& saddle) {
  return saddle.normal_form.omegas[0];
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
  const double linear_period = 2.0 * std::numbers::pi / omega_p(s.saddle);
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
  const Eigen::Vector3d linear(0.0, 0.0, -std::sqrt(2.0 * h / omega_p(s.saddle)));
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
  const System damped = two_dof(BallOnSurface(testing::ball(0.0, 0.5)), State::Zero());
  try {
    lyapunov_orbit(*damped.system, damped.saddle, 0.01);
    FAIL() << "a damped system was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not conservative"), std::string::npos) << e.what();
  }
  LyapunovOrbitOptions no_multiplier_tolerance;
  no_multiplier_tolerance.multiplier_tolerance = 0.0;
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, 0.01, no_multiplier_tolerance),
               std::invalid_argument);
  // The one centre mode of a 2-DOF saddle is mode 1; a guess has 2N - 1 = 3 entries.
  LyapunovOrbitOptions mode_two;
  mode_two.mode = 2;
  try {
    lyapunov_orbit(*s.system, s.saddle, 0.01, mode_two);
    FAIL() << "mode 2 of a 2-DOF saddle was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mode = 2 is not a centre mode"), std::string::npos)
        << e.what();
  }
  LyapunovOrbitOptions mode_zero;
  mode_zero.mode = 0;
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, 0.01, mode_zero), std::invalid_argument);
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, 0.01, {}, Eigen::VectorXd::Zero(4)),
               std::invalid_argument);
}

// One Newton step from the linear guess does not reach the rotating ball's orbit at
// h = 0.02: the summary says so (an explicit guess switches off the continuation fallback).
TEST(LyapunovOrbit, ReportsAFailureInsteadOfThrowing) {
  const System s = ball_system(1.0);
  LyapunovOrbitOptions options;
  options.max_iterations = 1;
  const double h = 0.02;
  const Eigen::Vector3d linear(0.0, 0.0, -std::sqrt(2.0 * h / omega_p(s.saddle)));
  const LyapunovOrbit orbit = lyapunov_orbit(*s.system, s.saddle, h, options, linear);
  EXPECT_FALSE(orbit.summary.converged());
  EXPECT_EQ(orbit.summary.stop, LyapunovStop::kMaxIterations) << orbit.summary.BriefReport();
  EXPECT_EQ(orbit.summary.iterations, 1);
  EXPECT_GT(orbit.summary.residual, options.residual_tolerance);
}

// A model system on dynamic vectors (ModelSystem) of a 2-DOF model: the kernel's dynamic path
// finds the orbit of the fixed-size one.
TEST(LyapunovOrbit, TheDynamicPathOnATwoDofModelFindsTheFixedSizeOrbit) {
  const System fixed = pcr3bp_l1();
  // ModelSystem directly: make_system gives a 2-DOF model its fixed-size system.
  const auto general = std::make_unique<ModelSystem<Pcr3bp>>(Pcr3bp(sun_jupiter()));
  const Saddle saddle =
      analyze_saddle(*general, Eigen::VectorXd(Pcr3bp::lagrange_point(kSunJupiterMu, 1)));
  const double h = 4e-4;
  const LyapunovOrbit a = lyapunov_orbit(*fixed.system, fixed.saddle, h);
  const LyapunovOrbit b = lyapunov_orbit(*general, saddle, h);
  ASSERT_TRUE(a.summary.converged()) << a.summary.BriefReport();
  ASSERT_TRUE(b.summary.converged()) << b.summary.BriefReport();
  EXPECT_NEAR(b.period, a.period, 1e-11 * a.period);
  EXPECT_LE((b.initial_state - a.initial_state).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_NEAR(b.multipliers[0].real(), a.multipliers[0].real(), 1e-8 * a.multipliers[0].real());
  EXPECT_TRUE(b.other_multipliers.empty());
}

// The spatial CR3BP (3 DOF) at Sun-Jupiter L1.
testing::GeneralSaddle spatial_l1() {
  return testing::general_saddle("cr3bp", {{"preset", "sun-jupiter"}}, "L1");
}

// The in-plane mode of the spatial problem's L1 is the planar problem's Lyapunov orbit: the
// same period and (x, y, px, py) at z = pz = 0, with the vertical pair as the other
// multipliers, on the unit circle.
TEST(LyapunovOrbit, TheSpatialProblemsPlanarModeIsThePlanarOrbit) {
  const testing::GeneralSaddle spatial = spatial_l1();
  const System planar = pcr3bp_l1();
  const double h = 4e-4;
  LyapunovOrbitOptions options;
  options.mode = centre_mode_in_plane(spatial.saddle, 2);
  const LyapunovOrbit orbit = lyapunov_orbit(*spatial.system, spatial.saddle, h, options);
  const LyapunovOrbit reference = lyapunov_orbit(*planar.system, planar.saddle, h);
  ASSERT_TRUE(orbit.summary.converged()) << orbit.summary.BriefReport();
  ASSERT_TRUE(reference.summary.converged()) << reference.summary.BriefReport();
  EXPECT_EQ(orbit.mode, options.mode);
  EXPECT_EQ(orbit.section_coordinates.size(), 5);
  EXPECT_NEAR(orbit.period, reference.period, 1e-10 * reference.period);
  const Eigen::VectorXd& z = orbit.initial_state;
  EXPECT_LE(std::max(std::abs(z[2]), std::abs(z[5])), 1e-12);
  // Its start (on another section: q_k of the spatial normal form) lies on the planar orbit:
  // the planar flow brings it back after the planar orbit's period, at the planar energy.
  const State in_plane(z[0], z[1], z[3], z[4]);
  EXPECT_NEAR(planar.system->hamiltonian(in_plane), reference.hamiltonian, 1e-12);
  const TwoDofFlowResult back = integrate(*planar.system, in_plane, 0.0, reference.period, {},
                                          LyapunovOrbitOptions::default_flow());
  ASSERT_TRUE(back.ok()) << back.message;
  EXPECT_LE((back.z_final - in_plane).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(orbit.multipliers[0].real(), reference.multipliers[0].real(),
              1e-7 * reference.multipliers[0].real());
  ASSERT_EQ(orbit.other_multipliers.size(), 2u);
  for (const auto& m : orbit.other_multipliers) EXPECT_NEAR(std::abs(m), 1.0, 1e-8) << m;
}

// The out-of-plane mode: the differential correction's orbit is the vertical family's orbit
// at the same energy (collocation, continued in h), periodic on the flow, out of the plane.
TEST(LyapunovOrbit, TheVerticalModeIsItsFamilysOrbit) {
  const testing::GeneralSaddle spatial = spatial_l1();
  const double h = 1e-3;
  LyapunovOrbitOptions options;
  options.mode = centre_mode_out_of_plane(spatial.saddle, 2);
  const LyapunovOrbit orbit = lyapunov_orbit(*spatial.system, spatial.saddle, h, options);
  ASSERT_TRUE(orbit.summary.converged()) << orbit.summary.BriefReport();
  EXPECT_LE(orbit.periodicity_residual, 1e-9);
  EXPECT_NEAR(orbit.energy, h, 1e-11);
  const CentreModeFamily family =
      centre_mode_family(*spatial.system, spatial.saddle, options.mode, 1e-5, h);
  ASSERT_TRUE(family.complete) << family.message;
  EXPECT_EQ(family.family.orbits.back().parameter, h);
  EXPECT_NEAR(orbit.period, family.family.orbits.back().period, 1e-8 * orbit.period);
  // Out of the plane: |z| and |pz| of the start are the orbit's size, not round-off.
  const Eigen::VectorXd dz = orbit.initial_state - spatial.saddle.state();
  EXPECT_GT(std::abs(dz[5]), 0.5 * dz.cwiseAbs().maxCoeff());
  EXPECT_GT(orbit.multipliers[0].real(), 10.0);
  ASSERT_EQ(orbit.other_multipliers.size(), 2u);
}

TEST(LyapunovOrbit, TheSpatialProblemRejectsAModeOutsideItsCentreModes) {
  const testing::GeneralSaddle spatial = spatial_l1();
  LyapunovOrbitOptions options;
  options.mode = 3;
  try {
    lyapunov_orbit(*spatial.system, spatial.saddle, 1e-3, options);
    FAIL() << "mode 3 of a 3-DOF saddle was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(1 .. 2)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(lyapunov_section_state(spatial.saddle, 1, Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  const Eigen::VectorXd z = lyapunov_section_state(spatial.saddle, 1, Eigen::VectorXd::Zero(5));
  EXPECT_EQ(z, spatial.saddle.state());
}

}  // namespace
}  // namespace escape
