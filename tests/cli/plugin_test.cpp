// Every command of `escape` on a user's model loaded with --plugin: the coupled quartic
// saddle of examples/user_model (built in the tree as ESCAPE_QUARTIC_PLUGIN) and a 3-DOF
// plugin, checked against their closed forms, and the refusals of the plugin loader as the
// tool reports them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::lines;
using testing::parse_output;
using testing::ProcessResult;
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
  EXPECT_GT(linear["trace"]["volume"].get<double>(), 0.0);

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

// A 3-DOF plugin (tests/plugins/tilted_saddle_3d.cpp) through linearize and transition: at
// f = 0 its saddle is the origin with lambda = sqrt(alpha), centre frequencies omega_y and
// omega_z, and Q = -c p damps each mode on its own: beta1 = (-c + sqrt(c^2 + 4 alpha)) / 2 and
// the foci -c / 2 +- i sqrt(omega^2 - c^2 / 4). Without damping the tube's trace on any
// section x = -d is the 3-sphere of centre-mode energy h: semi-axes sqrt(2h) along py and pz,
// sqrt(2h) / omega along y and z.
TEST(cliPlugin, AThreeDofPluginHasTheClosedFormSaddleAndTube) {
  const std::vector<std::string> plugin = {"--plugin", ESCAPE_TILTED_SADDLE_3D_PLUGIN};
  std::vector<std::string> linearize = plugin;
  for (const char* a :
       {"linearize", "--model", "tilted_saddle_3d", "--set", "alpha=2", "--set", "c=0.3"}) {
    linearize.push_back(a);
  }
  const Json j = run_json(linearize);
  const double c = 0.3;
  EXPECT_NEAR(j["lambda"].get<double>(), std::sqrt(2.0), 1e-14);
  ASSERT_EQ(j["omegas"].size(), 2u);
  EXPECT_NEAR(j["omegas"][0].get<double>(), 1.5, 1e-14);
  EXPECT_NEAR(j["omegas"][1].get<double>(), 2.5, 1e-14);
  EXPECT_EQ(j["krein_signs"], Json::array({1, 1}));
  EXPECT_FALSE(j["coupled"].get<bool>());
  const Json& damped = j["damped"];
  EXPECT_TRUE(damped["saddle"].get<bool>());
  EXPECT_NEAR(damped["beta1"].get<double>(), (-c + std::sqrt(c * c + 8.0)) / 2.0, 1e-13);
  ASSERT_EQ(damped["foci"].size(), 2u);
  std::vector<double> frequencies;
  for (const Json& focus : damped["foci"]) {
    EXPECT_NEAR(focus[0].get<double>(), -c / 2.0, 1e-13);
    frequencies.push_back(focus[1].get<double>());
  }
  std::sort(frequencies.begin(), frequencies.end());
  EXPECT_NEAR(frequencies[0], std::sqrt(1.5 * 1.5 - c * c / 4.0), 1e-13);
  EXPECT_NEAR(frequencies[1], std::sqrt(2.5 * 2.5 - c * c / 4.0), 1e-13);

  const double h = 0.01;
  for (const char* section : {"dx=-0.05", "x=-0.2"}) {
    SCOPED_TRACE(section);
    std::vector<std::string> transition = plugin;
    for (const char* a : {"transition", "--model", "tilted_saddle_3d", "--energy", "0.01",
                          "--section", section, "--points", "24"}) {
      transition.push_back(a);
    }
    const Json t = run_json(transition);
    EXPECT_EQ(t["kind"], "tube");
    EXPECT_EQ(t["section"]["free_coordinates"], Json::array({"dy", "dz", "dpy", "dpz"}));
    const Json& trace = t["trace"];
    ASSERT_EQ(trace["empty"], false);
    const double r = std::sqrt(2.0 * h);
    const std::vector<double> expected = {r, r, r / 1.5, r / 2.5};  // descending
    ASSERT_EQ(trace["semi_axes"].size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(trace["semi_axes"][k].get<double>(), expected[k], 1e-12 * r);
      EXPECT_NEAR(trace["center"][k].get<double>(), 0.0, 1e-14);
    }
    ASSERT_EQ(trace["points"].size(), 24u);
    for (const Json& p : trace["points"]) {
      // Each point has centre-mode energy h: (py^2 + omega_y^2 y^2 + pz^2 + omega_z^2 z^2) / 2.
      const double y = p[0], z = p[1], py = p[2], pz = p[3];
      EXPECT_NEAR((py * py + 2.25 * y * y + pz * pz + 6.25 * z * z) / 2.0, h, 1e-12 * h);
    }
  }
}

// A 4-DOF plugin (tests/plugins/chain_saddle_4d.cpp) through every command, against its
// closed forms: the saddle at the origin with lambda = 1, centre frequencies 1.2, 1.7, 2.3
// and, with Q = -c p, beta1 = (-c + sqrt(c^2 + 4)) / 2 and the foci -c / 2 +- i sqrt(omega^2 -
// c^2 / 4); the undamped tube's trace a 5-sphere of centre-mode energy h; bisection and the
// stable manifold on the same directions of S^5; the coupling leaves the saddle as it is; the
// first centre mode's orbits are harmonic (x stays 0); and a kick along x moves in the double
// well alone, as the 3-DOF plugin's with the same well and damping does.
TEST(cliPlugin, AFourDofPluginThroughEveryCommand) {
  const std::vector<std::string> plugins = {"--plugin", ESCAPE_CHAIN_SADDLE_4D_PLUGIN, "--plugin",
                                            ESCAPE_TILTED_SADDLE_3D_PLUGIN};
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), plugins.begin(), plugins.end());
    const ProcessResult r = run_escape(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return parse_output(r);
  };
  const double omega[3] = {1.2, 1.7, 2.3};
  const double c = 0.3;
  const Json lin = run({"linearize", "--model", "chain_saddle_4d", "--set", "c=0.3"});
  EXPECT_NEAR(lin["lambda"].get<double>(), 1.0, 1e-14);
  ASSERT_EQ(lin["omegas"].size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(lin["omegas"][k].get<double>(), omega[k], 1e-14);
  EXPECT_NEAR(lin["damped"]["beta1"].get<double>(), (-c + std::sqrt(c * c + 4.0)) / 2.0, 1e-13);
  std::vector<double> frequencies;
  for (const Json& focus : lin["damped"]["foci"]) {
    EXPECT_NEAR(focus[0].get<double>(), -c / 2.0, 1e-13);
    frequencies.push_back(focus[1].get<double>());
  }
  std::sort(frequencies.begin(), frequencies.end());
  ASSERT_EQ(frequencies.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(frequencies[k], std::sqrt(omega[k] * omega[k] - c * c / 4.0), 1e-13);
  }

  const double h = 0.01;
  const double r = std::sqrt(2.0 * h);
  const Json tube = run({"transition", "--model", "chain_saddle_4d", "--energy", "0.01",
                         "--section", "dx=-0.1", "--points", "12"});
  EXPECT_EQ(tube["kind"], "tube");
  EXPECT_EQ(tube["section"]["free_coordinates"],
            Json::array({"dy1", "dy2", "dy3", "dpy1", "dpy2", "dpy3"}));
  const std::vector<double> axes = {r, r, r, r / 1.2, r / 1.7, r / 2.3};  // descending
  ASSERT_EQ(tube["trace"]["semi_axes"].size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(tube["trace"]["semi_axes"][k].get<double>(), axes[k], 1e-12 * r);
  }

  std::vector<double> radii[2];
  int m = 0;
  for (const char* method : {"bisection", "manifold"}) {
    SCOPED_TRACE(method);
    const Json b = run({"boundary", "--model", "chain_saddle_4d", "--set", "c=0.1", "--energy",
                        "0.01", "--section", "dx=-0.1", "--method", method, "--rays", "16", "--tol",
                        "1e-10", "--quiet"});
    EXPECT_EQ(b["degrees_of_freedom"], 4);
    EXPECT_EQ(b["directions"]["sphere_dimension"], 5);
    EXPECT_EQ(b["summary"]["rays_ok"], 16);
    for (const Json& p : b["points"]) radii[m].push_back(p["radius"].get<double>());
    // The worst case over S^5 lies between the rays: at least their largest |r - 1|.
    EXPECT_GE(b["comparison"]["max_distance_linear"].get<double>(),
              b["comparison"]["max_distance_rays"].get<double>());
    ++m;
  }
  ASSERT_EQ(radii[0].size(), radii[1].size());
  for (std::size_t k = 0; k < radii[0].size(); ++k) EXPECT_NEAR(radii[1][k], radii[0][k], 1e-8);

  const Json family = run(
      {"continue", "--model", "chain_saddle_4d", "--param", "epsilon", "--to", "1.5", "--json"});
  EXPECT_NEAR(family["points"].back()["epsilon"].get<double>(), 1.5, 1e-12);
  for (const Json& point : family["points"]) {
    for (const Json& x : point["state"]) EXPECT_EQ(x.get<double>(), 0.0);
    EXPECT_NEAR(point["saddle"]["lambda"].get<double>(), 1.0, 1e-14);
  }

  const Json orbits = run({"lyapunov", "--model", "chain_saddle_4d", "--energy-range", "1e-5:1e-4",
                           "--orbits", "3", "--json"});
  ASSERT_EQ(orbits["orbits"].size(), 3u);
  for (const Json& orbit : orbits["orbits"]) {
    EXPECT_NEAR(orbit["period"].get<double>(), 2.0 * std::numbers::pi / 1.2, 1e-9);
  }

  const Json four = run({"impulse", "--model", "chain_saddle_4d", "--set", "c=0.2", "--at",
                         "x=-0.5,y1=0,y2=0,y3=0", "--json"});
  const Json three = run({"impulse", "--model", "tilted_saddle_3d", "--set", "c=0.2", "--at",
                          "x=-0.5,y=0,z=0", "--json"});
  EXPECT_NEAR(four["speed"].get<double>(), three["speed"].get<double>(),
              1e-9 * three["speed"].get<double>());
  EXPECT_NEAR(four["direction"][0].get<double>(), 1.0, 1e-9);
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

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A truncated library, an entry point without a models function, one that is data and a
// model whose coordinates repeat: refused with the file and the reason, no signal.
TEST(cliPlugin, BrokenPluginsAreRefusedWithoutCrashing) {
  const std::string cut = ::testing::TempDir() + "/cli_truncated_plugin.so";
  {
    std::ifstream in(ESCAPE_QUARTIC_PLUGIN, std::ios::binary);
    std::string head(3000, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    std::ofstream(cut, std::ios::binary | std::ios::trunc) << head;
  }
  const auto truncated = run_escape({"--plugin", cut, "models"});
  EXPECT_EQ(truncated.exit_code, 1);
  EXPECT_TRUE(contains(truncated.err, "plugin '" + cut +
                                          "': not a shared library that can be loaded: it is "
                                          "truncated"))
      << truncated.err;

  const auto null_models = run_escape({"--plugin", ESCAPE_NULL_MODELS_PLUGIN, "models"});
  EXPECT_EQ(null_models.exit_code, 1);
  EXPECT_TRUE(contains(null_models.err, "its entry point gave no models function (null)"))
      << null_models.err;

  const auto data = run_escape({"--plugin", ESCAPE_DATA_ENTRY_PLUGIN, "models"});
  EXPECT_EQ(data.exit_code, 1);
  EXPECT_TRUE(contains(data.err, "its escape_model_plugin_v1 is not a function but data"))
      << data.err;

  const auto twice = run_escape({"--plugin", ESCAPE_DUPLICATE_COORDINATES_PLUGIN, "models"});
  EXPECT_EQ(twice.exit_code, 1);
  EXPECT_TRUE(contains(twice.err, "model 'twice_x' has two coordinates named 'x'")) << twice.err;
}

std::vector<std::string> misbehaving(std::vector<std::string> args) {
  args.insert(args.begin(), {"--plugin", ESCAPE_MISBEHAVING_PLUGIN});
  return args;
}

// The models of tests/plugins/misbehaving_models.hpp: the message names the model, what is
// not finite and where, keeps the model's own exception text, and nothing of Ceres (glog)
// reaches standard error.
TEST(cliPlugin, ModelsThatCannotBeEvaluatedSaySo) {
  const auto nan = run_escape(misbehaving({"linearize", "--model", "nan_at_saddle"}));
  EXPECT_EQ(nan.exit_code, 1);
  EXPECT_TRUE(contains(nan.err,
                       "model 'nan_at_saddle' cannot be evaluated at the guess z = "
                       "(0, 0, 0, 0): H = nan"))
      << nan.err;
  const auto cone = run_escape(misbehaving({"linearize", "--model", "cone"}));
  EXPECT_EQ(cone.exit_code, 1);
  EXPECT_TRUE(contains(cone.err, "model 'cone' cannot be evaluated at the guess")) << cone.err;
  EXPECT_TRUE(contains(cone.err, "H is not differentiable there")) << cone.err;
  const auto thrown =
      run_escape(misbehaving({"linearize", "--model", "throwing", "--set", "radius=0"}));
  EXPECT_EQ(thrown.exit_code, 1);
  EXPECT_TRUE(contains(thrown.err, "throwing: H is undefined this far from the saddle"))
      << thrown.err;
  for (const auto* r : {&nan, &cone, &thrown}) {
    EXPECT_FALSE(contains(r->err, "WARNING")) << r->err;
    EXPECT_FALSE(contains(r->err, "trust_region_minimizer")) << r->err;
    EXPECT_EQ(lines(r->err).size(), 1u) << r->err;
  }
}

// The boundaries where the orbits reach the defect: the bisection's transit orbits leave the
// disc of radius 0.05 at h = 0.001, the manifold method's backward flights that of radius
// 0.02. The failure says what the model did, not only that a method found nothing ("no start
// point").
TEST(cliPlugin, BoundariesThatReachTheDefectSayWhatTheModelDid) {
  for (const auto& [method, radius] : std::vector<std::pair<std::string, std::string>>{
           {"manifold", "radius=0.02"}, {"bisection", "radius=0.05"}}) {
    SCOPED_TRACE(method);
    const std::vector<std::string> problem = {"--method",  method,     "--energy", "0.001",
                                              "--section", "dx=-0.03", "--rays",   "8",
                                              "--set",     "c=0.1",    "--set",    radius};
    std::vector<std::string> nan = {"boundary", "--model", "nan_away"};
    nan.insert(nan.end(), problem.begin(), problem.end());
    const auto n = run_escape(misbehaving(nan));
    EXPECT_EQ(n.exit_code, 1);
    EXPECT_TRUE(contains(n.err, "the vector field is not finite at t = ")) << n.err;
    EXPECT_TRUE(contains(n.err, ": model 'nan_away': H = nan")) << n.err;

    std::vector<std::string> throwing = {"boundary", "--model", "throwing"};
    throwing.insert(throwing.end(), problem.begin(), problem.end());
    const auto t = run_escape(misbehaving(throwing));
    EXPECT_EQ(t.exit_code, 1);
    EXPECT_TRUE(contains(t.err, "throwing: H is undefined this far from the saddle")) << t.err;
    for (const auto* r : {&n, &t}) EXPECT_FALSE(contains(r->err, "WARNING")) << r->err;
  }
}

// Every elementary function through the commands: the saddle of elementary_saddle.cpp has
// Hess V = [[-alpha, epsilon], [epsilon, omega^2]], so lambda^2 and -omega_p^2 are the
// eigenvalues of -Hess V; the nonlinear boundaries (the manifold method on the recorded
// tape) agree with each other near the linear one.
TEST(cliPlugin, AModelOfEveryElementaryFunctionRunsThroughTheCommands) {
  const std::vector<std::string> plugin = {"--plugin", ESCAPE_ELEMENTARY_PLUGIN};
  std::vector<std::string> args = plugin;
  for (const char* a : {"linearize", "--model", "elementary_saddle", "--set", "epsilon=0.2"}) {
    args.push_back(a);
  }
  const Json j = run_json(args);
  const double alpha = 1.0, w2 = 1.5 * 1.5, e = 0.2;
  const double root = std::sqrt((alpha + w2) * (alpha + w2) + 4.0 * e * e);
  EXPECT_NEAR(j["lambda"].get<double>(), std::sqrt((alpha - w2 + root) / 2.0), 1e-12);
  EXPECT_NEAR(j["omega_p"].get<double>(), std::sqrt((w2 - alpha + root) / 2.0), 1e-12);

  // The manifold method also solves every ray on the Taylor parameterization of W^s, which
  // runs the recorded tape (kAntiderivative nodes, integer powers as products) in Taylor
  // arithmetic.
  std::vector<double> areas;
  for (const std::vector<std::string>& method :
       {std::vector<std::string>{"--method", "bisection"},
        std::vector<std::string>{"--method", "manifold"},
        std::vector<std::string>{"--method", "manifold", "--start-surface", "parameterization"}}) {
    SCOPED_TRACE(method.back());
    std::vector<std::string> boundary = plugin;
    for (const char* a : {"boundary", "--model", "elementary_saddle", "--set", "c=0.2", "--energy",
                          "0.01", "--section", "dx=-0.1", "--rays", "16", "--tol", "1e-9"}) {
      boundary.push_back(a);
    }
    boundary.insert(boundary.end(), method.begin(), method.end());
    const Json b = run_json(boundary);
    EXPECT_EQ(b["summary"]["rays_ok"], 16);
    EXPECT_LT(b["comparison"]["relative_hausdorff"].get<double>(), 5e-3);
    EXPECT_GT(b["comparison"]["relative_hausdorff"].get<double>(), 1e-5);
    if (method.size() > 2) {
      EXPECT_EQ(b["manifold"]["parameterization"]["points_on_it"], 16);
    }
    areas.push_back(b["comparison"]["relative_area_boundary"].get<double>());
  }
  EXPECT_NEAR(areas[1], areas[0], 1e-7);
  EXPECT_NEAR(areas[2], areas[0], 1e-7);
}

}  // namespace
}  // namespace escape::cli
