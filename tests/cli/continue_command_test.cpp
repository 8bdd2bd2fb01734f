#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "escape/cli/cli.hpp"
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

TEST(cliContinue, ThreeDegreesOfFreedomAreNamed) {
  const auto r =
      run_escape({"continue", "--model", "cr3bp", "--from", "L1", "--param", "mu", "--to", "0.02"});
  EXPECT_EQ(r.exit_code, kExitFailure) << r.err;
  EXPECT_NE(r.err.find("escape continue: model 'cr3bp' has 3 degrees of freedom"),
            std::string::npos)
      << r.err;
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
