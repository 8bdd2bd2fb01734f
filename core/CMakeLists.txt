# The built-in models, in catalogue order: one header each under
# include/escape/core/models/, ending with its ESCAPE_REGISTER_MODEL line. A new model is its
# header plus one line here.
set(ESCAPE_BUILTIN_MODELS
  models/ball_on_surface.hpp
  models/arch.hpp
  models/ship.hpp
  models/pcr3bp.hpp
  models/cr3bp.hpp
  models/rotating_saddle.hpp)

set(ESCAPE_BUILTIN_MODEL_INCLUDES "")
foreach(header IN LISTS ESCAPE_BUILTIN_MODELS)
  string(APPEND ESCAPE_BUILTIN_MODEL_INCLUDES "#include \"escape/core/${header}\"\n")
endforeach()
configure_file(src/builtin_models.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_models.cpp @ONLY)
configure_file(src/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/escape/core/version.hpp @ONLY)

escape_add_library(core
  SOURCES
    ${CMAKE_CURRENT_BINARY_DIR}/builtin_models.cpp
    src/ceres_logging.cpp
    src/configuration_region.cpp
    src/dynamical_system.cpp
    src/progress.cpp
    src/atomic_file.cpp
    src/cancellation.cpp
    src/ellipse.cpp
    src/equilibrium.cpp
    src/flow.cpp
    src/flow_dop853.cpp
    src/flow_sundials.cpp
    src/format.cpp
    src/linear_classifier.cpp
    src/linearization.cpp
    src/mcgehee.cpp
    src/model_evaluation.cpp
    src/model_plugin.cpp
    src/model_registry.cpp
    src/normal_form.cpp
    src/symplectic_normal_form.cpp
    src/hyper_ellipsoid.cpp
    src/linear_section_trace.cpp
    src/linear_geometry_inputs.cpp
    src/critical_sphere.cpp
    src/parameters.cpp
    src/root_finding.cpp
    src/saddle.cpp
    src/section.cpp
    src/section_singularities.cpp
    src/transition_boundary.cpp
    src/critical_points.cpp
  DEPENDS
    Eigen3::Eigen
    Ceres::ceres
    Boost::headers
    SUNDIALS::cvodes
    SUNDIALS::arkode
    SUNDIALS::nvecserial
    ${CMAKE_DL_LIBS})
target_include_directories(escape_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/escape/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/escape/core)
# The entry point compiled into every model plugin (cmake/EscapeModel.cmake).
install(FILES plugin/model_plugin_entry.cpp DESTINATION ${CMAKE_INSTALL_DATADIR}/escape)
