#include "escape/core/model_plugin.hpp"

#include <elf.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "escape/core/equilibrium.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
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
  expect_contains(entry.origin(), "quartic_saddle");
  EXPECT_EQ(entry.coordinate_names, (std::vector<std::string>{"x", "y", "px", "py"}));

  // The saddle: lambda = sqrt(alpha), omega_p = omega; the wells at x = +-sqrt(alpha/beta).
  const ParameterValues values = entry.resolve({{"alpha", "2"}, {"omega", "1.25"}});
  const auto system = entry.make_two_dof_system(values);
  EXPECT_TRUE(system->is_conservative());
  const TwoDofEquilibrium saddle =
      solve_equilibrium(*system, State(find_equilibrium(entry, values, "saddle").guess));
  const SaddleNormalForm nf = compute_normal_form(linearize(*system, saddle.state));
  EXPECT_NEAR(nf.lambda, std::sqrt(2.0), 1e-13);
  EXPECT_NEAR(nf.omega_p, 1.25, 1e-13);
  const TwoDofEquilibrium well =
      solve_equilibrium(*system, State(find_equilibrium(entry, values, "W-").guess));
  EXPECT_NEAR(well.state[0], -std::sqrt(2.0), 1e-12);
  EXPECT_FALSE(entry.make_two_dof_system(entry.resolve({{"c", "0.1"}}))->is_conservative());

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
  expect_contains(wrong_api.what(), "model-plugin API version 999, this escape speaks version " +
                                        std::to_string(kModelPluginApiVersion));

  const std::size_t models = model_registry().size();
  const PluginError duplicate = refusal(ESCAPE_DUPLICATE_PLUGIN);
  EXPECT_EQ(duplicate.failure(), PluginFailure::kDuplicateModel);
  expect_contains(duplicate.what(), "model 'ball'");
  expect_contains(duplicate.what(), "already defined (built-in)");
  EXPECT_EQ(model_registry().size(), models) << "a refused plugin adds nothing";
  EXPECT_EQ(find_model("ball").origin(), "built-in");
}

// The first `bytes` bytes of `path` in a file of the test's temporary directory.
std::string truncated_copy(const std::string& path, std::uintmax_t bytes) {
  const std::filesystem::path out =
      std::filesystem::path(::testing::TempDir()) / ("truncated_" + std::to_string(bytes) + ".so");
  std::ifstream in(path, std::ios::binary);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  content.resize(std::min<std::size_t>(content.size(), bytes));
  std::ofstream(out, std::ios::binary | std::ios::trunc) << content;
  return out.string();
}

// dlopen maps a truncated library's segments past the end of the file: the first access is a
// SIGBUS. The loader checks the headers against the file's size first.
TEST(ModelPlugin, TruncatedFilesAreRefusedNotLoaded) {
  const std::uintmax_t size = std::filesystem::file_size(ESCAPE_QUARTIC_PLUGIN);
  for (const std::uintmax_t bytes : {std::uintmax_t{0}, std::uintmax_t{10}, std::uintmax_t{100},
                                     std::uintmax_t{3000}, size / 2, size - 1}) {
    SCOPED_TRACE(bytes);
    const std::string path = truncated_copy(ESCAPE_QUARTIC_PLUGIN, bytes);
    const PluginError e = refusal(path);
    EXPECT_EQ(e.failure(), PluginFailure::kNotLoadable);
    expect_contains(e.what(), "plugin '" + path + "': not a shared library that can be loaded: ");
    expect_contains(e.what(), bytes < 4 ? "not an ELF file" : "truncated");
    std::filesystem::remove(path);
  }
  const std::string cut_path = truncated_copy(ESCAPE_QUARTIC_PLUGIN, 3000);
  const PluginError cut = refusal(cut_path);
  expect_contains(cut.what(), "the file has 3000 bytes");
  std::filesystem::remove(cut_path);
}

TEST(ModelPlugin, FilesThatAreNotSharedLibrariesOfThisMachineAreRefused) {
  const std::filesystem::path dir(::testing::TempDir());
  std::ifstream in(ESCAPE_QUARTIC_PLUGIN, std::ios::binary);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto variant = [&](const std::string& name, std::size_t offset, const std::string& bytes) {
    std::string changed = content;
    changed.replace(offset, bytes.size(), bytes);
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << changed;
    const PluginError e = refusal(path);
    EXPECT_EQ(e.failure(), PluginFailure::kNotLoadable) << name;
    return std::string(e.what());
  };
  expect_contains(variant("class32.so", EI_CLASS, std::string(1, ELFCLASS32)),
                  "it is a 32-bit library, this escape is 64-bit");
  expect_contains(
      variant("executable.so", offsetof(Elf64_Ehdr, e_type), std::string("\x02\x00", 2)),
      "it is an ELF executable, not a shared library");
  // e_machine = 183 (AArch64) on x86-64, 62 (x86-64) elsewhere.
  const bool x86 = EM_X86_64 == reinterpret_cast<const Elf64_Ehdr*>(content.data())->e_machine;
  expect_contains(variant("machine.so", offsetof(Elf64_Ehdr, e_machine),
                          std::string(x86 ? "\xb7\x00" : "\x3e\x00", 2)),
                  std::string("it is built for ") + (x86 ? "AArch64" : "x86-64"));
}

TEST(ModelPlugin, EntryPointsThatCannotBeCalledAreRefused) {
  const PluginError null_models = refusal(ESCAPE_NULL_MODELS_PLUGIN);
  EXPECT_EQ(null_models.failure(), PluginFailure::kNotAModelLibrary);
  expect_contains(null_models.what(), std::string("plugin '") + ESCAPE_NULL_MODELS_PLUGIN + "'");
  expect_contains(null_models.what(), "its entry point gave no models function (null)");

  const PluginError data = refusal(ESCAPE_DATA_ENTRY_PLUGIN);
  EXPECT_EQ(data.failure(), PluginFailure::kNotAModelLibrary);
  expect_contains(data.what(), std::string("plugin '") + ESCAPE_DATA_ENTRY_PLUGIN + "'");
  expect_contains(data.what(), "its escape_model_plugin_v1 is not a function but data");
}

TEST(ModelPlugin, ModelsWithAmbiguousNamesAreRefused) {
  const std::size_t models = model_registry().size();
  const PluginError e = refusal(ESCAPE_DUPLICATE_COORDINATES_PLUGIN);
  EXPECT_EQ(e.failure(), PluginFailure::kBadModel);
  expect_contains(e.what(), "model 'twice_x' has two coordinates named 'x'");
  EXPECT_EQ(model_registry().size(), models);
}

}  // namespace
}  // namespace escape
