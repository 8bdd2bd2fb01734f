#include "escape/core/model_plugin.hpp"

#include <dlfcn.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "escape/core/format.hpp"

namespace escape {
namespace {

using EntryPoint = const EscapeModelPluginInfo* (*)();

std::string quoted(const char* text) {
  return text == nullptr ? "(none)" : std::string(text);
}

// The versions the plugin was built with against this build's; empty when they agree.
std::string version_mismatch(const EscapeModelPluginInfo& info) {
  if (info.api_version != kModelPluginApiVersion) {
    return "it was built for model-plugin API version " + format_number(info.api_version) +
           ", this escape speaks version " + format_number(kModelPluginApiVersion);
  }
  if (info.escape_version == nullptr || std::strcmp(info.escape_version, kVersion) != 0) {
    return "it was built against escape " + quoted(info.escape_version) + ", this is escape " +
           kVersion;
  }
  if (info.standard_library == nullptr ||
      std::strcmp(info.standard_library, kModelPluginStandardLibrary) != 0 ||
      info.model_entry_size != sizeof(ModelEntry)) {
    return "ABI mismatch: it was built with " + quoted(info.compiler) + " and " +
           quoted(info.standard_library) + " (ModelEntry of " +
           format_number(info.model_entry_size) + " bytes), this escape with " +
           kModelPluginCompiler + " and " + kModelPluginStandardLibrary + " (" +
           format_number(sizeof(ModelEntry)) + " bytes)";
  }
  return {};
}

}  // namespace

std::string to_string(PluginFailure failure) {
  switch (failure) {
    case PluginFailure::kNotFound:
      return "not found";
    case PluginFailure::kNotLoadable:
      return "not loadable";
    case PluginFailure::kNotAModelLibrary:
      return "not a model library";
    case PluginFailure::kVersionMismatch:
      return "version mismatch";
    case PluginFailure::kBadModel:
      return "bad model";
    case PluginFailure::kDuplicateModel:
      return "duplicate model";
  }
  return "unknown";
}

LoadedPlugin load_model_plugin(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string prefix = "plugin '" + path + "': ";
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw PluginError(PluginFailure::kNotFound,
                      prefix + (fs::exists(path, error) ? "not a regular file" : "no such file"));
  }
  const std::string canonical = fs::canonical(path).string();

  static std::mutex mutex;
  static std::map<std::string, std::vector<std::string>> loaded;  // canonical path -> models
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = loaded.find(canonical); it != loaded.end()) {
    return {path, it->second, true};
  }

  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw PluginError(PluginFailure::kNotLoadable,
                      prefix + "not a shared library that can be loaded: " + quoted(dlerror()));
  }
  // A refused plugin is unloaded again; an accepted one stays for the life of the process
  // (its code backs the catalogue entries).
  const auto refuse = [&](PluginFailure failure, const std::string& reason) {
    dlclose(handle);
    return PluginError(failure, prefix + reason);
  };
  void* symbol = dlsym(handle, kModelPluginEntryPoint);
  if (symbol == nullptr) {
    throw refuse(PluginFailure::kNotAModelLibrary,
                 std::string("not an escape model library (it has no ") + kModelPluginEntryPoint +
                     " entry point; build it with the CMake function escape_add_model)");
  }
  EntryPoint entry_point = nullptr;
  std::memcpy(&entry_point, &symbol, sizeof(entry_point));
  const EscapeModelPluginInfo* info = entry_point();
  if (info == nullptr)
    throw refuse(PluginFailure::kNotAModelLibrary, "its entry point gave nothing");
  if (const std::string mismatch = version_mismatch(*info); !mismatch.empty()) {
    throw refuse(PluginFailure::kVersionMismatch, mismatch + "; rebuild it against this escape");
  }

  std::size_t count = 0;
  const char* failure = nullptr;
  const void* models = info->models(&count, &failure);
  if (failure != nullptr) {
    throw refuse(PluginFailure::kBadModel, "its models cannot be built: " + quoted(failure));
  }
  if (models == nullptr || count == 0) {
    throw refuse(PluginFailure::kBadModel,
                 "it defines no models (is the ESCAPE_REGISTER_MODEL line missing?)");
  }
  std::vector<ModelEntry> entries;
  LoadedPlugin result{path, {}, false};
  for (std::size_t i = 0; i < count; ++i) {
    ModelEntry entry = static_cast<const ModelEntry*>(models)[i];
    entry.origin = "plugin " + path;
    result.models.push_back(entry.name);
    entries.push_back(std::move(entry));
  }
  try {
    register_models(std::move(entries));
  } catch (const DuplicateModelError& e) {
    throw refuse(PluginFailure::kDuplicateModel, e.what());
  } catch (const std::invalid_argument& e) {
    throw refuse(PluginFailure::kBadModel, e.what());
  }
  loaded.emplace(canonical, result.models);
  return result;
}

}  // namespace escape
