// escape impulse: output keys and their consistency, agreement with the library, the text
// report, a plugin model, and the errors (usage: exit 2; library: exit 1), each naming the
// value at fault.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "escape/cli/command.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/minimum_escape_speed.hpp"
#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::parse_output;
using testing::ProcessResult;
using testing::run_escape;
using testing::run_json;

// escape impulse on the rotating damped ball (omega = 1, c_d = 0.5), plus extra.
std::vector<std::string> ball_args(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"impulse", "--model", "ball",          "--set", "omega=1",
                                   "--set",   "c_d=0.5", "--equilibrium", "saddle"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

std::vector<double> numbers(const Json& array) {
  std::vector<double> out;
  for (const Json& x : array) out.push_back(x.get<double>());
  return out;
}

TEST(cliImpulse, JsonHasEveryKeyAndAgreesWithTheLibrary) {
  const Json j = run_json(ball_args({"--at", "x=-0.02,y=0", "--json"}));
  const double speed = j["speed"].get<double>();
  const std::vector<double> velocity = numbers(j["velocity"]);
  const std::vector<double> direction = numbers(j["direction"]);
  const std::vector<double> state = numbers(j["state"]);
  ASSERT_EQ(velocity.size(), 2u);
  ASSERT_EQ(direction.size(), 2u);
  ASSERT_EQ(state.size(), 4u);
  EXPECT_NEAR(std::hypot(velocity[0], velocity[1]), speed, 1e-15 * speed);
  EXPECT_NEAR(std::hypot(direction[0], direction[1]), 1.0, 1e-15);
  EXPECT_NEAR(velocity[0], speed * direction[0], 1e-15);
  EXPECT_EQ(state[0], -0.02);
  EXPECT_EQ(state[1], 0.0);
  EXPECT_GT(j["transit_time"].get<double>(), 0.0);
  const Json& optimizer = j["optimizer"];
  EXPECT_EQ(optimizer["algorithm"], "GN_DIRECT_L + LN_BOBYQA");
  EXPECT_GT(optimizer["evaluations"].get<int>(), 48);
  EXPECT_TRUE(optimizer["stop"] == "XTOL_REACHED" || optimizer["stop"] == "FTOL_REACHED")
      << optimizer["stop"];
  EXPECT_EQ(j["stop"], "converged");
  EXPECT_EQ(j["equilibrium"]["name"], "saddle");

  // The library on the same problem gives the same kick, bit for bit.
  const ModelEntry& entry = find_model("ball");
  const ParameterValues values = entry.resolve({{"omega", "1"}, {"c_d", "0.5"}});
  const std::shared_ptr<const DynamicalSystem> system = entry.make_system(values);
  const Saddle saddle = analyze_saddle(*system, find_equilibrium(entry, values, "saddle").guess);
  const MinimumEscapeSpeed m =
      minimum_escape_speed(KickProblem(system, saddle, Eigen::Vector2d(-0.02, 0.0)));
  ASSERT_TRUE(m.converged()) << m.message;
  EXPECT_EQ(speed, m.speed);
  EXPECT_EQ(velocity[1], m.velocity[1]);
  EXPECT_EQ(state[2], m.state[2]);
  EXPECT_EQ(j["transit_time"].get<double>(), m.transit_time);
  EXPECT_EQ(optimizer["evaluations"].get<int>(), m.evaluations);
}

// --tol is relative to the speed: the final bracket is that narrow.
TEST(cliImpulse, TolIsRelativeToTheSpeed) {
  const Json j = run_json(ball_args({"--at", "x=-0.02,y=0", "--json", "--tol", "1e-6"}));
  const double speed = j["speed"].get<double>();
  const std::vector<double> bracket = numbers(j["bracket"]);
  ASSERT_EQ(bracket.size(), 2u);
  EXPECT_EQ(bracket[1], speed);
  EXPECT_LT(bracket[0], speed);
  EXPECT_LE(speed - bracket[0], 1e-6 * speed);
  EXPECT_EQ(j["tolerance"].get<double>(), 1e-6);
}

TEST(cliImpulse, TextReport) {
  const ProcessResult r = run_escape(ball_args({"--at", "y=0,x=-0.02"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // The threshold speeds computed, out of the most the stages may compute (48 + 60).
  ASSERT_EQ(r.progress.size(), 1u);
  EXPECT_EQ(r.progress[0].rfind("threshold speeds: ", 0), 0u) << r.progress[0];
  EXPECT_NE(r.progress[0].find("/108 in "), std::string::npos) << r.progress[0];
  EXPECT_NE(r.out.find("smallest escaping speed 0.1345361"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("from q0 = (-0.02, 0)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("GN_DIRECT_L"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LN_BOBYQA"), std::string::npos) << r.out;
}

// The quartic saddle of examples/user_model with damping c and no coupling (epsilon = 0):
// the y motion only wastes energy, so the kick from the well W- at (-1, 0) is along +x,
// above the energetic bound sqrt(2 dE) with dE = alpha^2 / (4 beta) = 1/4.
TEST(cliImpulse, WorksOnAPluginModel) {
  const Json j =
      run_json({"--plugin", ESCAPE_QUARTIC_PLUGIN, "impulse", "--model", "quartic_saddle", "--set",
                "c=0.2", "--equilibrium", "saddle", "--at", "x=-1,y=0", "--json"});
  const std::vector<double> direction = numbers(j["direction"]);
  ASSERT_EQ(direction.size(), 2u);
  EXPECT_NEAR(direction[0], 1.0, 1e-6);
  EXPECT_NEAR(direction[1], 0.0, 2e-3);
  EXPECT_GT(j["speed"].get<double>(), std::sqrt(0.5));
  EXPECT_LT(j["speed"].get<double>(), 1.5 * std::sqrt(0.5));
}

// The key paths of a JSON value (objects' keys, recursively; arrays as one level).
void collect_keys(const Json& j, const std::string& prefix, std::set<std::string>* keys) {
  if (!j.is_object()) return;
  for (auto it = j.begin(); it != j.end(); ++it) {
    keys->insert(prefix + it.key());
    collect_keys(it.value(), prefix + it.key() + ".", keys);
  }
}

// The spatial CR3BP at z = 0 (internal drag) is the planar one: the optimal kick has no z
// component and the same speed; the JSON has the same keys in 3 DOF as in 2, with vectors of
// N and 2N entries.
TEST(cliImpulse, SpatialCr3bpInItsPlaneIsThePlanarOne) {
  const std::vector<std::string> common = {
      "--set", "drag=internal", "--set", "c_h=0.01", "--equilibrium", "L1", "--json"};
  std::vector<std::string> planar = {"impulse", "--model", "pcr3bp", "--at", "x=0.92,y=0"};
  std::vector<std::string> spatial = {"impulse", "--model", "cr3bp", "--at", "x=0.92,y=0,z=0"};
  planar.insert(planar.end(), common.begin(), common.end());
  spatial.insert(spatial.end(), common.begin(), common.end());
  const Json p = run_json(planar);
  const Json s = run_json(spatial);
  ASSERT_EQ(p["stop"], "converged");
  ASSERT_EQ(s["stop"], "converged");
  const double speed = p["speed"].get<double>();
  EXPECT_NEAR(s["speed"].get<double>(), speed, 1e-9 * speed);
  const std::vector<double> vp = numbers(p["velocity"]), vs = numbers(s["velocity"]);
  ASSERT_EQ(vp.size(), 2u);
  ASSERT_EQ(vs.size(), 3u);
  EXPECT_NEAR(vs[0], vp[0], 1e-6 * speed);
  EXPECT_NEAR(vs[1], vp[1], 1e-6 * speed);
  EXPECT_LT(std::abs(vs[2]), 1e-6 * speed);  // no kick out of the plane
  EXPECT_EQ(numbers(s["direction"]).size(), 3u);
  EXPECT_EQ(numbers(s["configuration"]).size(), 3u);
  const std::vector<double> state = numbers(s["state"]);
  ASSERT_EQ(state.size(), 6u);
  EXPECT_EQ(state[2], 0.0);
  EXPECT_LT(std::abs(state[5]), 1e-6 * speed);
  EXPECT_EQ(numbers(s["equilibrium"]["state"]).size(), 6u);
  EXPECT_EQ(s["equilibrium"]["coordinates"].size(), 6u);
  EXPECT_NEAR(s["energetic_bound"].get<double>(), p["energetic_bound"].get<double>(),
              1e-12 * speed);
  EXPECT_NEAR(s["transit_time"].get<double>(), p["transit_time"].get<double>(), 1e-6);
  std::set<std::string> keys_p, keys_s;
  collect_keys(p, "", &keys_p);
  collect_keys(s, "", &keys_s);
  EXPECT_EQ(keys_s, keys_p);
}

// The rotating saddle with a = 0 is linear (quadratic H, gyroscopic and damping forces linear
// in p): its minimum kick is the closed form |b| / |a| of docs/escape.md in 3 DOF, with n the
// row of q1 in C^-1 (conservative, first passage) or the left eigenvector of beta1 (damped).
TEST(cliImpulse, LinearRotatingSaddleMatchesTheClosedFormIn3Dof) {
  for (const char* damping : {"0", "0.2"}) {
    SCOPED_TRACE(std::string("c = ") + damping);
    const bool damped = std::string(damping) != "0";
    std::vector<std::string> args = {"impulse",
                                     "--model",
                                     "rotating_saddle",
                                     "--set",
                                     "a=0",
                                     "--set",
                                     std::string("c=") + damping,
                                     "--at",
                                     "x=-0.3,y=0.1,z=0.2",
                                     "--json"};
    if (!damped) args.insert(args.end(), {"--criterion", "first-passage"});
    const Json j = run_json(args);
    ASSERT_EQ(j["stop"], "converged");

    const ModelEntry& entry = find_model("rotating_saddle");
    const ParameterValues values = entry.resolve({{"a", "0"}, {"c", damping}});
    const auto system = entry.make_system(values);
    const Saddle saddle = analyze_saddle(*system, find_equilibrium(entry, values, "saddle").guess);
    const Eigen::VectorXd n = damped ? saddle.normal_form.damped.unstable_left
                                     : Eigen::VectorXd(saddle.normal_form.C_inverse.row(0));
    const Eigen::MatrixXd& S = saddle.linearization.hessian;
    const Eigen::MatrixXd mass_inverse = S.bottomRightCorner(3, 3).inverse();
    const Eigen::VectorXd q0{{-0.3, 0.1, 0.2}};
    Eigen::VectorXd rest(6);  // dz at rest: dH/dp = S_pq dq + S_pp dp = 0
    rest << q0 - saddle.state().head(3), -mass_inverse * S.bottomLeftCorner(3, 3) * q0;
    const Eigen::VectorXd a = mass_inverse * n.tail(3);
    const double b = n.dot(rest);
    const Eigen::VectorXd closed_form = -b * a / a.squaredNorm();
    EXPECT_NEAR(j["speed"].get<double>(), closed_form.norm(), 1e-9 * closed_form.norm());
    const std::vector<double> direction = numbers(j["direction"]);
    ASSERT_EQ(direction.size(), 3u);
    EXPECT_LT((Eigen::Vector3d(direction[0], direction[1], direction[2]) - closed_form.normalized())
                  .norm(),
              1e-4);
  }
}

// The 3-DOF tilted double well without tilt and coupling (f = epsilon = 0) and the 2-DOF
// quartic saddle with the same alpha, beta and damping are the same decoupled x motion plus
// damped transverse oscillators, which only take energy: from the well (x = +-1) the minimum
// kick is along the x axis, the 1-D threshold, the same number in both (above the energetic
// bound sqrt(2 alpha^2 / (4 beta)) = sqrt(1/2), which damping makes insufficient).
TEST(cliImpulse, Tilted3DofWellIsTheDecoupled2DofOne) {
  const Json two =
      run_json({"--plugin", ESCAPE_QUARTIC_PLUGIN, "impulse", "--model", "quartic_saddle", "--set",
                "c=0.2", "--set", "epsilon=0", "--set", "alpha=1", "--set", "beta=1",
                "--equilibrium", "saddle", "--at", "x=-1,y=0", "--json"});
  const Json three = run_json({"--plugin",
                               ESCAPE_TILTED_SADDLE_3D_PLUGIN,
                               "impulse",
                               "--model",
                               "tilted_saddle_3d",
                               "--set",
                               "c=0.2",
                               "--set",
                               "epsilon=0",
                               "--set",
                               "f=0",
                               "--set",
                               "alpha=1",
                               "--set",
                               "beta=1",
                               "--equilibrium",
                               "saddle",
                               "--at",
                               "x=1,y=0,z=0",
                               "--json"});
  ASSERT_EQ(two["stop"], "converged");
  ASSERT_EQ(three["stop"], "converged");
  const double speed = two["speed"].get<double>();
  EXPECT_NEAR(three["speed"].get<double>(), speed, 1e-9 * speed);
  EXPECT_NEAR(three["energetic_bound"].get<double>(), std::sqrt(0.5), 1e-12);
  EXPECT_GT(speed, std::sqrt(0.5));
  const std::vector<double> direction = numbers(three["direction"]);
  ASSERT_EQ(direction.size(), 3u);
  EXPECT_NEAR(direction[0], -1.0, 1e-8);
  EXPECT_LT(std::hypot(direction[1], direction[2]), 1e-4);
  EXPECT_EQ(three["neck"]["target_side"], "left");
}

void expect_error(const std::vector<std::string>& args, int code, const std::string& text) {
  const ProcessResult r = run_escape(args);
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(cliImpulse, UsageErrorsNameTheValue) {
  expect_error(ball_args({"--at", "x=-0.02"}), kExitUsage,
               "the position coordinate 'y' is missing");
  expect_error(ball_args({"--at", "x=-0.02,z=1"}), kExitUsage, "unknown coordinate 'z'");
  expect_error(ball_args({"--at", "x=-0.02,y=0,px=1"}), kExitUsage,
               "'px' is a momentum, not a position coordinate");
  expect_error(ball_args({"--at", "x=-0.02,x=0,y=0"}), kExitUsage, "'x' is given twice");
  expect_error(ball_args({"--at", "x=nan,y=0"}), kExitUsage, "x = nan is not finite");
  expect_error(ball_args({"--at", "x=abc,y=0"}), kExitUsage, "'abc' is not a number");
  expect_error(ball_args({"--at", "x=-0.02,y=0", "--tol", "0"}), kExitUsage, "--tol 0: expected");
  expect_error(ball_args({"--at", "x=-0.02,y=0", "--tol", "-1e-8"}), kExitUsage,
               "--tol -1e-08: expected");
  expect_error(ball_args({"--at", "x=-0.02,y=0", "--bound", "1"}), kExitUsage,
               "--bound 1: expected a finite number > 1");
  expect_error(ball_args({}), kExitUsage, "--at");
  expect_error({"impulse", "--model", "ship", "--set", "c_1=0.1", "--at", "X=0"}, kExitUsage,
               "the position coordinate 'Y' is missing");
}

// Every option's bad values are named with the option and what is expected: a tolerance that
// double precision cannot meet (before: "find_root: max iterations"), a step or bound whose
// scan would have more speeds than the limit, counts above their bound (before: these ran
// without end or progress).
TEST(cliImpulse, ValuesThatCannotWorkAreRefusedUpFront) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--tol", "1e-300"},
       "--tol 1e-300: expected at least 8.881784197001252e-16, the smallest relative tolerance "
       "double precision can meet"},
      {{"--tol", "nan"}, "--tol nan: expected a number > 0 and below --step 0.05"},
      {{"--tol", "inf"}, "--tol inf: expected a number > 0 and below --step 0.05"},
      {{"--step", "1e-9"},
       "--step 1e-09 with --bound 4 makes up to 1386294363 scan speeds per direction, more than "
       "10000; expected --step >= 0.000139"},
      {{"--step", "1e-300"}, "--step 1e-300 with --bound 4 makes up to"},
      {{"--bound", "1e300"}, "--step 0.05 with --bound 1e+300 makes up to 14160 scan speeds"},
      {{"--bound", "nan"}, "--bound nan: expected a finite number > 1"},
      {{"--global-evaluations", "2000000000"},
       "--global-evaluations 2000000000: expected an integer in [3, 100000]"},
      {{"--global-evaluations", "2"}, "--global-evaluations 2: expected an integer in [3, 100000]"},
      {{"--half-width", "inf"}, "--half-width inf: expected a finite number >= 0"},
      {{"--time-limit", "-1"}, "--time-limit -1: expected a finite number >= 0"},
  };
  for (const auto& [extra, message] : cases) {
    std::vector<std::string> args = {"--at", "x=-0.02,y=0"};
    args.insert(args.end(), extra.begin(), extra.end());
    expect_error(ball_args(args), kExitUsage, message);
  }
  // The limits are in --help, and the defaults are shown as typed.
  const ProcessResult help = run_escape({"impulse", "--help"});
  for (const char* word :
       {"--step arg (=0.05)", "--tol arg (=1e-10)", "least 8.881784197001252e-16",
        "at most 10000 speeds per direction", "3 .. 100000", "--quiet"}) {
    EXPECT_NE(help.out.find(word), std::string::npos) << word << " not in: " << help.out;
  }
}

// An orbit undecided at the time limit names --time-limit (the classifier retries at 4x it).
TEST(cliImpulse, UndecidedAtTheTimeLimitNamesTheOption) {
  expect_error(ball_args({"--at", "x=-0.02,y=0", "--time-limit", "1e-3"}), kExitFailure,
               "--time-limit 0.001 decides it neither way (the classifier retries at 4x it)");
}

TEST(cliImpulse, ALightlyDampedSaddleIsADampedSaddleAndItsUndecidedOrbitSaysWhatToChange) {
  // c_d = 1e-6: a saddle x focus (once refused as "not a saddle"); an orbit kicked into the
  // well stays there ~10 / delta, beyond the flow's step budget: the message says what to do.
  expect_error({"impulse", "--model", "arch", "--set", "c_d=1e-6", "--equilibrium", "S1", "--at",
                "X=0.001,Y=0", "--quiet"},
               kExitFailure, "decide on the first passage instead (--criterion first-passage)");
  const ProcessResult r = run_escape({"impulse", "--model", "arch", "--set", "c_d=1e-6",
                                      "--equilibrium", "S1", "--at", "X=0.001,Y=0", "--quiet"});
  EXPECT_EQ(r.err.find("not a saddle"), std::string::npos) << r.err;
}

TEST(cliImpulse, QuietHasNoProgress) {
  const ProcessResult r = run_escape(ball_args({"--at", "x=-0.02,y=0", "--quiet"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.progress.empty());
  EXPECT_EQ(r.err, "");
}

TEST(cliImpulse, LibraryErrorsExitOne) {
  // No escape up to a bound of 1.02 x the energetic bound (the threshold is ~1.04 x it).
  expect_error(ball_args({"--at", "x=-0.02,y=0", "--bound", "1.02"}), kExitFailure,
               "no escape up to the bound: no direction escapes up to the scan's bound (1.02");
  // A step finer than the global stage's default tolerance is valid (the stage follows it).
  expect_error(
      ball_args({"--at", "x=-0.02,y=0", "--step", "1e-7", "--tol", "1e-9", "--bound", "1.0001"}),
      kExitFailure, "no escape up to the bound");
  // A centre is not a saddle.
  expect_error({"impulse", "--model", "ship", "--set", "c_1=0.1", "--set", "c_2=0.1",
                "--equilibrium", "upright", "--at", "X=0.1,Y=0"},
               kExitFailure,
               "--equilibrium upright of model ship: the equilibrium is not an "
               "index-1 saddle");
  // Without damping the energy cannot decide.
  expect_error({"impulse", "--model", "ball", "--at", "x=-0.02,y=0"}, kExitFailure,
               "model ball is conservative for these parameters");
  // External damping in the rotating frame gains energy: undecided.
  expect_error(ball_args({"--set", "damping=external", "--at", "x=-0.02,y=0"}), kExitFailure,
               "undecided");
  // On the dividing surface there is no side.
  expect_error(ball_args({"--at", "x=0,y=0"}), kExitFailure,
               "lies on the saddle's dividing surface");
}

// Without damping the first passage decides.
TEST(cliImpulse, ConservativeModelWithFirstPassage) {
  const Json j = run_json({"impulse", "--model", "ball", "--set", "omega=1", "--at", "x=-0.02,y=0",
                           "--criterion", "first-passage", "--json"});
  EXPECT_EQ(j["stop"], "converged");
  EXPECT_EQ(j["neck"]["criterion"], "first passage");
  EXPECT_GT(j["speed"].get<double>(), j["energetic_bound"].get<double>());
}

}  // namespace
}  // namespace escape::cli
