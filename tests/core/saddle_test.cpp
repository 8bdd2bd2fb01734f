#include "escape/core/saddle.hpp"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Case {
  const char* model;
  std::map<std::string, std::string> settings;
  const char* equilibrium;
};

// The fixed-size form of a general 2-DOF saddle is what analyze_saddle gives on the fixed-size
// system from the same guess, bit for bit: focus, node, conservative and drag saddles.
TEST(Saddle, TheFixedSizeFormIsTheTwoDofAnalysisBitForBit) {
  const std::vector<Case> cases = {
      {"ball", {{"omega", "1"}, {"c_d", "0.5"}}, "saddle"},
      {"ball", {{"c_d", "1e6"}}, "saddle"},
      {"ball", {}, "saddle"},
      {"ship", {{"c_1", "0.5"}, {"c_2", "0.1"}}, "saddle+"},
      {"pcr3bp", {{"preset", "sun-jupiter"}, {"drag", "external"}, {"c_h", "0.05"}}, "L1"},
      {"arch", {{"c_d", "0.5"}}, "S1"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.model);
    const ModelEntry& entry = find_model(c.model);
    const ParameterValues values = entry.resolve(c.settings);
    const std::unique_ptr<TwoDofSystem> system = entry.make_two_dof_system(values);
    const VectorXd guess = find_equilibrium(entry, values, c.equilibrium).guess;
    const TwoDofSaddle direct = analyze_saddle(*system, State(guess));
    const DynamicalSystem& general_system = *system;
    const Saddle general = analyze_saddle(general_system, guess);
    EXPECT_EQ(general.normal_form.options.neck_coordinate, 0);
    const TwoDofSaddle two = two_dof_saddle(general);
    EXPECT_EQ(two.state(), direct.state());
    EXPECT_EQ(two.equilibrium.summary.iterations, direct.equilibrium.summary.iterations);
    EXPECT_EQ(two.linearization.hessian, direct.linearization.hessian);
    EXPECT_EQ(two.linearization.A, direct.linearization.A);
    EXPECT_EQ(two.normal_form.lambda, direct.normal_form.lambda);
    EXPECT_EQ(two.normal_form.omega_p, direct.normal_form.omega_p);
    EXPECT_EQ(two.normal_form.C, direct.normal_form.C);
    EXPECT_EQ(two.normal_form.C_inverse, direct.normal_form.C_inverse);
    EXPECT_EQ(two.normal_form.Delta, direct.normal_form.Delta);
    EXPECT_EQ(two.normal_form.damped.type, direct.normal_form.damped.type);
    EXPECT_EQ(two.normal_form.damped.basis, direct.normal_form.damped.basis);
    EXPECT_EQ(two.normal_form.damped.unstable_left, direct.normal_form.damped.unstable_left);
  }
}

// The options of the normal form are kept, so the fixed-size form is computed with them.
TEST(Saddle, TheFixedSizeFormKeepsTheNormalFormOptions) {
  const ModelEntry& entry = find_model("ball");
  const ParameterValues values = entry.resolve({{"c_d", "0.5"}});
  const std::unique_ptr<DynamicalSystem> system = entry.make_system(values);
  SymplecticNormalFormOptions options;
  options.coupling_tolerance = 1e-3;
  const Saddle saddle = analyze_saddle(*system, VectorXd::Zero(4), {}, options);
  EXPECT_EQ(saddle.normal_form.options.coupling_tolerance, 1e-3);
  NormalFormOptions two_options;
  two_options.coupling_tolerance = 1e-3;
  const TwoDofSaddle direct =
      analyze_saddle(*entry.make_two_dof_system(values), State::Zero(), {}, two_options);
  EXPECT_EQ(two_dof_saddle(saddle).normal_form.coupled, direct.normal_form.coupled);
  EXPECT_EQ(two_dof_saddle(saddle).normal_form.C, direct.normal_form.C);
}

TEST(Saddle, TheFixedSizeFormNeedsTwoDegreesOfFreedom) {
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve({{"preset", "sun-jupiter"}});
  const Saddle saddle =
      analyze_saddle(*entry.make_system(values), find_equilibrium(entry, values, "L1").guess);
  try {
    two_dof_saddle(saddle);
    FAIL() << "a 3-DOF saddle was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 degrees of freedom"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace escape
