// escape boundary: output keys, --method linear against escape transition, the bisection
// boundary on the damped ball against the linear trace, CSV output, failed rays, the empty
// trace, and errors. Bisection runs use few rays and a loose tolerance to stay fast.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "escape/cli/cli.hpp"
#include "escape/core/ellipse.hpp"
#include "escape/core/format.hpp"
#include "escape/core/model_plugin.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"
#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::lines;
using testing::parse_output;
using testing::ProcessResult;
using testing::run_escape;
using testing::run_json;

constexpr int kRays = 12;

// escape <command> --model ball --set omega=1 --set c_d=... --energy 0.01 --section dx=-0.02
std::vector<std::string> ball_args(const std::string& command, const std::string& c_d,
                                   const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {command,   "--model",   "ball",       "--set",
                                   "omega=1", "--set",     "c_d=" + c_d, "--energy",
                                   "0.01",    "--section", "dx=-0.02"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// escape boundary --method M on the ball with kRays rays at tolerance 1e-8 (none for the
// linear trace, which takes no tolerance), plus extra.
std::vector<std::string> boundary_args(const std::string& method, const std::string& c_d,
                                       const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args =
      ball_args("boundary", c_d, {"--method", method, "--rays", std::to_string(kRays)});
  if (method != "linear") args.insert(args.end(), {"--tol", "1e-8"});
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// The rows after the header as (u, v) pairs.
std::vector<std::vector<double>> csv_rows(const std::vector<std::string>& rows) {
  std::vector<std::vector<double>> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto comma = rows[i].find(',');
    EXPECT_NE(comma, std::string::npos) << rows[i];
    if (comma == std::string::npos) continue;
    out.push_back({std::stod(rows[i].substr(0, comma)), std::stod(rows[i].substr(comma + 1))});
  }
  return out;
}

void expect_exit(const std::vector<std::string>& args, int code,
                 const std::vector<std::string>& words);

// The free coordinates of the printed points, [[u, v], ...] (each point an object).
Json section_points(const Json& points) {
  Json out = Json::array();
  for (const Json& p : points) out.push_back(p["point"]);
  return out;
}

// The linear trace's ellipse from the JSON's linear_trace (center, semi_axes, axes).
Ellipse2 reference_of(const Json& trace) {
  const double a = trace["semi_axes"][0].get<double>(), c = trace["semi_axes"][1].get<double>();
  Ellipse2 reference;
  reference.center = {trace["center"][0].get<double>(), trace["center"][1].get<double>()};
  Eigen::Matrix2d rotation;
  for (int k = 0; k < 2; ++k) {
    rotation.col(k) =
        Eigen::Vector2d(trace["axes"][k][0].get<double>(), trace["axes"][k][1].get<double>());
  }
  reference.shape =
      rotation * Eigen::Vector2d(1.0 / (a * a), 1.0 / (c * c)).asDiagonal() * rotation.transpose();
  return reference;
}

// | |w| - 1 | of each printed point: its distance from the linear trace in the trace's own
// coordinates w (the trace is the unit circle there).
std::vector<double> distances_from_trace(const Json& j) {
  const Ellipse2 reference = reference_of(j["linear_trace"]);
  std::vector<double> out;
  for (const Json& p : j["points"]) {
    const Eigen::Vector2d x(p["point"][0].get<double>(), p["point"][1].get<double>());
    out.push_back(std::abs(std::sqrt(reference.level(x)) - 1.0));
  }
  return out;
}

// The worst case's optimizer: its algorithm, samples (the printed points) and ray solves
// (the gaps' and both extrema's), in every dimension.
void expect_optimizer_counts(const Json& j) {
  const Json& w = j["worst_case"];
  const Json& optimizer = w["optimizer"];
  EXPECT_EQ(optimizer["algorithm"], "LN_BOBYQA");
  EXPECT_EQ(optimizer["samples"].get<std::size_t>(), j["points"].size());
  EXPECT_EQ(optimizer["evaluations"].get<int>(), optimizer["filled"].get<int>() +
                                                     w["farthest"]["evaluations"].get<int>() +
                                                     w["nearest"]["evaluations"].get<int>());
}

// The worst case's keys, and its values consistent with its points and with the printed
// boundary: no printed point is farther from the trace than the farthest point (to the
// rays' tolerance), none nearer than the nearest.
void expect_worst_case(const Json& j, double tolerance) {
  ASSERT_TRUE(j["worst_case"].is_object()) << j["worst_case"];
  const Json& w = j["worst_case"];
  const Ellipse2 reference = reference_of(j["linear_trace"]);
  for (const char* which : {"farthest", "nearest"}) {
    const Json& e = w[which];
    for (const char* key : {"angle", "radius", "distance", "signed", "section_distance",
                            "sampled_distance", "evaluations", "candidates"}) {
      EXPECT_TRUE(e[key].is_number()) << which << "." << key;
    }
    EXPECT_EQ(e["found"], true) << which;
    EXPECT_TRUE(e["stop"].is_string()) << which;
    EXPECT_EQ(e["point"].size(), 2u) << which;
    EXPECT_EQ(e["state"].size(), 4u) << which;
    EXPECT_EQ(e["distance"].get<double>(), std::abs(e["signed"].get<double>())) << which;
    EXPECT_EQ(e["signed"].get<double>(), e["radius"].get<double>() - 1.0) << which;
    const Eigen::Vector2d x(e["point"][0].get<double>(), e["point"][1].get<double>());
    EXPECT_NEAR(std::sqrt(reference.level(x)), e["radius"].get<double>(), 1e-12) << which;
    EXPECT_EQ(e["state"][0].get<double>(), -0.02) << which;  // on the section x = -0.02
    EXPECT_GE(e["section_distance"].get<double>(), 0.0) << which;
  }
  const std::vector<double> d = distances_from_trace(j);
  const double sampled_max = *std::max_element(d.begin(), d.end());
  const double sampled_min = *std::min_element(d.begin(), d.end());
  EXPECT_GE(w["farthest"]["distance"].get<double>(), sampled_max - tolerance);
  EXPECT_LE(w["nearest"]["distance"].get<double>(), sampled_min + tolerance);
  EXPECT_LE(w["nearest"]["distance"].get<double>(), w["farthest"]["distance"].get<double>());
  EXPECT_EQ(j["comparison"]["max_distance_linear"], w["farthest"]["distance"]);
  EXPECT_NEAR(j["comparison"]["max_distance_rays"].get<double>(), sampled_max, 1e-12);
  EXPECT_GE(j["comparison"]["max_distance_linear"].get<double>(),
            j["comparison"]["max_distance_rays"].get<double>() - tolerance);
  expect_optimizer_counts(j);
  const Json& optimizer = w["optimizer"];
  EXPECT_GT(optimizer["integrations"].get<long>(), optimizer["evaluations"].get<long>());
  EXPECT_EQ(optimizer["converged"], true) << optimizer;
  EXPECT_TRUE(optimizer["stop"].is_string());
  EXPECT_EQ(optimizer["angle_tolerance"], 1e-6);
}

// The damped ball of the paper's figures: omega = 1, c_d = 0.5, h = 0.01, dx = -0.02.
class cliBoundaryBisection : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { result_ = new Json(run_json(boundary_args("bisection", "0.5"))); }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
  }
  static const Json& result() { return *result_; }

 private:
  static Json* result_;
};

Json* cliBoundaryBisection::result_ = nullptr;

TEST_F(cliBoundaryBisection, PrintsEveryRequiredKey) {
  const Json& j = result();
  for (const char* key : {"method", "model", "parameters", "equilibrium", "energy", "energy_mode",
                          "degrees_of_freedom", "kind", "section", "directions", "neck", "points",
                          "summary", "failed_rays", "linear_trace", "comparison", "worst_case"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["degrees_of_freedom"], 2);
  EXPECT_EQ(j["directions"]["count"], kRays);
  EXPECT_EQ(j["directions"]["sphere_dimension"], 1);
  EXPECT_EQ(j.begin().key(), "method");
  EXPECT_EQ(j["method"], "bisection");
  EXPECT_EQ(j["model"], "ball");
  EXPECT_EQ(j["parameters"]["c_d"], 0.5);
  EXPECT_EQ(j["equilibrium"]["name"], "saddle");
  EXPECT_EQ(j["energy"], 0.01);
  EXPECT_EQ(j["energy_mode"], "full");
  EXPECT_EQ(j["kind"], "ellipsoid");
  EXPECT_EQ(j["section"]["spec"], "dx=-0.02");
  EXPECT_EQ(j["section"]["free_coordinates"], Json::array({"dy", "dpy"}));

  const Json& summary = j["summary"];
  for (const char* key : {"rays", "rays_ok", "rays_failed", "integrations", "undecided", "retries",
                          "wall_time", "cpu_time", "threads", "tolerance"}) {
    EXPECT_TRUE(summary[key].is_number()) << key;
  }
  EXPECT_EQ(summary["stop"], "complete");
  EXPECT_EQ(summary["rays"], kRays);
  EXPECT_EQ(summary["tolerance"], 1e-8);
  EXPECT_GE(summary["threads"].get<int>(), 1);
  EXPECT_GT(summary["wall_time"].get<double>(), 0.0);

  const Json& trace = j["linear_trace"];
  EXPECT_EQ(trace["empty"], false);
  for (const char* key : {"center", "semi_axes", "axes", "volume", "toward_saddle_fraction"}) {
    EXPECT_TRUE(trace.contains(key)) << key;
  }
  EXPECT_NEAR(trace["volume"].get<double>(), 0.011045, 1e-6);  // as in escape transition

  for (const char* key : {"relative_hausdorff", "relative_area_linear", "relative_area_boundary",
                          "relative_area_overlap"}) {
    EXPECT_TRUE(j["comparison"][key].is_number()) << key;
  }
  EXPECT_GT(j["neck"]["half_width"].get<double>(), 0.02);  // contains the section
  EXPECT_GT(j["neck"]["time_limit"].get<double>(), 0.0);
  EXPECT_TRUE(j["comparison"]["max_distance_linear"].is_number());
  EXPECT_TRUE(j["comparison"]["max_distance_rays"].is_number());
  EXPECT_TRUE(j.contains("worst_case"));
}

TEST_F(cliBoundaryBisection, WorstCaseIsBeyondEveryPrintedPoint) {
  const Json& j = result();
  expect_worst_case(j, 1e-8);
  // The printed points, with a ray in each of their gaps (12 rays are more than 2 pi / 32
  // apart), are where the search began.
  const std::vector<double> d = distances_from_trace(j);
  EXPECT_GE(j["worst_case"]["farthest"]["sampled_distance"].get<double>(),
            *std::max_element(d.begin(), d.end()) - 1e-12);
  EXPECT_EQ(j["worst_case"]["optimizer"]["filled"], 2 * kRays);
  EXPECT_EQ(j["worst_case"]["optimizer"]["radius_tolerance"], 1e-8);
  // Twelve rays miss the largest distance (0.00463 of the trace's size, between the rays)
  // by more than the tolerance; the Hausdorff distance of the polygons measures another thing.
  EXPECT_GT(j["worst_case"]["farthest"]["distance"].get<double>(),
            *std::max_element(d.begin(), d.end()) + 1e-6);
  EXPECT_NEAR(j["worst_case"]["farthest"]["distance"].get<double>(), 0.00463024, 1e-7);
}

TEST_F(cliBoundaryBisection, NoWorstCaseLeavesEverythingElseAsItWas) {
  const Json j = run_json(boundary_args("bisection", "0.5", {"--no-worst-case"}));
  EXPECT_TRUE(j["worst_case"].is_null());
  EXPECT_TRUE(j["comparison"]["max_distance_linear"].is_null());
  EXPECT_EQ(j["comparison"]["max_distance_rays"], result()["comparison"]["max_distance_rays"]);
  EXPECT_EQ(j["points"], result()["points"]);
  for (const char* key : {"relative_hausdorff", "relative_area_linear", "relative_area_boundary",
                          "relative_area_overlap"}) {
    EXPECT_EQ(j["comparison"][key], result()["comparison"][key]) << key;
  }
  expect_exit(boundary_args("linear", "0.5", {"--no-worst-case"}), kExitFailure,
              {"--no-worst-case does not apply to --method linear"});
}

TEST_F(cliBoundaryBisection, AllRaysSucceedNearTheLinearTraceInFewIntegrations) {
  const Json& j = result();
  const Json& summary = j["summary"];
  EXPECT_EQ(summary["rays_ok"], kRays);
  EXPECT_EQ(summary["rays_failed"], 0);
  EXPECT_EQ(summary["undecided"], 0);
  EXPECT_TRUE(j["failed_rays"].is_array());
  EXPECT_TRUE(j["failed_rays"].empty());
  ASSERT_EQ(j["points"].size(), static_cast<std::size_t>(kRays));
  for (const Json& p : j["points"]) {
    ASSERT_EQ(p.size(), 4u) << p;  // direction, radius, point, state
    ASSERT_EQ(p["point"].size(), 2u);
    EXPECT_TRUE(p["point"][0].is_number() && p["point"][1].is_number()) << p;
    EXPECT_EQ(p["state"].size(), 4u);
    EXPECT_EQ(p["state"][0].get<double>(), -0.02);  // on the section x = -0.02
    EXPECT_NEAR(std::hypot(p["direction"][0].get<double>(), p["direction"][1].get<double>()), 1.0,
                1e-15);
    EXPECT_NEAR(p["radius"].get<double>(), 1.0, 0.1);
  }

  // The nonlinear boundary differs from the linear trace, by little at this energy.
  const double hausdorff = j["comparison"]["relative_hausdorff"];
  EXPECT_GT(hausdorff, 0.0);
  EXPECT_LT(hausdorff, 0.1);
  // Both polygons have kRays vertices at the same directions: same discretization.
  const double linear = j["comparison"]["relative_area_linear"];
  EXPECT_NEAR(linear, kRays * std::sin(2 * std::numbers::pi / kRays) / (2 * std::numbers::pi),
              1e-9);
  const double boundary = j["comparison"]["relative_area_boundary"];
  const double overlap = j["comparison"]["relative_area_overlap"];
  EXPECT_NEAR(boundary, linear, 0.1 * linear);
  EXPECT_LE(overlap, std::min(boundary, linear) * (1 + 1e-12));
  EXPECT_GT(overlap, 0.9 * linear);

  // The secant search (bisection_boundary.hpp) narrows a bracket of width ~0.05 to 1e-8
  // in ~5-10 classifications (plain bisection would take ~27 halvings), plus the bracket.
  const double per_ray = summary["integrations"].get<double>() / kRays;
  EXPECT_GE(per_ray, 5.0);
  EXPECT_LE(per_ray, 60.0);
}

TEST_F(cliBoundaryBisection, CsvIsTheJsonPointsAndThreadsDoNotChangeThem) {
  const ProcessResult csv =
      run_escape(boundary_args("bisection", "0.5", {"--csv", "--threads", "1"}));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.err, "");
  const std::vector<std::string> rows = lines(csv.out);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kRays + 1));
  EXPECT_EQ(rows[0], "dy,dpy");
  const auto values = csv_rows(rows);
  const Json& points = result()["points"];
  ASSERT_EQ(values.size(), points.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(values[i][0], points[i]["point"][0].get<double>()) << rows[i + 1];
    EXPECT_EQ(values[i][1], points[i]["point"][1].get<double>()) << rows[i + 1];
  }
}

TEST_F(cliBoundaryBisection, QuadraticEnergyModeGivesAnotherBoundary) {
  const Json q = run_json(boundary_args("bisection", "0.5", {"--energy-mode", "quadratic"}));
  EXPECT_EQ(q["energy_mode"], "quadratic");
  EXPECT_EQ(q["summary"]["rays_ok"], kRays);
  EXPECT_EQ(q["linear_trace"], result()["linear_trace"]);  // the linear geometry is the same
  EXPECT_NE(q["points"], result()["points"]);
  const double hausdorff = q["comparison"]["relative_hausdorff"];
  EXPECT_GT(hausdorff, 0.0);
  EXPECT_LT(hausdorff, 0.1);
}

// The stable-manifold boundary of the same ball, against the bisection boundary above.
class cliBoundaryManifold : public cliBoundaryBisection {
 protected:
  static void SetUpTestSuite() {
    cliBoundaryBisection::SetUpTestSuite();
    manifold_ = new Json(run_json(
        ball_args("boundary", "0.5",
                  {"--method", "manifold", "--points", std::to_string(kRays), "--tol", "1e-10"})));
  }
  static void TearDownTestSuite() {
    delete manifold_;
    manifold_ = nullptr;
    cliBoundaryBisection::TearDownTestSuite();
  }
  static const Json& manifold() { return *manifold_; }

 private:
  static Json* manifold_;
};

Json* cliBoundaryManifold::manifold_ = nullptr;

TEST_F(cliBoundaryManifold, TheParameterizationGivesTheSamePointsWithoutFlights) {
  const Json fast =
      run_json(ball_args("boundary", "0.5",
                         {"--method", "manifold", "--points", std::to_string(kRays), "--tol",
                          "1e-10", "--start-surface", "parameterization", "--no-worst-case"}));
  const Json& p = fast["manifold"]["parameterization"];
  ASSERT_TRUE(p.is_object());
  EXPECT_GE(p["order"].get<int>(), 10);
  EXPECT_EQ(p["points_on_it"], kRays);  // every ray solved on K: no flights
  EXPECT_EQ(fast["summary"]["rays_ok"], kRays);
  EXPECT_TRUE(manifold()["manifold"]["parameterization"].is_null());  // the flights' run
  // The same boundary as the flights', ray by ray, to the tolerances (trace units ~1e-1).
  ASSERT_EQ(fast["points"].size(), manifold()["points"].size());
  double largest = 0.0;
  for (std::size_t k = 0; k < fast["points"].size(); ++k) {
    const Json& a = fast["points"][k]["point"];
    const Json& b = manifold()["points"][k]["point"];
    largest = std::max({largest, std::abs(a[0].get<double>() - b[0].get<double>()),
                        std::abs(a[1].get<double>() - b[1].get<double>())});
  }
  EXPECT_LT(largest, 1e-9);
  expect_exit(ball_args("boundary", "0.5", {"--method", "manifold", "--start-surface", "graph"}),
              kExitUsage, {"--start-surface", "flights", "parameterization"});
  expect_exit(ball_args("boundary", "0.5",
                        {"--method", "bisection", "--start-surface", "parameterization"}),
              kExitFailure, {"--start-surface does not apply to --method bisection"});
}

TEST_F(cliBoundaryManifold, PrintsTheKeysOfTheOtherMethodsAndItsOwnSummary) {
  const Json& j = manifold();
  for (const char* key :
       {"method", "model", "parameters", "equilibrium", "energy", "energy_mode",
        "degrees_of_freedom", "kind", "section", "directions", "points", "summary", "manifold",
        "failed_rays", "linear_trace", "comparison", "worst_case"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_FALSE(j.contains("neck"));
  EXPECT_EQ(j["summary"].size(), result()["summary"].size());  // the same keys for every method
  EXPECT_EQ(j["method"], "manifold");
  EXPECT_EQ(j["linear_trace"], result()["linear_trace"]);
  const Json& summary = j["summary"];
  for (const char* key : {"rays", "rays_ok", "rays_failed", "integrations", "undecided", "retries",
                          "wall_time", "cpu_time", "threads", "tolerance"}) {
    EXPECT_TRUE(summary[key].is_number()) << key;
  }
  EXPECT_EQ(summary["rays"], kRays);
  EXPECT_EQ(summary["rays_ok"], kRays);
  EXPECT_EQ(summary["rays_failed"], 0);
  EXPECT_EQ(summary["tolerance"], 1e-10);
  const Json& own = j["manifold"];
  for (const char* key : {"shots", "newton_iterations", "forward_time"}) {
    EXPECT_TRUE(own[key].is_number()) << key;
  }
  EXPECT_EQ(own["closed"], true);
  EXPECT_EQ(own["trace"]["stop"], "closed");
  EXPECT_GE(own["trace"]["steps"].get<int>(), 32);  // at most 2 pi / 32 per step
  EXPECT_GE(own["start"]["shots"].get<int>(), 1);
  EXPECT_TRUE(own["refinement"]["refined"].is_boolean());
  EXPECT_TRUE(own["refinement"]["forward_flights"].is_number());
  EXPECT_EQ(own["refinement"]["refined"].get<bool>(),
            own["refinement"]["forward_flights"].get<long>() > 0);
  // Every flight counts in the summary: the shots and the refinement's forward flights.
  EXPECT_EQ(summary["integrations"].get<long>(),
            own["shots"].get<long>() + own["refinement"]["forward_flights"].get<long>());
  EXPECT_TRUE(j["failed_rays"].empty());
}

TEST_F(cliBoundaryManifold, AgreesWithBisectionRayByRay) {
  const Json& m = manifold()["points"];
  const Json& b = result()["points"];
  ASSERT_EQ(m.size(), static_cast<std::size_t>(kRays));
  ASSERT_EQ(b.size(), m.size());
  // Bisection ran to 1e-8 of the trace's size; the semi-axes set the scale.
  const double size = result()["linear_trace"]["semi_axes"][1].get<double>();
  for (std::size_t i = 0; i < m.size(); ++i) {
    const double d = std::hypot(m[i]["point"][0].get<double>() - b[i]["point"][0].get<double>(),
                                m[i]["point"][1].get<double>() - b[i]["point"][1].get<double>());
    EXPECT_LT(d, 1e-6 * size) << "ray " << i;
  }
  EXPECT_NEAR(manifold()["comparison"]["relative_hausdorff"].get<double>(),
              result()["comparison"]["relative_hausdorff"].get<double>(), 1e-6);
}

// The manifold's worst case is located by bisection rays too: the same point as the
// bisection boundary's, to the two runs' ray tolerances (1e-10 and 1e-8).
TEST_F(cliBoundaryManifold, WorstCaseIsTheBisectionsToo) {
  expect_worst_case(manifold(), 1e-8);
  EXPECT_EQ(manifold()["worst_case"]["optimizer"]["radius_tolerance"], 1e-10);
  EXPECT_NEAR(manifold()["worst_case"]["farthest"]["distance"].get<double>(),
              result()["worst_case"]["farthest"]["distance"].get<double>(), 2e-8);
  EXPECT_NEAR(manifold()["worst_case"]["farthest"]["angle"].get<double>(),
              result()["worst_case"]["farthest"]["angle"].get<double>(), 1e-3);
}

TEST_F(cliBoundaryManifold, CsvIsTheJsonPoints) {
  const ProcessResult csv = run_escape(ball_args(
      "boundary", "0.5",
      {"--method", "manifold", "--rays", std::to_string(kRays), "--tol", "1e-10", "--csv"}));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const std::vector<std::string> rows = lines(csv.out);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kRays + 1));
  EXPECT_EQ(rows[0], "dy,dpy");
  const auto values = csv_rows(rows);
  const Json& points = manifold()["points"];
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(values[i][0], points[i]["point"][0].get<double>()) << rows[i + 1];
    EXPECT_EQ(values[i][1], points[i]["point"][1].get<double>()) << rows[i + 1];
  }
}

TEST(cliBoundary, LinearMethodIsTheTransitionTrace) {
  const Json boundary = run_json(boundary_args("linear", "0.5"));
  const Json transition =
      run_json(ball_args("transition", "0.5", {"--points", std::to_string(kRays)}));
  EXPECT_EQ(boundary["method"], "linear");
  ASSERT_EQ(boundary["points"].size(), static_cast<std::size_t>(kRays));
  EXPECT_EQ(section_points(boundary["points"]), transition["trace"]["points"]);
  // The same object: the transition's trace is the boundary's linear trace with its points.
  Json trace = transition["trace"];
  trace.erase("points");
  EXPECT_EQ(boundary["linear_trace"], trace);
  for (const Json& p : boundary["points"]) EXPECT_NEAR(p["radius"].get<double>(), 1.0, 1e-12);
  for (const char* key :
       {"model", "parameters", "equilibrium", "energy", "energy_mode", "kind", "section"}) {
    EXPECT_EQ(boundary[key], transition[key]) << key;
  }
  EXPECT_EQ(boundary["summary"]["rays_ok"], kRays);
  EXPECT_EQ(boundary["summary"]["integrations"], 0);
  EXPECT_TRUE(boundary["failed_rays"].empty());
  EXPECT_TRUE(boundary["comparison"].is_null());
  EXPECT_TRUE(boundary["worst_case"].is_null());
  EXPECT_FALSE(boundary.contains("neck"));
}

TEST(cliBoundary, LinearCsvHasTheHeaderAndOneRowPerPoint) {
  const ProcessResult result = run_escape(boundary_args("linear", "0.5", {"--csv"}));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const std::vector<std::string> rows = lines(result.out);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kRays + 1));
  EXPECT_EQ(rows[0], "dy,dpy");
  const ProcessResult transition =
      run_escape(ball_args("transition", "0.5", {"--csv", "--points", std::to_string(kRays)}));
  EXPECT_EQ(result.out, transition.out);
}

TEST(cliBoundary, EmptyTraceIsAResultForLinearAndAnErrorForBisection) {
  const Json linear = run_json(boundary_args("linear", "8"));
  EXPECT_TRUE(linear["points"].empty());
  EXPECT_EQ(linear["linear_trace"]["empty"], true);
  EXPECT_TRUE(linear["linear_trace"]["reason"].is_string());
  EXPECT_TRUE(linear["linear_trace"]["volume"].is_null());
  EXPECT_EQ(linear["summary"]["rays_ok"], 0);

  const ProcessResult bisection = run_escape(boundary_args("bisection", "8"));
  EXPECT_EQ(bisection.exit_code, kExitFailure);
  EXPECT_EQ(bisection.out, "");
  for (const char* word : {"bisection needs a transit start point", "empty", "--method linear"}) {
    EXPECT_NE(bisection.err.find(word), std::string::npos) << word << " not in: " << bisection.err;
  }
}

TEST(cliBoundary, UndecidedRaysAreReportedNotGuessed) {
  // Orbits started near the boundary linger in the neck for ~ln(1/tol) / lambda ~ 3; a
  // time limit of 3.7 leaves some rays undecided.
  // A boundary with failed rays is incomplete: its points are printed, the exit code is 1.
  const ProcessResult result =
      run_escape(boundary_args("bisection", "0.5", {"--time-limit", "3.7", "--compact"}));
  ASSERT_EQ(result.exit_code, kExitFailure) << result.err;
  const Json j = parse_output(result);
  const Json& summary = j["summary"];
  const int failed = summary["rays_failed"];
  EXPECT_GT(failed, 0);
  EXPECT_EQ(summary["rays_ok"].get<int>() + failed, kRays);
  EXPECT_GE(summary["undecided"].get<int>(), failed);
  EXPECT_EQ(j["points"].size(), summary["rays_ok"].get<std::size_t>());
  ASSERT_EQ(j["failed_rays"].size(), static_cast<std::size_t>(failed));
  for (const Json& ray : j["failed_rays"]) {
    ASSERT_EQ(ray["direction"].size(), 2u) << ray;
    EXPECT_NEAR(std::hypot(ray["direction"][0].get<double>(), ray["direction"][1].get<double>()),
                1.0, 1e-15);
    EXPECT_NE(ray["reason"].get<std::string>().find("time limit"), std::string::npos) << ray;
  }
  EXPECT_NE(result.err.find("INCOMPLETE boundary"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("rays failed"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("--time-limit"), std::string::npos) << result.err;

  // A time limit too short for any boundary point is an error.
  const ProcessResult none = run_escape(boundary_args("bisection", "0.5", {"--time-limit", "1"}));
  EXPECT_EQ(none.exit_code, kExitFailure);
  EXPECT_EQ(none.out, "");
  EXPECT_NE(none.err.find("time limit"), std::string::npos) << none.err;
}

TEST(cliBoundary, TheDefaultNeckEndsBeforeTheWellsOfAPluginModel) {
  // The coupled quartic double well (wells at x = +-1) with the section 0.3 from the saddle:
  // 5 x the section's reach would contain the wells, where captured orbits stay undecided.
  const ProcessResult result =
      run_escape({"--plugin", ESCAPE_QUARTIC_PLUGIN, "boundary", "--method", "bisection", "--model",
                  "quartic_saddle", "--set", "c=0.2", "--energy", "0.01", "--section", "dx=-0.3",
                  "--rays", "16", "--no-worst-case", "--compact", "--quiet"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Json j = parse_output(result);
  EXPECT_EQ(j["summary"]["rays_ok"], 16);
  const double half_width = j["neck"]["half_width"];
  EXPECT_LT(half_width, 1.0);  // inside the wells
  EXPECT_GT(half_width, 0.3);  // around the section
}

TEST(cliBoundary, FailedMeridiansOfTheEllipsoidHaveTheirOwnAngles) {
  // On this section most meridians of the nonlinear ellipsoid do not reach it: each failed
  // one is reported at its own angle (where the linear ellipsoid cuts the section on it),
  // and the boundary is incomplete (exit 1, with the points found).
  const ProcessResult result = run_escape(
      {"boundary",      "--method",      "ellipsoid", "--model",  "pcr3bp", "--set",
       "drag=internal", "--set",         "c_h=0.01",  "--energy", "1e-4",   "--section",
       "dx=-0.01",      "--energy-mode", "quadratic", "--rays",   "16",     "--no-worst-case",
       "--compact",     "--quiet"});
  ASSERT_EQ(result.exit_code, kExitFailure) << result.err;
  EXPECT_NE(result.err.find("INCOMPLETE boundary"), std::string::npos) << result.err;
  const Json j = parse_output(result);
  const Json& failed = j["failed_rays"];
  ASSERT_GE(failed.size(), 2u);
  EXPECT_EQ(j["summary"]["stop"], "partial");
  std::set<double> angles;
  for (const Json& ray : failed) {
    // The direction of the meridian's linear estimate, a unit vector.
    const double u = ray["direction"][0], v = ray["direction"][1];
    EXPECT_NEAR(std::hypot(u, v), 1.0, 1e-15) << ray;
    angles.insert(std::atan2(v, u));
  }
  EXPECT_EQ(angles.size(), failed.size()) << failed;  // no two meridians at one angle
}

TEST(cliBoundary, SectionAcrossTheDividingSurfaceIsWarnedAbout) {
  // A section in y through the neck: its points lie on both sides of xi = 0.
  const ProcessResult result = run_escape({"boundary", "--method", "bisection", "--model", "ball",
                                           "--set", "omega=1", "--energy", "0.01", "--section",
                                           "dy=0.01", "--rays", "6", "--tol", "1e-6", "--csv"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(lines(result.out).front(), "dx,dpx");
  EXPECT_NE(result.err.find("warning: the section crosses the saddle's dividing surface xi = 0"),
            std::string::npos)
      << result.err;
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

// The nonlinear transition ellipsoid cut by the section, meridian by meridian: its points
// lie on the boundary that bisection finds along rays (interpolated between the rays), on
// the strongly damped rotating ball where the ellipsoid's parametrization is regular.
TEST(cliBoundary, EllipsoidMethodLiesOnTheBisectionBoundary) {
  const Json e = run_json(ball_args("boundary", "2", {"--method", "ellipsoid", "--rays", "16"}));
  EXPECT_EQ(e["method"], "ellipsoid");
  EXPECT_EQ(e["summary"]["rays_ok"], 16);
  EXPECT_EQ(e["summary"]["stop"], "complete");
  EXPECT_TRUE(e["summary"]["tolerance"].is_null());
  EXPECT_LE(e["ellipsoid"]["max_energy_residual"].get<double>(), 1e-10);
  EXPECT_EQ(e["ellipsoid"]["closed"], true);
  const Json b = run_json(
      ball_args("boundary", "2", {"--method", "bisection", "--rays", "32", "--tol", "1e-10"}));
  const Ellipse2 reference = reference_of(b["linear_trace"]);
  std::vector<double> radii;
  for (const Json& p : b["points"]) {
    const Eigen::Vector2d d(p["point"][0].get<double>() - reference.center[0],
                            p["point"][1].get<double>() - reference.center[1]);
    radii.push_back(std::sqrt(d.dot(reference.shape * d)));
  }
  std::vector<Eigen::Vector2d> points;
  for (const Json& p : e["points"]) {
    points.emplace_back(p["point"][0].get<double>(), p["point"][1].get<double>());
  }
  EXPECT_LT(radial_deviation(points, radii, reference), 1e-6);
  // Not the linear trace: the comparison has something to measure.
  EXPECT_GT(e["comparison"]["relative_hausdorff"].get<double>(), 1e-4);
  // Its worst case, by bisection rays seeded from the meridians, is bisection's (both at
  // the ray tolerance 1e-10), and beyond its own points, which lie off the rays' angles.
  expect_worst_case(e, 1e-6);  // the meridians agree with bisection to 1e-6 (above)
  EXPECT_NEAR(e["worst_case"]["farthest"]["distance"].get<double>(),
              b["worst_case"]["farthest"]["distance"].get<double>(), 1e-9);
  // Its meridians are solved to their own tolerances, and it classifies no orbits.
  expect_exit(ball_args("boundary", "2", {"--method", "ellipsoid", "--tol", "1e-8"}), kExitFailure,
              {"--tol does not apply to --method ellipsoid"});
  expect_exit(ball_args("boundary", "2", {"--method", "ellipsoid", "--neck-width", "0.2"}),
              kExitFailure, {"--neck-width applies to --method bisection only"});
}

// --method ellipsoid on models of 3 degrees of freedom (the spatial CR3BP with internal drag,
// the damped rotating saddle, the tilted_saddle_3d plugin): every meridian cuts the section,
// the output is the library's answer, and each point lies on the bisection boundary along its
// own direction (the state of energy h just inside it transits, the one just outside does not).
TEST(cliBoundary, EllipsoidOnThreeDofModelsLiesOnTheBisectionBoundary) {
  load_model_plugin(ESCAPE_TILTED_SADDLE_3D_PLUGIN);
  struct Case {
    const char* model;
    const char* equilibrium;
    std::map<std::string, std::string> settings;
    double energy;
    double displacement;
  };
  for (const Case& k : {Case{"cr3bp",
                             "L1",
                             {{"preset", "sun-jupiter"}, {"drag", "internal"}, {"c_h", "0.1"}},
                             1e-4,
                             -0.01},
                        Case{"rotating_saddle", "saddle", {{"c", "0.1"}}, 0.01, -0.2},
                        Case{"tilted_saddle_3d", "saddle", {{"c", "0.1"}}, 0.01, -0.2}}) {
    SCOPED_TRACE(k.model);
    constexpr int kMeridians = 6;
    std::vector<std::string> args = {"--plugin",   ESCAPE_TILTED_SADDLE_3D_PLUGIN,
                                     "boundary",   "--method",
                                     "ellipsoid",  "--model",
                                     k.model,      "--equilibrium",
                                     k.equilibrium};
    for (const auto& [name, value] : k.settings)
      args.insert(args.end(), {"--set", name + "=" + value});
    args.insert(args.end(), {"--energy", format_number(k.energy), "--section",
                             "dx=" + format_number(k.displacement), "--rays",
                             std::to_string(kMeridians), "--quiet"});
    const Json j = run_json(args);
    EXPECT_EQ(j["method"], "ellipsoid");
    EXPECT_EQ(j["degrees_of_freedom"], 3);
    EXPECT_EQ(j["summary"]["stop"], "complete");
    EXPECT_EQ(j["summary"]["rays_ok"], kMeridians);
    EXPECT_EQ(j["ellipsoid"]["closed"], true);
    EXPECT_EQ(j["ellipsoid"]["toward_saddle_fraction"], 1.0);
    ASSERT_EQ(j["points"].size(), static_cast<std::size_t>(kMeridians));
    const ModelEntry& entry = find_model(k.model);
    const TransitProblem problem = make_transit_problem(entry, entry.resolve(k.settings),
                                                        k.equilibrium, 0, k.displacement, k.energy);
    const TransitBoundary library = nonlinear_ellipsoid_boundary(problem, kMeridians);
    const NeckClassifier neck(problem.system(), problem.saddle(), problem.neck());
    const HyperEllipsoid& e = problem.linear_trace().ellipsoid;
    auto transits = [&](const Eigen::VectorXd& direction, double radius) {
      const auto z = problem.energy_section().state(e.center + e.axes * e.semi_axes.asDiagonal() *
                                                                   (radius * direction));
      return z && neck.classify(*z).outcome == NeckOutcome::kTransitRight;
    };
    for (std::size_t i = 0; i < j["points"].size(); ++i) {
      const Json& p = j["points"][i];
      const double radius = p["radius"].get<double>();
      Eigen::VectorXd direction(4);
      for (Eigen::Index c = 0; c < 4; ++c) direction[c] = p["direction"][c].get<double>();
      EXPECT_NEAR(radius, library.points[i].radius, 1e-14) << i;
      EXPECT_LT((direction - library.points[i].direction).norm(), 1e-14) << i;
      EXPECT_TRUE(transits(direction, radius * (1.0 - 1e-8))) << i;
      EXPECT_FALSE(transits(direction, radius * (1.0 + 1e-8))) << i;
    }
  }
}

TEST(cliBoundary, MethodMustBeOneOfTheKnownOnes) {
  expect_exit(boundary_args("newton", "0.5"), kExitUsage,
              {"--method", "bisection, manifold, ellipsoid, linear", "newton"});
  expect_exit(ball_args("boundary", "0.5"), kExitUsage,
              {"--method", "bisection, manifold, ellipsoid, linear"});
}

TEST(cliBoundary, BadOptionValuesAreReported) {
  auto bisection = [](std::vector<std::string> extra) {
    extra.insert(extra.begin(), {"--method", "bisection"});
    return ball_args("boundary", "0.5", extra);
  };
  expect_exit(bisection({"--rays", "2"}), kExitFailure, {"--rays", "2"});
  expect_exit(bisection({"--tol", "0"}), kExitFailure, {"--tol", "0"});
  expect_exit(bisection({"--tol", "-1e-8"}), kExitFailure, {"--tol", "-1e-08"});
  expect_exit(bisection({"--threads", "0"}), kExitFailure, {"--threads", ">= 1"});
  expect_exit(bisection({"--neck-width", "-1"}), kExitFailure, {"--neck-width", "-1"});
  expect_exit(bisection({"--time-limit", "0"}), kExitFailure, {"--time-limit", "> 0"});
  expect_exit(bisection({"--rays", "many"}), kExitUsage, {"--rays"});
  expect_exit(bisection({"--points", "2"}), kExitFailure, {"--points must be >= 3, got 2"});
  // One rule for the tolerance of every method: small against the trace, above round-off.
  for (const char* method : {"bisection", "manifold"}) {
    for (const char* tol : {"10", "1", "0.01", "1e-300"}) {
      expect_exit(ball_args("boundary", "0.5", {"--method", method, "--tol", tol}), kExitFailure,
                  {"--tol " + std::string(tol == std::string("1e-300") ? "1e-300" : tol),
                   "must be in [1e-14, 0.01)"});
    }
  }
  // Counts are capped before anything is allocated.
  expect_exit(bisection({"--rays", "100000000"}), kExitFailure,
              {"--rays 100000000 is above the maximum 1000000"});
  expect_exit(ball_args("boundary", "0.5", {"--method", "manifold", "--points", "2000000000"}),
              kExitFailure, {"--points 2000000000 is above the maximum 1000000"});
  expect_exit(bisection({"--points", "12", "--rays", "16"}), kExitFailure,
              {"--points 12", "--rays 16", "disagree"});
  expect_exit(bisection({"--json", "--csv"}), kExitUsage, {"--json", "--csv"});
  expect_exit(bisection({"--energy-mode", "cubic"}), kExitUsage, {"cubic", "full", "quadratic"});
}

TEST(cliBoundary, ManifoldNeedsDampingAndRejectsTheNeckWidth) {
  expect_exit(boundary_args("manifold", "0"), kExitFailure, {"damped saddle", "Lyapunov"});
  expect_exit(boundary_args("manifold", "0.5", {"--neck-width", "0.5"}), kExitFailure,
              {"--neck-width", "bisection only"});
}

TEST(cliBoundary, OptionsTheMethodDoesNotUseAreRejected) {
  for (const char* option : {"--tol", "--threads", "--time-limit", "--neck-width"}) {
    expect_exit(
        boundary_args("linear", "0.5", {option, "2"}), kExitFailure,
        {option, option == std::string("--neck-width") ? "bisection only"
                                                       : "does not apply to --method linear"});
  }
  expect_exit(boundary_args("linear", "0.5", {"--csv", "--compact"}), kExitFailure,
              {"--compact", "--csv"});
  expect_exit(ball_args("transition", "0.5", {"--csv", "--compact"}), kExitFailure,
              {"--compact", "--csv"});
  expect_exit({"continue", "--model", "ball", "--param", "k1", "--to", "-5", "--compact"},
              kExitFailure, {"--compact", "--json"});
  expect_exit({"lyapunov", "--model", "ball", "--energy-range", "1e-3:2e-3", "--compact"},
              kExitFailure, {"--compact", "--json"});
  // Where they apply they are accepted.
  const ProcessResult csv = run_escape(boundary_args("linear", "0.5", {"--csv"}));
  EXPECT_EQ(csv.exit_code, 0) << csv.err;
  const ProcessResult compact = run_escape(boundary_args("linear", "0.5", {"--compact"}));
  EXPECT_EQ(compact.exit_code, 0) << compact.err;
  EXPECT_EQ(lines(compact.out).size(), 1u);
}

TEST(cliBoundary, NeckMustContainTheSection) {
  // The section is at dx = -0.02: a neck of half width 0.01 does not reach it.
  expect_exit(boundary_args("bisection", "0.5", {"--neck-width", "0.01"}), kExitFailure,
              {"--neck-width", "does not contain the section"});
}

TEST(cliBoundary, HelpDescribesTheOptionsAndTheOutput) {
  const ProcessResult result = run_escape({"boundary", "--help"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.err, "");
  EXPECT_NE(result.out.find("usage: escape boundary"), std::string::npos) << result.out;
  for (const char* word :
       {"--method",           "--model",      "--set",     "--equilibrium", "--energy",
        "--energy-mode",      "--section",    "--rays",    "--tol",         "--threads",
        "--neck-width",       "--time-limit", "--json",    "--csv",         "--compact",
        "relative_hausdorff", "failed_rays",  "Examples:", "worst_case",    "max_distance_linear",
        "--no-worst-case",    "LN_BOBYQA"}) {
    EXPECT_NE(result.out.find(word), std::string::npos) << word;
  }
  EXPECT_NE(result.out.find("--points"), std::string::npos);
  EXPECT_NE(result.out.find("manifold"), std::string::npos);
  EXPECT_NE(run_escape({"--help"}).out.find("boundary"), std::string::npos);
}

TEST(cliBoundary, RunsInProcess) {
  std::ostringstream out, err;
  const int code =
      run(ball_args("boundary", "0.5", {"--method", "linear", "--csv", "--rays", "3"}), out, err);
  EXPECT_EQ(code, kExitSuccess) << err.str();
  EXPECT_EQ(lines(out.str()).size(), 4u);
}

// --- The worst case in N degrees of freedom: the directions on the sphere S^(2N-3).

// escape boundary on an N-DOF model with `extra` (quiet, compact, 2 threads).
Json boundary_n(const std::vector<std::string>& model, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"boundary"};
  args.insert(args.end(), model.begin(), model.end());
  args.insert(args.end(), extra.begin(), extra.end());
  args.insert(args.end(), {"--threads", "2", "--quiet", "--compact"});
  return run_json(args);
}

const std::vector<std::string> kSunJupiterL1 = {
    "--set", "preset=sun-jupiter", "--set", "drag=internal", "--set",   "c_h=1e-3", "--equilibrium",
    "L1",    "--energy",           "1e-4",  "--section",     "dx=-0.01"};

std::vector<std::string> with_model(const std::string& model, std::vector<std::string> rest) {
  rest.insert(rest.begin(), {"--model", model});
  return rest;
}

// The N-DOF worst case's keys, and its values consistent with its points and the printed
// boundary (as expect_worst_case in 2 DOF): each extremum has the boundary points' keys, the
// direction instead of the angle and its search's neighbourhood instead of the bracket.
void expect_worst_case_n(const Json& j, double tolerance) {
  ASSERT_TRUE(j["worst_case"].is_object()) << j["worst_case"];
  const Json& w = j["worst_case"];
  const std::size_t n = j["linear_trace"]["center"].size();
  for (const char* which : {"farthest", "nearest"}) {
    const Json& e = w[which];
    EXPECT_EQ(e["found"], true) << which;
    for (const char* key : {"radius", "distance", "signed", "section_distance", "sampled_distance",
                            "neighbourhood", "evaluations", "candidates"}) {
      EXPECT_TRUE(e[key].is_number()) << which << "." << key;
    }
    EXPECT_FALSE(e.contains("angle")) << which;
    EXPECT_FALSE(e.contains("bracket")) << which;
    EXPECT_EQ(e["direction"].size(), n) << which;
    EXPECT_EQ(e["sampled_direction"].size(), n) << which;
    EXPECT_EQ(e["point"].size(), n) << which;
    EXPECT_EQ(e["state"].size(), n + 2) << which;
    EXPECT_EQ(e["distance"].get<double>(), std::abs(e["signed"].get<double>())) << which;
    EXPECT_EQ(e["signed"].get<double>(), e["radius"].get<double>() - 1.0) << which;
    EXPECT_TRUE(e["stop"].is_string()) << which;
  }
  double sampled_max = 0.0, sampled_min = INFINITY;
  for (const Json& p : j["points"]) {
    const double d = std::abs(p["radius"].get<double>() - 1.0);
    sampled_max = std::max(sampled_max, d);
    sampled_min = std::min(sampled_min, d);
  }
  EXPECT_GE(w["farthest"]["distance"].get<double>(), sampled_max - tolerance);
  EXPECT_LE(w["nearest"]["distance"].get<double>(), sampled_min + tolerance);
  EXPECT_EQ(j["comparison"]["max_distance_linear"], w["farthest"]["distance"]);
  EXPECT_NEAR(j["comparison"]["max_distance_rays"].get<double>(), sampled_max, 1e-12);
  expect_optimizer_counts(j);
  EXPECT_EQ(w["optimizer"]["converged"], true) << w["optimizer"];
  EXPECT_EQ(w["optimizer"]["max_spacing"], 1.0);
}

// The spatial CR3BP at Sun-Jupiter L1 is symmetric in z: its farthest point from the linear
// trace lies in the plane z = p_z = 0 and is the planar problem's, |r - 1| the same to the
// rays' tolerance, by either method's samples.
TEST(cliBoundaryN, TheWorstCaseOfTheSpatialCr3bpIsThePlanarOne) {
  const Json planar =
      boundary_n(with_model("pcr3bp", kSunJupiterL1), {"--method", "bisection", "--tol", "1e-10"});
  ASSERT_EQ(planar["worst_case"]["optimizer"]["converged"], true) << planar["worst_case"];
  const double expected = planar["worst_case"]["farthest"]["distance"].get<double>();
  for (const char* method : {"bisection", "manifold"}) {
    const Json j = boundary_n(with_model("cr3bp", kSunJupiterL1),
                              {"--method", method, "--rays", "64", "--tol", "1e-10"});
    EXPECT_EQ(j["degrees_of_freedom"], 3);
    expect_worst_case_n(j, 1e-10);
    const Json& farthest = j["worst_case"]["farthest"];
    EXPECT_NEAR(farthest["distance"].get<double>(), expected, 2e-10) << method;
    // Between the rays: farther than every printed point.
    EXPECT_GT(farthest["distance"].get<double>(),
              j["comparison"]["max_distance_rays"].get<double>() + 1e-3)
        << method;
    EXPECT_LT(std::abs(farthest["state"][2].get<double>()), 1e-7) << method;  // z
    EXPECT_LT(std::abs(farthest["state"][5].get<double>()), 1e-7) << method;  // p_z
    EXPECT_LE(j["worst_case"]["nearest"]["distance"].get<double>(), 1e-10) << method;
  }
}

// rotating_saddle with a = 0 is exactly quadratic: its boundary is the linear trace, and the
// located worst case is zero to the rays' tolerance.
TEST(cliBoundaryN, TheWorstCaseIsZeroOnTheQuadraticRotatingSaddle) {
  const std::vector<std::string> model = {"--model",   "rotating_saddle", "--set",    "a=0",
                                          "--set",     "c=0.1",           "--energy", "0.01",
                                          "--section", "dx=-0.2"};
  for (const char* method : {"bisection", "manifold"}) {
    const Json j = boundary_n(model, {"--method", method, "--rays", "32", "--tol", "1e-10"});
    expect_worst_case_n(j, 1e-10);
    EXPECT_LE(j["worst_case"]["farthest"]["distance"].get<double>(), 2e-10) << method;
    EXPECT_GT(j["worst_case"]["optimizer"]["filled"].get<int>(), 0) << method;
  }
}

// A 3-DOF plugin model gets its worst case too, and --no-worst-case leaves it out and
// everything else as it was.
TEST(cliBoundaryN, TheWorstCaseOfAPluginAndNoWorstCase) {
  const std::vector<std::string> args = {"--plugin",
                                         ESCAPE_TILTED_SADDLE_3D_PLUGIN,
                                         "boundary",
                                         "--model",
                                         "tilted_saddle_3d",
                                         "--set",
                                         "c=0.1",
                                         "--energy",
                                         "0.05",
                                         "--section",
                                         "dx=-0.2",
                                         "--method",
                                         "bisection",
                                         "--rays",
                                         "32",
                                         "--tol",
                                         "1e-10",
                                         "--threads",
                                         "2",
                                         "--quiet",
                                         "--compact"};
  const Json j = run_json(args);
  expect_worst_case_n(j, 1e-10);
  EXPECT_GT(j["worst_case"]["farthest"]["distance"].get<double>(), 1e-4);
  std::vector<std::string> without = args;
  without.push_back("--no-worst-case");
  const Json k = run_json(without);
  EXPECT_TRUE(k["worst_case"].is_null());
  EXPECT_TRUE(k["comparison"]["max_distance_linear"].is_null());
  EXPECT_EQ(k["comparison"]["max_distance_rays"], j["comparison"]["max_distance_rays"]);
  EXPECT_EQ(k["points"], j["points"]);
  EXPECT_EQ(k["linear_trace"], j["linear_trace"]);
  // The linear trace has no worst case in N DOF either.
  std::vector<std::string> linear(args.begin(), args.begin() + 11);
  linear.insert(linear.end(), {"--method", "linear", "--no-worst-case"});
  expect_exit(linear, kExitFailure, {"--no-worst-case does not apply to --method linear"});
}

}  // namespace
}  // namespace escape::cli
