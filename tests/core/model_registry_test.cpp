#include "escape/core/model_registry.hpp"

#include <gtest/gtest.h>

#include "escape/core/equilibrium.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/arch.hpp"
#include "escape/core/register_model.hpp"

namespace escape {
namespace {

TEST(ModelRegistry, FindsTheBallAndBuildsItsSystem) {
  const ModelEntry& ball = find_model("ball");
  EXPECT_EQ(ball.coordinate_names, (std::vector<std::string>{"x", "y", "px", "py"}));
  const auto values = resolve_parameters(ball.name, ball.parameters, {{"omega", "1"}});
  const auto system = ball.make_two_dof_system(values);
  const NamedEquilibrium saddle = find_equilibrium(ball, values, "saddle");
  const TwoDofEquilibrium eq = solve_equilibrium(*system, State(saddle.guess));
  EXPECT_LT(eq.state.norm(), 1e-14);
}

TEST(ModelRegistry, UnknownNamesListTheValidOnes) {
  try {
    find_model("bal");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ball"), std::string::npos) << e.what();
  }
  const ModelEntry& ball = find_model("ball");
  const auto values =
      resolve_parameters(ball.name, ball.parameters, std::map<std::string, std::string>{});
  try {
    find_equilibrium(ball, values, "L1");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("saddle"), std::string::npos) << e.what();
  }
}

TEST(ModelRegistry, InvalidParametersAreRejectedWhenBuilding) {
  const ModelEntry& ball = find_model("ball");
  EXPECT_THROW(resolve_parameters(ball.name, ball.parameters, {{"I", "0"}}), std::invalid_argument);
  ParameterValues values = ball.resolve();
  std::vector<std::pair<std::string, ParameterValue>> entries = values.entries();
  for (auto& [name, value] : entries) {
    if (name == "I") value = 0.0;
  }
  EXPECT_THROW(ball.make_two_dof_system(ParameterValues(entries)), std::invalid_argument);
}

// A model compiled into the program, registered from user code.
struct TestWell {
  struct Parameters {
    double k = 2.0;
  };
  static constexpr int degrees_of_freedom = 2;
  Parameters parameters;
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    return 0.5 * p.dot(p) + 0.5 * parameters.k * (q[1] * q[1] - q[0] * q[0]);
  }
  static ModelDescription<TestWell> describe() {
    ModelDescription<TestWell> d("test_well", "a quadratic saddle");
    d.coordinates = {"u", "v", "pu", "pv"};
    d.parameters.real("k", &Parameters::k, "1", "curvature").greater_than(0.0);
    d.equilibrium("origin", "the saddle", State::Zero());
    return d;
  }
};

TEST(ModelRegistry, UserCodeRegistersAModelOnceAndOnlyOnce) {
  register_model<TestWell>();
  const ModelEntry& well = find_model("test_well");
  EXPECT_EQ(well.origin(), "built-in");
  EXPECT_EQ(well.degrees_of_freedom, 2);
  EXPECT_TRUE(well.make_two_dof_system(well.resolve())->is_conservative());
  EXPECT_THROW(well.resolve({{"k", "-1"}}), std::invalid_argument);
  try {
    register_model<TestWell>();
    FAIL() << "a second model named test_well was accepted";
  } catch (const DuplicateModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'test_well'"), std::string::npos) << e.what();
  }
  ModelEntry malformed = make_model_entry<TestWell>();
  malformed.name = "malformed";
  malformed.coordinate_names.pop_back();
  EXPECT_THROW(register_model(malformed), std::invalid_argument);
}

// Each of the names the command line reads (--section x=.., --at x=..,y=.., --set k=..,
// --equilibrium ..) must name one thing.
void expect_refused(const ModelEntry& entry, const std::string& part) {
  try {
    register_model(entry);
    FAIL() << "accepted: " << part;
  } catch (const DuplicateModelError& e) {
    FAIL() << e.what();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(ModelRegistry, NamesThatWouldBeAmbiguousAreRefused) {
  const std::size_t models = model_registry().size();
  ModelEntry base = make_model_entry<TestWell>();
  base.name = "test_well_names";
  ModelEntry e = base;
  e.coordinate_names = {"x", "x", "px", "px"};
  expect_refused(e, "model 'test_well_names' has two coordinates named 'x'");
  e.coordinate_names = {"x", "dx", "px", "py"};
  expect_refused(e, "coordinate name 'dx' reads as the displacement of coordinate 'x'");
  e.coordinate_names = {"x", "y=1", "px", "py"};
  expect_refused(e, "coordinate name 'y=1' contains '='");
  e.coordinate_names = {"x", "", "px", "py"};
  expect_refused(e, "coordinate name '' is empty");
  e = base;
  e.parameters.push_back(e.parameters.front());
  expect_refused(e, "model 'test_well_names' has two parameters named 'k'");
  e = base;
  e.parameters.front().name = "k,l";
  expect_refused(e, "parameter name 'k,l' contains ','");
  EXPECT_EQ(model_registry().size(), models);
}

// Two equilibria of one name: refused when the entry is made, and when looked up in an entry
// made by hand.
struct TwoOrigins : TestWell {
  static ModelDescription<TwoOrigins> describe() {
    ModelDescription<TwoOrigins> d("two_origins", "a saddle listed twice");
    d.coordinates = {"u", "v", "pu", "pv"};
    d.parameters.real("k", &Parameters::k, "1", "curvature").greater_than(0.0);
    d.equilibrium("origin", "the saddle", State::Zero());
    d.equilibrium("origin", "the saddle again", State::Zero());
    return d;
  }
};

TEST(ModelRegistry, EquilibriumNamesAreUnique) {
  try {
    make_model_entry<TwoOrigins>();
    FAIL() << "two equilibria named 'origin' were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("model 'two_origins' has two equilibria named 'origin'"),
              std::string::npos)
        << e.what();
  }
  ModelEntry entry = make_model_entry<TestWell>();
  entry.equilibria = [](const ParameterValues&) {
    return std::vector<NamedEquilibrium>{{"origin", "one", State::Zero(), true, {}},
                                         {"origin", "two", State::Zero(), true, {}}};
  };
  try {
    find_equilibrium(entry, entry.resolve(), "origin");
    FAIL() << "an ambiguous equilibrium name was looked up";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has two equilibria named 'origin'"), std::string::npos)
        << e.what();
  }
}

TEST(ModelRegistry, KnownEquilibriaThatDoNotExistSayWhy) {
  const ModelEntry& arch = find_model("arch");
  const auto low = arch.resolve({{"N_T", "100"}});
  const auto equilibria = arch.equilibria(low);
  ASSERT_EQ(equilibria.size(), 5u) << "every named equilibrium is listed";
  try {
    find_equilibrium(arch, low, "S1");
    FAIL() << "S1 exists at N_T = 100?";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("equilibrium 'S1' of model 'arch' does not exist for these parameters"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("N_T = 100 N"), std::string::npos) << message;
    EXPECT_EQ(message.find("unknown"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(find_equilibrium(arch, low, "W1"));
}

}  // namespace
}  // namespace escape
