#include "escape/manifolds/centre_mode_family.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "escape/core/model_registry.hpp"

namespace escape {
namespace {

using Eigen::VectorXd;

struct EarthMoonL1 {
  std::unique_ptr<DynamicalSystemN> system;
  SaddleN saddle;
  double h_star = 0.0;
};

EarthMoonL1 earth_moon_l1() {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve({{"preset", "earth-moon"}});
  EarthMoonL1 e;
  e.system = entry.make_system_n(values);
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
  const auto system = entry.make_system_n(damped);
  EXPECT_THROW(centre_mode_problem(*system, em.saddle, 1), std::invalid_argument);
}

}  // namespace
}  // namespace escape
