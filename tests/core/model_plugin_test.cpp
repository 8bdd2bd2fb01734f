#include "escape/core/model_plugin.hpp"

#include <gtest/gtest.h>

#include <string>

#include "escape/core/equilibrium.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/normal_form.hpp"

namespace escape {
namespace {

PluginError refusal(const std::string& path) {
  try {
    load_model_plugin(path);
  } catch (const PluginError& e) {
    return e;
  }
  ADD_FAILURE() << "expected " << path << " to be refused";
  return PluginError(PluginFailure::kBadModel, "");
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << text;
}

TEST(ModelPlugin, TheExampleModelJoinsTheCatalogueAndRuns) {
  const LoadedPlugin plugin = load_model_plugin(ESCAPE_QUARTIC_PLUGIN);
  EXPECT_EQ(plugin.models, (std::vector<std::string>{"quartic_saddle"}));
  const ModelEntry& entry = find_model("quartic_saddle");
  expect_contains(entry.origin, "quartic_saddle");
  EXPECT_EQ(entry.coordinate_names, (std::vector<std::string>{"x", "y", "px", "py"}));

  // The saddle: lambda = sqrt(alpha), omega_p = omega; the wells at x = +-sqrt(alpha/beta).
  const ParameterValues values = entry.resolve({{"alpha", "2"}, {"omega", "1.25"}});
  const auto system = entry.make_system(values);
  EXPECT_TRUE(system->is_conservative());
  const Equilibrium saddle =
      solve_equilibrium(*system, find_equilibrium(entry, values, "saddle").guess);
  const SaddleNormalForm nf = compute_normal_form(linearize(*system, saddle.state));
  EXPECT_NEAR(nf.lambda, std::sqrt(2.0), 1e-13);
  EXPECT_NEAR(nf.omega_p, 1.25, 1e-13);
  const Equilibrium well = solve_equilibrium(*system, find_equilibrium(entry, values, "W-").guess);
  EXPECT_NEAR(well.state[0], -std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(entry.make_system(entry.resolve({{"c", "0.1"}}))->is_conservative());

  // Loading the same file again adds nothing and is no error.
  const LoadedPlugin again = load_model_plugin(ESCAPE_QUARTIC_PLUGIN);
  EXPECT_TRUE(again.already_loaded);
}

TEST(ModelPlugin, RefusalsNameTheFileAndTheReason) {
  const PluginError missing = refusal("/no/such/plugin.so");
  EXPECT_EQ(missing.failure(), PluginFailure::kNotFound);
  expect_contains(missing.what(), "plugin '/no/such/plugin.so': no such file");

  const PluginError not_library = refusal(ESCAPE_NOT_A_LIBRARY);
  EXPECT_EQ(not_library.failure(), PluginFailure::kNotLoadable);
  expect_contains(not_library.what(), std::string("plugin '") + ESCAPE_NOT_A_LIBRARY + "'");
  expect_contains(not_library.what(), "not a shared library that can be loaded");

  const PluginError not_model = refusal(ESCAPE_NOT_A_MODEL_PLUGIN);
  EXPECT_EQ(not_model.failure(), PluginFailure::kNotAModelLibrary);
  expect_contains(not_model.what(), "not an escape model library");
  expect_contains(not_model.what(), ESCAPE_NOT_A_MODEL_PLUGIN);

  const PluginError wrong_api = refusal(ESCAPE_WRONG_API_PLUGIN);
  EXPECT_EQ(wrong_api.failure(), PluginFailure::kVersionMismatch);
  expect_contains(wrong_api.what(), "model-plugin API version 999, this escape speaks version 1");

  const std::size_t models = model_registry().size();
  const PluginError duplicate = refusal(ESCAPE_DUPLICATE_PLUGIN);
  EXPECT_EQ(duplicate.failure(), PluginFailure::kDuplicateModel);
  expect_contains(duplicate.what(), "model 'ball'");
  expect_contains(duplicate.what(), "already defined (built-in)");
  EXPECT_EQ(model_registry().size(), models) << "a refused plugin adds nothing";
  EXPECT_EQ(find_model("ball").origin, "built-in");
}

}  // namespace
}  // namespace escape
