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
#include "escape/core/models/pcr3bp.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

struct System {
  std::unique_ptr<DynamicalSystem> system;
  Saddle saddle;
};

System ball_system(double omega) {
  System s;
  s.system = make_system(BallOnSurface(testing::ball(omega, 0.0)));
  s.saddle = analyze_saddle(*s.system, State::Zero());
  return s;
}

System pcr3bp_l1() {
  Pcr3bpParameters p;
  p.mu = kSunJupiterMu;
  System s;
  s.system = make_system(Pcr3bp(p));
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

// The family by pseudo-arclength continuation in h: complete, periods growing with h, each
// point an orbit of its own energy; resampled at given energies it matches a direct
// correction there.
TEST(LyapunovFamily, RotatingBallFromSmallToLargeEnergy) {
  const System s = ball_system(1.0);
  LyapunovFamilyOptions options;
  const LyapunovFamily family = lyapunov_family(*s.system, s.saddle, 1e-4, 0.02, options);
  ASSERT_TRUE(family.complete) << family.message;
  ASSERT_GE(family.orbits.size(), 3u);
  EXPECT_NEAR(family.orbits.back().energy, 0.02, 1e-10);
  for (std::size_t i = 0; i < family.orbits.size(); ++i) {
    const LyapunovOrbit& o = family.orbits[i];
    EXPECT_LE(o.periodicity_residual, 1e-8) << i;
    if (i > 0) {
      EXPECT_GT(o.energy, family.orbits[i - 1].energy);
    }
  }
  options.orbits = 3;
  const LyapunovFamily resampled = lyapunov_family(*s.system, s.saddle, 1e-4, 0.02, options);
  ASSERT_TRUE(resampled.complete) << resampled.message;
  ASSERT_EQ(resampled.orbits.size(), 3u);
  const LyapunovOrbit direct = lyapunov_orbit(*s.system, s.saddle, 0.02);
  ASSERT_TRUE(direct.summary.converged()) << direct.summary.BriefReport();
  EXPECT_NEAR(resampled.orbits[2].period, direct.period, 1e-10);
  EXPECT_LE((resampled.orbits[2].initial_state - direct.initial_state).norm(), 1e-9);
  EXPECT_NEAR(resampled.orbits[1].energy, 0.5 * (1e-4 + 0.02), 1e-12);
}

// The Sun-Jupiter L1 family over AUTO-07p's range (to its E = -1.5, h = 0.01985) in a few
// dozen steps, with AUTO's NTST = 100 periods (tests/benchmarks/data/
// auto07p_sj_l1_lyapunov.csv; AUTO's NTST 50 and 100 differ by 4e-9) at its energies
// E = |v|^2 / 2 - (x^2 + y^2) / 2 - (1 - mu) / r1 - mu / r2 - mu (1 - mu) / 2, and every
// orbit periodic on the true flow.
TEST(LyapunovFamily, SunJupiterL1MatchesAuto07p) {
  const System s = pcr3bp_l1();
  const double mu = kSunJupiterMu, x = s.saddle.state()[0];
  const double energy_l1 =
      -(0.5 * x * x + (1.0 - mu) / std::abs(x + mu) + mu / std::abs(x - 1.0 + mu)) -
      0.5 * mu * (1.0 - mu);
  struct Point {
    double energy, period;
  };
  const Point points[] = {
      {-1.5183057778, 2.9395544537}, {-1.5114704849, 3.2930811489}, {-1.4999999214, 5.1229567974}};
  LyapunovFamilyOptions options;
  for (const Point& p : points) options.energies.push_back(p.energy - energy_l1);
  const LyapunovFamily family =
      lyapunov_family(*s.system, s.saddle, 1e-4, options.energies.back(), options);
  ASSERT_TRUE(family.complete) << family.message;
  EXPECT_LE(family.continuation.steps, 30) << family.message;
  ASSERT_EQ(family.orbits.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const LyapunovOrbit& o = family.orbits[i];
    EXPECT_NEAR(o.period, points[i].period, 1e-8 * points[i].period) << i;
    EXPECT_NEAR(o.energy, options.energies[i], 1e-12) << i;
    EXPECT_LE(o.periodicity_residual, 1e-9) << i;
  }
}

// Far along the Sun-Jupiter L1 family (multipliers ~2000-4000, close approaches to Jupiter)
// 40 intervals miss the true flow: without doublings the family says so (not complete, the
// orbits "not periodic on the flow"); with them it is recomputed on 80 intervals and every
// orbit passes the check.
TEST(LyapunovFamily, MeshIsDoubledUntilTheOrbitsArePeriodicOnTheFlow) {
  const System s = pcr3bp_l1();
  LyapunovFamilyOptions options;
  options.orbits = 3;
  options.max_mesh_doublings = 0;
  const LyapunovFamily coarse = lyapunov_family(*s.system, s.saddle, 0.05, 0.15, options);
  EXPECT_FALSE(coarse.complete) << coarse.message;
  EXPECT_TRUE(std::any_of(coarse.orbits.begin(), coarse.orbits.end(), [](const LyapunovOrbit& o) {
    return o.summary.stop == LyapunovStop::kNotPeriodic;
  }));
  options.max_mesh_doublings = 2;
  const LyapunovFamily fine = lyapunov_family(*s.system, s.saddle, 0.05, 0.15, options);
  ASSERT_TRUE(fine.complete) << fine.message;
  EXPECT_NE(fine.message.find("mesh doubled"), std::string::npos) << fine.message;
  ASSERT_EQ(fine.orbits.size(), 3u);
  for (const LyapunovOrbit& o : fine.orbits) {
    EXPECT_EQ(o.summary.stop, LyapunovStop::kConverged) << o.summary.BriefReport();
    EXPECT_LE(o.periodicity_residual, 1e-6 * o.initial_state.cwiseAbs().maxCoeff());
    EXPECT_GT(o.multipliers[0].real(), 500.0);
  }
}

// The multipliers of an orbit from an independent computation: the variational equations by
// ARKODE's Fehlberg 8 (the library uses DOP853) over a period from the orbit's state at T / 16
// (the library chooses its own base point), sorted by modulus.
std::vector<std::complex<double>> variational_multipliers(const DynamicalSystem& system,
                                                          const LyapunovOrbit& orbit) {
  FlowOptions flow;
  flow.method = FlowMethod::kFehlberg8;
  flow.relative_tolerance = 1e-13;
  flow.absolute_tolerance = 1e-15;
  const double t0 = orbit.period / 16.0;
  const FlowResult to_base = integrate(system, orbit.initial_state, 0.0, t0, {}, flow);
  EXPECT_TRUE(to_base.ok()) << to_base.message;
  const VariationalResult r = integrate_variational(system, to_base.z_final, Matrix4::Identity(),
                                                    t0, t0 + orbit.period, {}, flow);
  EXPECT_TRUE(r.flow.ok()) << r.flow.message;
  const Eigen::Vector4cd eig = Matrix4(r.tangents_final).eigenvalues();
  std::vector<std::complex<double>> values(eig.data(), eig.data() + 4);
  std::sort(values.begin(), values.end(),
            [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  return values;
}

// Far along the Sun-Jupiter L1 family (h = 0.05 and 0.2, periods ~8, multipliers 628 and
// 5199) the initial state is the close approach to Jupiter, where the monodromy has entries
// ~1e8: there the collocation's product gave the trivial pair 1.19, 0.81 and
// lambda_u lambda_s = 0.69 (h = 0.05), -3.6 (h = 0.2), yet "converged". Every orbit keeps the
// structure of a Hamiltonian orbit to 1e-6 and matches the independent variational integration.
TEST(LyapunovFamily, FarSunJupiterMultipliersKeepTheSymplecticStructure) {
  const System s = pcr3bp_l1();
  LyapunovFamilyOptions options;
  options.energies = {0.05, 0.2};
  const LyapunovFamily family = lyapunov_family(*s.system, s.saddle, 1e-4, 0.2, options);
  ASSERT_TRUE(family.complete) << family.message;
  ASSERT_EQ(family.orbits.size(), 2u);
  for (const LyapunovOrbit& o : family.orbits) {
    ASSERT_TRUE(o.summary.converged()) << o.summary.BriefReport();
    const auto& m = o.multipliers;
    EXPECT_GT(m[0].real(), 500.0) << o.energy;
    EXPECT_LE(std::abs(m[0] * m[3] - 1.0), 1e-6) << o.energy << ": " << m[0] << " " << m[3];
    EXPECT_LE(std::abs(m[1] - 1.0), 1e-6) << o.energy << ": " << m[1];
    EXPECT_LE(std::abs(m[2] - 1.0), 1e-6) << o.energy << ": " << m[2];
    EXPECT_LE(o.summary.multiplier_error, 1e-6) << o.summary.BriefReport();
    EXPECT_GE(o.summary.multiplier_error, std::abs(m[0] * m[3] - 1.0));
    const std::vector<std::complex<double>> reference = variational_multipliers(*s.system, o);
    EXPECT_LE(std::abs(m[0] - reference[0]), 1e-6 * std::abs(reference[0])) << o.energy;
    EXPECT_LE(std::abs(m[3] - reference[3]), 1e-6 * std::abs(reference[3])) << o.energy;
    // The stable tube's monodromy at z0 is the flow's too: the flow direction is its
    // eigenvector to the accuracy of the integration.
    const State f = s.system->vector_field(o.initial_state);
    EXPECT_LE((o.monodromy * f - f).norm(), 1e-6 * f.norm()) << o.energy;
  }
}

// The check refuses convergence when the monodromy is not accurate enough: with the
// variational equations integrated to 1e-8 instead of 1e-13, the h = 0.2 orbit's multipliers
// miss by ~3e-5, so it is "multipliers inaccurate" and the family is not complete.
TEST(LyapunovFamily, InaccurateMultipliersAreNotConverged) {
  const System s = pcr3bp_l1();
  LyapunovFamilyOptions options;
  options.energies = {0.2};
  options.monodromy_flow.relative_tolerance = 1e-8;
  options.monodromy_flow.absolute_tolerance = 1e-10;
  const LyapunovFamily family = lyapunov_family(*s.system, s.saddle, 1e-4, 0.2, options);
  EXPECT_FALSE(family.complete) << family.message;
  EXPECT_NE(family.message.find("some orbits did not converge"), std::string::npos)
      << family.message;
  ASSERT_EQ(family.orbits.size(), 1u);
  const LyapunovOrbit& o = family.orbits[0];
  EXPECT_EQ(o.summary.stop, LyapunovStop::kInaccurateMultipliers) << o.summary.BriefReport();
  EXPECT_FALSE(o.summary.converged());
  EXPECT_GT(o.summary.multiplier_error, o.summary.multiplier_tolerance);
  EXPECT_EQ(o.summary.multiplier_tolerance, 1e-6);
  EXPECT_EQ(to_string(o.summary.stop), "multipliers inaccurate");
  EXPECT_NE(o.summary.BriefReport().find("multiplier error"), std::string::npos);
  // The orbit itself is as periodic as ever: only its multipliers are refused.
  EXPECT_LE(o.periodicity_residual, 1e-6 * o.initial_state.cwiseAbs().maxCoeff());
}

// At h = 1e-14 the difference H(z0) - H(L1) (H ~ -1.52) keeps only two digits; every orbit
// must still have the energy asked for, to energy_tolerance relative to h. The quadratic
// energy H2(dz), exact up to O(|dz|^3) ~ 1e-7 h here, checks it independently.
TEST(LyapunovFamily, TinyEnergiesAreMetToTheRelativeTolerance) {
  const System s = pcr3bp_l1();
  const double h_start = 1e-14, h_end = 1e-13;
  for (const int orbits : {0, 4}) {
    LyapunovFamilyOptions options;
    options.orbits = orbits;
    const LyapunovFamily family = lyapunov_family(*s.system, s.saddle, h_start, h_end, options);
    ASSERT_TRUE(family.complete) << family.message;
    ASSERT_GE(family.orbits.size(), 2u);
    for (std::size_t i = 0; i < family.orbits.size(); ++i) {
      const LyapunovOrbit& o = family.orbits[i];
      const double asked = orbits == 0 ? family.branch.points[i].parameter
                                       : h_start + (h_end - h_start) * i / (orbits - 1);
      ASSERT_TRUE(o.summary.converged()) << o.summary.BriefReport();
      EXPECT_LE(std::abs(o.energy - asked), options.orbit.energy_tolerance * asked)
          << "orbits " << orbits << " #" << i << ": h " << o.energy << " asked " << asked;
      EXPECT_LE(o.summary.energy_error, options.orbit.energy_tolerance);
      const double quadratic =
          s.saddle.linearization.quadratic_energy(o.initial_state - s.saddle.state());
      EXPECT_NEAR(quadratic, asked, 1e-6 * asked) << "orbits " << orbits << " #" << i;
    }
  }
}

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
  const auto damped = make_system(BallOnSurface(testing::ball(0.0, 0.5)));
  const Saddle saddle = analyze_saddle(*damped, State::Zero());
  try {
    lyapunov_orbit(*damped, saddle, 0.01);
    FAIL() << "a damped system was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not conservative"), std::string::npos) << e.what();
  }
  EXPECT_THROW(lyapunov_family(*s.system, s.saddle, 0.01, 0.01), std::invalid_argument);
  LyapunovOrbitOptions no_multiplier_tolerance;
  no_multiplier_tolerance.multiplier_tolerance = 0.0;
  EXPECT_THROW(lyapunov_orbit(*s.system, s.saddle, 0.01, no_multiplier_tolerance),
               std::invalid_argument);
  // Counts past what fits in memory are refused before anything is allocated.
  LyapunovFamilyOptions too_many;
  too_many.orbits = LyapunovFamilyOptions::kMaxOrbits + 1;
  try {
    lyapunov_family(*s.system, s.saddle, 0.01, 0.02, too_many);
    FAIL() << "orbits above the maximum were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("orbits = 100001"), std::string::npos) << e.what();
  }
  LyapunovFamilyOptions fine_mesh;
  fine_mesh.continuation.collocation.intervals = CollocationOptions::kMaxIntervals + 1;
  EXPECT_THROW(lyapunov_family(*s.system, s.saddle, 0.01, 0.02, fine_mesh), std::invalid_argument);
  LyapunovFamilyOptions long_family;
  long_family.continuation.max_steps = PeriodicFamilyOptions::kMaxSteps + 1;
  EXPECT_THROW(lyapunov_family(*s.system, s.saddle, 0.01, 0.02, long_family),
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
