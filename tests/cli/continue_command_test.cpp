#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "escape/cli/cli.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::parse_output;
using testing::run_escape;

// Sun-Jupiter L1 with external drag, followed from c_h = 0 to 0.2.
TEST(cliContinue, PcrtbpL1WithExternalDragReachesTheTarget) {
  const auto r =
      run_escape({"continue", "--model", "pcr3bp", "--set", "mu=9.537e-4", "--set", "drag=external",
                  "--from", "L1", "--param", "c_h", "--to", "0.2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  EXPECT_EQ(j["summary"]["stop_reason"], "target reached");
  ASSERT_GE(j["points"].size(), 3u);
  const Json& last = j["points"].back();
  EXPECT_DOUBLE_EQ(last["c_h"].get<double>(), 0.2);
  for (const auto& p : j["points"]) EXPECT_LE(p["residual"].get<double>(), 1e-12);
  // The undamped start is the collinear point L1 (y = 0); drag moves it to y < 0.
  EXPECT_NEAR(j["points"][0]["state"][1].get<double>(), 0.0, 1e-12);
  EXPECT_LT(last["state"][1].get<double>(), -0.01);
  EXPECT_TRUE(j.contains("special_points"));
  // Every point is an index-1 saddle with its rates, and carries b1, b2, b3 of the effective
  // quadratic Hamiltonian: (2 mu_bar, 0, -mu_bar) at c_h = 0, b2 != 0 once L1 has moved.
  for (const auto& p : j["points"]) {
    ASSERT_TRUE(p["saddle"].is_object()) << p.dump();
    EXPECT_GT(p["saddle"]["lambda"].get<double>(), 2.0);
    EXPECT_GT(p["saddle"]["omega_p"].get<double>(), 1.0);
  }
  const Json& first = j["points"][0];
  EXPECT_NEAR(first["saddle"]["lambda"].get<double>(), 2.681129, 1e-6);
  EXPECT_NEAR(first["b1"].get<double>(), -2 * first["b3"].get<double>(), 1e-9);
  EXPECT_NEAR(first["b2"].get<double>(), 0.0, 1e-12);
  EXPECT_GT(first["b1"].get<double>(), 2.0);
  EXPECT_GT(std::abs(last["b2"].get<double>()), 1e-3);
}

// L2 meets another equilibrium in a fold at c_h = 0.1756 and turns back; with --min 0 the
// run stops where the branch returns to c_h = 0. Past the fold the points are no saddles.
TEST(cliContinue, PcrtbpL2FoldsAndStopsOnTheBound) {
  const auto r = run_escape({"continue", "--model", "pcr3bp", "--set", "drag=external", "--from",
                             "L2", "--param", "c_h", "--to", "0.2", "--min", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  EXPECT_EQ(j["summary"]["stop_reason"], "parameter left bounds");
  EXPECT_EQ(j["points"].back()["c_h"].get<double>(), 0.0);
  int folds = 0;
  for (const auto& p : j["special_points"]) {
    if (p["type"] == "fold") {
      ++folds;
      EXPECT_NEAR(p["c_h"].get<double>(), 0.175608, 1e-5);
    }
  }
  EXPECT_EQ(folds, 1);
  EXPECT_TRUE(j["points"][0]["saddle"].is_object());
  EXPECT_TRUE(j["points"].back()["saddle"].is_null());
  EXPECT_TRUE(j["points"].back()["b1"].is_number());
}

// Other models: lambda, omega_p where the point is an index-1 saddle, no b columns.
TEST(cliContinue, ShipAndArchBranches) {
  const auto ship = run_escape({"continue", "--model", "ship", "--from", "saddle+", "--param",
                                "c_1", "--to", "0.3", "--json"});
  ASSERT_EQ(ship.exit_code, 0) << ship.err;
  const Json s = parse_output(ship);
  EXPECT_EQ(s["summary"]["stop_reason"], "target reached");
  for (const auto& p : s["points"]) {
    EXPECT_TRUE(p["saddle"].is_object());
    EXPECT_FALSE(p.contains("b1"));
    EXPECT_NEAR(p["state"][0].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(p["state"][1].get<double>(), 0.5, 1e-12);
  }
  const auto arch =
      run_escape({"continue", "--model", "arch", "--set", "gamma_2=2e-5", "--from", "S1", "--param",
                  "gamma_1", "--to", "1e-4", "--initial-step", "1e-5", "--max-step", "2e-5"});
  ASSERT_EQ(arch.exit_code, 0) << arch.err;
  EXPECT_NE(arch.err.find("target reached"), std::string::npos) << arch.err;
  const std::string header = arch.out.substr(0, arch.out.find('\n'));
  EXPECT_EQ(header.rfind("index,gamma_1,X,Y,pX,pY,", 0), 0u) << header;
  EXPECT_NE(header.find(",is_saddle,lambda,omega_p"), std::string::npos) << header;
  EXPECT_EQ(header.find("b1"), std::string::npos) << header;
  // The same with Newton as the corrector.
  const auto newton = run_escape({"continue", "--model", "arch", "--set", "gamma_2=2e-5", "--from",
                                  "S1", "--param", "gamma_1", "--to", "1e-4", "--initial-step",
                                  "1e-5", "--max-step", "2e-5", "--corrector", "newton", "--json"});
  ASSERT_EQ(newton.exit_code, 0) << newton.err;
  const Json n = parse_output(newton);
  EXPECT_EQ(n["summary"]["stop_reason"], "target reached");
  EXPECT_EQ(n["summary"]["corrector"], "newton");
  EXPECT_TRUE(n["points"].back()["saddle"].is_object());
  const auto bad_corrector = run_escape({"continue", "--model", "ship", "--from", "saddle+",
                                         "--param", "c_1", "--to", "1", "--corrector", "lm"});
  EXPECT_EQ(bad_corrector.exit_code, 1);
  EXPECT_NE(bad_corrector.err.find("ceres or newton"), std::string::npos) << bad_corrector.err;
  const auto bad = run_escape({"continue", "--model", "arch", "--from", "S1", "--param", "gamma_1",
                               "--to", "1e-4", "--max-step", "-1"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--max-step must be > 0, got -1"), std::string::npos) << bad.err;
}

// A branch that stops short of --to is printed, explained on stderr and exits 1.
TEST(cliContinue, BranchShortOfTheTargetIsIncomplete) {
  const auto steps = run_escape({"continue", "--model", "pcr3bp", "--set", "drag=external",
                                 "--from", "L1", "--param", "c_h", "--to", "1e6"});
  EXPECT_EQ(steps.exit_code, 1) << steps.err;
  EXPECT_EQ(steps.out.rfind("index,c_h,", 0), 0u) << steps.out.substr(0, 80);
  EXPECT_EQ(testing::lines(steps.out).size(), 502u);  // the header and 501 points
  for (const char* word : {"INCOMPLETE", "short of --to 1e+06", "max steps", "c_h = "}) {
    EXPECT_NE(steps.err.find(word), std::string::npos) << word << " not in: " << steps.err;
  }
  // mu -> 0 is a singular limit (L1 runs into the planet): the corrector keeps failing near it.
  const auto singular = run_escape({"continue", "--model", "pcr3bp", "--from", "L1", "--param",
                                    "mu", "--to", "1e-12", "--json"});
  EXPECT_EQ(singular.exit_code, 1) << singular.err;
  EXPECT_FALSE(parse_output(singular)["points"].empty());
  EXPECT_NE(singular.err.find("short of --to 1e-12"), std::string::npos) << singular.err;
  const auto help = run_escape({"continue", "--help"});
  EXPECT_NE(help.out.find("Exit status 1 if the branch stops short of --to"), std::string::npos);
}

// A target on the end of the parameter's range, or just inside an excluded end, is reached
// exactly: the model's range is known, so the predictor beyond it is solved on the end (or
// kept short of it) instead of halving the step against the model's refusal. Before: "step
// size below minimum" for both.
TEST(cliContinue, TargetsAtTheEdgeOfTheRangeAreReached) {
  const auto half = run_escape(
      {"continue", "--model", "pcr3bp", "--from", "L1", "--param", "mu", "--to", "0.5", "--json"});
  ASSERT_EQ(half.exit_code, 0) << half.err;
  const Json h = parse_output(half);
  EXPECT_EQ(h["summary"]["stop_reason"], "target reached");
  EXPECT_EQ(h["points"].back()["mu"].get<double>(), 0.5);
  // Equal masses: L1 is the midpoint between them.
  EXPECT_NEAR(h["points"].back()["state"][0].get<double>(), 0.0, 1e-12);
  const auto ball =
      run_escape({"continue", "--model", "ball", "--param", "k1", "--to", "-1e-12", "--json"});
  ASSERT_EQ(ball.exit_code, 0) << ball.err;
  const Json b = parse_output(ball);
  EXPECT_EQ(b["summary"]["stop_reason"], "target reached");
  EXPECT_EQ(b["points"].back()["k1"].get<double>(), -1e-12);
  EXPECT_EQ(b["summary"]["rejected_steps"], 0);
}

// A parameter that cannot be varied from its value towards --to is named with the model's
// reason before anything is computed.
TEST(cliContinue, ParametersThatCannotBeVariedSayWhy) {
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"--model", "pcr3bp", "--from", "L1", "--param", "c_h", "--to", "0.2"},
       {"--param c_h cannot be varied from 0", "c_h = ", "drag = none"}},
      {{"--model", "pcr3bp", "--set", "preset=sun-jupiter", "--from", "L1", "--param", "mu", "--to",
        "0.01"},
       {"mu is set by preset = sun-jupiter"}},
      {{"--model", "pcr3bp", "--from", "L1", "--param", "mu", "--to", "0.9"},
       {"--to 0.9 is outside the range of mu", "mu must be in (0, 0.5], got 0.9"}},
      {{"--model", "ball", "--param", "k1", "--to", "1"},
       {"--to 1 is outside the range of k1", "no saddle"}},
  };
  for (const auto& [options, words] : cases) {
    std::vector<std::string> args = {"continue"};
    args.insert(args.end(), options.begin(), options.end());
    const auto r = run_escape(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.out, "");
    for (const std::string& word : words) {
      EXPECT_NE(r.err.find(word), std::string::npos) << word << " not in: " << r.err;
    }
  }
}

// --from is --equilibrium under another name: two different names are a usage error.
TEST(cliContinue, FromAndEquilibriumMustAgree) {
  for (const char* command : {"continue", "lyapunov"}) {
    std::vector<std::string> args = {command, "--model",       "pcr3bp", "--from",
                                     "L1",    "--equilibrium", "L2"};
    if (args[0] == "continue") {
      args.insert(args.end(), {"--param", "mu", "--to", "0.02"});
    } else {
      args.insert(args.end(), {"--energy-range", "1e-4:2e-4"});
    }
    const auto conflict = run_escape(args);
    EXPECT_EQ(conflict.exit_code, 2) << command;
    EXPECT_EQ(conflict.out, "");
    for (const char* word : {"--from L1", "--equilibrium L2", "different equilibria"}) {
      EXPECT_NE(conflict.err.find(word), std::string::npos) << word << " not in: " << conflict.err;
    }
    args[6] = "L1";  // the same name twice
    const auto same = run_escape(args);
    EXPECT_EQ(same.exit_code, 0) << command << ": " << same.err;
  }
}

TEST(cliContinue, NonFiniteNumbersAreNamed) {
  auto ball = [](std::vector<std::string> extra) {
    std::vector<std::string> args = {"continue", "--model", "ball", "--param", "k1"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_escape(args);
  };
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--to", "nan"}, "--to must be a finite number, got nan"},
      {{"--to", "inf"}, "--to must be a finite number, got inf"},
      {{"--to", "1", "--initial-step", "nan"}, "--initial-step must be a finite number, got nan"},
      {{"--to", "1", "--max-step", "inf"}, "--max-step must be a finite number, got inf"},
      {{"--to", "1", "--min", "nan"}, "--min must be a number"},
      {{"--to", "1", "--max", "nan"}, "--max must be a number"},
      {{"--to", "1", "--max-steps", "0"}, "--max-steps must be >= 1, got 0"},
      {{"--to", "-5.91"}, "--to must differ from the start value -5.91"},
  };
  for (const auto& [extra, message] : cases) {
    const auto r = ball(extra);
    EXPECT_EQ(r.exit_code, 1) << message;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(message), std::string::npos) << message << " not in: " << r.err;
  }
}

std::vector<std::string> l1_with_drag(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"continue", "--model", "pcr3bp",  "--set", "drag=external",
                                   "--from",   "L1",      "--param", "c_h"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// Each command line fails with `code`, nothing on stdout and the message on stderr, which
// names no library field (min_step is derived, never typed) nor library function.
void expect_errors(const std::vector<std::pair<std::vector<std::string>, std::string>>& cases,
                   int code) {
  for (const auto& [args, message] : cases) {
    const auto r = run_escape(args);
    EXPECT_EQ(r.exit_code, code) << message << ": " << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(message), std::string::npos) << message << " not in: " << r.err;
    for (const char* internal : {"min_step", "max_step", "continue_equilibrium"}) {
      EXPECT_EQ(r.err.find(internal), std::string::npos) << internal << " in: " << r.err;
    }
  }
}

// --to, --min and --max that contradict each other or the start value are a usage error
// naming the options (before, --to 0.2 --max 0.1 stopped at 0.1 with exit 0, saying nothing of
// --to).
TEST(cliContinue, ConflictingBoundsAreAUsageErrorNamingBoth) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {l1_with_drag({"--to", "0.2", "--max", "0.1"}),
       "--to 0.2 lies above --max 0.1: the branch would stop on --max before reaching it"},
      {l1_with_drag({"--to", "0.2", "--min", "0.3", "--max", "0.25"}),
       "--min 0.3 must be below --max 0.25"},
      {l1_with_drag({"--to", "0.2", "--min", "0.1", "--max", "0.1"}),
       "--min 0.1 must be below --max 0.1"},
      {l1_with_drag({"--to", "0.2", "--min", "0.05"}),
       "--min 0.05 lies above the start value c_h = 0"},
      {l1_with_drag({"--to", "0.2", "--max", "-1"}), "--max -1 lies below the start value c_h = 0"},
      {{"continue", "--model", "pcr3bp", "--from", "L1", "--param", "mu", "--to", "1e-4", "--min",
        "5e-4"},
       "--to 1e-04 lies below --min 5e-04: the branch would stop on --min before reaching it"},
      {l1_with_drag({"--to", "0.2", "--initial-step", "0.01", "--max-step", "1e-3"}),
       "--initial-step 0.01 must not exceed --max-step 0.001"},
  };
  expect_errors(cases, kExitUsage);
}

// Each option is named as typed, with its value; min_step (derived from --initial-step) never
// appears as if the user had given it. Counts have an upper bound.
TEST(cliContinue, StepOptionsAreNamedAsTyped) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {l1_with_drag({"--to", "0.2", "--initial-step", "0"}), "--initial-step must be > 0, got 0"},
      {l1_with_drag({"--to", "0.2", "--initial-step", "-1"}), "--initial-step must be > 0, got -1"},
      {l1_with_drag({"--to", "0.2", "--max-step", "0"}), "--max-step must be > 0, got 0"},
      {l1_with_drag({"--to", "0.2", "--max-steps", "2000000000"}),
       "--max-steps must be at most 100000 (the points are kept in memory), got 2000000000"},
      {l1_with_drag({"--to", "0.2", "--initial-step", "1e-300", "--max-step", "1e-6"}),
       "--initial-step 1e-300 is too small for the start point: the smallest step, 1e-3 x "
       "--initial-step, would be below"},
      // Without --initial-step the first step is --max-step where that is smaller: named as such.
      {l1_with_drag({"--to", "0.2", "--max-step", "1e-300"}),
       "--max-step 1e-300 is too small for the start point: the smallest step, 1e-3 x the first "
       "step (--max-step, below the default --initial-step), would be below"},
  };
  expect_errors(cases, kExitFailure);
  const auto help = run_escape({"continue", "--help"});
  EXPECT_NE(help.out.find("step limit (at most 100000)"), std::string::npos) << help.out;
}

// Without --min the L2 branch returns to c_h = 0, the end of c_h's range: it stops there,
// named, as with --min 0 (before: "step size below minimum" after 36 rejected steps, 30 of
// them against the edge), and the run is complete.
TEST(cliContinue, BranchReachingTheEndOfTheRangeIsComplete) {
  const auto r =
      run_escape({"continue", "--model", "pcr3bp", "--set", "mu=9.537e-4", "--set", "drag=external",
                  "--from", "L2", "--param", "c_h", "--to", "0.2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  EXPECT_EQ(j["summary"]["stop_reason"], "parameter range end");
  EXPECT_EQ(j["points"].back()["c_h"].get<double>(), 0.0);
  // The branch --min 0 gives, point for point, with its rejected steps (near the fold).
  const auto bounded =
      run_escape({"continue", "--model", "pcr3bp", "--set", "mu=9.537e-4", "--set", "drag=external",
                  "--from", "L2", "--param", "c_h", "--to", "0.2", "--min", "0", "--json"});
  ASSERT_EQ(bounded.exit_code, 0) << bounded.err;
  const Json b = parse_output(bounded);
  EXPECT_EQ(j["points"], b["points"]);
  EXPECT_EQ(j["summary"]["rejected_steps"], b["summary"]["rejected_steps"]);
  EXPECT_LT(j["summary"]["rejected_steps"].get<int>(), 10);
  for (const char* word :
       {"reached the lower bound 0 of c_h (its range: >= 0)",
        "on the edge of the range of c_h (>= 0; the model is not defined beyond it), short of "
        "--to 0.2: complete"}) {
    EXPECT_NE(r.err.find(word), std::string::npos) << word << " not in: " << r.err;
  }
  EXPECT_EQ(r.err.find("INCOMPLETE"), std::string::npos) << r.err;
}

// The steps are reported on stderr like the other commands' work (a one-line summary when
// stderr is not a terminal); --quiet silences it.
TEST(cliContinue, ReportsProgressUnlessQuiet) {
  const auto r = run_escape(l1_with_drag({"--to", "0.05"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(r.progress.size(), 1u) << r.err;
  EXPECT_EQ(r.progress[0].rfind("continuation steps: ", 0), 0u) << r.progress[0];
  EXPECT_NE(r.progress[0].find("/500 in "), std::string::npos) << r.progress[0];
  const auto quiet = run_escape(l1_with_drag({"--to", "0.05", "--quiet"}));
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_TRUE(quiet.progress.empty());
  EXPECT_EQ(quiet.out, r.out);
}

// ---------------------------------------------------------------------------------------
// Models of three degrees of freedom, through the same code path as the planar ones.

double number(const Json& value) {
  return value.get<double>();
}

// The spatial CR3BP with external drag, continued in c_h from L1: the shifted L1 stays in the
// plane (z = 0 = pz) and is the planar model's shifted L1, point by point: the planar branch
// visits the same values of c_h (the out-of-plane components of the tangent vanish, so the
// steps are the planar ones), and the planar equilibrium solved directly at each c_h of the
// spatial branch is its (x, y, px, py). The saddle has the planar lambda, and the planar
// omega_p is one of its two centre frequencies (the other is the vertical one).
TEST(cliContinue, SpatialCr3bpL1WithDragIsThePlanarShiftedL1) {
  const auto spatial = run_escape({"continue", "--model", "cr3bp", "--set", "drag=external",
                                   "--from", "L1", "--param", "c_h", "--to", "0.2", "--json"});
  ASSERT_EQ(spatial.exit_code, 0) << spatial.err;
  const Json s = parse_output(spatial);
  EXPECT_EQ(s["summary"]["stop_reason"], "target reached");
  EXPECT_EQ(s["state_names"], Json::array({"x", "y", "z", "px", "py", "pz"}));
  const auto planar_run = run_escape({"continue", "--model", "pcr3bp", "--set", "drag=external",
                                      "--from", "L1", "--param", "c_h", "--to", "0.2", "--json"});
  ASSERT_EQ(planar_run.exit_code, 0) << planar_run.err;
  const Json p = parse_output(planar_run);
  ASSERT_EQ(s["points"].size(), p["points"].size());
  ASSERT_GE(s["points"].size(), 3u);

  const ModelEntry& pcr3bp = find_model("pcr3bp");
  for (std::size_t i = 0; i < s["points"].size(); ++i) {
    const Json& point = s["points"][i];
    const Json& z = point["state"];
    ASSERT_EQ(z.size(), 6u);
    const double c_h = number(point["c_h"]);
    SCOPED_TRACE("c_h = " + std::to_string(c_h));
    EXPECT_LE(std::abs(number(z[2])), 1e-14);
    EXPECT_LE(std::abs(number(z[5])), 1e-14);
    const Eigen::Vector4d in_plane(number(z[0]), number(z[1]), number(z[3]), number(z[4]));
    const Json& q = p["points"][i]["state"];
    EXPECT_NEAR(number(p["points"][i]["c_h"]), c_h, 1e-12);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(number(q[k]), in_plane[k], 1e-10);

    std::ostringstream text;
    text.precision(17);
    text << c_h;
    const ParameterValues values = pcr3bp.resolve({{"drag", "external"}, {"c_h", text.str()}});
    const Saddle planar = analyze_saddle(*pcr3bp.make_system(values), in_plane);
    EXPECT_LE((planar.state() - in_plane).cwiseAbs().maxCoeff(), 1e-10);
    ASSERT_TRUE(point["saddle"].is_object()) << point.dump();
    const Json& rates = point["saddle"];
    EXPECT_NEAR(number(rates["lambda"]), planar.normal_form.lambda, 1e-10);
    ASSERT_EQ(rates["omegas"].size(), 2u);
    EXPECT_EQ(number(rates["omega_p"]), number(rates["omegas"][0]));
    const double omega_p = planar.normal_form.omegas.at(0);
    EXPECT_LT(std::min(std::abs(number(rates["omegas"][0]) - omega_p),
                       std::abs(number(rates["omegas"][1]) - omega_p)),
              1e-10);
  }
}

// The origin of the rotating saddle stays an equilibrium for every rotation rate omega; its
// exponents are the roots s of det P(s) = 0, P(s) = s^2 I + 2 s [Omega]x + K + Omega Omega^T
// - |Omega|^2 I with K = diag(-k1, k2, k3) (r'' + 2 Omega x r' + Omega x (Omega x r) + K r =
// 0). Continued in omega: lambda and both centre frequencies solve it at every saddle point,
// and the saddle ends in a branch/saddle-node point where det P(0) = 0 (the rotation
// stabilizes it), after which no point is a saddle.
TEST(cliContinue, RotatingSaddleRatesSolveTheCharacteristicEquation) {
  const auto r = run_escape({"continue", "--model", "rotating_saddle", "--from", "saddle",
                             "--param", "omega", "--to", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  EXPECT_EQ(j["summary"]["stop_reason"], "target reached");
  const double k1 = 1.0, k2 = 2.0, k3 = 3.0, theta = 0.6, phi = 0.8;  // the defaults
  const auto characteristic = [&](double omega, std::complex<double> s) {
    const Eigen::Vector3d w =
        omega * Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                std::cos(theta));
    Eigen::Matrix3d cross;
    cross << 0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0;
    const Eigen::Matrix3d stiffness = Eigen::Vector3d(-k1, k2, k3).asDiagonal().toDenseMatrix() +
                                      w * w.transpose() -
                                      w.squaredNorm() * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3cd P = s * s * Eigen::Matrix3cd::Identity() +
                               2.0 * s * cross.cast<std::complex<double>>() +
                               stiffness.cast<std::complex<double>>();
    // Relative to the size of its terms.
    const double scale = std::norm(s) + 2.0 * std::abs(s) * omega + stiffness.norm();
    return std::abs(P.determinant()) / (scale * scale * scale);
  };
  int saddles = 0;
  double saddle_node = -1.0;
  for (const Json& sp : j["special_points"]) {
    if (sp["type"] == "branch/saddle-node") saddle_node = number(sp["omega"]);
  }
  ASSERT_GT(saddle_node, 0.5);
  EXPECT_LT(characteristic(saddle_node, 0.0), 1e-9) << "omega = " << saddle_node;
  for (const Json& point : j["points"]) {
    const double omega = number(point["omega"]);
    for (const Json& x : point["state"]) EXPECT_EQ(number(x), 0.0);
    EXPECT_EQ(point["saddle"].is_object(), omega < saddle_node) << "omega = " << omega;
    if (!point["saddle"].is_object()) continue;
    ++saddles;
    const Json& rates = point["saddle"];
    EXPECT_LT(characteristic(omega, number(rates["lambda"])), 1e-12) << "omega = " << omega;
    ASSERT_EQ(rates["omegas"].size(), 2u);
    EXPECT_LT(number(rates["omegas"][0]), number(rates["omegas"][1]));
    for (const Json& frequency : rates["omegas"]) {
      EXPECT_LT(characteristic(omega, std::complex<double>(0.0, number(frequency))), 1e-12)
          << "omega = " << omega;
    }
  }
  EXPECT_GE(saddles, 5);
  // The CSV has the second centre frequency as omega_3.
  const auto csv = run_escape({"continue", "--model", "rotating_saddle", "--from", "saddle",
                               "--param", "omega", "--to", "1"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const std::string header = csv.out.substr(0, csv.out.find('\n'));
  EXPECT_EQ(header.rfind("index,omega,x,y,z,px,py,pz,", 0), 0u) << header;
  EXPECT_EQ(header.substr(header.size() - 33), ",is_saddle,lambda,omega_p,omega_3") << header;
}

// The 3-DOF plugin tilted_saddle_3d (tests/plugins): its saddle continued in the tilt f runs
// on the closed form f = alpha x - beta x^3 (alpha = beta = 1) into the fold at f = 2 / (3
// sqrt 3), x = 1 / sqrt 3, where it meets the well W+, and back to f = 0 at x = 1. On the way
// the saddle has lambda = sqrt(1 - 3 x^2) and the centre frequencies sqrt(1.5^2 + x^2 / 2),
// sqrt(2.5^2 + x^2 / 2); the damped well is stable.
TEST(cliContinue, ThreeDegreesOfFreedomPluginThroughItsFold) {
  const auto r = run_escape({"--plugin", ESCAPE_TILTED_SADDLE_3D_PLUGIN, "continue", "--model",
                             "tilted_saddle_3d", "--set", "c=0.1", "--from", "saddle", "--param",
                             "f", "--to", "0.5", "--min", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = parse_output(r);
  EXPECT_EQ(j["summary"]["stop_reason"], "parameter left bounds");
  const Json* fold = nullptr;
  for (const Json& sp : j["special_points"]) {
    if (sp["type"] == "fold") fold = &sp;
  }
  ASSERT_NE(fold, nullptr) << j["special_points"].dump();
  EXPECT_TRUE((*fold)["located"].get<bool>());
  EXPECT_NEAR(number((*fold)["f"]), 2.0 / (3.0 * std::sqrt(3.0)), 1e-9);
  EXPECT_NEAR(number((*fold)["state"][0]), 1.0 / std::sqrt(3.0), 1e-6);
  const int fold_step = (*fold)["step"].get<int>();
  for (const Json& point : j["points"]) {
    const double f = number(point["f"]);
    const double x = number(point["state"][0]);
    SCOPED_TRACE("f = " + std::to_string(f) + ", x = " + std::to_string(x));
    EXPECT_NEAR(x - x * x * x, f, 1e-12);
    for (std::size_t k = 1; k < 6; ++k) EXPECT_LE(std::abs(number(point["state"][k])), 1e-12);
    const bool before_fold = point["index"].get<int>() < fold_step;
    EXPECT_EQ(point["unstable_count"].get<int>(), before_fold ? 1 : 0);
    ASSERT_EQ(point["saddle"].is_object(), before_fold);
    if (!before_fold) continue;
    const Json& rates = point["saddle"];
    EXPECT_NEAR(number(rates["lambda"]), std::sqrt(1.0 - 3.0 * x * x), 1e-8);
    ASSERT_EQ(rates["omegas"].size(), 2u);
    EXPECT_NEAR(number(rates["omegas"][0]), std::sqrt(1.5 * 1.5 + 0.5 * x * x), 1e-10);
    EXPECT_NEAR(number(rates["omegas"][1]), std::sqrt(2.5 * 2.5 + 0.5 * x * x), 1e-10);
  }
  EXPECT_EQ(number(j["points"].back()["f"]), 0.0);
  EXPECT_NEAR(number(j["points"].back()["state"][0]), 1.0, 1e-12);
}

TEST(cliContinue, CsvAndErrors) {
  const auto csv = run_escape({"continue", "--model", "pcr3bp", "--set", "drag=external", "--from",
                               "L1", "--param", "c_h", "--to", "0.05"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("index,c_h,", 0), 0u) << csv.out.substr(0, 80);
  const std::string header = csv.out.substr(0, csv.out.find('\n'));
  EXPECT_GE(header.size(), 33u);
  EXPECT_EQ(header.substr(header.size() - 33), "is_saddle,lambda,omega_p,b1,b2,b3") << header;
  const auto bad =
      run_escape({"continue", "--model", "pcr3bp", "--from", "L1", "--param", "drag", "--to", "1"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("c_h"), std::string::npos) << bad.err;
  const auto missing = run_escape({"continue", "--model", "pcr3bp", "--from", "L1"});
  EXPECT_EQ(missing.exit_code, 2);
}

}  // namespace
}  // namespace escape::cli
