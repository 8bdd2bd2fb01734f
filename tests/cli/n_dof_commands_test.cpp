// escape linearize and escape transition on models of 3 degrees of freedom (cr3bp,
// rotating_saddle): the 2-DOF keys with their meaning, the N-DOF keys, the trace as a
// 3-ellipsoid in the 4 free coordinates, CSV, and the commands that refuse N != 2.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "escape/cli/cli.hpp"
#include "escape/core/format.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/linear_comparison.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"
#include "escape/manifolds/transit_problem.hpp"
#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::lines;
using testing::parse_output;
using testing::ProcessResult;
using testing::run_escape;
using testing::run_json;

const std::vector<std::string> kSunJupiterInternal = {
    "--model",       "cr3bp", "--set",    "preset=sun-jupiter", "--set",
    "drag=internal", "--set", "c_h=1e-3", "--equilibrium",      "L1"};

std::vector<std::string> with(std::vector<std::string> head, const std::vector<std::string>& a,
                              const std::vector<std::string>& b = {}) {
  head.insert(head.end(), a.begin(), a.end());
  head.insert(head.end(), b.begin(), b.end());
  return head;
}

// The library's problem of the boundary tests' command lines.
TransitProblem sun_jupiter_problem() {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values =
      entry.resolve({{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "1e-3"}});
  return make_transit_problem(entry, values, "L1", 0, -0.01, 1e-4);
}

Eigen::VectorXd vector_of(const Json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  return v;
}

TEST(cliLinearizeN, SpatialCr3bpHoldsThePlanarSaddleAndTheVerticalFrequency) {
  const Json j = run_json(
      {"linearize", "--model", "cr3bp", "--set", "preset=earth-moon", "--equilibrium", "L1"});
  const Json planar = run_json(
      {"linearize", "--model", "pcr3bp", "--set", "preset=earth-moon", "--equilibrium", "L1"});
  EXPECT_EQ(j["model"], "cr3bp");
  ASSERT_EQ(j["eigenvalues_M"].size(), 6u);
  ASSERT_EQ(j["eigenvalues_A"].size(), 6u);
  for (const char* key : {"hessian", "M", "D", "A", "C", "C_inverse", "Lambda", "Delta"}) {
    ASSERT_EQ(j[key].size(), 6u) << key;
    EXPECT_EQ(j[key][0].size(), 6u) << key;
  }
  const double lambda = j["lambda"];
  EXPECT_NEAR(lambda, planar["lambda"].get<double>(), 1e-12 * lambda);
  ASSERT_EQ(j["omegas"].size(), 2u);
  EXPECT_EQ(j["omega_p"], j["omegas"][0]);  // the first (lowest) centre frequency
  const double x = j["equilibrium"]["state"][0];
  const double omega_z = std::sqrt(Pcr3bp::mu_bar(kEarthMoonMu, x));
  const double omega_planar = planar["omega_p"];
  // Earth-Moon L1: the vertical frequency is the lower one, 3 % below the planar.
  EXPECT_NEAR(j["omegas"][0].get<double>(), omega_z, 1e-10);
  EXPECT_NEAR(j["omegas"][1].get<double>(), omega_planar, 1e-10);
  EXPECT_EQ(j["krein_signs"], Json::array({1, 1}));
  ASSERT_EQ(j["coupling_blocks"].size(), 2u);
  EXPECT_EQ(j["coupling_blocks"][1]["center"], 3);
  EXPECT_EQ(j["coupled"], false);
  EXPECT_LT(j["symplectic_error"].get<double>(), 1e-12);
  EXPECT_EQ(j["damped"]["description"], "saddle x center^2");
}

TEST(cliLinearizeN, DampedRotatingSaddleCouplesBothCentres) {
  const Json j = run_json({"linearize", "--model", "rotating_saddle", "--set", "c=0.1"});
  EXPECT_EQ(j["coupled"], true);
  for (const Json& block : j["coupling_blocks"]) EXPECT_EQ(block["coupled"], true) << block;
  EXPECT_EQ(j["damped"]["description"], "saddle x focus^2");
  int unstable = 0;
  for (const Json& e : j["eigenvalues_A"]) unstable += e[0].get<double>() > 0.0 ? 1 : 0;
  EXPECT_EQ(unstable, 1);
  // Sorted by decreasing real part: the first is beta1.
  EXPECT_NEAR(j["eigenvalues_A"][0][0].get<double>(), j["damped"]["beta1"].get<double>(), 1e-12);
}

TEST(cliTransitionN, TheSpatialTraceIsTheLibrarysThreeEllipsoid) {
  const Json j = run_json(with({"transition"}, kSunJupiterInternal,
                               {"--energy", "1e-4", "--section", "dx=-0.01", "--points", "40"}));
  EXPECT_EQ(j["kind"], "ellipsoid");
  EXPECT_EQ(j["section"]["free_coordinates"], Json::array({"dy", "dz", "dpy", "dpz"}));
  const Json& trace = j["trace"];
  ASSERT_EQ(trace["empty"], false);
  const Eigen::VectorXd center = vector_of(trace["center"]);
  const Eigen::VectorXd semi_axes = vector_of(trace["semi_axes"]);
  ASSERT_EQ(center.size(), 4);
  ASSERT_EQ(semi_axes.size(), 4);
  Eigen::MatrixXd axes(4, 4);
  for (int k = 0; k < 4; ++k) axes.col(k) = vector_of(trace["axes"][k]);
  for (int k = 0; k + 1 < 4; ++k) EXPECT_GE(semi_axes[k], semi_axes[k + 1]);
  EXPECT_LT((axes.transpose() * axes - Eigen::MatrixXd::Identity(4, 4)).cwiseAbs().maxCoeff(),
            1e-12);
  const double volume = trace["volume"];
  EXPECT_NEAR(volume, std::numbers::pi * std::numbers::pi / 2.0 * semi_axes.prod(), 1e-12 * volume);
  ASSERT_EQ(trace["points"].size(), 40u);
  for (const Json& p : trace["points"]) {
    const Eigen::VectorXd y = axes.transpose() * (vector_of(p) - center);
    EXPECT_NEAR(y.cwiseQuotient(semi_axes).squaredNorm(), 1.0, 1e-9);
  }
  // The library's trace of the same saddle and section.
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values =
      entry.resolve({{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "1e-3"}});
  const Saddle saddle =
      analyze_saddle(*entry.make_system(values), find_equilibrium(entry, values, "L1").guess);
  const SectionTrace library =
      linear_section_trace(saddle.linearization.hessian, saddle.linearization.A,
                           transit_functional(saddle.normal_form), 0, -0.01, 1e-4);
  EXPECT_LT((library.ellipsoid.center - center).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((library.ellipsoid.semi_axes - semi_axes).cwiseAbs().maxCoeff(), 1e-15);
  // Positions project to a bounded 3-dimensional region of transition with damping.
  EXPECT_EQ(j["configuration"]["shape"], "ellipsoid");
  EXPECT_EQ(j["configuration"]["coordinates"], Json::array({"dx", "dy", "dz"}));
  EXPECT_EQ(j["omegas"].size(), 2u);
}

TEST(cliTransitionN, DampingShrinksTheTubesTraceAndTheTubeProjectsToACylinder) {
  const std::vector<std::string> section = {"--energy", "1e-4", "--section", "dx=-0.01"};
  const Json tube =
      run_json(with({"transition", "--model", "cr3bp", "--equilibrium", "L1"}, section));
  const Json damped = run_json(with({"transition"}, kSunJupiterInternal, section));
  EXPECT_EQ(tube["kind"], "tube");
  EXPECT_LT(damped["trace"]["volume"].get<double>(), tube["trace"]["volume"].get<double>());
  EXPECT_EQ(tube["configuration"]["shape"], "cylinder");
  EXPECT_EQ(tube["configuration"]["unbounded_directions"].size(), 1u);
}

TEST(cliTransitionN, CsvHasTheFourFreeCoordinatesAndOneRowPerPoint) {
  const ProcessResult r =
      run_escape(with({"transition"}, kSunJupiterInternal,
                      {"--energy", "1e-4", "--section", "dx=-0.01", "--points", "7", "--csv"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> rows = lines(r.out);
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[0], "dy,dz,dpy,dpz");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(std::count(rows[i].begin(), rows[i].end(), ','), 3) << rows[i];
  }
}

TEST(cliTransitionN, SectionsTakeTheSameFormsWithThreePositions) {
  const Json relative = run_json(
      with({"transition"}, kSunJupiterInternal, {"--energy", "1e-4", "--section", "dy=0.001"}));
  EXPECT_EQ(relative["section"]["free_coordinates"], Json::array({"dx", "dz", "dpx", "dpz"}));
  const double x_l1 = relative["equilibrium"]["state"][0];
  const Json absolute =
      run_json(with({"transition"}, kSunJupiterInternal,
                    {"--energy", "1e-4", "--section", "x=" + format_number(x_l1 - 0.01)}));
  EXPECT_NEAR(absolute["section"]["displacement"].get<double>(), -0.01, 1e-15);
  const ProcessResult momentum = run_escape(
      with({"transition"}, kSunJupiterInternal, {"--energy", "1e-4", "--section", "pz=0"}));
  EXPECT_EQ(momentum.exit_code, 1);
  EXPECT_NE(momentum.err.find("valid coordinates: x, y, z (or dx, dy, dz)"), std::string::npos)
      << momentum.err;
}

TEST(cliTransitionN, ASectionThatDoesNotCutTheTransitNamesItsCoordinateAndMomentum) {
  // At L1 the transit involves only the planar motion: a section in z leaves pz, which the
  // energy would close, out of the boundary.
  for (const char* command : {"transition", "boundary"}) {
    std::vector<std::string> args = {command};
    if (std::string(command) == "boundary") args = {"boundary", "--method", "bisection"};
    const ProcessResult result =
        run_escape(with(args, kSunJupiterInternal, {"--energy", "1e-4", "--section", "dz=0.001"}));
    EXPECT_EQ(result.exit_code, 1) << command;
    EXPECT_NE(result.err.find("section 'dz=0.001': a section in z does not cut the transit "
                              "boundary: the boundary does not involve pz"),
              std::string::npos)
        << result.err;
  }
}

TEST(cliTransitionN, ASectionThroughAPrimaryIsWarnedAboutByName) {
  for (const char* model : {"pcr3bp", "cr3bp"}) {
    for (const char* command : {"transition", "boundary"}) {
      std::vector<std::string> args = {command};
      if (std::string(command) == "boundary") {
        args = {"boundary", "--method", "bisection", "--rays", "8", "--quiet"};
      }
      for (const std::string& arg : std::vector<std::string>{"--model", model, "--energy", "1e-3",
                                                             "--section", "x=0.999046"}) {
        args.push_back(arg);
      }
      const ProcessResult result = run_escape(args);
      EXPECT_NE(result.err.find("escape: warning: the section x=0.999046 passes"),
                std::string::npos)
          << model << " " << command << ": " << result.err;
      EXPECT_NE(result.err.find("from the primary m2"), std::string::npos) << result.err;
    }
    // Near L1 nothing is said.
    const ProcessResult near_l1 =
        run_escape({"transition", "--model", model, "--energy", "1e-4", "--section", "dx=-0.01"});
    EXPECT_EQ(near_l1.exit_code, 0);
    EXPECT_EQ(near_l1.err, "");
  }
}

// escape boundary on a 3-DOF model: the bisection over S^3 gives the library's boundary, each
// point with its direction, free coordinates and state on the section; the comparison with
// the linear trace; the linear method at the same directions; CSV; the 2-DOF-only methods and
// options refused by name.
TEST(cliBoundaryN, BisectionOverTheSphereOfDirections) {
  const std::vector<std::string> args =
      with({"boundary"}, kSunJupiterInternal,
           {"--energy", "1e-4", "--section", "dx=-0.01", "--method", "bisection", "--rays", "12"});
  const Json j = run_json(args);
  EXPECT_EQ(j["method"], "bisection");
  EXPECT_EQ(j["degrees_of_freedom"], 3);
  EXPECT_EQ(j["kind"], "ellipsoid");
  EXPECT_EQ(j["section"]["free_coordinates"], Json::array({"dy", "dz", "dpy", "dpz"}));
  EXPECT_EQ(j["directions"]["count"], 12);
  EXPECT_EQ(j["directions"]["sphere_dimension"], 3);
  EXPECT_EQ(j["summary"]["rays_ok"], 12);
  EXPECT_EQ(j["summary"]["rays_failed"], 0);
  EXPECT_EQ(j["summary"]["undecided"], 0);
  EXPECT_EQ(j["summary"]["stop"], "complete");
  EXPECT_EQ(j["summary"]["tolerance"], 1e-10);
  EXPECT_GT(j["summary"]["integrations"].get<int>(), 12 * 3);
  EXPECT_GT(j["neck"]["half_width"].get<double>(), 0.0);
  EXPECT_TRUE(j["failed_rays"].empty());

  // The library's boundary of the same problem, point for point.
  const TransitProblem problem = sun_jupiter_problem();
  BisectionOptions options;
  options.rays = 12;
  const TransitBoundary library = bisection_boundary(problem, options);
  const Eigen::VectorXd eq = problem.saddle().state();
  ASSERT_EQ(j["points"].size(), 12u);
  for (std::size_t k = 0; k < 12; ++k) {
    const Json& p = j["points"][k];
    const Eigen::VectorXd u = vector_of(p["direction"]);
    const Eigen::VectorXd x = vector_of(p["point"]);
    const Eigen::VectorXd z = vector_of(p["state"]);
    ASSERT_EQ(u.size(), 4);
    ASSERT_EQ(z.size(), 6);
    EXPECT_NEAR(u.norm(), 1.0, 1e-14);
    EXPECT_NEAR(p["radius"].get<double>(), library.points[k].radius, 1e-14);
    EXPECT_LT((x - library.points[k].point).norm(), 1e-15);
    EXPECT_NEAR(z[0], eq[0] - 0.01, 1e-15);
    const Eigen::VectorXd free{{z[1] - eq[1], z[2] - eq[2], z[4] - eq[4], z[5] - eq[5]}};
    EXPECT_LT((free - x).norm(), 1e-15);
  }
  const LinearComparison c = compare_with_linear(library);
  const Json& comparison = j["comparison"];
  EXPECT_EQ(comparison["points"], 12);
  EXPECT_NEAR(comparison["max_relative_error"].get<double>(), c.max_relative_error, 1e-14);
  EXPECT_NEAR(comparison["hausdorff"].get<double>(), c.hausdorff, 1e-15);
  EXPECT_NEAR(comparison["volume_ratio"].get<double>(), c.volume_ratio, 1e-14);
  EXPECT_GT(comparison["max_relative_error"].get<double>(), 1e-3);  // the nonlinearity shows
  for (const char* key : {"max_radial_error", "rms_radial_error", "rms_relative_error",
                          "volume_nonlinear", "volume_linear"}) {
    EXPECT_TRUE(comparison[key].is_number()) << key;
  }
  EXPECT_NEAR(j["linear_trace"]["volume"].get<double>(), comparison["volume_linear"].get<double>(),
              0.0);
}

TEST(cliBoundaryN, LinearMethodAndCsv) {
  const std::vector<std::string> base =
      with({"boundary"}, kSunJupiterInternal, {"--energy", "1e-4", "--section", "dx=-0.01"});
  const Json j = run_json(with(base, {"--method", "linear", "--rays", "8"}));
  EXPECT_EQ(j["method"], "linear");
  EXPECT_TRUE(j["comparison"].is_null());
  EXPECT_TRUE(j["summary"]["tolerance"].is_null());
  EXPECT_EQ(j["summary"]["integrations"], 0);
  ASSERT_EQ(j["points"].size(), 8u);
  const Eigen::VectorXd center = vector_of(j["linear_trace"]["center"]);
  const Eigen::VectorXd semi = vector_of(j["linear_trace"]["semi_axes"]);
  for (const Json& p : j["points"]) {
    EXPECT_EQ(p["radius"], 1.0);
    // On the trace: the distance from the centre lies between the smallest and largest axes.
    const double r = (vector_of(p["point"]) - center).norm();
    EXPECT_GE(r, semi.minCoeff() * (1 - 1e-12));
    EXPECT_LE(r, semi.maxCoeff() * (1 + 1e-12));
  }
  const ProcessResult csv =
      run_escape(with(base, {"--method", "bisection", "--rays", "5", "--csv"}));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const std::vector<std::string> rows = lines(csv.out);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0], "dy,dz,dpy,dpz");
  EXPECT_EQ(std::count(rows[1].begin(), rows[1].end(), ','), 3);
}

// The stable manifold over S^3: the library's points, the bisection's radii to 1e-6 relative,
// the manifold's own summary, and no neck (it classifies no orbits).
TEST(cliBoundaryN, ManifoldOverTheSphereOfDirections) {
  const std::vector<std::string> args =
      with({"boundary"}, kSunJupiterInternal,
           {"--energy", "1e-4", "--section", "dx=-0.01", "--method", "manifold", "--rays", "12"});
  const Json j = run_json(args);
  EXPECT_EQ(j["method"], "manifold");
  EXPECT_EQ(j["summary"]["rays_ok"], 12);
  EXPECT_EQ(j["summary"]["stop"], "complete");
  EXPECT_EQ(j["summary"]["tolerance"], 1e-10);
  EXPECT_FALSE(j.contains("neck"));
  const Json& m = j["manifold"];
  EXPECT_GE(m["shots"].get<int>(), 12);
  EXPECT_EQ(m["refinement"]["refined_rays"], 12);
  EXPECT_GT(m["refinement"]["forward_flights"].get<int>(), m["shots"].get<int>());
  EXPECT_GT(m["forward_time"].get<double>(), 0.0);
  EXPECT_EQ(j["summary"]["integrations"].get<long>(),
            m["shots"].get<long>() + m["refinement"]["forward_flights"].get<long>());

  const TransitProblem problem = sun_jupiter_problem();
  ManifoldShootingOptions options;
  options.rays = 12;
  const TransitBoundary library = stable_manifold_boundary(problem, options);
  BisectionOptions bo;
  bo.rays = 12;
  const TransitBoundary bisection = bisection_boundary(problem, bo);
  ASSERT_EQ(j["points"].size(), 12u);
  for (std::size_t k = 0; k < 12; ++k) {
    const Json& p = j["points"][k];
    EXPECT_NEAR(p["radius"].get<double>(), library.points[k].radius, 1e-14);
    EXPECT_LT((vector_of(p["state"]) - library.points[k].state).norm(), 1e-14);
    EXPECT_NEAR(p["radius"].get<double>(), bisection.points[k].radius,
                1e-6 * bisection.points[k].radius);
  }
  EXPECT_NEAR(j["comparison"]["max_relative_error"].get<double>(),
              compare_with_linear(library).max_relative_error, 1e-14);
}

TEST(cliBoundaryN, RefusesTheTwoDofMethodsByName) {
  const std::vector<std::string> base =
      with({"boundary"}, kSunJupiterInternal, {"--energy", "1e-4", "--section", "dx=-0.01"});
  const ProcessResult chart =
      run_escape(with(base, {"--method", "manifold", "--start-surface", "parameterization"}));
  EXPECT_EQ(chart.exit_code, 1);
  EXPECT_NE(chart.err.find("--start-surface parameterization is implemented for 2 degrees of "
                           "freedom only"),
            std::string::npos)
      << chart.err;
  // Without damping the saddle's stable manifold bounds no transit region.
  const ProcessResult conservative =
      run_escape({"boundary", "--model", "cr3bp", "--equilibrium", "L1", "--energy", "1e-4",
                  "--section", "dx=-0.01", "--method", "manifold", "--rays", "8"});
  EXPECT_EQ(conservative.exit_code, 1);
  EXPECT_NE(conservative.err.find("needs a damped saddle"), std::string::npos) << conservative.err;
  const ProcessResult narrow =
      run_escape(with(base, {"--method", "bisection", "--neck-width", "1e-6"}));
  EXPECT_EQ(narrow.exit_code, 1);
  EXPECT_NE(narrow.err.find("does not contain the section"), std::string::npos) << narrow.err;
}

// The keys of a JSON object.
std::set<std::string> keys(const Json& j) {
  std::set<std::string> out;
  for (auto it = j.begin(); it != j.end(); ++it) out.insert(it.key());
  return out;
}

const std::vector<std::string> kDampedBall = {"--model",   "ball",    "--set",    "omega=1",
                                              "--set",     "c_d=0.5", "--energy", "0.01",
                                              "--section", "dx=-0.02"};
const std::vector<std::string> kSunJupiterSection = {"--energy", "1e-4", "--section", "dx=-0.01"};

// escape boundary prints one shape in every dimension: the damped ball (2 DOF) and the
// spatial three-body problem (3 DOF) have the same keys in the result, a point, the summary
// and the linear trace, method by method, and their comparisons the keys of every dimension
// (the 2-DOF polygons and worst case add theirs).
TEST(cliBoundaryShape, TwoAndThreeDegreesOfFreedomPrintTheSameKeys) {
  for (const std::string method : {"bisection", "manifold", "linear"}) {
    std::vector<std::string> options = {"--method", method, "--rays", "8", "--quiet", "--compact"};
    if (method != "linear") options.insert(options.end(), {"--tol", "1e-8"});
    const Json two = run_json(with(with({"boundary"}, kDampedBall), options));
    const Json three =
        run_json(with(with({"boundary"}, kSunJupiterInternal, kSunJupiterSection), options));
    EXPECT_EQ(two["degrees_of_freedom"], 2);
    EXPECT_EQ(three["degrees_of_freedom"], 3);
    EXPECT_EQ(keys(two), keys(three)) << method;
    ASSERT_FALSE(two["points"].empty()) << method;
    ASSERT_FALSE(three["points"].empty()) << method;
    EXPECT_EQ(keys(two["points"][0]), keys(three["points"][0])) << method;
    EXPECT_EQ(keys(two["points"][0]),
              (std::set<std::string>{"direction", "radius", "point", "state"}));
    EXPECT_EQ(two["points"][0]["point"].size(), 2u);
    EXPECT_EQ(three["points"][0]["point"].size(), 4u);
    EXPECT_EQ(keys(two["summary"]), keys(three["summary"])) << method;
    EXPECT_EQ(keys(two["summary"]),
              (std::set<std::string>{"rays", "rays_ok", "rays_failed", "integrations", "undecided",
                                     "retries", "wall_time", "cpu_time", "threads", "tolerance",
                                     "stop"}));
    EXPECT_EQ(keys(two["linear_trace"]), keys(three["linear_trace"])) << method;
    EXPECT_EQ(keys(two["directions"]), keys(three["directions"])) << method;
    if (method == "linear") {
      EXPECT_TRUE(two["comparison"].is_null());
      EXPECT_TRUE(three["comparison"].is_null());
      continue;
    }
    // The same keys; the polygons of a curve are numbers in 2 DOF and null in 3.
    EXPECT_EQ(keys(two["comparison"]), keys(three["comparison"])) << method;
    for (const std::string& key : keys(three["comparison"])) {
      EXPECT_TRUE(two["comparison"][key].is_number()) << method << ": " << key;
      const bool polygon = key.starts_with("relative_");
      EXPECT_EQ(three["comparison"][key].is_null(), polygon) << method << ": " << key;
    }
    EXPECT_EQ(keys(two["comparison"]).count("max_distance_linear"), 1u) << method;
    EXPECT_EQ(keys(three["comparison"]).count("max_distance_linear"), 1u) << method;
    // The worst case: the same keys but the 2-DOF angle and bracket of the rays, the N-DOF
    // direction of the best sample and neighbourhood of the search.
    EXPECT_EQ(keys(two["worst_case"]), keys(three["worst_case"])) << method;
    EXPECT_EQ(keys(two["worst_case"]["optimizer"]), keys(three["worst_case"]["optimizer"]));
    std::set<std::string> planar = keys(two["worst_case"]["farthest"]);
    std::set<std::string> spatial = keys(three["worst_case"]["farthest"]);
    for (const char* key : {"angle", "bracket"}) EXPECT_EQ(planar.erase(key), 1u) << key;
    planar.erase("reason");  // only where a search did not converge
    spatial.erase("reason");
    for (const char* key : {"sampled_direction", "neighbourhood"}) {
      EXPECT_EQ(spatial.erase(key), 1u) << key;
    }
    EXPECT_EQ(planar, spatial) << method;
  }
}

// A failed ray is {direction, reason} in every dimension: bisection rays with a time limit
// that leaves some orbits undecided (exit 1, with the points found).
TEST(cliBoundaryShape, FailedRaysHaveTheSameKeysInEveryDimension) {
  const std::vector<std::string> options = {"--method", "bisection", "--rays",
                                            "8",        "--tol",     "1e-8",
                                            "--quiet",  "--compact", "--no-worst-case"};
  const ProcessResult two =
      run_escape(with(with({"boundary"}, kDampedBall), options, {"--time-limit", "3.7"}));
  const ProcessResult three =
      run_escape(with(with({"boundary"}, kSunJupiterInternal), kSunJupiterSection,
                      with(options, {"--time-limit", "8.9"})));
  ASSERT_EQ(two.exit_code, kExitFailure) << two.err;
  ASSERT_EQ(three.exit_code, kExitFailure) << three.err;
  const Json a = parse_output(two), b = parse_output(three);
  ASSERT_FALSE(a["failed_rays"].empty());
  ASSERT_FALSE(b["failed_rays"].empty());
  EXPECT_EQ(keys(a), keys(b));
  for (const Json* j : {&a, &b}) {
    for (const Json& ray : (*j)["failed_rays"]) {
      EXPECT_EQ(keys(ray), (std::set<std::string>{"direction", "reason"})) << ray;
      EXPECT_EQ(ray["direction"].size(), (*j)["points"][0]["direction"].size()) << ray;
    }
  }
  EXPECT_EQ(keys(a["summary"]), keys(b["summary"]));
  EXPECT_EQ(a["summary"]["stop"], "partial");
  EXPECT_EQ(b["summary"]["stop"], "partial");
}

// escape linearize prints one damped spectrum in every dimension.
TEST(cliLinearizeShape, TheDampedSpectrumHasTheSameKeysInEveryDimension) {
  const Json two = run_json({"linearize", "--model", "ball", "--set", "c_d=0.5"});
  const Json three = run_json(with({"linearize"}, kSunJupiterInternal));
  EXPECT_EQ(keys(two), keys(three));
  EXPECT_EQ(keys(two["damped"]), keys(three["damped"]));
  EXPECT_EQ(two["damped"]["foci"].size(), 1u);    // one centre plane
  EXPECT_EQ(three["damped"]["foci"].size(), 2u);  // two
  EXPECT_EQ(two["damped"]["unstable"].size(), 4u);
  EXPECT_EQ(three["damped"]["unstable"].size(), 6u);
}

// transition and every boundary method on two more 3-DOF models, the damped rotating saddle
// and the tilted_saddle_3d plugin: the trace's points lie on the ellipsoid it reports, the
// linear method is that trace (r = 1), bisection and the stable manifold find every
// direction and agree along each, and the boundary lies near the trace at this small energy.
TEST(cliEveryN, TransitionAndTheBoundaryMethodsAgreeOnMoreThreeDofModels) {
  for (const char* model : {"rotating_saddle", "tilted_saddle_3d"}) {
    SCOPED_TRACE(model);
    const std::vector<std::string> problem = {"--model",  model,  "--set",     "c=0.1",
                                              "--energy", "0.01", "--section", "dx=-0.2"};
    auto run = [&](std::vector<std::string> args) {
      args.insert(args.begin(), {"--plugin", ESCAPE_TILTED_SADDLE_3D_PLUGIN});
      args.insert(args.end(), problem.begin(), problem.end());
      return run_json(args);
    };
    const Json transition = run({"transition", "--points", "20"});
    EXPECT_EQ(transition["kind"], "ellipsoid");
    const Json& trace = transition["trace"];
    ASSERT_EQ(trace["empty"], false);
    const Eigen::VectorXd center = vector_of(trace["center"]);
    const Eigen::VectorXd semi_axes = vector_of(trace["semi_axes"]);
    ASSERT_EQ(semi_axes.size(), 4);
    Eigen::MatrixXd axes(4, 4);
    for (int k = 0; k < 4; ++k) axes.col(k) = vector_of(trace["axes"][k]);
    for (const Json& p : trace["points"]) {
      const Eigen::VectorXd y = axes.transpose() * (vector_of(p) - center);
      EXPECT_NEAR(y.cwiseQuotient(semi_axes).squaredNorm(), 1.0, 1e-9);
    }

    const Json linear = run({"boundary", "--method", "linear", "--rays", "16", "--quiet"});
    EXPECT_EQ(vector_of(linear["linear_trace"]["center"]), center);
    EXPECT_EQ(vector_of(linear["linear_trace"]["semi_axes"]), semi_axes);
    for (const Json& p : linear["points"]) EXPECT_NEAR(p["radius"].get<double>(), 1.0, 1e-12);

    std::vector<double> radii[2];
    int m = 0;
    for (const char* method : {"bisection", "manifold"}) {
      SCOPED_TRACE(method);
      const Json b = run({"boundary", "--method", method, "--rays", "16", "--tol", "1e-10",
                          "--no-worst-case", "--quiet"});
      EXPECT_EQ(b["degrees_of_freedom"], 3);
      EXPECT_EQ(b["summary"]["rays_ok"], 16);
      for (const Json& p : b["points"]) radii[m].push_back(p["radius"].get<double>());
      EXPECT_LT(b["comparison"]["max_distance_rays"].get<double>(), 0.05);
      EXPECT_GT(b["comparison"]["max_distance_rays"].get<double>(), 1e-6);
      EXPECT_TRUE(b["comparison"]["relative_hausdorff"].is_null());
      ++m;
    }
    ASSERT_EQ(radii[0].size(), radii[1].size());
    for (std::size_t k = 0; k < radii[0].size(); ++k) EXPECT_NEAR(radii[1][k], radii[0][k], 1e-8);
  }
}

}  // namespace
}  // namespace escape::cli
