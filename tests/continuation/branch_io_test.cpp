#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "escape/continuation/branch_csv.hpp"
#include "escape/continuation/branch_json.hpp"
#include "escape/continuation/continuation.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

Branch cubic() {
  ContinuationOptions options;
  options.target_parameter = 3.0;
  return continue_branch(testing::cubic_problem(), Eigen::VectorXd::Constant(1, -1.5), -1.0,
                         options);
}

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(continuationBranchJson, PointsSpecialPointsAndSummaryUnderTheirNames) {
  const Branch branch = cubic();
  const nlohmann::ordered_json json = branch_to_json(branch);
  EXPECT_EQ(json["parameter_name"], "p");
  EXPECT_EQ(json["state_names"], nlohmann::ordered_json::array({"u"}));
  EXPECT_EQ(json["summary"]["stop_reason"], "target reached");
  EXPECT_EQ(json["summary"]["steps"], branch.summary.steps);
  EXPECT_EQ(json["summary"]["newton_iterations"], branch.summary.newton_iterations);
  EXPECT_EQ(json["summary"]["rejected_steps"], branch.summary.rejected_steps);
  EXPECT_TRUE(json["summary"].contains("wall_time_seconds"));
  ASSERT_EQ(json["points"].size(), branch.points.size());
  const auto& last = json["points"].back();
  EXPECT_EQ(last["p"], 3.0);
  EXPECT_EQ(last["state"].size(), 1u);
  EXPECT_LE(last["residual"].get<double>(), 1e-12);
  EXPECT_EQ(last["tangent"].size(), 2u);
  EXPECT_FALSE(last.contains("stable"));  // no stability callback
  ASSERT_EQ(json["special_points"].size(), 2u);
  EXPECT_EQ(json["special_points"][0]["type"], "fold");
  EXPECT_NEAR(json["special_points"][0]["p"].get<double>(), branch.special_points[0].parameter,
              0.0);
  EXPECT_EQ(json["special_points"][0]["state"].size(), 1u);

  // Round trip through text: doubles come back exactly.
  std::ostringstream text;
  write_branch_json(branch, text);
  const auto parsed = nlohmann::json::parse(text.str());
  EXPECT_EQ(parsed["special_points"][1]["p"].get<double>(), branch.special_points[1].parameter);
}

TEST(continuationBranchJson, StabilityAndSaddleFields) {
  ContinuationProblem problem = testing::circle_problem();
  problem.stability = [](const Eigen::VectorXd& x, double) {
    return Eigen::VectorXcd::Constant(1, std::complex<double>(x(0), 0.0));
  };
  const Branch branch = continue_branch(problem, Eigen::VectorXd::Constant(1, 1.0), 0.0);
  EquilibriumBranch family;  // the writer only needs points and saddle entries to agree
  family.branch = branch;
  family.saddle.assign(branch.points.size(), std::nullopt);
  family.saddle[0] = SaddleRates{2.0, {3.0}};
  const auto json = branch_to_json(family);
  EXPECT_EQ(json["points"][0]["unstable_count"], 1);
  EXPECT_EQ(json["points"][0]["stable"], false);
  EXPECT_EQ(json["points"][0]["eigenvalues"][0], nlohmann::ordered_json::array({1.0, 0.0}));
  EXPECT_EQ(json["points"][0]["saddle"]["lambda"], 2.0);
  EXPECT_EQ(json["points"][0]["saddle"]["omega_p"], 3.0);
  EXPECT_FALSE(json["points"][0]["saddle"].contains("omegas"));  // omega_p is the only one
  EXPECT_TRUE(json["points"][1]["saddle"].is_null());
  // x crosses zero at the two folds: the eigenvalue x changes sign there too.
  int changes = 0;
  for (const auto& p : json["special_points"]) {
    if (p["type"] == "branch/saddle-node") {
      ++changes;
      EXPECT_TRUE(p.contains("unstable_before"));
    }
  }
  EXPECT_EQ(changes, 2);
  family.saddle.pop_back();
  EXPECT_THROW(branch_to_json(family), std::invalid_argument);
}

TEST(continuationBranchCsv, HeadersAndRows) {
  const Branch branch = cubic();
  std::ostringstream points, special;
  write_branch_csv(branch, points);
  write_special_points_csv(branch, special);
  EXPECT_EQ(first_line(points.str()), "index,p,u,residual,newton_iterations,step_size,t_p,t_u");
  EXPECT_EQ(lines(points.str()), branch.points.size() + 1);
  EXPECT_EQ(first_line(special.str()),
            "type,step,p,u,located,arclength_bracket,unstable_before,unstable_after");
  EXPECT_EQ(lines(special.str()), 3u);
  EXPECT_EQ(special.str().find("fold,"), first_line(special.str()).size() + 1);

  const auto path = std::filesystem::temp_directory_path() / "escape_continuation_points.csv";
  write_branch_csv(branch, path);
  std::ifstream in(path);
  std::stringstream read;
  read << in.rdbuf();
  EXPECT_EQ(read.str(), points.str());
  std::filesystem::remove(path);
  EXPECT_THROW(write_branch_csv(branch, std::filesystem::path("/nonexistent/dir/x.csv")),
               std::runtime_error);
}

TEST(continuationBranchCsv, EquilibriumColumns) {
  ContinuationProblem problem = testing::circle_problem();
  problem.stability = [](const Eigen::VectorXd& x, double) {
    return Eigen::VectorXcd::Constant(1, std::complex<double>(x(0), 0.5));
  };
  EquilibriumBranch family;
  family.branch = continue_branch(problem, Eigen::VectorXd::Constant(1, 1.0), 0.0);
  family.saddle.assign(family.branch.points.size(), std::nullopt);
  family.saddle[0] = SaddleRates{2.0, {3.0}};
  std::ostringstream out;
  write_branch_csv(family, out);
  EXPECT_EQ(first_line(out.str()),
            "index,s,x0,residual,newton_iterations,step_size,t_s,t_x0,unstable_count,eig0_re,"
            "eig0_im,is_saddle,lambda,omega_p");
  const std::string text = out.str();
  const std::string row0 =
      text.substr(text.find('\n') + 1, text.find('\n', text.find('\n') + 1) - text.find('\n') - 1);
  EXPECT_EQ(row0.substr(row0.size() - 6), ",1,2,3");
}

// A branch of N = 3 degrees of freedom: the centre frequencies after omega_p get their own
// CSV columns (omega_3) and a JSON list (omegas, all of them); a saddle with another number of
// them is refused. Two points by hand: a saddle, then none.
TEST(continuationBranchCsv, CentreFrequenciesOfThreeDegreesOfFreedom) {
  EquilibriumBranch family;
  family.branch.parameter_name = "s";
  family.branch.state_names = {"x", "y", "z", "px", "py", "pz"};
  for (double s : {0.0, 1.0}) {
    BranchPoint point;
    point.parameter = s;
    point.state = Eigen::VectorXd::Constant(6, s);
    point.tangent = Eigen::VectorXd::Unit(7, 6);
    family.branch.points.push_back(point);
  }
  family.saddle = {SaddleRates{2.0, {3.0, 5.0}}, std::nullopt};
  EXPECT_EQ(family.degrees_of_freedom(), 3);
  std::ostringstream out;
  write_branch_csv(family, out);
  const std::string text = out.str();
  EXPECT_EQ(first_line(text).substr(first_line(text).size() - 33),
            ",is_saddle,lambda,omega_p,omega_3")
      << first_line(text);
  const std::string rows = text.substr(text.find('\n') + 1);
  const std::string row0 = rows.substr(0, rows.find('\n'));
  const std::string row1 = rows.substr(rows.find('\n') + 1);
  EXPECT_EQ(row0.substr(row0.size() - 8), ",1,2,3,5") << row0;
  EXPECT_EQ(row1.substr(row1.size() - 6), ",0,,,\n") << row1;
  const nlohmann::ordered_json json = branch_to_json(family);
  EXPECT_EQ(json["points"][0]["saddle"]["lambda"], 2.0);
  EXPECT_EQ(json["points"][0]["saddle"]["omega_p"], 3.0);
  EXPECT_EQ(json["points"][0]["saddle"]["omegas"], nlohmann::ordered_json::array({3.0, 5.0}));
  EXPECT_TRUE(json["points"][1]["saddle"].is_null());

  family.saddle[1] = SaddleRates{2.0, {3.0}};
  std::ostringstream bad;
  for (const auto& write : {std::function<void()>([&] { write_branch_csv(family, bad); }),
                            std::function<void()>([&] { branch_to_json(family); })}) {
    try {
      write();
      ADD_FAILURE() << "a saddle with one centre frequency in 3 DOF was written";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(
                    "a saddle with 1 centre frequencies on a branch of 3 degrees of freedom (2 "
                    "expected)"),
                std::string::npos)
          << e.what();
    }
  }
}

// Named per-point quantities: extra CSV columns and JSON keys, empty / null where absent,
// and the input checks of add_point_quantities.
TEST(continuationBranchCsv, PointQuantities) {
  EquilibriumBranch family;
  family.branch =
      continue_branch(testing::circle_problem(), Eigen::VectorXd::Constant(1, 1.0), 0.0);
  family.saddle.assign(family.branch.points.size(), std::nullopt);
  const std::size_t n = family.branch.points.size();
  // x0^2 and x0 + s where x0 > 0, nothing elsewhere.
  add_point_quantities(family, {"square", "sum"}, [](const Eigen::VectorXd& z, double s) {
    return z[0] > 0 ? std::optional<std::vector<double>>(std::vector<double>{z[0] * z[0], z[0] + s})
                    : std::nullopt;
  });
  ASSERT_EQ(family.quantities.size(), 2u);
  ASSERT_EQ(family.quantities[0].values.size(), n);
  EXPECT_EQ(family.quantities[0].name, "square");
  EXPECT_EQ(*family.quantities[0].values[0], 1.0);  // the start x0 = 1, s = 0
  EXPECT_EQ(*family.quantities[1].values[0], 1.0);
  std::ostringstream out;
  write_branch_csv(family, out);
  EXPECT_EQ(first_line(out.str()).substr(first_line(out.str()).size() - 35),
            "is_saddle,lambda,omega_p,square,sum");
  const nlohmann::ordered_json json = branch_to_json(family);
  EXPECT_EQ(json["points"][0]["square"], 1.0);
  bool some_null = false;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(json["points"][i]["sum"].is_null(), !family.quantities[1].values[i].has_value());
    some_null = some_null || json["points"][i]["sum"].is_null();
  }
  EXPECT_TRUE(some_null);  // the circle has x0 < 0 on its far side

  auto f = [](const Eigen::VectorXd&, double) {
    return std::optional<std::vector<double>>(std::vector<double>{1.0});
  };
  EXPECT_THROW(add_point_quantities(family, {"square"}, f), std::invalid_argument);  // taken
  EXPECT_THROW(add_point_quantities(family, {"s"}, f), std::invalid_argument);       // parameter
  EXPECT_THROW(add_point_quantities(family, {}, f), std::invalid_argument);
  EXPECT_THROW(add_point_quantities(family, {"a", "b"}, f), std::invalid_argument);  // 1 value
  EXPECT_THROW(add_point_quantities(family, {"a"}, {}), std::invalid_argument);
  family.quantities[0].values.pop_back();
  std::ostringstream bad;
  EXPECT_THROW(write_branch_csv(family, bad), std::invalid_argument);
  EXPECT_THROW(branch_to_json(family), std::invalid_argument);
}

}  // namespace
}  // namespace escape
