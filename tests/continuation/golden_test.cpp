// Regression against golden data: the special points and a subsample of the branch of the
// cubic and circle runs, in the library's own CSV formats, generated once by this code and
// checked in under tests/continuation/golden/. Numbers must agree to 1e-9 (relative to
// max(1, |value|)), text and integers exactly.
//
// To regenerate after an intended change of the algorithm, run
//   ESCAPE_UPDATE_GOLDEN=1 build/release/tests/continuation/continuation_tests
//       --gtest_filter='continuationGolden.*'
// (one command line)
// and review the diff of tests/continuation/golden/ before committing it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "escape/continuation/branch_csv.hpp"
#include "escape/continuation/continuation.hpp"
#include "escape/continuation/equilibrium_family.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

constexpr double kGoldenTolerance = 1e-9;
constexpr std::size_t kSubsample = 10;  // every 10th point of the branch, and the last

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream fields(line);
    while (std::getline(fields, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

bool as_number(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

Branch subsample(const Branch& branch) {
  Branch out = branch;
  out.points.clear();
  for (std::size_t i = 0; i < branch.points.size(); ++i) {
    if (i % kSubsample == 0 || i + 1 == branch.points.size())
      out.points.push_back(branch.points[i]);
  }
  return out;
}

void check_against_golden(const std::string& name, const std::string& computed) {
  const std::filesystem::path path =
      std::filesystem::path(ESCAPE_CONTINUATION_GOLDEN_DIR) / (name + ".csv");
  const char* update = std::getenv("ESCAPE_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream(path) << computed;
    std::cout << "regenerated " << path << "\n";
    return;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << "missing golden file " << path << " (regenerate with ESCAPE_UPDATE_GOLDEN=1)";
  std::stringstream stored;
  stored << in.rdbuf();
  const auto expected = parse_csv(stored.str());
  const auto actual = parse_csv(computed);
  ASSERT_EQ(actual.size(), expected.size()) << name << ": number of rows";
  ASSERT_FALSE(expected.empty());
  ASSERT_EQ(actual[0], expected[0]) << name << ": header";
  double worst = 0.0;
  for (std::size_t r = 1; r < expected.size(); ++r) {
    ASSERT_EQ(actual[r].size(), expected[r].size()) << name << " row " << r;
    for (std::size_t c = 0; c < expected[r].size(); ++c) {
      double a = 0.0, e = 0.0;
      if (as_number(actual[r][c], &a) && as_number(expected[r][c], &e)) {
        const double error = std::abs(a - e) / std::max(1.0, std::abs(e));
        worst = std::max(worst, error);
        EXPECT_LE(error, kGoldenTolerance)
            << name << " row " << r << ", column " << expected[0][c] << ": " << actual[r][c]
            << " vs golden " << expected[r][c];
      } else {
        EXPECT_EQ(actual[r][c], expected[r][c])
            << name << " row " << r << ", column " << expected[0][c];
      }
    }
  }
  std::cout << name << ": " << expected.size() - 1 << " rows, largest relative difference " << worst
            << "\n";
}

void check_branch(const std::string& name, const Branch& branch) {
  std::ostringstream special, points;
  write_special_points_csv(branch, special);
  write_branch_csv(subsample(branch), points);
  check_against_golden(name + "_special_points", special.str());
  check_against_golden(name + "_branch", points.str());
}

TEST(continuationGolden, Cubic) {
  ContinuationOptions options;
  options.target_parameter = 3.0;
  const Branch branch =
      continue_branch(testing::cubic_problem(), Eigen::VectorXd::Constant(1, -1.5), -1.0, options);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kTargetReached);
  check_branch("cubic", branch);
}

TEST(continuationGolden, Circle) {
  const Branch branch =
      continue_branch(testing::circle_problem(), Eigen::VectorXd::Constant(1, 1.0), 0.0);
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kClosedLoop);
  check_branch("circle", branch);
}

// ---------------------------------------------------------------------------------------
// Sun-Jupiter L1 and L2 under external drag, continued in c_h from the undamped collinear
// points with the corrector tolerance 1e-12 (max |F|): the whole branch (states, lambda,
// omega_p, b1, b2, b3 of the effective quadratic Hamiltonian) against golden data, and the
// shifted points quoted in docs/models/pcr3bp.md, solved directly at the quoted c_h from
// the branch, to 1e-9.

struct QuotedPoint {
  double c_h, x, y;
};

EquilibriumBranch pcr3bp_drag_branch(int which, double target, int max_steps) {
  const SystemAtParameter system_at = [](double c_h) {
    Pcr3bpParameters p;
    p.mu = kSunJupiterMu;
    p.drag = Pcr3bpDrag::kExternal;
    p.c_h = c_h;
    return make_system(Pcr3bp(p));
  };
  EquilibriumContinuationOptions options;
  options.parameter_name = "c_h";
  options.continuation.corrector.residual_tolerance = 1e-12;
  options.continuation.max_steps = max_steps;
  options.continuation.parameter_min = 0.0;
  options.continuation.max_step = 0.01;  // a point at least every 0.01 in c_h
  EquilibriumBranch family =
      continue_equilibrium(system_at, Eigen::VectorXd(Pcr3bp::lagrange_point(kSunJupiterMu, which)),
                           0.0, target, options);
  add_point_quantities(family, {"b1", "b2", "b3"}, [](const Eigen::VectorXd& z, double) {
    const auto b = Pcr3bp::quadratic_coefficients(kSunJupiterMu, z[0], z[1]);
    return std::optional<std::vector<double>>(std::vector<double>{b.b1, b.b2, b.b3});
  });
  return family;
}

// The equilibrium at c_h, solved by Ceres from the branch interpolated linearly between the
// first two points that bracket c_h.
Eigen::VectorXd solve_at(const EquilibriumBranch& family, double c_h) {
  const auto& points = family.branch.points;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double s0 = points[i - 1].parameter, s1 = points[i].parameter;
    if ((s0 - c_h) * (s1 - c_h) <= 0.0) {
      const double t = s1 == s0 ? 0.0 : (c_h - s0) / (s1 - s0);
      const Eigen::VectorXd guess = (1 - t) * family.state(i - 1) + t * family.state(i);
      Pcr3bpParameters p;
      p.mu = kSunJupiterMu;
      p.drag = Pcr3bpDrag::kExternal;
      p.c_h = c_h;
      const Equilibrium eq = solve_equilibrium(*make_system(Pcr3bp(p)), guess);
      EXPECT_TRUE(eq.summary.converged) << eq.summary.BriefReport();
      return eq.state;
    }
  }
  ADD_FAILURE() << "c_h = " << c_h << " is not on the branch";
  return Eigen::VectorXd::Zero(4);
}

void check_pcr3bp_branch(const std::string& name, const EquilibriumBranch& family,
                         const std::vector<QuotedPoint>& quoted) {
  for (std::size_t i = 0; i < family.branch.points.size(); ++i) {
    EXPECT_LE(family.branch.points[i].residual, 1e-12) << name << " point " << i;
  }
  for (const QuotedPoint& q : quoted) {
    const Eigen::VectorXd z = solve_at(family, q.c_h);
    EXPECT_NEAR(z[0], q.x, 1e-9) << name << " at c_h = " << q.c_h;
    EXPECT_NEAR(z[1], q.y, 1e-9) << name << " at c_h = " << q.c_h;
    EXPECT_NEAR(z[2], -z[1], 1e-12);
    EXPECT_NEAR(z[3], z[0], 1e-12);
  }
  std::ostringstream special, points;
  write_special_points_csv(family.branch, special);
  write_branch_csv(family, points);
  check_against_golden(name + "_special_points", special.str());
  check_against_golden(name + "_branch", points.str());
  std::cout << name << ": " << family.branch.summary.BriefReport() << "\n";
}

TEST(continuationGolden, Pcr3bpL1ExternalDrag) {
  const EquilibriumBranch l1 = pcr3bp_drag_branch(1, 0.2, 1000);
  ASSERT_EQ(l1.branch.summary.stop_reason, ContinuationStopReason::kTargetReached)
      << l1.branch.summary.BriefReport();
  EXPECT_EQ(l1.branch.points.back().parameter, 0.2);
  // L1 stays an index-1 saddle (saddle x focus) all the way: no special point.
  EXPECT_TRUE(l1.branch.special_points.empty());
  for (const auto& rates : l1.saddle) EXPECT_TRUE(rates.has_value());
  check_pcr3bp_branch("pcr3bp_l1", l1,
                      {{0.01, 0.9324246219, -0.0027059050},
                       {0.05, 0.9337644829, -0.0135718046},
                       {0.1, 0.9382706860, -0.0274203799},
                       {0.2, 0.9655177422, -0.0571569683}});
}

// L2 cannot reach c_h = 0.2: at c_h = 0.17561 it meets, in a saddle-node (fold), the
// equilibrium that starts at L5 for c_h = 0. The branch turns back there and runs down to
// c_h = 0 at L5 (index-2 saddle after the fold, a sink after a Hopf-type crossing), where it
// stops on the bound c_h >= 0.
TEST(continuationGolden, Pcr3bpL2ExternalDragThroughItsFold) {
  const EquilibriumBranch l2 = pcr3bp_drag_branch(2, 0.2, 1000);
  const Branch& branch = l2.branch;
  ASSERT_EQ(branch.summary.stop_reason, ContinuationStopReason::kParameterLeftBounds)
      << branch.summary.BriefReport();
  EXPECT_EQ(branch.points.back().parameter, 0.0);
  EXPECT_LT((l2.state(branch.points.size() - 1) -
             Eigen::VectorXd(Pcr3bp::lagrange_point(kSunJupiterMu, 5)))
                .cwiseAbs()
                .maxCoeff(),
            1e-10);
  const auto fold =
      std::find_if(branch.special_points.begin(), branch.special_points.end(),
                   [](const SpecialPoint& p) { return p.type == SpecialPointType::kFold; });
  ASSERT_NE(fold, branch.special_points.end());
  EXPECT_TRUE(fold->located);
  EXPECT_NEAR(fold->parameter, 0.175608, 1e-6);
  EXPECT_NEAR(fold->state[0], 1.013823, 1e-6);
  EXPECT_NEAR(fold->state[1], -0.070147, 1e-6);
  // Every point before the fold is an index-1 saddle with its rates; none after it.
  for (std::size_t i = 0; i < branch.points.size(); ++i) {
    EXPECT_EQ(l2.saddle[i].has_value(), int(i) < fold->step) << "point " << i;
  }
  check_pcr3bp_branch("pcr3bp_l2", l2,
                      {{0.01, 1.0687074035, -0.0040742035},
                       {0.05, 1.0658212363, -0.0202717630},
                       {0.1, 1.0563225088, -0.0399247492}});
}

}  // namespace
}  // namespace escape
