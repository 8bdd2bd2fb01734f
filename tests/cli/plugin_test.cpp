// Every command of `escape` on a user's model loaded with --plugin: the coupled quartic
// saddle of examples/user_model (built in the tree as ESCAPE_QUARTIC_PLUGIN), checked
// against its closed forms, and the refusals of the plugin loader as the tool reports them.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::parse_output;
using testing::run_escape;
using testing::run_json;

std::vector<std::string> with_plugin(std::vector<std::string> args) {
  args.insert(args.begin(), {"--plugin", ESCAPE_QUARTIC_PLUGIN});
  return args;
}

TEST(cliPlugin, ModelsListsThePluginModel) {
  const Json j = run_json(with_plugin({"models", "--json", "--model", "quartic_saddle"}));
  ASSERT_EQ(j["models"].size(), 1u);
  const Json& m = j["models"][0];
  EXPECT_EQ(m["name"], "quartic_saddle");
  EXPECT_NE(m["origin"].get<std::string>().find("quartic_saddle"), std::string::npos);
  ASSERT_EQ(m["parameters"].size(), 5u);
  EXPECT_EQ(m["parameters"][0]["name"], "alpha");
  EXPECT_EQ(m["parameters"][0]["range"], "> 0");
  EXPECT_EQ(m["parameters"][4]["default"], 0.0);
  ASSERT_EQ(m["equilibria"].size(), 3u);
  EXPECT_EQ(m["equilibria"][1]["name"], "W+");
  EXPECT_DOUBLE_EQ(m["equilibria"][1]["guess"][0].get<double>(), 1.0);
  // Without the plugin the model is unknown.
  EXPECT_EQ(run_escape({"models", "--model", "quartic_saddle"}).exit_code, 1);
}

// With damping c: A has the eigenvalues (-c +- sqrt(c^2 + 4 alpha)) / 2 and
// (-c +- sqrt(c^2 - 4 omega^2)) / 2.
TEST(cliPlugin, LinearizeGivesTheClosedForm) {
  const Json j = run_json(with_plugin(
      {"linearize", "--model", "quartic_saddle", "--set", "alpha=2", "--set", "c=0.3"}));
  EXPECT_NEAR(j["lambda"].get<double>(), std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(j["omega_p"].get<double>(), 1.5, 1e-14);
  EXPECT_NEAR(j["damped"]["beta1"].get<double>(), (-0.3 + std::sqrt(0.09 + 8.0)) / 2.0, 1e-13);
  EXPECT_FALSE(j["coupled"].get<bool>());
}

TEST(cliPlugin, TransitionAndBoundaryAgree) {
  const std::vector<std::string> problem = {"--model",  "quartic_saddle", "--set",     "c=0.2",
                                            "--energy", "0.01",           "--section", "dx=-0.1"};
  std::vector<std::string> transition = {"transition"};
  transition.insert(transition.end(), problem.begin(), problem.end());
  const Json linear = run_json(with_plugin(transition));
  EXPECT_EQ(linear["kind"], "ellipsoid");
  EXPECT_GT(linear["trace"]["area"].get<double>(), 0.0);

  for (const char* method : {"bisection", "manifold"}) {
    SCOPED_TRACE(method);
    std::vector<std::string> boundary = {"boundary", "--method", method, "--rays",
                                         "16",       "--tol",    "1e-9"};
    boundary.insert(boundary.end(), problem.begin(), problem.end());
    const Json j = run_json(with_plugin(boundary));
    EXPECT_EQ(j["summary"]["rays_ok"], 16);
    // A weakly nonlinear neck at h = 0.01: the nonlinear boundary is close to the trace.
    EXPECT_LT(j["comparison"]["relative_hausdorff"].get<double>(), 5e-3);
    EXPECT_GT(j["comparison"]["relative_hausdorff"].get<double>(), 1e-6);
  }
}

// The wells move as x = sqrt(alpha / beta): W+ continued in beta.
// Runs a command that reports its summary on stderr: exit 0 and JSON on stdout.
Json run_reporting(const std::vector<std::string>& args) {
  const auto r = run_escape(with_plugin(args));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return parse_output(r);
}

TEST(cliPlugin, ContinueFollowsTheWell) {
  const Json j = run_reporting({"continue", "--model", "quartic_saddle", "--from", "W+", "--param",
                                "beta", "--to", "4", "--json"});
  ASSERT_GT(j["points"].size(), 2u);
  for (const Json& point : j["points"]) {
    const double beta = point["beta"].get<double>();
    EXPECT_NEAR(point["state"][0].get<double>(), std::sqrt(1.0 / beta), 1e-9);
  }
  EXPECT_NEAR(j["points"].back()["beta"].get<double>(), 4.0, 1e-9);
}

// Small Lyapunov orbits of the conservative saddle have the linear period 2 pi / omega.
TEST(cliPlugin, LyapunovOrbitsOfTheSaddle) {
  const Json j = run_reporting({"lyapunov", "--model", "quartic_saddle", "--from", "saddle",
                                "--energy-range", "1e-6:1e-5", "--orbits", "3", "--json"});
  ASSERT_EQ(j["orbits"].size(), 3u);
  EXPECT_NEAR(j["linear_period"].get<double>(), 2.0 * std::numbers::pi / 1.5, 1e-13);
  for (const Json& orbit : j["orbits"]) {
    EXPECT_NEAR(orbit["period"].get<double>(), j["linear_period"].get<double>(), 1e-3);
    EXPECT_LE(orbit["periodicity_residual"].get<double>(), 1e-9);
  }
}

TEST(cliPlugin, RefusedPluginsNameTheFileAndTheReason) {
  const auto missing = run_escape({"--plugin", "/no/such.so", "models"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("plugin '/no/such.so': no such file"), std::string::npos)
      << missing.err;

  const auto not_model = run_escape({"--plugin", ESCAPE_NOT_A_MODEL_PLUGIN, "models"});
  EXPECT_EQ(not_model.exit_code, 1);
  EXPECT_NE(not_model.err.find("not an escape model library"), std::string::npos) << not_model.err;
  EXPECT_TRUE(not_model.out.empty());

  const auto wrong = run_escape({"--plugin", ESCAPE_WRONG_API_PLUGIN, "models"});
  EXPECT_EQ(wrong.exit_code, 1);
  EXPECT_NE(wrong.err.find("API version 999"), std::string::npos) << wrong.err;

  const auto duplicate = run_escape({"--plugin", ESCAPE_DUPLICATE_PLUGIN, "models"});
  EXPECT_EQ(duplicate.exit_code, 1);
  EXPECT_NE(duplicate.err.find("model 'ball'"), std::string::npos) << duplicate.err;

  const auto late = run_escape({"models", "--plugin", ESCAPE_QUARTIC_PLUGIN});
  EXPECT_EQ(late.exit_code, 2);
  EXPECT_NE(late.err.find("--plugin goes before the command"), std::string::npos) << late.err;

  // The same file twice is loaded once.
  const auto twice = run_escape({"--plugin", ESCAPE_QUARTIC_PLUGIN, "--plugin",
                                 ESCAPE_QUARTIC_PLUGIN, "models", "--model", "quartic_saddle"});
  EXPECT_EQ(twice.exit_code, 0) << twice.err;
}

}  // namespace
}  // namespace escape::cli
