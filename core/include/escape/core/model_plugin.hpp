#pragma once
// Models from shared libraries. A plugin is built from a model's one file by the CMake
// function escape_add_model (shipped with the installed package):
//
//   find_package(escape CONFIG REQUIRED)
//   escape_add_model(quartic_saddle quartic_saddle.cpp)   # -> quartic_saddle.so
//
// and loaded into the catalogue by `escape --plugin quartic_saddle.so <command>` or
// load_model_plugin(). The plugin's one C entry point, escape_model_plugin_v1, returns an
// EscapeModelPluginInfo; the host reads the versions in it before it touches any C++ object
// of the plugin, and refuses, saying both sides' values, a plugin built for another plugin
// API, another version of escape or another C++ standard library (ModelEntry holds
// std::string and std::function, whose layout the library fixes).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/model_registry.hpp"
#include "escape/core/version.hpp"

extern "C" {
struct EscapeModelPluginInfo {
  std::uint32_t api_version;       // escape::kModelPluginApiVersion of the plugin's headers
  std::uint32_t model_entry_size;  // sizeof(escape::ModelEntry) in the plugin
  const char* escape_version;      // escape::kVersion of the plugin's headers
  const char* standard_library;    // escape::kModelPluginStandardLibrary of the plugin's build
  const char* compiler;            // for messages
  // The plugin's models as an array of escape::ModelEntry (count in *count), or null with
  // the reason in *error. Called only once the fields above have been accepted.
  const void* (*models)(std::size_t* count, const char** error);
};
}

#define ESCAPE_DETAIL_STRING_(x) #x
#define ESCAPE_DETAIL_STRING(x) ESCAPE_DETAIL_STRING_(x)

namespace escape {

// 2: TwoDofSystem and DynamicalSystem gained model_name() (their vtables changed).
// 3: DynamicalSystem gained vector_field_into and vector_field_with_jacobian_into.
// 4: the general system took the name DynamicalSystem and the 2-DOF one TwoDofSystem (the
//    entries' mangled names changed).
inline constexpr std::uint32_t kModelPluginApiVersion = 4;
inline constexpr const char* kModelPluginEntryPoint = "escape_model_plugin_v1";

#if defined(__GLIBCXX__)
inline constexpr const char* kModelPluginStandardLibrary =
    "libstdc++ " ESCAPE_DETAIL_STRING(__GLIBCXX__);
#elif defined(_LIBCPP_VERSION)
inline constexpr const char* kModelPluginStandardLibrary =
    "libc++ " ESCAPE_DETAIL_STRING(_LIBCPP_VERSION);
#else
inline constexpr const char* kModelPluginStandardLibrary = "unknown C++ standard library";
#endif

#if defined(__clang__)
inline constexpr const char* kModelPluginCompiler = "clang " __clang_version__;
#elif defined(__GNUC__)
inline constexpr const char* kModelPluginCompiler = "g++ " __VERSION__;
#else
inline constexpr const char* kModelPluginCompiler = "unknown compiler";
#endif

// Why a plugin was refused.
enum class PluginFailure {
  kNotFound,  // no such file
  // Not a shared library this process can load: not ELF, truncated (a header, segment or
  // section past the end of the file), for another class, byte order or machine, or
  // refused by dlopen (its message). Checked before dlopen, which maps what the file claims.
  kNotLoadable,
  // No escape_model_plugin_v1 entry point, or one that is not a function of the library, or
  // that gives an address outside it or no models function.
  kNotAModelLibrary,
  kVersionMismatch,  // plugin API, escape version or C++ library differ
  kBadModel,         // a model of the plugin is malformed (e.g. two coordinates named x)
  kDuplicateModel,   // a model name is already in the catalogue
};

std::string to_string(PluginFailure failure);

// The message names the plugin's file and the reason.
class PluginError : public std::runtime_error {
 public:
  PluginError(PluginFailure failure, const std::string& message)
      : std::runtime_error(message), failure_(failure) {}
  PluginFailure failure() const { return failure_; }

 private:
  PluginFailure failure_;
};

struct LoadedPlugin {
  std::string path;                 // as given
  std::vector<std::string> models;  // the names it added, in its order
  bool already_loaded = false;      // the same file was loaded before: nothing was added
};

// Loads the plugin at `path` and registers its models (all or none). Loading the same file
// again adds nothing. The library stays loaded until the process ends. Throws PluginError.
LoadedPlugin load_model_plugin(const std::string& path);

}  // namespace escape
