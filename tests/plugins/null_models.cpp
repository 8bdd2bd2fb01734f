// A library with the right entry point and versions but no `models` function (a null
// pointer): the host must refuse it rather than call it.
#include "escape/core/model_plugin.hpp"

namespace {
const EscapeModelPluginInfo kInfo{escape::kModelPluginApiVersion,
                                  static_cast<std::uint32_t>(sizeof(escape::ModelEntry)),
                                  escape::kVersion,
                                  escape::kModelPluginStandardLibrary,
                                  escape::kModelPluginCompiler,
                                  nullptr};
}  // namespace

extern "C" __attribute__((visibility("default"))) const EscapeModelPluginInfo*
escape_model_plugin_v1() {
  return &kInfo;
}
