escape_add_test(manifolds_tests
  SOURCES
    bisection_boundary_test.cpp
    boundary_method_test.cpp
    linear_comparison_test.cpp
    boundary_convergence_test.cpp
    boundary_comparison_test.cpp
    configuration_transit_region_test.cpp
    energy_section_test.cpp
    linear_error_test.cpp
    neck_classifier_test.cpp
    neck_width_test.cpp
    nonlinear_transition_ellipsoid_test.cpp
    parallel_for_test.cpp
    power_law_fit_test.cpp
    stable_manifold_boundary_test.cpp
    stable_manifold_shooting_test.cpp
    stable_manifold_parameterization_test.cpp
    transit_problem_test.cpp
    manifold_boundary_family_test.cpp
    lyapunov_orbit_test.cpp
    centre_mode_family_test.cpp
    stable_tube_test.cpp
    kick_problem_test.cpp
    minimum_escape_speed_test.cpp
  LIBS escape::manifolds)
target_include_directories(manifolds_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core)
# The library's private parallel_for.hpp (manifolds/src), for its own test.
target_include_directories(manifolds_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../manifolds/src)
# AUTO-07p's Earth-Moon L1 halo bifurcation and halo family (docs/continuation.md), read by
# centre_mode_family_test.
target_compile_definitions(manifolds_tests PRIVATE
  ESCAPE_AUTO_HALO_TABLE="${CMAKE_CURRENT_SOURCE_DIR}/../benchmarks/data/auto07p_em_l1_halo_bifurcation.csv"
  ESCAPE_AUTO_HALO_FAMILY="${CMAKE_CURRENT_SOURCE_DIR}/../benchmarks/data/auto07p_em_l1_halo_family.csv")
