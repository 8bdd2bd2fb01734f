// escape transition: output keys, the trace's ellipse, tube vs ellipsoid, the empty
// trace, CSV output, agreement with the library, and errors.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "escape/cli/cli.hpp"
#include "escape/core/configuration_region.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/normal_form.hpp"
#include "escape/core/section.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::lines;
using testing::parse_output;
using testing::ProcessResult;
using testing::run_escape;
using testing::run_json;

// escape transition --model ball --set s... --energy 0.01 --section dx=-0.02 extra...
std::vector<std::string> ball_args(const std::vector<std::string>& settings,
                                   const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"transition", "--model", "ball"};
  for (const auto& setting : settings) {
    args.push_back("--set");
    args.push_back(setting);
  }
  for (const char* arg : {"--energy", "0.01", "--section", "dx=-0.02"}) {
    args.emplace_back(arg);
  }
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

Json transition_ball(const std::vector<std::string>& settings,
                     const std::vector<std::string>& extra = {}) {
  return run_json(ball_args(settings, extra));
}

TEST(cliTransition, PrintsEveryRequiredKey) {
  const Json j = transition_ball({"omega=1", "c_d=0.5"});
  for (const char* key :
       {"model", "parameters", "equilibrium", "energy", "energy_mode", "kind", "section", "trace",
        "configuration", "lambda", "omega_p", "omegas", "coupled"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["model"], "ball");
  EXPECT_EQ(j["parameters"].size(), 7u);  // all of them, defaults included
  EXPECT_EQ(j["parameters"]["c_d"], 0.5);
  EXPECT_EQ(j["parameters"]["k1"], -5.91);
  EXPECT_EQ(j["equilibrium"]["name"], "saddle");
  EXPECT_EQ(j["equilibrium"]["state"].size(), 4u);
  EXPECT_EQ(j["energy"], 0.01);
  EXPECT_EQ(j["energy_mode"], "full");
  EXPECT_TRUE(j["lambda"].is_number());
  EXPECT_TRUE(j["omega_p"].is_number());
  EXPECT_EQ(j["coupled"], true);

  const Json& section = j["section"];
  EXPECT_EQ(section["spec"], "dx=-0.02");
  EXPECT_EQ(section["coordinate"], "x");
  EXPECT_EQ(section["displacement"], -0.02);
  EXPECT_EQ(section["free_coordinates"], Json::array({"dy", "dpy"}));

  const Json& trace = j["trace"];
  for (const char* key :
       {"empty", "points", "center", "semi_axes", "axes", "volume", "toward_saddle_fraction"}) {
    EXPECT_TRUE(trace.contains(key)) << key;
  }
  EXPECT_FALSE(trace.contains("reason"));  // only for an empty trace

  const Json& configuration = j["configuration"];
  EXPECT_EQ(configuration["coordinates"], Json::array({"dx", "dy"}));
  EXPECT_EQ(configuration["shape"], "ellipsoid");
  EXPECT_EQ(configuration["rank"], 2);
  for (const char* key : {"center", "semi_axes", "axes", "volume"}) {
    EXPECT_TRUE(configuration[key].is_number() || configuration[key].is_array()) << key;
  }
  EXPECT_FALSE(configuration.contains("unstable_region"));  // conservative only
  EXPECT_FALSE(configuration.contains("critical_sphere"));
}

TEST(cliTransition, DampedBallTraceIsTheEllipseItReports) {
  const Json j = transition_ball({"omega=1", "c_d=0.5"}, {"--points", "50"});
  EXPECT_EQ(j["kind"], "ellipsoid");
  const Json& trace = j["trace"];
  ASSERT_EQ(trace["empty"], false);
  ASSERT_EQ(trace["points"].size(), 50u);
  const double cu = trace["center"][0], cv = trace["center"][1];
  const double a = trace["semi_axes"][0], b = trace["semi_axes"][1];
  // The major axis is the first principal axis.
  const double angle = std::atan2(trace["axes"][0][1].get<double>(), trace["axes"][0][0]);
  EXPECT_GE(a, b);
  EXPECT_GT(b, 0.0);
  for (const Json& p : trace["points"]) {
    ASSERT_EQ(p.size(), 2u);
    const double du = p[0].get<double>() - cu, dv = p[1].get<double>() - cv;
    const double x = std::cos(angle) * du + std::sin(angle) * dv;   // along the major axis
    const double y = -std::sin(angle) * du + std::cos(angle) * dv;  // along the minor axis
    EXPECT_NEAR((x / a) * (x / a) + (y / b) * (y / b), 1.0, 1e-9) << p;
  }
  const double area = trace["volume"];  // of an ellipse: its area
  EXPECT_NEAR(area, std::numbers::pi * a * b, 1e-9 * area);
  // docs/linear-geometry.md: the trace area at omega = 1, c_d = 0.5 is 0.011045.
  EXPECT_NEAR(area, 0.011045, 1e-6);
  // The section dx = -0.02 is transverse on the approach side.
  EXPECT_EQ(trace["toward_saddle_fraction"], 1.0);
  // The keys of any number of degrees of freedom: the volume is the area, the first
  // principal axis is the major axis at `angle` (up to its sign), the second orthogonal.
  EXPECT_NEAR(trace["volume"].get<double>(), area, 1e-12 * area);
  ASSERT_EQ(trace["axes"].size(), 2u);
  const double ax = trace["axes"][0][0], ay = trace["axes"][0][1];
  EXPECT_NEAR(std::abs(ax * std::cos(angle) + ay * std::sin(angle)), 1.0, 1e-9);
  const double bx = trace["axes"][1][0], by = trace["axes"][1][1];
  EXPECT_NEAR(ax * bx + ay * by, 0.0, 1e-12);
}

TEST(cliTransition, ConservativeBallHasATubeAndStrips) {  // cylinders in 2 DOF
  const Json j = transition_ball({"omega=1", "c_d=0"}, {"--points", "12"});
  EXPECT_EQ(j["kind"], "tube");
  EXPECT_EQ(j["coupled"], false);
  EXPECT_EQ(j["trace"]["empty"], false);
  EXPECT_EQ(j["trace"]["points"].size(), 12u);
  const Json& configuration = j["configuration"];
  EXPECT_EQ(configuration["shape"], "cylinder");
  for (const Json* strip : {&configuration, &configuration["unstable_region"]}) {
    EXPECT_EQ((*strip)["shape"], "cylinder");
    EXPECT_EQ((*strip)["rank"], 1);
    // The strip: its normal is the cross-section's basis, its direction the unbounded one,
    // its half width the cross-section's one semi-axis.
    const double d0 = (*strip)["unbounded_directions"][0][0];
    const double d1 = (*strip)["unbounded_directions"][0][1];
    const double n0 = (*strip)["cross_section_basis"][0][0];
    const double n1 = (*strip)["cross_section_basis"][0][1];
    EXPECT_NEAR(d0 * d0 + d1 * d1, 1.0, 1e-12);
    EXPECT_NEAR(n0 * n0 + n1 * n1, 1.0, 1e-12);
    EXPECT_NEAR(d0 * n0 + d1 * n1, 0.0, 1e-12);
    ASSERT_EQ((*strip)["semi_axes"].size(), 1u);
    EXPECT_GT((*strip)["semi_axes"][0].get<double>(), 0.0);
    EXPECT_EQ((*strip)["center"], Json::array({0.0}));
  }
  // The periodic orbit's positions (the critical sphere's in 2 DOF) lie inside the strip.
  const Json& orbit = configuration["critical_sphere"];
  ASSERT_EQ(orbit.size(), 12u);
  const double n0 = configuration["cross_section_basis"][0][0];
  const double n1 = configuration["cross_section_basis"][0][1];
  const double half_width = configuration["semi_axes"][0];
  for (const Json& p : orbit) {
    EXPECT_LE(std::abs(n0 * p[0].get<double>() + n1 * p[1].get<double>()), half_width * (1 + 1e-9));
  }
}

TEST(cliTransition, DampingShrinksTheTrace) {
  const double weak = transition_ball({"omega=1", "c_d=0.2"})["trace"]["volume"];
  const double strong = transition_ball({"omega=1", "c_d=1.0"})["trace"]["volume"];
  EXPECT_GT(weak, 0.0);
  EXPECT_LT(strong, weak);
}

TEST(cliTransition, LargeDampingGivesAnEmptyTraceNotAnError) {
  const Json j = transition_ball({"omega=1", "c_d=8"});
  EXPECT_EQ(j["kind"], "ellipsoid");
  const Json& trace = j["trace"];
  EXPECT_EQ(trace["empty"], true);
  ASSERT_TRUE(trace["reason"].is_string());
  EXPECT_NE(trace["reason"].get<std::string>().find("dx=-0.02"), std::string::npos);
  EXPECT_TRUE(trace["points"].is_array());
  EXPECT_TRUE(trace["points"].empty());
  for (const char* key : {"center", "semi_axes", "toward_saddle_fraction", "axes", "volume"}) {
    EXPECT_TRUE(trace.contains(key)) << key;  // the keys stay, as null
    EXPECT_TRUE(trace[key].is_null()) << key;
  }
  // The ellipse of transition still exists; it just does not reach |dx| = 0.02.
  EXPECT_EQ(j["configuration"]["shape"], "ellipsoid");
}

TEST(cliTransition, OverdampedSaddleHasAThinTransitionEllipsoid) {
  // c_d = 1e6: a saddle x node. The ellipsoid {n . dz = 0, H2 = h} is flattened onto
  // dx = -1e-6 dpx, so its trace reaches only sections very close to the saddle and its
  // position-space projection is a thin ellipse (not a strip).
  const Json j = run_json({"transition", "--model", "ball", "--set", "c_d=1e6", "--energy", "0.01",
                           "--section", "dx=-1e-7"});
  EXPECT_EQ(j["kind"], "ellipsoid");
  EXPECT_EQ(j["trace"]["empty"], false);
  EXPECT_GT(j["trace"]["volume"].get<double>(), 0.0);
  const Json& region = j["configuration"];
  ASSERT_EQ(region["shape"], "ellipsoid");
  const double major = region["semi_axes"][0].get<double>();
  const double minor = region["semi_axes"][1].get<double>();
  EXPECT_GT(minor, 1e-7);
  EXPECT_LT(minor, 1e-6);
  EXPECT_GT(major, 1e-2);
  const Json far = run_json({"transition", "--model", "ball", "--set", "c_d=1e6", "--energy",
                             "0.01", "--section", "dx=-0.02"});
  EXPECT_EQ(far["trace"]["empty"], true);
  const Json linear =
      run_json({"boundary", "--method", "linear", "--model", "ball", "--set", "c_d=1e6", "--energy",
                "0.01", "--section", "dx=-1e-7", "--rays", "16"});
  EXPECT_EQ(linear["points"].size(), 16u);
}

TEST(cliTransition, CsvHasTheFreeCoordinatesAndOneRowPerPoint) {
  const ProcessResult result =
      run_escape(ball_args({"omega=1", "c_d=0.5"}, {"--csv", "--points", "17"}));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const std::vector<std::string> rows = lines(result.out);
  ASSERT_EQ(rows.size(), 18u);
  EXPECT_EQ(rows[0], "dy,dpy");

  // The rows are the JSON's points, exactly.
  const Json points =
      transition_ball({"omega=1", "c_d=0.5"}, {"--points", "17"})["trace"]["points"];
  ASSERT_EQ(points.size(), 17u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string& row = rows[i + 1];
    const auto comma = row.find(',');
    ASSERT_NE(comma, std::string::npos) << row;
    EXPECT_EQ(std::stod(row.substr(0, comma)), points[i][0].get<double>()) << row;
    EXPECT_EQ(std::stod(row.substr(comma + 1)), points[i][1].get<double>()) << row;
  }
}

TEST(cliTransition, CsvOfAnEmptyTraceIsTheHeaderAlone) {
  const ProcessResult result = run_escape(ball_args({"omega=1", "c_d=8"}, {"--csv"}));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "dy,dpy\n");
  EXPECT_NE(result.err.find("empty trace"), std::string::npos) << result.err;
}

TEST(cliTransition, SectionInYHasFreeCoordinatesXAndPx) {
  const ProcessResult result =
      run_escape({"transition", "--model", "ball", "--set", "omega=1", "--energy", "0.01",
                  "--section", "dy=0.01", "--csv", "--points", "4"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(lines(result.out).front(), "dx,dpx");
}

TEST(cliTransition, AbsoluteAndRelativeSectionsAgreeAtTheOrigin) {
  // The ball's saddle is the origin, so x=-0.02 and dx=-0.02 are the same plane.
  const ProcessResult absolute = run_escape({"transition", "--model", "ball", "--set", "omega=1",
                                             "--energy", "0.01", "--section", "x=-0.02"});
  ASSERT_EQ(absolute.exit_code, 0) << absolute.err;
  const Json a = parse_output(absolute);
  const Json r = transition_ball({"omega=1"});
  EXPECT_EQ(a["section"]["spec"], "x=-0.02");
  EXPECT_EQ(a["section"]["value"], -0.02);
  EXPECT_EQ(a["section"]["displacement"], -0.02);
  EXPECT_EQ(a["trace"], r["trace"]);
}

TEST(cliTransition, EnergyModeIsRecordedAndLeavesTheLinearGeometryAlone) {
  const Json full = transition_ball({"omega=1", "c_d=0.5"});
  const Json quadratic = transition_ball({"omega=1", "c_d=0.5"}, {"--energy-mode", "quadratic"});
  EXPECT_EQ(full["energy_mode"], "full");
  EXPECT_EQ(quadratic["energy_mode"], "quadratic");
  EXPECT_EQ(full["trace"], quadratic["trace"]);
  EXPECT_EQ(full["configuration"], quadratic["configuration"]);
  EXPECT_EQ(transition_ball({}, {"--energy-mode", "full"})["energy_mode"], "full");
}

TEST(cliTransition, MatchesTheLibraryBitForBit) {
  const Json j = transition_ball({"omega=1", "c_d=0.5"}, {"--points", "9"});
  const ModelEntry& entry = find_model("ball");
  const ParameterValues values =
      resolve_parameters("ball", entry.parameters, {{"omega", "1"}, {"c_d", "0.5"}});
  const auto system = entry.make_two_dof_system(values);
  const TwoDofEquilibrium eq =
      solve_equilibrium(*system, State(find_equilibrium(entry, values, "saddle").guess));
  const TwoDofLinearization lin = linearize(*system, eq.state);
  const SaddleNormalForm nf = compute_normal_form(lin);
  const LinearTransitionBoundary boundary(lin, nf, 0.01);
  const TwoDofSectionTrace trace =
      boundary.trace(parse_section("dx=-0.02", entry.coordinate_names, eq.state), 9);
  ASSERT_FALSE(trace.empty);
  const HyperEllipsoid ellipse = hyper_ellipsoid_of(trace.ellipse);
  EXPECT_EQ(j["trace"]["volume"].get<double>(), ellipse.volume());
  EXPECT_EQ(j["trace"]["axes"][0][0].get<double>(), ellipse.axes(0, 0));
  EXPECT_EQ(j["trace"]["axes"][0][1].get<double>(), ellipse.axes(1, 0));
  EXPECT_EQ(j["trace"]["semi_axes"][1].get<double>(), ellipse.semi_axes[1]);
  EXPECT_EQ(j["trace"]["toward_saddle_fraction"].get<double>(), trace.toward_saddle_fraction);
  for (std::size_t i = 0; i < trace.points.size(); ++i) {
    EXPECT_EQ(j["trace"]["points"][i][0].get<double>(), trace.points[i][0]);
    EXPECT_EQ(j["trace"]["points"][i][1].get<double>(), trace.points[i][1]);
  }
  EXPECT_EQ(j["lambda"].get<double>(), nf.lambda);
}

std::set<std::string> keys_of(const Json& object) {
  std::set<std::string> out;
  for (auto it = object.begin(); it != object.end(); ++it) out.insert(it.key());
  return out;
}

// One JSON shape in every dimension: a 2-DOF model's trace and regions have the keys of a
// 3-DOF model's (an ellipse's angle is that of axes[0], its area the volume; a strip's
// normal, direction and half width are the cylinder's cross-section basis, unbounded
// direction and semi-axis).
TEST(cliTransition, TheKeysAreThoseOfEveryDimension) {
  for (const char* c : {"0.1", "0"}) {
    const Json two = transition_ball({"omega=1", std::string("c_d=") + c});
    const Json three =
        run_json({"transition", "--model", "rotating_saddle", "--set", std::string("c=") + c,
                  "--energy", "0.01", "--section", "dx=-0.2"});
    EXPECT_EQ(two["kind"], three["kind"]);
    EXPECT_EQ(keys_of(two), keys_of(three));
    EXPECT_EQ(keys_of(two["trace"]), keys_of(three["trace"]));
    EXPECT_EQ(keys_of(two["configuration"]), keys_of(three["configuration"])) << c;
    EXPECT_EQ(two["configuration"]["shape"], three["configuration"]["shape"]);
    if (two["kind"] == "tube") {
      EXPECT_EQ(two["configuration"]["shape"], "cylinder");
      EXPECT_EQ(keys_of(two["configuration"]["unstable_region"]),
                keys_of(three["configuration"]["unstable_region"]));
      EXPECT_EQ(three["configuration"]["critical_sphere"][0].size(), 3u);
    }
  }
}

// The region is the N-DOF one (transit_region) and equals the paper's 2-DOF ellipse of
// transition and strip (configuration_region).
TEST(cliTransition, TheRegionIsThePapersEllipseOrStrip) {
  for (const char* c_d : {"0.5", "0"}) {
    const Json j = transition_ball({"omega=1", std::string("c_d=") + c_d});
    const ModelEntry& entry = find_model("ball");
    const ParameterValues values =
        resolve_parameters("ball", entry.parameters, {{"omega", "1"}, {"c_d", c_d}});
    const auto system = entry.make_two_dof_system(values);
    const TwoDofEquilibrium eq =
        solve_equilibrium(*system, State(find_equilibrium(entry, values, "saddle").guess));
    const TwoDofLinearization lin = linearize(*system, eq.state);
    const ConfigurationRegion region =
        configuration_region(LinearTransitionBoundary(lin, compute_normal_form(lin), 0.01));
    const Json& c = j["configuration"];
    if (region.shape == RegionShape::kEllipse) {
      const Eigen::Vector2d axes = region.ellipse.semi_axes();
      EXPECT_NEAR(c["semi_axes"][0].get<double>(), axes[0], 1e-12 * axes[0]);
      EXPECT_NEAR(c["semi_axes"][1].get<double>(), axes[1], 1e-12 * axes[0]);
      EXPECT_NEAR(c["volume"].get<double>(), region.ellipse.area(), 1e-12 * region.ellipse.area());
      const double angle = region.ellipse.angle();
      const double ax = c["axes"][0][0], ay = c["axes"][0][1];
      EXPECT_NEAR(std::abs(ax * std::cos(angle) + ay * std::sin(angle)), 1.0, 1e-12);
    } else {
      EXPECT_EQ(c["shape"], "cylinder");
      EXPECT_NEAR(c["semi_axes"][0].get<double>(), region.strip_half_width,
                  1e-12 * region.strip_half_width);
      const double n0 = c["cross_section_basis"][0][0], n1 = c["cross_section_basis"][0][1];
      EXPECT_NEAR(std::abs(n0 * region.strip_normal[0] + n1 * region.strip_normal[1]), 1.0, 1e-12);
    }
  }
}

TEST(cliTransition, CompactIsOneLine) {
  const ProcessResult result = run_escape(ball_args({"omega=1"}, {"--compact", "--json"}));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out.find('\n'), result.out.size() - 1);
  EXPECT_EQ(Json::parse(result.out), transition_ball({"omega=1"}));
}

void expect_exit(const std::vector<std::string>& args, int code,
                 const std::vector<std::string>& words) {
  const ProcessResult result = run_escape(args);
  EXPECT_EQ(result.exit_code, code) << result.err;
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(result.err.rfind("escape: error: ", 0), 0u) << result.err;
  for (const auto& word : words) {
    EXPECT_NE(result.err.find(word), std::string::npos) << word << " not in: " << result.err;
  }
}

std::vector<std::string> with_section(const std::string& spec) {
  return {"transition", "--model", "ball", "--energy", "0.01", "--section", spec};
}

TEST(cliTransition, BadSectionNamesTheValidCoordinates) {
  expect_exit(with_section("dz=0.1"), kExitFailure, {"dz", "x", "y", "dx", "dy"});
  expect_exit(with_section("q=1"), kExitFailure, {"'q'", "valid coordinates"});
  expect_exit(with_section("dx"), kExitFailure, {"COORD=VALUE", "x, y"});
  expect_exit(with_section("dx=abc"), kExitFailure, {"abc"});
}

TEST(cliTransition, MomentumSectionIsRejected) {
  expect_exit(with_section("dpx=0.1"), kExitFailure, {"position", "x, y"});
  expect_exit(with_section("py=0"), kExitFailure, {"position"});
}

TEST(cliTransition, NonPositiveEnergyNamesTheValue) {
  const std::vector<std::string> energies = {"-1", "0", "-0.5"};
  for (const std::string& energy : energies) {
    // "--energy -1" (a negative number as the next argument) and "--energy=-1".
    expect_exit({"transition", "--model", "ball", "--energy", energy, "--section", "dx=-0.02"},
                kExitFailure, {"--energy", "> 0", "got " + energy});
    expect_exit({"transition", "--model", "ball", "--energy=" + energy, "--section", "dx=-0.02"},
                kExitFailure, {"got " + energy});
  }
  expect_exit({"transition", "--model", "ball", "--energy", "inf", "--section", "dx=-0.02"},
              kExitFailure, {"--energy", "inf"});
}

// The linear geometry grows like sqrt(h): areas like h, up to where a double overflows.
TEST(cliTransition, HugeEnergiesGiveFiniteAreasOrAClearError) {
  for (const std::vector<std::string>& settings :
       {std::vector<std::string>{}, std::vector<std::string>{"--set", "c_d=0.5"}}) {
    auto at = [&settings](const std::string& energy) {
      std::vector<std::string> args = {"transition", "--model",   "ball",    "--energy",
                                       energy,       "--section", "dx=-0.02"};
      args.insert(args.end(), settings.begin(), settings.end());
      return args;
    };
    const Json small = run_json(at("1e100"));
    const Json huge = run_json(at("1e200"));
    for (const char* key : {"trace", "configuration"}) {
      if (small[key]["shape"] == "cylinder") continue;  // a strip's width grows like sqrt(h)
      ASSERT_TRUE(huge[key]["volume"].is_number()) << key << ": " << huge[key].dump();
      EXPECT_NEAR(huge[key]["volume"].get<double>() / small[key]["volume"].get<double>(), 1e100,
                  1e88)
          << key;
    }
    std::vector<std::string> boundary = at("1e200");
    boundary[0] = "boundary";
    boundary.insert(boundary.end(), {"--method", "linear"});
    const Json linear = run_json(boundary);
    EXPECT_DOUBLE_EQ(linear["linear_trace"]["volume"].get<double>(),
                     huge["trace"]["volume"].get<double>());
    // The library's check, naming the energy, where the trace is made.
    expect_exit(at("1.7e308"), kExitFailure,
                {"energy 1.7e+308", "is not a finite number", "too large"});
  }
}

// A tiny energy whose trace does not reach the section is an empty trace, as the library
// (and the Python module) gives it; the position-space region at that energy is tiny but
// finite (its semi-axes ~ sqrt(h)).
TEST(cliTransition, TinyEnergiesGiveTheEmptyTraceAndAFiniteRegion) {
  const Json tiny = run_json({"transition", "--model", "ball", "--set", "c_d=0.5", "--energy",
                              "1e-320", "--section", "dx=-0.02"});
  EXPECT_EQ(tiny["trace"]["empty"], true);
  EXPECT_TRUE(tiny["trace"]["volume"].is_null());
  const Json unit = run_json({"transition", "--model", "ball", "--set", "c_d=0.5", "--energy", "1",
                              "--section", "dx=-0.02"});
  const Json& region = tiny["configuration"];
  ASSERT_EQ(region["shape"], "ellipsoid");
  const double scale = std::sqrt(1e-320);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(region["semi_axes"][k].get<double>(),
                scale * unit["configuration"]["semi_axes"][k].get<double>(), 1e-12 * scale);
  }
  EXPECT_EQ(region["axes"], unit["configuration"]["axes"]);
  // The tube reaches every section at every energy, but at 1e-320 its trace on dx = -0.02
  // is below the round-off of H2 there (~1e-15): refused, where it used to come out as the
  // round-off's ellipse. Above the round-off the trace's area is proportional to h.
  expect_exit({"transition", "--model", "ball", "--energy", "1e-320", "--section", "dx=-0.02"},
              kExitFailure, {"energy 1e-320 is below the round-off of H2 on section 'dx=-0.02'"});
  const auto tube_area = [](const char* energy) {
    return run_json({"transition", "--model", "ball", "--energy", energy, "--section",
                     "dx=-0.02"})["trace"]["volume"]
        .get<double>();
  };
  EXPECT_NEAR(tube_area("1e-13") / tube_area("1e-3"), 1e-10, 1e-10 * 1e-2);
  // Through the saddle the trace at 1e-320 has an infinite shape ~ 1 / h: refused, naming
  // the energy.
  expect_exit({"transition", "--model", "ball", "--set", "c_d=0.5", "--energy", "1e-320",
               "--section", "dx=0"},
              kExitFailure, {"energy 1e-320", "is not a finite number"});
}

TEST(cliTransition, MissingOrMalformedOptionsAreUsageErrors) {
  expect_exit({"transition", "--model", "ball", "--section", "dx=-0.02"}, kExitUsage, {"--energy"});
  expect_exit({"transition", "--model", "ball", "--energy", "0.01"}, kExitUsage, {"--section"});
  expect_exit({"transition", "--energy", "0.01", "--section", "dx=-0.02"}, kExitUsage, {"--model"});
}

TEST(cliTransition, BadOptionValuesAreReported) {
  std::vector<std::string> args = with_section("dx=-0.02");
  auto plus = [&](std::vector<std::string> extra) {
    std::vector<std::string> out = args;
    out.insert(out.end(), extra.begin(), extra.end());
    return out;
  };
  expect_exit(plus({"--energy-mode", "linear"}), kExitUsage, {"linear", "full", "quadratic"});
  expect_exit(plus({"--json", "--csv"}), kExitUsage, {"--json", "--csv"});
  expect_exit(plus({"--points", "2"}), kExitFailure, {"--points", "2"});
  expect_exit(plus({"--points", "-1"}), kExitFailure, {"--points must be >= 3", "-1"});
  expect_exit(plus({"--points", "1000000000"}), kExitFailure,
              {"--points must be <= 1000000", "got 1000000000"});
  expect_exit(plus({"--points", "many"}), kExitUsage, {"--points"});
  expect_exit({"transition", "--model", "ball", "--energy", "abc", "--section", "dx=-0.02"},
              kExitUsage, {"abc", "--energy"});
}

TEST(cliTransition, LibraryErrorsAreFailures) {
  expect_exit({"transition", "--model", "ball", "--set", "omega=10", "--energy", "0.01",
               "--section", "dx=-0.02"},
              kExitFailure, {"saddle"});
  expect_exit({"transition", "--model", "ball", "--set", "nope=1", "--energy", "0.01", "--section",
               "dx=-0.02"},
              kExitFailure, {"nope", "omega"});
}

TEST(cliTransition, HelpDescribesTheOptionsAndTheOutput) {
  const ProcessResult result = run_escape({"transition", "--help"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.err, "");
  EXPECT_NE(result.out.find("usage: escape transition"), std::string::npos) << result.out;
  for (const char* word :
       {"--model", "--set", "--equilibrium", "--energy", "--energy-mode", "--section", "--points",
        "--json", "--csv", "--compact", "dCOORD", "toward_saddle_fraction", "Examples:"}) {
    EXPECT_NE(result.out.find(word), std::string::npos) << word;
  }
  const ProcessResult overview = run_escape({"--help"});
  EXPECT_NE(overview.out.find("transition"), std::string::npos);
}

TEST(cliTransition, RunsInProcess) {
  std::ostringstream out, err;
  const int code = run({"transition", "--model", "ball", "--energy", "0.01", "--section",
                        "dx=-0.02", "--csv", "--points", "3"},
                       out, err);
  EXPECT_EQ(code, kExitSuccess) << err.str();
  EXPECT_EQ(lines(out.str()).size(), 4u);
}

}  // namespace
}  // namespace escape::cli
