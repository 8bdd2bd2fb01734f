# Install the libraries and headers and export the CMake package `escape`:
#   find_package(escape CONFIG REQUIRED)
#   target_link_libraries(my_study PRIVATE escape::core escape::manifolds)
include(CMakePackageConfigHelpers)

install(EXPORT escapeTargets NAMESPACE escape:: FILE escapeTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/escape)
set(ESCAPE_MODEL_PLUGIN_ENTRY_INSTALLED ${CMAKE_INSTALL_DATADIR}/escape/model_plugin_entry.cpp)
configure_package_config_file(cmake/escapeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/escapeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/escape
  PATH_VARS ESCAPE_MODEL_PLUGIN_ENTRY_INSTALLED)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/escapeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/escapeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/escapeConfigVersion.cmake
              ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EscapeModel.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/escape)
