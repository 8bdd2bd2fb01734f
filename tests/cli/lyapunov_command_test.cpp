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
  EXPECT_EQ(j["summary"]["continuation"]["stop_reason"], "target reached");
  const double linear = j["linear_period"].get<double>();
  EXPECT_NEAR(linear, 2.0 * std::numbers::pi / j["omega_p"].get<double>(), 1e-14);
  double previous = 0.0;
  for (std::size_t i = 0; i < 5; ++i) {
    const Json& o = j["orbits"][i];
    EXPECT_NEAR(o["h"].get<double>(), 1e-4 + 9e-4 * i / 4.0, 1e-12);
    EXPECT_NEAR(o["energy"].get<double>() - j["equilibrium"]["hamiltonian"].get<double>(),
                o["h"].get<double>(), 1e-12);
    EXPECT_LE(o["periodicity_residual"].get<double>(), 1e-9);
    EXPECT_EQ(o["summary"]["stop"], "converged");
    ASSERT_EQ(o["state"].size(), 4u);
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
    EXPECT_EQ(o["summary"]["stop"], "converged") << h;
    std::vector<std::complex<double>> m;
    for (const auto& z : o["multipliers"]) m.emplace_back(z[0].get<double>(), z[1].get<double>());
    ASSERT_EQ(m.size(), 4u);
    EXPECT_GT(m[0].real(), 500.0) << h;
    EXPECT_LE(std::abs(m[0] * m[3] - 1.0), 1e-6) << h << ": " << m[0] << " " << m[3];
    EXPECT_LE(std::abs(m[1] - 1.0), 1e-6) << h << ": " << m[1];
    EXPECT_LE(std::abs(m[2] - 1.0), 1e-6) << h << ": " << m[2];
    const double error = o["summary"]["multiplier_error"].get<double>();
    EXPECT_LE(error, 1e-6) << h;
    EXPECT_GE(error, std::abs(m[0] * m[3] - 1.0)) << h;
    EXPECT_EQ(o["summary"]["multiplier_tolerance"].get<double>(), 1e-6);
  }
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
// orbit has the energy asked for to its stated relative tolerance.
TEST(cliLyapunov, TinyEnergiesAreMet) {
  const auto r = run_escape({"lyapunov", "--model", "pcr3bp", "--from", "L1", "--energy-range",
                             "1e-14:1e-13", "--orbits", "4", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  ASSERT_EQ(j["orbits"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const Json& o = j["orbits"][i];
    const double asked = 1e-14 + 9e-14 * i / 3.0;
    const double tolerance = o["summary"]["energy_tolerance"].get<double>();
    EXPECT_EQ(o["summary"]["stop"], "converged");
    EXPECT_LE(tolerance, 1e-9);
    EXPECT_LE(std::abs(o["h"].get<double>() - asked), tolerance * asked) << i;
    EXPECT_LE(o["summary"]["energy_error"].get<double>(), tolerance);
  }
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
      EXPECT_EQ(o["summary"]["stop"], "converged") << c.model;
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
  EXPECT_EQ(j["summary"]["continuation"]["stop_reason"], "max steps");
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
  const auto alone =
      run_escape(earth_moon_l1({"--energy-range", "1e-4:1e-3", "--switch-at", "BP1"}));
  EXPECT_EQ(alone.exit_code, 2);
  const auto branch = run_escape(earth_moon_l1({"--family", "planar", "--energy-range", "1e-4:1e-3",
                                                "--switch-at", "BP1", "--branch", "east"}));
  EXPECT_EQ(branch.exit_code, 2);
  const auto planar_model = run_escape({"lyapunov", "--model", "pcr3bp", "--from", "L1", "--family",
                                        "planar", "--energy-range", "1e-4:1e-3"});
  EXPECT_EQ(planar_model.exit_code, 2);
  EXPECT_NE(planar_model.err.find("3 or more degrees of freedom"), std::string::npos)
      << planar_model.err;
  // The range does not reach BP1.
  const auto missing = run_escape(
      earth_moon_l1({"--family", "planar", "--energy-range", "1e-4:1e-3", "--switch-at", "BP1"}));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("has 0 branch points"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace escape::cli
