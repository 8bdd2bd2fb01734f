# escape_add_model(<target> <source>...): a model plugin, the shared library that
# `escape --plugin <file>` and escape::load_model_plugin() load, built from a model's own
# file(s), each ending with its ESCAPE_REGISTER_MODEL(Type) line
# (escape/core/register_model.hpp). Shipped with the installed package:
#
#   find_package(escape CONFIG REQUIRED)
#   escape_add_model(quartic_saddle quartic_saddle.cpp)   # -> quartic_saddle.so
#
# The plugin links escape::core statically with its symbols hidden, and exports one C entry
# point (ESCAPE_MODEL_PLUGIN_ENTRY, the source compiled into every plugin) through which the
# host checks the versions before it reads the models.
function(escape_add_model target)
  if(NOT ARGN)
    message(FATAL_ERROR "escape_add_model(${target}): give the model's source file(s)")
  endif()
  if(NOT EXISTS "${ESCAPE_MODEL_PLUGIN_ENTRY}")
    message(FATAL_ERROR "escape_add_model: the plugin entry point "
                        "'${ESCAPE_MODEL_PLUGIN_ENTRY}' does not exist")
  endif()
  add_library(${target} MODULE ${ARGN} "${ESCAPE_MODEL_PLUGIN_ENTRY}")
  target_link_libraries(${target} PRIVATE escape::core)
  target_compile_definitions(${target} PRIVATE ESCAPE_PLUGIN)
  set_target_properties(${target} PROPERTIES PREFIX ""
                                             CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${target} PRIVATE "LINKER:--exclude-libs,ALL")
endfunction()
