#pragma once
// ESCAPE_REGISTER_MODEL(Type);  the last line of a model's file, at global scope. It makes
// the DescribedModel `Type` (model_description.hpp) part of the catalogue wherever the file
// is built as a model:
//   - in a plugin (a shared library made by the CMake function escape_add_model, which
//     defines ESCAPE_PLUGIN): the plugin offers the model to `escape --plugin <path>` and to
//     load_model_plugin (model_plugin.hpp);
//   - in the library's own list of built-in models (core/CMakeLists.txt), which defines
//     ESCAPE_COLLECT_BUILTIN_MODELS while it collects them, in list order;
//   - anywhere else (a header included by a test or a study) it only checks the model: call
//     escape::register_model<Type>() to add a model compiled into a program.

#include "escape/core/model_registry.hpp"

#define ESCAPE_DETAIL_CONCAT_(a, b) a##b
#define ESCAPE_DETAIL_CONCAT(a, b) ESCAPE_DETAIL_CONCAT_(a, b)

namespace escape::detail {

using ModelEntryFactory = ModelEntry (*)();

#if defined(ESCAPE_PLUGIN)
// Defined in the plugin's entry point (model_plugin_entry.cpp), which escape_add_model
// compiles into every plugin: the plugin's own list, read by the host after it has checked
// the plugin's versions.
void add_plugin_model(ModelEntryFactory factory);

template <class M>
struct PluginModelRegistrar {
  PluginModelRegistrar() { add_plugin_model(&make_model_entry<M>); }
};
#endif

// Built-in model number N of the collecting translation unit (its `type`).
template <int N>
struct BuiltinModel {};

}  // namespace escape::detail

// Used as `ESCAPE_REGISTER_MODEL(Type);`. Every form checks that Type is a DescribedModel.
#define ESCAPE_DETAIL_CHECK_MODEL(Type)         \
  static_assert(::escape::DescribedModel<Type>, \
                #Type " is not a DescribedModel (see escape/core/model_description.hpp)")

#if defined(ESCAPE_PLUGIN)
#define ESCAPE_REGISTER_MODEL(Type)                                               \
  ESCAPE_DETAIL_CHECK_MODEL(Type);                                                \
  static const ::escape::detail::PluginModelRegistrar<Type> ESCAPE_DETAIL_CONCAT( \
      escape_plugin_model_, __COUNTER__) {}
#elif defined(ESCAPE_COLLECT_BUILTIN_MODELS)
#define ESCAPE_REGISTER_MODEL(Type)                  \
  ESCAPE_DETAIL_CHECK_MODEL(Type);                   \
  template <>                                        \
  struct escape::detail::BuiltinModel<__COUNTER__> { \
    using type = Type;                               \
  }
#else
#define ESCAPE_REGISTER_MODEL(Type) ESCAPE_DETAIL_CHECK_MODEL(Type)
#endif
