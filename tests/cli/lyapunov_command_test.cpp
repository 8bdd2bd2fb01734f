#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::parse_output;
using testing::run_escape;

// Sun-Jupiter L1: five orbits evenly spaced in h, each periodic, with the multipliers of a
// Hamiltonian periodic orbit, and periods above the linear 2 pi / omega_p growing with h.
TEST(cliLyapunov, PcrtbpL1FamilyAsJson) {
  const auto r = run_escape({"lyapunov", "--model", "pcr3bp", "--set", "mu=9.537e-4", "--from",
                             "L1", "--energy-range", "1e-4:1e-3", "--orbits", "5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  ASSERT_EQ(j["orbits"].size(), 5u);
  EXPECT_TRUE(j["summary"]["complete"].get<bool>());
  EXPECT_EQ(j["summary"]["continuation"]["stop"], "target reached");
  EXPECT_EQ(j["family"], "planar");
  EXPECT_EQ(j["mode"], 1);
  EXPECT_EQ(j["special_points"].size(), 0u);
  const double linear = j["linear_period"].get<double>();
  EXPECT_NEAR(linear, 2.0 * std::numbers::pi / j["omega"].get<double>(), 1e-14);
  double previous = 0.0;
  for (std::size_t i = 0; i < 5; ++i) {
    const Json& o = j["orbits"][i];
    EXPECT_NEAR(o["h"].get<double>(), 1e-4 + 9e-4 * i / 4.0, 1e-12);
    EXPECT_NEAR(o["energy"].get<double>() - j["equilibrium"]["hamiltonian"].get<double>(),
                o["h"].get<double>(), 1e-12);
    EXPECT_LE(o["periodicity_residual"].get<double>(), 1e-9);
    EXPECT_EQ(o["stop"], "converged");
    ASSERT_EQ(o["state"].size(), 4u);
    // One non-trivial pair, its trace 2 x the stability index.
    ASSERT_EQ(o["pair_traces"].size(), 1u);
    EXPECT_NEAR(o["pair_traces"][0].get<double>(), 2.0 * o["stability_index"].get<double>(),
                1e-12 * o["pair_traces"][0].get<double>());
    ASSERT_EQ(o["multipliers"].size(), 4u);
    std::complex<double> product = 1.0;
    for (const auto& m : o["multipliers"]) {
      ASSERT_EQ(m.size(), 2u);
      product *= std::complex<double>(m[0].get<double>(), m[1].get<double>());
    }
    EXPECT_NEAR(std::abs(product - 1.0), 0.0, 1e-7);
    EXPECT_GT(o["multipliers"][0][0].get<double>(), 100.0);
    const double period = o["period"].get<double>();
    EXPECT_GT(period, linear);
    EXPECT_GT(period, previous);
    previous = period;
  }
}

// Far along the Sun-Jupiter L1 family (to h = 0.2, multipliers up to 5199) every orbit's
// multipliers keep the structure of a Hamiltonian orbit: lambda_u lambda_s = 1 and the
// trivial pair at 1, to 1e-6, and each orbit reports its multiplier_error. (From the
// collocation's product at the initial state, the close approach to Jupiter, h = 0.05 had the
// trivial pair 1.19, 0.81 and h = 0.2 lambda_u lambda_s = -3.6, all "converged".)
TEST(cliLyapunov, FarFamilyMultipliersKeepTheSymplecticStructure) {
  const auto r = run_escape({"lyapunov", "--model", "pcr3bp", "--set", "mu=9.537e-4", "--from",
                             "L1", "--energy-range", "1e-4:0.2", "--orbits", "5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  EXPECT_TRUE(j["summary"]["complete"].get<bool>());
  ASSERT_EQ(j["orbits"].size(), 5u);
  for (const Json& o : j["orbits"]) {
    const double h = o["h"].get<double>();
    EXPECT_EQ(o["stop"], "converged") << h;
    std::vector<std::complex<double>> m;
    for (const auto& z : o["multipliers"]) m.emplace_back(z[0].get<double>(), z[1].get<double>());
    ASSERT_EQ(m.size(), 4u);
    EXPECT_GT(m[0].real(), 500.0) << h;
    EXPECT_LE(std::abs(m[0] * m[3] - 1.0), 1e-6) << h << ": " << m[0] << " " << m[3];
    EXPECT_LE(std::abs(m[1] - 1.0), 1e-6) << h << ": " << m[1];
    EXPECT_LE(std::abs(m[2] - 1.0), 1e-6) << h << ": " << m[2];
    const double error = o["multiplier_error"].get<double>();
    EXPECT_LE(error, 1e-6) << h;
    EXPECT_GE(error, std::abs(m[0] * m[3] - 1.0)) << h;
  }
  EXPECT_EQ(j["summary"]["continuation"]["multiplier_tolerance"].get<double>(), 1e-6);
}

std::vector<std::string> earth_moon_l1(std::vector<std::string> extra);

// Every count option has a documented maximum, refused before anything runs (100000 mesh
// intervals used to end in SIGSEGV under a memory limit, 2e9 orbits were accepted).
TEST(cliLyapunov, CountOptionsHaveDocumentedMaxima) {
  const std::vector<std::string> base = {"lyapunov", "--model",        "pcr3bp",   "--from",
                                         "L1",       "--energy-range", "1e-4:1e-3"};
  const struct {
    const char* option;
    const char* value;
    const char* message;
  } cases[] = {{"--orbits", "2000000000", "--orbits 2000000000 is above the maximum 100000"},
               {"--max-steps", "10001", "--max-steps 10001 is above the maximum 10000"},
               {"--mesh-intervals", "100000", "--mesh-intervals 100000 is above the maximum 1000"}};
  for (const auto& c : cases) {
    for (const bool spatial : {false, true}) {
      std::vector<std::string> args =
          spatial ? earth_moon_l1({"--family", "planar", "--energy-range", "1e-4:1e-3"}) : base;
      args.insert(args.end(), {c.option, c.value});
      const auto r = run_escape(args);
      EXPECT_EQ(r.exit_code, 2) << c.option << " " << r.err;
      EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    }
  }
  const auto help = run_escape({"lyapunov", "--help"});
  ASSERT_EQ(help.exit_code, 0) << help.err;
  // The help wraps its lines: compare with the whitespace collapsed.
  std::string text;
  for (const char c : help.out) {
    const bool space = c == ' ' || c == '\n';
    if (!space || (!text.empty() && text.back() != ' ')) text += space ? ' ' : c;
  }
  for (const char* bound : {"N in [2, 100000]", "N in [1, 10000]", "N in [3, 1000]"}) {
    EXPECT_NE(text.find(bound), std::string::npos) << bound << "\n" << help.out;
  }
}

// Tiny energies (H(L1) ~ -1.52 leaves h = 1e-14 two digits in a plain difference): every
// orbit has the energy asked for. Checked on the orbits themselves: near the saddle the
// amplitude |z0 - z*| of the orbit of energy h grows as sqrt(h), so amplitude / sqrt(h) is the
// same for all of them (an energy off by 3 %, the plain difference's round-off at 1e-14,
// would move it by 1.5 %).
TEST(cliLyapunov, TinyEnergiesAreMet) {
  const auto r = run_escape({"lyapunov", "--model", "pcr3bp", "--from", "L1", "--energy-range",
                             "2e-14:1e-13", "--orbits", "4", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  ASSERT_EQ(j["orbits"].size(), 4u);
  const Json& saddle = j["equilibrium"]["state"];
  std::vector<double> ratio;
  for (std::size_t i = 0; i < 4; ++i) {
    const Json& o = j["orbits"][i];
    const double asked = 2e-14 + 8e-14 * i / 3.0;
    EXPECT_EQ(o["stop"], "converged");
    EXPECT_NEAR(o["h"].get<double>(), asked, 1e-9 * asked) << i;
    double amplitude = 0.0;
    for (std::size_t k = 0; k < 4; ++k) {
      amplitude =
          std::max(amplitude, std::abs(o["state"][k].get<double>() - saddle[k].get<double>()));
    }
    ratio.push_back(amplitude / std::sqrt(asked));
  }
  for (std::size_t i = 1; i < 4; ++i) EXPECT_NEAR(ratio[i], ratio[0], 1e-4 * ratio[0]) << i;
}

// The same engine on the other saddles of the library: the ship's capsize saddle and the
// arch's snap-through saddle (dimensional units: periods of milliseconds, energies of
// microjoules). Small orbits have the linear period and lambda_u = exp(lambda T); every
// orbit is periodic on the true flow and has the multipliers of a Hamiltonian orbit.
TEST(cliLyapunov, ShipAndArchSaddles) {
  struct Case {
    const char* model;
    const char* saddle;
    const char* range;
  };
  for (const Case c : {Case{"ship", "saddle+", "1e-4:0.05"}, Case{"arch", "S1", "1e-7:1e-5"}}) {
    const auto r = run_escape({"lyapunov", "--model", c.model, "--from", c.saddle, "--energy-range",
                               c.range, "--orbits", "3", "--json"});
    ASSERT_EQ(r.exit_code, 0) << c.model << ": " << r.err;
    const Json j = parse_output(r);
    EXPECT_TRUE(j["summary"]["complete"].get<bool>()) << c.model;
    ASSERT_EQ(j["orbits"].size(), 3u) << c.model;
    const double linear = j["linear_period"].get<double>();
    const double lambda = j["lambda"].get<double>();
    const Json& first = j["orbits"][0];
    EXPECT_NEAR(first["period"].get<double>(), linear, 1e-3 * linear) << c.model;
    EXPECT_NEAR(first["multipliers"][0][0].get<double>(),
                std::exp(lambda * first["period"].get<double>()), 1e-2 * std::exp(lambda * linear))
        << c.model;
    for (const Json& o : j["orbits"]) {
      EXPECT_EQ(o["stop"], "converged") << c.model;
      double size = 0.0;
      for (const auto& v : o["state"]) size = std::max(size, std::abs(v.get<double>()));
      EXPECT_LE(o["periodicity_residual"].get<double>(), 1e-9 * size) << c.model;
      const double u = o["multipliers"][0][0].get<double>();
      const double s = o["multipliers"][3][0].get<double>();
      EXPECT_GT(u, 10.0) << c.model;
      EXPECT_NEAR(u * s, 1.0, 1e-8) << c.model;
    }
  }
}

TEST(cliLyapunov, MaxStepsLimitsTheContinuation) {
  const std::vector<std::string> args = {"lyapunov", "--model",        "pcr3bp",    "--from",
                                         "L1",       "--energy-range", "1e-4:1e-3", "--json"};
  auto with = [&args](const std::string& steps) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--max-steps", steps});
    return run_escape(a);
  };
  const auto short_run = with("2");
  EXPECT_EQ(short_run.exit_code, 1) << short_run.err;
  const Json j = parse_output(short_run);
  EXPECT_EQ(j["summary"]["continuation"]["stop"], "max steps");
  EXPECT_EQ(j["summary"]["continuation"]["steps"], 2);
  EXPECT_FALSE(j["summary"]["complete"].get<bool>());
  EXPECT_EQ(j["orbits"].size(), 3u);
  const auto enough = with("1000");
  EXPECT_EQ(enough.exit_code, 0) << enough.err;
  const auto zero = with("0");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("--max-steps 0"), std::string::npos) << zero.err;
  EXPECT_NE(run_escape({"lyapunov", "--help"}).out.find("--max-steps"), std::string::npos);
  std::vector<std::string> bad_mesh = args;
  bad_mesh.insert(bad_mesh.end(), {"--mesh-intervals", "2"});
  const auto bad = run_escape(bad_mesh);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--mesh-intervals 2"), std::string::npos) << bad.err;
  // Self-convergence: half the mesh gives the same periods to 1e-10.
  auto periods = [&args](const std::string& intervals) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--orbits", "3", "--mesh-intervals", intervals});
    const auto r = run_escape(a);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const Json out = parse_output(r);
    std::vector<double> t;
    for (const Json& o : out["orbits"]) t.push_back(o["period"].get<double>());
    return t;
  };
  const std::vector<double> coarse = periods("20"), fine = periods("40");
  ASSERT_EQ(coarse.size(), 3u);
  ASSERT_EQ(fine.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(coarse[i], fine[i], 1e-10 * fine[i]) << i;
}

TEST(cliLyapunov, CsvByDefaultAndErrors) {
  const auto csv = run_escape({"lyapunov", "--model", "ball", "--set", "omega=1", "--energy-range",
                               "1e-3:4e-3", "--orbits", "3"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("index,energy,h,period,", 0), 0u) << csv.out.substr(0, 80);
  std::istringstream lines(csv.out);
  std::string line;
  int rows = 0;
  std::getline(lines, line);
  EXPECT_NE(line.find(",x,y,px,py,"), std::string::npos) << line;
  while (std::getline(lines, line)) {
    ++rows;
    EXPECT_NE(line.find(",converged"), std::string::npos) << line;
  }
  EXPECT_EQ(rows, 3);

  const auto damped = run_escape(
      {"lyapunov", "--model", "ball", "--set", "c_d=0.5", "--energy-range", "1e-3:4e-3"});
  EXPECT_EQ(damped.exit_code, 1);
  EXPECT_NE(damped.err.find("not conservative"), std::string::npos) << damped.err;
  const auto bad_range = run_escape({"lyapunov", "--model", "ball", "--energy-range", "1e-3:-1"});
  EXPECT_EQ(bad_range.exit_code, 2);
  EXPECT_NE(bad_range.err.find("--energy-range"), std::string::npos) << bad_range.err;
  const auto missing = run_escape({"lyapunov", "--model", "ball"});
  EXPECT_EQ(missing.exit_code, 2);
  const auto one =
      run_escape({"lyapunov", "--model", "ball", "--energy-range", "1e-3:2e-3", "--orbits", "1"});
  EXPECT_EQ(one.exit_code, 2);
}

std::vector<std::string> earth_moon_l1(std::vector<std::string> extra) {
  std::vector<std::string> args = {"lyapunov",          "--model", "cr3bp", "--set",
                                   "preset=earth-moon", "--from",  "L1",    "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// The planar family of the spatial CR3BP (Earth-Moon L1) up to just past the halo
// bifurcation: every orbit in z = p_z = 0 with six multipliers of product 1, and one special
// point, BP1, a located branch point between the orbits' energies with energy = H(L1) + h.
TEST(cliLyapunovSpatial, PlanarFamilyListsTheHaloBranchPoint) {
  const auto r = run_escape(earth_moon_l1({"--family", "planar", "--energy-range", "1e-4:0.0075"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  EXPECT_EQ(j["family"], "planar");
  EXPECT_TRUE(j["summary"]["complete"].get<bool>());
  const double h_star = j["equilibrium"]["hamiltonian"].get<double>();
  ASSERT_GE(j["orbits"].size(), 2u);
  for (const Json& o : j["orbits"]) {
    ASSERT_EQ(o["state"].size(), 6u);
    EXPECT_EQ(o["state"][2].get<double>(), 0.0);
    EXPECT_EQ(o["state"][5].get<double>(), 0.0);
    EXPECT_NEAR(o["energy"].get<double>() - h_star, o["h"].get<double>(), 1e-13);
    ASSERT_EQ(o["multipliers"].size(), 6u);
    std::complex<double> product = 1.0;
    for (const auto& m : o["multipliers"]) {
      product *= std::complex<double>(m[0].get<double>(), m[1].get<double>());
    }
    EXPECT_NEAR(std::abs(product - 1.0), 0.0, 1e-6);
  }
  ASSERT_EQ(j["special_points"].size(), 1u);
  const Json& bp = j["special_points"][0];
  EXPECT_EQ(bp["label"], "BP1");
  EXPECT_EQ(bp["type"], "branch_point");
  EXPECT_TRUE(bp["located"].get<bool>());
  EXPECT_EQ(bp["pair"], 1);
  EXPECT_LE(std::abs(bp["test_value"].get<double>()), 1e-9);
  EXPECT_NEAR(bp["energy"].get<double>() - h_star, bp["h"].get<double>(), 1e-13);
  EXPECT_GT(bp["h"].get<double>(), 1e-4);
  EXPECT_LT(bp["h"].get<double>(), 0.0075);
  EXPECT_EQ(bp["state"].size(), 6u);
  EXPECT_GT(bp["period"].get<double>(), j["orbits"][0]["period"].get<double>());
  EXPECT_LT(bp["period"].get<double>(), j["orbits"].back()["period"].get<double>());
}

// --switch-at BP1: the halo branch, three orbits at h_bp + (0.03 - h_bp) k / 3; north and
// south are mirror images in z (same energies and periods, z and p_z negated), off the plane,
// and the switch's point is the planar family's BP1.
TEST(cliLyapunovSpatial, HaloBranchesFromTheBranchPoint) {
  std::vector<Json> runs;
  for (const std::string branch : {"north", "south"}) {
    const auto r = run_escape(
        earth_moon_l1({"--family", "planar", "--energy-range", "1e-4:0.0075", "--switch-at", "BP1",
                       "--branch", branch, "--branch-end", "0.03", "--orbits", "3"}));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    runs.push_back(parse_output(r));
  }
  const Json& north = runs[0];
  const Json& south = runs[1];
  EXPECT_EQ(north["family"], "switched");
  EXPECT_EQ(north["switch"]["at"], "BP1");
  EXPECT_EQ(north["switch"]["branch"], "north");
  EXPECT_EQ(north["switch"]["point"]["type"], "branch_point");
  const double h_bp = north["switch"]["point"]["h"].get<double>();
  ASSERT_EQ(north["orbits"].size(), 3u);
  ASSERT_EQ(south["orbits"].size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const Json& n = north["orbits"][k];
    const Json& s = south["orbits"][k];
    EXPECT_NEAR(n["h"].get<double>(), h_bp + (0.03 - h_bp) * (k + 1) / 3.0, 1e-14);
    EXPECT_EQ(n["h"], s["h"]);
    EXPECT_EQ(n["period"], s["period"]);
    for (int c = 0; c < 6; ++c) {
      const double sign = (c == 2 || c == 5) ? -1.0 : 1.0;
      EXPECT_EQ(n["state"][c].get<double>(), sign * s["state"][c].get<double>()) << c;
    }
    EXPECT_GT(std::abs(n["state"][2].get<double>()), 0.01);
    // The halo orbits' multipliers (six of them) keep the Hamiltonian structure.
    EXPECT_EQ(n["stop"], "converged");
    EXPECT_LE(n["multiplier_error"].get<double>(), 1e-6);
    for (const auto& t : n["trivial_multipliers"]) EXPECT_NEAR(t.get<double>(), 1.0, 1e-6);
  }
  EXPECT_LE(north["summary"]["continuation"]["max_multiplier_error"].get<double>(), 1e-6);
  EXPECT_LE(north["switch"]["point"]["multiplier_error"].get<double>(), 1e-6);
  // The period grows from the branch point's along the halo branch.
  EXPECT_GT(north["orbits"][0]["period"].get<double>(),
            north["switch"]["point"]["period"].get<double>());
}

// The vertical family starts at the vertical frequency's period and leaves the plane.
TEST(cliLyapunovSpatial, VerticalFamily) {
  const auto r = run_escape(
      earth_moon_l1({"--family", "vertical", "--energy-range", "1e-5:0.02", "--orbits", "3"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  ASSERT_EQ(j["orbits"].size(), 3u);
  const double linear = j["linear_period"].get<double>();
  EXPECT_NEAR(linear, 2.0 * std::numbers::pi / j["omega"].get<double>(), 1e-14);
  EXPECT_NEAR(j["orbits"][0]["period"].get<double>(), linear, 1e-3 * linear);
  EXPECT_GT(std::abs(j["orbits"][2]["state"][5].get<double>()), 0.01);
}

TEST(cliLyapunovSpatial, BadArgumentsAreRejected) {
  const auto family =
      run_escape(earth_moon_l1({"--family", "radial", "--energy-range", "1e-4:1e-3"}));
  EXPECT_EQ(family.exit_code, 2);
  EXPECT_NE(family.err.find("--family 'radial'"), std::string::npos) << family.err;
  const auto label = run_escape(
      earth_moon_l1({"--family", "planar", "--energy-range", "1e-4:1e-3", "--switch-at", "PD1"}));
  EXPECT_EQ(label.exit_code, 2);
  EXPECT_NE(label.err.find("--switch-at 'PD1'"), std::string::npos) << label.err;
  const auto branch = run_escape(earth_moon_l1({"--family", "planar", "--energy-range", "1e-4:1e-3",
                                                "--switch-at", "BP1", "--branch", "east"}));
  EXPECT_EQ(branch.exit_code, 2);
  // A model of 2 degrees of freedom has one centre mode: no vertical family.
  const auto planar_model = run_escape({"lyapunov", "--model", "pcr3bp", "--from", "L1", "--family",
                                        "vertical", "--energy-range", "1e-4:1e-3"});
  EXPECT_EQ(planar_model.exit_code, 2);
  EXPECT_NE(planar_model.err.find("--family vertical: model 'pcr3bp' has 2 degrees of freedom"),
            std::string::npos)
      << planar_model.err;
  // The range does not reach BP1.
  const auto missing = run_escape(
      earth_moon_l1({"--family", "planar", "--energy-range", "1e-4:1e-3", "--switch-at", "BP1"}));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("has 0 branch points"), std::string::npos) << missing.err;
}

// One code path for every N: the spatial CR3BP's default family (no --family) is the planar
// one, and restricted to z = p_z = 0 its orbits are the planar CR3BP's at the same mu and
// energies (periods to 1e-9, states to 1e-8).
TEST(cliLyapunovEveryN, SpatialPlanarFamilyIsThePlanarModels) {
  const std::vector<std::string> common = {"--set",          "mu=9.537e-4", "--from",   "L1",
                                           "--energy-range", "1e-4:0.01",   "--orbits", "4",
                                           "--json"};
  std::vector<std::string> spatial_args = {"lyapunov", "--model", "cr3bp"};
  std::vector<std::string> planar_args = {"lyapunov", "--model", "pcr3bp"};
  spatial_args.insert(spatial_args.end(), common.begin(), common.end());
  planar_args.insert(planar_args.end(), common.begin(), common.end());
  const auto spatial_run = run_escape(spatial_args);
  const auto planar_run = run_escape(planar_args);
  ASSERT_EQ(spatial_run.exit_code, 0) << spatial_run.err;
  ASSERT_EQ(planar_run.exit_code, 0) << planar_run.err;
  const Json spatial = parse_output(spatial_run);
  const Json planar = parse_output(planar_run);
  EXPECT_EQ(spatial["family"], "planar");
  EXPECT_EQ(planar["family"], "planar");
  ASSERT_EQ(spatial["orbits"].size(), 4u);
  ASSERT_EQ(planar["orbits"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const Json& s = spatial["orbits"][i];
    const Json& p = planar["orbits"][i];
    EXPECT_EQ(s["h"], p["h"]);
    const double period = p["period"].get<double>();
    EXPECT_NEAR(s["period"].get<double>(), period, 1e-9 * period) << i;
    EXPECT_EQ(s["state"][2].get<double>(), 0.0);
    EXPECT_EQ(s["state"][5].get<double>(), 0.0);
    const std::size_t in_plane[] = {0, 1, 3, 4};
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(s["state"][in_plane[k]].get<double>(), p["state"][k].get<double>(), 1e-8)
          << i << " " << k;
    }
    // The planar model's one non-trivial pair is the spatial family's in-plane one.
    const double trace = p["pair_traces"][0].get<double>();
    EXPECT_NEAR(s["pair_traces"][0].get<double>(), trace, 1e-6 * trace) << i;
  }
}

// A model of 2 degrees of freedom gives the same JSON as one of 3: the same keys for the run
// and for each orbit, multipliers with the trivial pair and special points (none here);
// --family planar is its one family, the default.
TEST(cliLyapunovEveryN, TwoDofFamiliesHaveTheKeysOfEveryN) {
  const auto ball = run_escape({"lyapunov", "--model", "ball", "--set", "omega=1", "--energy-range",
                                "1e-3:4e-3", "--orbits", "3", "--json"});
  const auto ball_planar =
      run_escape({"lyapunov", "--model", "ball", "--set", "omega=1", "--family", "planar",
                  "--energy-range", "1e-3:4e-3", "--orbits", "3", "--json"});
  const auto spatial = run_escape(earth_moon_l1({"--energy-range", "1e-4:1e-3", "--orbits", "3"}));
  ASSERT_EQ(ball.exit_code, 0) << ball.err;
  ASSERT_EQ(ball_planar.exit_code, 0) << ball_planar.err;
  ASSERT_EQ(spatial.exit_code, 0) << spatial.err;
  const Json b = parse_output(ball), s = parse_output(spatial);
  const Json bp = parse_output(ball_planar);
  auto keys = [](const Json& object) {
    std::vector<std::string> k;
    for (auto it = object.begin(); it != object.end(); ++it) k.push_back(it.key());
    std::sort(k.begin(), k.end());
    return k;
  };
  EXPECT_EQ(keys(b), keys(s));
  EXPECT_EQ(keys(b["orbits"][0]), keys(s["orbits"][0]));
  EXPECT_EQ(keys(b["summary"]["continuation"]), keys(s["summary"]["continuation"]));
  EXPECT_TRUE(b["special_points"].is_array());
  ASSERT_EQ(b["orbits"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const Json& o = b["orbits"][i];
    EXPECT_EQ(o["period"], bp["orbits"][i]["period"]);
    EXPECT_EQ(o["stop"], "converged");
    ASSERT_EQ(o["multipliers"].size(), 4u);
    ASSERT_EQ(o["trivial_multipliers"].size(), 2u);
    for (const auto& t : o["trivial_multipliers"]) EXPECT_NEAR(t.get<double>(), 1.0, 1e-6);
    // The ball's saddle: lambda_u = exp(lambda T) for small orbits, lambda_u lambda_s = 1.
    const double u = o["multipliers"][0][0].get<double>();
    const double st = o["multipliers"][3][0].get<double>();
    EXPECT_NEAR(u * st, 1.0, 1e-8);
    EXPECT_NEAR(u, std::exp(b["lambda"].get<double>() * o["period"].get<double>()), 0.05 * u);
  }
}

std::vector<std::string> tilted_3d(std::vector<std::string> extra) {
  std::vector<std::string> args = {"--plugin",         ESCAPE_TILTED_SADDLE_3D_PLUGIN,
                                   "lyapunov",         "--model",
                                   "tilted_saddle_3d", "--from",
                                   "saddle",           "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// The 3-DOF plugin: without tilt the line x = p_x = 0 is invariant and each transverse
// oscillator is harmonic there, so the planar (y) and vertical (z) families have the periods
// 2 pi / omega_y and 2 pi / omega_z at every energy; with a tilt the saddle moves off x = 0,
// the oscillators couple to x, and the periods tend to 2 pi / omega_k (omega_k^2 = omega^2 +
// epsilon x*^2) as h -> 0, linearly in h.
TEST(cliLyapunovEveryN, TiltedSaddlePluginPeriods) {
  for (const auto& [family, omega] : {std::pair{"planar", 1.5}, std::pair{"vertical", 2.5}}) {
    const auto r =
        run_escape(tilted_3d({"--family", family, "--energy-range", "1e-3:0.2", "--orbits", "3"}));
    ASSERT_EQ(r.exit_code, 0) << family << ": " << r.err;
    const Json j = parse_output(r);
    EXPECT_EQ(j["family"], family);
    ASSERT_EQ(j["orbits"].size(), 3u);
    for (const Json& o : j["orbits"]) {
      EXPECT_NEAR(o["period"].get<double>(), 2.0 * std::numbers::pi / omega, 1e-9) << family;
      EXPECT_EQ(o["stop"], "converged");
    }
  }
  for (const auto& [family, omega] : {std::pair{"planar", 1.5}, std::pair{"vertical", 2.5}}) {
    const auto r = run_escape(tilted_3d(
        {"--set", "f=0.2", "--family", family, "--energy-range", "1e-6:1e-5", "--orbits", "2"}));
    ASSERT_EQ(r.exit_code, 0) << family << ": " << r.err;
    const Json j = parse_output(r);
    const double x_star = j["equilibrium"]["state"][0].get<double>();
    EXPECT_GT(std::abs(x_star), 0.1);
    const double linear = 2.0 * std::numbers::pi / std::sqrt(omega * omega + 0.5 * x_star * x_star);
    EXPECT_NEAR(j["linear_period"].get<double>(), linear, 1e-12 * linear) << family;
    const double d_small = j["orbits"][0]["period"].get<double>() - linear;
    const double d_large = j["orbits"][1]["period"].get<double>() - linear;
    EXPECT_LE(std::abs(d_small), 1e-5 * linear) << family;
    EXPECT_NE(d_large, 0.0);
    EXPECT_NEAR(d_large / d_small, 10.0, 0.5) << family << ": " << d_small << " " << d_large;
  }
}

// rotating_saddle (3 DOF, Coriolis coupling of every coordinate): both centre modes' periods
// tend to 2 pi / omega_k, the deviation linear in h.
TEST(cliLyapunovEveryN, RotatingSaddlePeriodsTendToTheLinearOnes) {
  double omegas[2] = {0.0, 0.0};
  int index = 0;
  for (const char* family : {"planar", "vertical"}) {
    const auto r = run_escape({"lyapunov", "--model", "rotating_saddle", "--family", family,
                               "--energy-range", "1e-7:1e-6", "--orbits", "2", "--json"});
    ASSERT_EQ(r.exit_code, 0) << family << ": " << r.err;
    const Json j = parse_output(r);
    const double omega = j["omega"].get<double>();
    omegas[index++] = omega;
    const double linear = 2.0 * std::numbers::pi / omega;
    const double d_small = j["orbits"][0]["period"].get<double>() - linear;
    const double d_large = j["orbits"][1]["period"].get<double>() - linear;
    EXPECT_LE(std::abs(d_small), 1e-5 * linear) << family;
    EXPECT_NE(d_large, 0.0);
    EXPECT_NEAR(d_large / d_small, 10.0, 0.5) << family << ": " << d_small << " " << d_large;
    for (const Json& o : j["orbits"]) EXPECT_EQ(o["stop"], "converged") << family;
  }
  EXPECT_NE(omegas[0], omegas[1]);
}

// A family that starts far from the saddle, where the linear orbit is no guess (Sun-Jupiter L1
// at h = 0.05, period 8 against the linear 2.9): its first orbit is continued from a smaller
// energy, in 3 DOF as in 2 (the spatial planar family equals the planar model's).
TEST(cliLyapunovEveryN, FamiliesStartFarFromTheSaddle) {
  std::vector<double> periods[2];
  int index = 0;
  for (const char* model : {"cr3bp", "pcr3bp"}) {
    const auto r = run_escape({"lyapunov", "--model", model, "--set", "mu=9.537e-4", "--from", "L1",
                               "--energy-range", "0.05:0.1", "--orbits", "2", "--json"});
    ASSERT_EQ(r.exit_code, 0) << model << ": " << r.err;
    const Json j = parse_output(r);
    EXPECT_NE(j["summary"]["message"].get<std::string>().find("continued by collocation from h ="),
              std::string::npos)
        << j["summary"]["message"];
    for (const Json& o : j["orbits"]) {
      EXPECT_EQ(o["stop"], "converged") << model;
      periods[index].push_back(o["period"].get<double>());
    }
    ++index;
  }
  ASSERT_EQ(periods[0].size(), 2u);
  ASSERT_EQ(periods[1].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GT(periods[1][i], 7.0);
    EXPECT_NEAR(periods[0][i], periods[1][i], 1e-9 * periods[1][i]) << i;
  }
}

}  // namespace
}  // namespace escape::cli
