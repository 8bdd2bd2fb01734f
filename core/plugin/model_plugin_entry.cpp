// The entry point of a model plugin, compiled into every plugin by the CMake function
// escape_add_model (beside the model's own file). The models' ESCAPE_REGISTER_MODEL lines
// add their factories to this plugin's list while the library loads; the host calls
// escape_model_plugin_v1, checks the versions, and only then asks for the entries.

#include <exception>
#include <vector>

#include "escape/core/model_plugin.hpp"
#include "escape/core/register_model.hpp"

namespace escape::detail {

namespace {
std::vector<ModelEntryFactory>& plugin_models() {
  static std::vector<ModelEntryFactory> factories;
  return factories;
}

const void* plugin_entries(std::size_t* count, const char** error) {
  static std::vector<ModelEntry> entries;
  static std::string failure;
  static bool built = false;
  if (!built) {
    built = true;
    try {
      for (ModelEntryFactory factory : plugin_models()) entries.push_back(factory());
    } catch (const std::exception& e) {
      entries.clear();
      failure = e.what();
    }
  }
  if (!failure.empty()) {
    *error = failure.c_str();
    return nullptr;
  }
  *count = entries.size();
  return entries.data();
}

const EscapeModelPluginInfo kInfo{kModelPluginApiVersion,
                                  static_cast<std::uint32_t>(sizeof(ModelEntry)),
                                  kVersion,
                                  kModelPluginStandardLibrary,
                                  kModelPluginCompiler,
                                  &plugin_entries};
}  // namespace

void add_plugin_model(ModelEntryFactory factory) {
  plugin_models().push_back(factory);
}

}  // namespace escape::detail

extern "C" __attribute__((visibility("default"))) const EscapeModelPluginInfo*
escape_model_plugin_v1() {
  return &escape::detail::kInfo;
}
