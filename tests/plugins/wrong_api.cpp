// A library with the plugin entry point of a future plugin API: the host must refuse it
// from the version fields alone, without calling `models`.
#include "escape/core/model_plugin.hpp"

namespace {
const void* no_models(std::size_t* count, const char** error) {
  *count = 0;
  *error = "must not be called";
  return nullptr;
}
const EscapeModelPluginInfo kInfo{999, 0, "99.0.0", "none", "none", &no_models};
}  // namespace

extern "C" __attribute__((visibility("default"))) const EscapeModelPluginInfo*
escape_model_plugin_v1() {
  return &kInfo;
}
