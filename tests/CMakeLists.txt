find_package(GTest REQUIRED)
include(GoogleTest)

# escape_add_test(<name> SOURCES ... LIBS ...): one GoogleTest executable per source folder.
function(escape_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  escape_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(plugins)

escape_add_test(core_tests
  SOURCES
    core/autodiff_test.cpp
    core/ball_on_surface_test.cpp
    core/cancellation_test.cpp
    core/configuration_region_test.cpp
    core/elementary_functions_test.cpp
    core/ellipse_test.cpp
    core/equilibrium_test.cpp
    core/dynamical_system_test.cpp
    core/flow_test.cpp
    core/jet_test.cpp
    core/linear_classifier_test.cpp
    core/linearization_test.cpp
    core/mcgehee_test.cpp
    core/model_conformance_test.cpp
    core/model_evaluation_test.cpp
    core/model_plugin_test.cpp
    core/model_registry_test.cpp
    core/normal_form_test.cpp
    core/parameter_table_test.cpp
    core/parameters_test.cpp
    core/root_finding_test.cpp
    core/saddle_test.cpp
    core/section_test.cpp
    core/section_singularities_test.cpp
    core/structural_test.cpp
    core/symplectic_normal_form_test.cpp
    core/hyper_ellipsoid_test.cpp
    core/linear_section_trace_test.cpp
    core/critical_sphere_test.cpp
    core/transition_boundary_test.cpp
  LIBS escape::core)
target_compile_definitions(core_tests PRIVATE ${ESCAPE_TEST_PLUGIN_DEFINITIONS})
add_dependencies(core_tests test_plugins)
# The flow's internal switches (core/src/flow_backend.hpp), for the tests that check that
# the choices give the same results.
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/src)
# The models of tests/plugins/misbehaving_models.hpp, built without the catalogue.
target_include_directories(core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/plugins)

# Test folders that mirror other source folders register themselves when present.
foreach(folder core/models continuation manifolds benchmarks)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()

if(ESCAPE_BUILD_STUDIES)
  add_subdirectory(cli)
  add_subdirectory(studies)
  if(TARGET escape_python)
    add_subdirectory(python)
  endif()
endif()
add_subdirectory(package)
