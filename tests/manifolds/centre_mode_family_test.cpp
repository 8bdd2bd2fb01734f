#include "escape/manifolds/centre_mode_family.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "escape/core/flow.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/manifolds/lyapunov_orbit.hpp"
#include "manifold_test_support.hpp"

namespace escape {
namespace {

using Eigen::VectorXd;

struct EarthMoonL1 {
  std::unique_ptr<DynamicalSystem> system;
  Saddle saddle;
  double h_star = 0.0;
};

EarthMoonL1 earth_moon_l1() {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve({{"preset", "earth-moon"}});
  EarthMoonL1 e;
  e.system = entry.make_system(values);
  e.saddle = analyze_saddle(*e.system, find_equilibrium(entry, values, "L1").guess);
  e.h_star = e.system->hamiltonian(e.saddle.state());
  return e;
}

// AUTO-07p's special points of the Earth-Moon L1 planar Lyapunov family
// (tests/benchmarks/data/auto07p_em_l1_halo_bifurcation.csv, docs/continuation.md): label ->
// (E, period) of its NTST 100 run.
std::map<std::string, std::pair<double, double>> auto_table() {
  std::ifstream in(ESCAPE_AUTO_HALO_TABLE);
  EXPECT_TRUE(in.good()) << ESCAPE_AUTO_HALO_TABLE;
  std::map<std::string, std::pair<double, double>> table;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string ntst, label, point, type, e, jacobi, period;
    std::getline(row, ntst, ',');
    std::getline(row, label, ',');
    std::getline(row, point, ',');
    std::getline(row, type, ',');
    std::getline(row, e, ',');
    std::getline(row, jacobi, ',');
    std::getline(row, period, ',');
    if (ntst == "100") table[label] = {std::stod(e), std::stod(period)};
  }
  return table;
}

// The planar family of Earth-Moon L1 stays in z = p_z = 0; its vertical pair passes +1 at
// the halo bifurcation (BP1) and again at BP2 (the axial family): energies within 1e-8 of
// AUTO-07p's (which prints 11 digits), periods within 1e-8 relative, and BP1's Jacobi
// constant C = -2E - mu (1 - mu) is the 3.1743 of the literature.
TEST(manifoldsCentreModeFamily, EarthMoonPlanarBranchPointsMatchAuto) {
  const EarthMoonL1 em = earth_moon_l1();
  const auto table = auto_table();
  ASSERT_EQ(table.count("BP1"), 1u);
  ASSERT_EQ(table.count("BP2"), 1u);
  EXPECT_NEAR(em.h_star, table.at("L1").first, 1e-10);
  const int planar = centre_mode_in_plane(em.saddle, 2);
  const int vertical = centre_mode_out_of_plane(em.saddle, 2);
  EXPECT_NE(planar, vertical);
  const CentreModeFamily f = centre_mode_family(*em.system, em.saddle, planar, 1e-4, 0.09);
  ASSERT_TRUE(f.complete) << f.message;
  // Every orbit's multipliers (from the variational equations) keep the Hamiltonian
  // structure: pairs' products and the trivial pair at 1.
  ASSERT_EQ(f.multipliers.size(), f.family.orbits.size());
  EXPECT_LE(f.max_multiplier_error, 1e-6);
  for (const FloquetMultipliers& m : f.multipliers) {
    EXPECT_LE(m.error, 1e-6);
    EXPECT_NEAR(m.trivial.first, 1.0, 1e-6);
    EXPECT_NEAR(m.trivial.second, 1.0, 1e-6);
  }
  for (const PeriodicOrbitSolution& o : f.family.orbits) {
    EXPECT_EQ(o.values.row(2).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(o.values.row(5).cwiseAbs().maxCoeff(), 0.0);
  }
  std::vector<const FloquetSpecialPoint*> bps;
  for (const FloquetSpecialPoint& p : f.special_points) {
    if (p.type == FloquetPointType::kBranchPoint) bps.push_back(&p);
  }
  ASSERT_EQ(bps.size(), 2u);
  const double mu = 0.01215;
  for (std::size_t k = 0; k < bps.size(); ++k) {
    const auto& [e_auto, t_auto] = table.at(k == 0 ? "BP1" : "BP2");
    const FloquetSpecialPoint& p = *bps[k];
    EXPECT_TRUE(p.located()) << p.message;
    const double e = em.h_star + p.orbit.parameter;
    EXPECT_NEAR(e, e_auto, 1e-8) << p.message;
    EXPECT_NEAR(p.orbit.period, t_auto, 1e-8 * t_auto) << p.message;
    // The pair that passes +1 is the vertical one (the planar pair is hyperbolic, ~1e3).
    ASSERT_EQ(p.multipliers.traces.size(), 2u);
    EXPECT_EQ(p.pair, 1);
    EXPECT_GT(p.multipliers.traces[0], 100.0);
    if (k == 0) {
      EXPECT_NEAR(-2.0 * e - mu * (1.0 - mu), 3.1743, 5e-5);
    }
  }
}

// The states where the orbit crosses y = 0 (tau by bisection between the sign changes of a
// 400-point grid).
std::vector<VectorXd> xz_plane_crossings(const PeriodicOrbitSolution& o) {
  std::vector<VectorXd> crossings;
  const int grid = 400;
  for (int i = 0; i < grid; ++i) {
    double a = static_cast<double>(i) / grid, b = static_cast<double>(i + 1) / grid;
    double ya = o.at(a)[1];
    if (!(ya * o.at(b)[1] < 0.0) && ya != 0.0) continue;
    for (int it = 0; it < 60; ++it) {
      const double c = 0.5 * (a + b);
      if (ya * o.at(c)[1] <= 0.0) {
        b = c;
      } else {
        a = c;
        ya = o.at(c)[1];
      }
    }
    crossings.push_back(o.at(0.5 * (a + b)));
  }
  return crossings;
}

// Branch switching at BP1 onto the halo families: the amplitudes +-1e-3 give two branches,
// continued 0.01 in h beyond BP1, that are mirror images in z (R x_north(tau) = x_south(tau),
// same period), leave the plane, and are symmetric w.r.t. the xz-plane: each orbit crosses
// y = 0 twice, perpendicularly (p_x = p_z = 0 there, the fixed set of the reversing symmetry
// (x, y, z, p_x, p_y, p_z, t) -> (x, -y, z, -p_x, p_y, -p_z, -t)).
TEST(manifoldsCentreModeFamily, EarthMoonHaloBranchesAreMirrorImagesAndXzSymmetric) {
  const EarthMoonL1 em = earth_moon_l1();
  const int planar = centre_mode_in_plane(em.saddle, 2);
  const CentreModeFamily f = centre_mode_family(*em.system, em.saddle, planar, 1e-4, 0.0085);
  ASSERT_TRUE(f.complete) << f.message;
  ASSERT_FALSE(f.special_points.empty());
  const FloquetSpecialPoint& bp = f.special_points.front();
  ASSERT_EQ(bp.type, FloquetPointType::kBranchPoint);
  const VectorXd reflection = coordinate_reflection(3, 2);
  const double h_end = bp.orbit.parameter + 0.01;
  std::vector<PeriodicOrbitSolution> ends;
  for (const double amplitude : {1e-3, -1e-3}) {
    const CentreModeFamily halo = switched_centre_mode_family(*em.system, em.saddle, planar, bp,
                                                              reflection, amplitude, h_end);
    ASSERT_TRUE(halo.complete) << halo.message;
    const PeriodicOrbitSolution& last = halo.family.orbits.back();
    EXPECT_NEAR(last.parameter, h_end, 1e-14);
    EXPECT_GT(last.values.row(2).cwiseAbs().maxCoeff(), 0.02);
    EXPECT_LE(std::abs(last.unfolding), 1e-10);
    for (const PeriodicOrbitSolution* o : {&halo.family.orbits[1], &last}) {
      const std::vector<VectorXd> crossings = xz_plane_crossings(*o);
      ASSERT_EQ(crossings.size(), 2u);
      for (const VectorXd& x : crossings) {
        EXPECT_LE(std::abs(x[3]), 1e-9);
        EXPECT_LE(std::abs(x[5]), 1e-9);
      }
    }
    ends.push_back(last);
  }
  EXPECT_NEAR(ends[0].period, ends[1].period, 1e-10 * ends[0].period);
  for (double tau = 0.0; tau < 1.0; tau += 0.02) {
    const VectorXd mirrored = reflection.asDiagonal() * ends[0].at(tau);
    EXPECT_LE((mirrored - ends[1].at(tau)).cwiseAbs().maxCoeff(), 1e-9) << tau;
  }
}

// The vertical family starts at the vertical frequency: its first orbit has the period
// 2 pi / omega_z to O(h), its states leave the plane, and it is followed to h = 0.05.
TEST(manifoldsCentreModeFamily, EarthMoonVerticalFamilyStartsAtTheVerticalFrequency) {
  const EarthMoonL1 em = earth_moon_l1();
  const int vertical = centre_mode_out_of_plane(em.saddle, 2);
  const double omega = em.saddle.normal_form.omegas[static_cast<std::size_t>(vertical - 1)];
  const CentreModeFamily f = centre_mode_family(*em.system, em.saddle, vertical, 1e-5, 0.05);
  ASSERT_TRUE(f.complete) << f.message;
  const PeriodicOrbitSolution& first = f.family.orbits.front();
  EXPECT_NEAR(first.period, 2.0 * std::numbers::pi / omega, 1e-3 * first.period);
  EXPECT_GT(first.values.row(2).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT(f.family.orbits.back().values.row(2).cwiseAbs().maxCoeff(), 0.1);
  for (const PeriodicOrbitSolution& o : f.family.orbits) EXPECT_LE(std::abs(o.unfolding), 1e-10);
}

// AUTO-07p's halo family H1 from BP1 (tests/benchmarks/data/auto07p_em_l1_halo_family.csv,
// its NTST 100 run): our halo orbits at exactly AUTO's energies have its periods to 1e-8
// relative, and the larger of the two z excursions of our branch (max z, -min z) is AUTO's
// MAX z (its mesh points against our polynomial sampled at 4000 points) to 1e-5.
TEST(manifoldsCentreModeFamily, EarthMoonHaloFamilyMatchesAuto) {
  const EarthMoonL1 em = earth_moon_l1();
  std::ifstream in(ESCAPE_AUTO_HALO_FAMILY);
  ASSERT_TRUE(in.good()) << ESCAPE_AUTO_HALO_FAMILY;
  std::vector<std::array<double, 3>> rows;  // E, period, max z
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string point, e, period, max_z;
    std::getline(row, point, ',');
    std::getline(row, e, ',');
    std::getline(row, period, ',');
    std::getline(row, max_z, ',');
    rows.push_back({std::stod(e), std::stod(period), std::stod(max_z)});
  }
  ASSERT_EQ(rows.size(), 10u);
  const int planar = centre_mode_in_plane(em.saddle, 2);
  const CentreModeFamily f = centre_mode_family(*em.system, em.saddle, planar, 1e-4, 0.0085);
  ASSERT_TRUE(f.complete) << f.message;
  CentreModeFamilyOptions options;
  for (const auto& r : rows) options.continuation.report_parameters.push_back(r[0] - em.h_star);
  const double h_end = rows.back()[0] - em.h_star;
  const CentreModeFamily halo =
      switched_centre_mode_family(*em.system, em.saddle, planar, f.special_points.front(),
                                  coordinate_reflection(3, 2), 1e-3, h_end, options);
  ASSERT_TRUE(halo.complete) << halo.message;
  ASSERT_EQ(halo.family.reported.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const PeriodicOrbitSolution& o = halo.family.reported[k];
    EXPECT_NEAR(o.period, rows[k][1], 1e-8 * rows[k][1]) << k;
    double top = -INFINITY, bottom = INFINITY;
    for (int i = 0; i < 4000; ++i) {
      const double z = o.at(i / 4000.0)[2];
      top = std::max(top, z);
      bottom = std::min(bottom, z);
    }
    EXPECT_NEAR(std::max(top, -bottom), rows[k][2], 1e-5) << k;
  }
}

// A monodromy integrated too loosely (1e-6 instead of 1e-13) misses the structure by more
// than multiplier_tolerance: the family says so and is not complete.
TEST(manifoldsCentreModeFamily, InaccurateMultipliersMakeTheFamilyIncomplete) {
  const EarthMoonL1 em = earth_moon_l1();
  const int planar = centre_mode_in_plane(em.saddle, 2);
  CentreModeFamilyOptions options;
  options.monodromy_flow.relative_tolerance = 1e-6;
  options.monodromy_flow.absolute_tolerance = 1e-8;
  const CentreModeFamily f =
      centre_mode_family(*em.system, em.saddle, planar, 1e-4, 0.0075, options);
  EXPECT_EQ(f.family.summary.stop, PeriodicFamilyStop::kTargetReached);
  EXPECT_FALSE(f.complete) << f.message;
  EXPECT_GT(f.max_multiplier_error, options.multiplier_tolerance);
  EXPECT_NE(f.message.find("multipliers inaccurate"), std::string::npos) << f.message;
}

TEST(manifoldsCentreModeFamily, BadInputIsRejected) {
  const EarthMoonL1 em = earth_moon_l1();
  EXPECT_THROW(centre_mode_in_plane(em.saddle, 3), std::invalid_argument);
  EXPECT_THROW(coordinate_reflection(3, -1), std::invalid_argument);
  EXPECT_THROW(centre_mode_problem(*em.system, em.saddle, 0), std::invalid_argument);
  EXPECT_THROW(centre_mode_problem(*em.system, em.saddle, 3), std::invalid_argument);
  EXPECT_THROW(centre_mode_family(*em.system, em.saddle, 1, 1e-3, 1e-3), std::invalid_argument);
  EXPECT_THROW(centre_mode_family(*em.system, em.saddle, 1, -1e-3, 1e-2), std::invalid_argument);
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues damped =
      entry.resolve({{"preset", "earth-moon"}, {"drag", "internal"}, {"c_h", "0.01"}});
  const auto system = entry.make_system(damped);
  EXPECT_THROW(centre_mode_problem(*system, em.saddle, 1), std::invalid_argument);
}

// ---- Two degrees of freedom: the Lyapunov family is the family of the one centre mode. ----

struct TwoDof {
  std::unique_ptr<DynamicalSystem> system;
  Saddle saddle;
  // The same model on the 2-DOF stack, for the independent checks.
  std::unique_ptr<TwoDofSystem> system_2;
  TwoDofSaddle saddle_2;
};

TwoDof rotating_ball() {
  TwoDof s;
  s.system = make_system(BallOnSurface(testing::ball(1.0, 0.0)));
  s.saddle = analyze_saddle(*s.system, VectorXd::Zero(4));
  s.system_2 = make_two_dof_system(BallOnSurface(testing::ball(1.0, 0.0)));
  s.saddle_2 = analyze_saddle(*s.system_2, State::Zero());
  return s;
}

TwoDof sun_jupiter_l1() {
  Pcr3bpParameters p;
  p.mu = kSunJupiterMu;
  TwoDof s;
  s.system = make_system(Pcr3bp(p));
  s.saddle = analyze_saddle(*s.system, VectorXd(Pcr3bp::lagrange_point(p.mu, 1)));
  s.system_2 = make_two_dof_system(Pcr3bp(p));
  s.saddle_2 = analyze_saddle(*s.system_2, Pcr3bp::lagrange_point(p.mu, 1));
  return s;
}

std::vector<double> evenly(double a, double b, int n) {
  std::vector<double> at;
  for (int k = 0; k < n; ++k) at.push_back(k + 1 == n ? b : a + (b - a) * k / (n - 1));
  return at;
}

// The family by pseudo-arclength continuation in h: complete, periods growing with h, each
// orbit periodic on the true flow; resampled at given energies its last orbit is the one the
// 2-DOF stack's differential correction finds at that energy (lyapunov_orbit).
TEST(manifoldsCentreModeFamilyTwoDof, RotatingBallFromSmallToLargeEnergy) {
  const TwoDof s = rotating_ball();
  CentreModeFamilyOptions options;
  const CentreModeFamily family = centre_mode_family(*s.system, s.saddle, 1, 1e-4, 0.02, options);
  ASSERT_TRUE(family.complete) << family.message;
  const auto& orbits = family.family.orbits;
  ASSERT_GE(orbits.size(), 3u);
  EXPECT_EQ(orbits.back().parameter, 0.02);
  for (std::size_t i = 0; i < orbits.size(); ++i) {
    EXPECT_LE(family.periodicity[i].residual, 1e-8) << i;
    if (i > 0) {
      EXPECT_GT(orbits[i].parameter, orbits[i - 1].parameter);
    }
  }
  options.continuation.report_parameters = evenly(1e-4, 0.02, 3);
  const CentreModeFamily resampled =
      centre_mode_family(*s.system, s.saddle, 1, 1e-4, 0.02, options);
  ASSERT_TRUE(resampled.complete) << resampled.message;
  ASSERT_EQ(resampled.family.reported.size(), 3u);
  const LyapunovOrbit direct = lyapunov_orbit(*s.system_2, s.saddle, 0.02);
  ASSERT_TRUE(direct.summary.converged()) << direct.summary.BriefReport();
  const PeriodicOrbitSolution& last = resampled.family.reported[2];
  EXPECT_NEAR(last.period, direct.period, 1e-10);
  EXPECT_LE((s.saddle.state() + last.initial_state() - VectorXd(direct.initial_state)).norm(),
            1e-9);
  EXPECT_EQ(resampled.family.reported[1].parameter, 0.5 * (1e-4 + 0.02));
}

// The Sun-Jupiter L1 family over AUTO-07p's range (to its E = -1.5, h = 0.01985) in a few
// dozen steps, with AUTO's NTST = 100 periods (tests/benchmarks/data/
// auto07p_sj_l1_lyapunov.csv; AUTO's NTST 50 and 100 differ by 4e-9) at its energies
// E = |v|^2 / 2 - (x^2 + y^2) / 2 - (1 - mu) / r1 - mu / r2 - mu (1 - mu) / 2, every orbit
// periodic on the true flow, and no special point (one hyperbolic pair, far from +-1).
TEST(manifoldsCentreModeFamilyTwoDof, SunJupiterL1MatchesAuto07p) {
  const TwoDof s = sun_jupiter_l1();
  const double mu = kSunJupiterMu, x = s.saddle.state()[0];
  const double energy_l1 =
      -(0.5 * x * x + (1.0 - mu) / std::abs(x + mu) + mu / std::abs(x - 1.0 + mu)) -
      0.5 * mu * (1.0 - mu);
  struct Point {
    double energy, period;
  };
  const Point points[] = {
      {-1.5183057778, 2.9395544537}, {-1.5114704849, 3.2930811489}, {-1.4999999214, 5.1229567974}};
  CentreModeFamilyOptions options;
  for (const Point& p : points)
    options.continuation.report_parameters.push_back(p.energy - energy_l1);
  const CentreModeFamily family = centre_mode_family(
      *s.system, s.saddle, 1, 1e-4, options.continuation.report_parameters.back(), options);
  ASSERT_TRUE(family.complete) << family.message;
  EXPECT_LE(family.family.summary.steps, 30) << family.message;
  EXPECT_TRUE(family.special_points.empty());
  ASSERT_EQ(family.family.reported.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const PeriodicOrbitSolution& o = family.family.reported[i];
    EXPECT_NEAR(o.period, points[i].period, 1e-8 * points[i].period) << i;
    EXPECT_LE(family.reported_periodicity[i].residual, 1e-9) << i;
    ASSERT_EQ(family.reported_multipliers[i].pairs.size(), 1u);
  }
}

// Far along the Sun-Jupiter L1 family (multipliers ~2000-4000, close approaches to Jupiter)
// 40 intervals miss the true flow: without doublings the family says so (not complete, orbits
// not periodic on the flow); with them it is recomputed on 80 intervals and every orbit passes.
TEST(manifoldsCentreModeFamilyTwoDof, MeshIsDoubledUntilTheOrbitsArePeriodicOnTheFlow) {
  const TwoDof s = sun_jupiter_l1();
  CentreModeFamilyOptions options;
  options.continuation.report_parameters = evenly(0.05, 0.15, 3);
  options.max_mesh_doublings = 0;
  const CentreModeFamily coarse = centre_mode_family(*s.system, s.saddle, 1, 0.05, 0.15, options);
  EXPECT_FALSE(coarse.complete) << coarse.message;
  EXPECT_NE(coarse.message.find("not periodic on the flow"), std::string::npos) << coarse.message;
  EXPECT_EQ(coarse.mesh_intervals, 40);
  options.max_mesh_doublings = 2;
  const CentreModeFamily fine = centre_mode_family(*s.system, s.saddle, 1, 0.05, 0.15, options);
  ASSERT_TRUE(fine.complete) << fine.message;
  EXPECT_NE(fine.message.find("mesh doubled"), std::string::npos) << fine.message;
  EXPECT_GT(fine.mesh_intervals, 40);
  ASSERT_EQ(fine.family.reported.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(fine.reported_periodicity[i].periodic) << i;
    EXPECT_GT(fine.reported_multipliers[i].pairs.front().first.real(), 500.0) << i;
  }
}

// Far along the Sun-Jupiter L1 family (h = 0.05 and 0.2, multipliers 628 and 5199) the orbits'
// multipliers keep the structure of a Hamiltonian orbit to 1e-6 and match an independent
// computation: the 2-DOF stack's variational equations by ARKODE's Fehlberg 8 over a period
// from the orbit's state at T / 16.
TEST(manifoldsCentreModeFamilyTwoDof, FarSunJupiterMultipliersKeepTheSymplecticStructure) {
  const TwoDof s = sun_jupiter_l1();
  CentreModeFamilyOptions options;
  options.continuation.report_parameters = {0.05, 0.2};
  const CentreModeFamily family = centre_mode_family(*s.system, s.saddle, 1, 1e-4, 0.2, options);
  ASSERT_TRUE(family.complete) << family.message;
  ASSERT_EQ(family.family.reported.size(), 2u);
  FlowOptions flow;
  flow.method = FlowMethod::kFehlberg8;
  flow.relative_tolerance = 1e-13;
  flow.absolute_tolerance = 1e-15;
  for (std::size_t i = 0; i < 2; ++i) {
    const PeriodicOrbitSolution& o = family.family.reported[i];
    const FloquetMultipliers& m = family.reported_multipliers[i];
    ASSERT_EQ(m.pairs.size(), 1u);
    const auto [u, st] = m.pairs[0];
    EXPECT_GT(u.real(), 500.0) << o.parameter;
    EXPECT_LE(std::abs(u * st - 1.0), 1e-6) << o.parameter << ": " << u << " " << st;
    EXPECT_LE(std::abs(m.trivial.first - 1.0), 1e-6) << o.parameter;
    EXPECT_LE(std::abs(m.trivial.second - 1.0), 1e-6) << o.parameter;
    EXPECT_LE(m.error, 1e-6) << o.parameter;
    const State z0 = State(s.saddle.state() + o.initial_state());
    const double t0 = o.period / 16.0;
    const TwoDofFlowResult to_base = integrate(*s.system_2, z0, 0.0, t0, {}, flow);
    ASSERT_TRUE(to_base.ok()) << to_base.message;
    const TwoDofVariationalResult r = integrate_variational(
        *s.system_2, to_base.z_final, Matrix4::Identity(), t0, t0 + o.period, {}, flow);
    ASSERT_TRUE(r.flow.ok()) << r.flow.message;
    const Eigen::Vector4cd eig = Matrix4(r.tangents_final).eigenvalues();
    std::vector<std::complex<double>> reference(eig.data(), eig.data() + 4);
    std::sort(reference.begin(), reference.end(),
              [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
    EXPECT_LE(std::abs(u - reference[0]), 1e-6 * std::abs(reference[0])) << o.parameter;
    EXPECT_LE(std::abs(st - reference[3]), 1e-6 * std::abs(reference[3])) << o.parameter;
  }
}

// The check refuses a family whose monodromies are not accurate enough: with the variational
// equations integrated to 1e-8 instead of 1e-13 the h = 0.2 orbit's multipliers miss by
// ~3e-5, so the family is not complete, though its orbits are as periodic as ever.
TEST(manifoldsCentreModeFamilyTwoDof, InaccurateMultipliersMakeTheFamilyIncomplete) {
  const TwoDof s = sun_jupiter_l1();
  CentreModeFamilyOptions options;
  options.continuation.report_parameters = {0.2};
  options.monodromy_flow.relative_tolerance = 1e-8;
  options.monodromy_flow.absolute_tolerance = 1e-10;
  const CentreModeFamily family = centre_mode_family(*s.system, s.saddle, 1, 1e-4, 0.2, options);
  EXPECT_FALSE(family.complete) << family.message;
  EXPECT_NE(family.message.find("multipliers inaccurate"), std::string::npos) << family.message;
  ASSERT_EQ(family.family.reported.size(), 1u);
  EXPECT_GT(family.reported_multipliers[0].error, options.multiplier_tolerance);
  EXPECT_TRUE(family.reported_periodicity[0].periodic);
}

// At h ~ 1e-14 the difference H(z0) - H(L1) (H ~ -1.52) keeps only two digits; every orbit
// must still have the energy asked for. The quadratic energy H2(dz) of the 2-DOF saddle,
// exact up to O(|dz|^3) ~ 1e-7 h here, checks it independently.
TEST(manifoldsCentreModeFamilyTwoDof, TinyEnergiesAreMet) {
  const TwoDof s = sun_jupiter_l1();
  const double h_start = 2e-14, h_end = 1e-13;
  for (const bool every_orbit : {true, false}) {
    CentreModeFamilyOptions options;
    if (!every_orbit) options.continuation.report_parameters = evenly(h_start, h_end, 4);
    const CentreModeFamily family =
        centre_mode_family(*s.system, s.saddle, 1, h_start, h_end, options);
    ASSERT_TRUE(family.complete) << family.message;
    const auto& orbits = every_orbit ? family.family.orbits : family.family.reported;
    ASSERT_GE(orbits.size(), 2u);
    for (std::size_t i = 0; i < orbits.size(); ++i) {
      const double asked = orbits[i].parameter;
      const double quadratic =
          s.saddle_2.linearization.quadratic_energy(State(orbits[i].initial_state()));
      EXPECT_NEAR(quadratic, asked, 1e-6 * asked) << every_orbit << " #" << i;
    }
  }
}

TEST(manifoldsCentreModeFamilyTwoDof, BadInputIsRejected) {
  const TwoDof s = rotating_ball();
  EXPECT_THROW(centre_mode_family(*s.system, s.saddle, 1, 0.01, 0.01), std::invalid_argument);
  EXPECT_THROW(centre_mode_family(*s.system, s.saddle, 2, 0.01, 0.02), std::invalid_argument);
  CentreModeFamilyOptions fine_mesh;
  fine_mesh.continuation.collocation.intervals = CollocationOptions::kMaxIntervals + 1;
  EXPECT_THROW(centre_mode_family(*s.system, s.saddle, 1, 0.01, 0.02, fine_mesh),
               std::invalid_argument);
  CentreModeFamilyOptions long_family;
  long_family.continuation.max_steps = PeriodicFamilyOptions::kMaxSteps + 1;
  EXPECT_THROW(centre_mode_family(*s.system, s.saddle, 1, 0.01, 0.02, long_family),
               std::invalid_argument);
  CentreModeFamilyOptions no_tolerance;
  no_tolerance.periodicity_tolerance = 0.0;
  try {
    centre_mode_family(*s.system, s.saddle, 1, 0.01, 0.02, no_tolerance);
    FAIL() << "periodicity_tolerance = 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("periodicity_tolerance = 0"), std::string::npos)
        << e.what();
  }
  CentreModeFamilyOptions doublings;
  doublings.max_mesh_doublings = 11;
  EXPECT_THROW(centre_mode_family(*s.system, s.saddle, 1, 0.01, 0.02, doublings),
               std::invalid_argument);
  const auto damped = make_system(BallOnSurface(testing::ball(0.0, 0.5)));
  const Saddle saddle = analyze_saddle(*damped, VectorXd::Zero(4));
  try {
    centre_mode_family(*damped, saddle, 1, 0.01, 0.02);
    FAIL() << "a damped system was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not conservative"), std::string::npos) << e.what();
  }
}

// A tiny orbit (h = 1e-13, amplitude 3e-7 about L1 at x = 0.93) carries in f and grad H the
// round-off of z* + x relative to |x|, 1e-9: the section's projector then errs by ~1e-9, the
// reduced return map by ~lambda_u 1e-9. Its hyperbolic pair keeps lambda_u lambda_s = 1 to
// 1e-8 and equals the 2-DOF stack's eigenvalues of the same monodromy (the reduced map's gave
// lambda_u lambda_s - 1 = -6e-7).
TEST(manifoldsCentreModeFamilyTwoDof, TinyOrbitsKeepTheirHyperbolicPair) {
  const TwoDof s = sun_jupiter_l1();
  CentreModeFamilyOptions options;
  options.continuation.report_parameters = {1e-13};
  const CentreModeFamily family = centre_mode_family(*s.system, s.saddle, 1, 2e-14, 1e-13, options);
  ASSERT_EQ(family.family.reported.size(), 1u) << family.message;
  const FloquetMultipliers& m = family.reported_multipliers[0];
  ASSERT_EQ(m.pairs.size(), 1u);
  const auto [u, st] = m.pairs[0];
  EXPECT_GT(u.real(), 2000.0);
  EXPECT_LE(std::abs(u * st - 1.0), 1e-8) << u << " " << st;
  // The same orbit's monodromy on the 2-DOF stack, from its initial state.
  const PeriodicOrbitSolution& o = family.family.reported[0];
  const TwoDofVariationalResult r =
      integrate_variational(*s.system_2, State(s.saddle.state() + o.initial_state()),
                            Matrix4::Identity(), 0.0, o.period, {}, centre_mode_monodromy_flow());
  ASSERT_TRUE(r.flow.ok()) << r.flow.message;
  const Eigen::Vector4cd eig = Matrix4(r.tangents_final).eigenvalues();
  double largest = 0.0;
  for (int k = 0; k < 4; ++k) largest = std::max(largest, std::abs(eig[k]));
  EXPECT_NEAR(std::abs(u), largest, 1e-8 * largest);
}

}  // namespace
}  // namespace escape
