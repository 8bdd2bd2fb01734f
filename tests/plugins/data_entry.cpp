// A library whose escape_model_plugin_v1 is data, not a function (the plugin's info itself
// under the entry point's name): calling it would jump into data.
#include "escape/core/model_plugin.hpp"

extern "C" __attribute__((visibility("default")))
EscapeModelPluginInfo escape_model_plugin_v1{escape::kModelPluginApiVersion,
                                             static_cast<std::uint32_t>(sizeof(escape::ModelEntry)),
                                             escape::kVersion,
                                             escape::kModelPluginStandardLibrary,
                                             escape::kModelPluginCompiler,
                                             nullptr};
