# Benchmarks (Google Benchmark): built with the tests, run by hand, never timed in CTest.
#   build/release/tests/benchmarks/boundary_benchmark --benchmark_counters_tabular=true
find_package(benchmark REQUIRED)
add_executable(boundary_benchmark boundary_benchmark.cpp)
target_link_libraries(boundary_benchmark PRIVATE escape::manifolds benchmark::benchmark)
target_include_directories(boundary_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core
                                                      ${CMAKE_CURRENT_SOURCE_DIR}/../manifolds)
escape_set_warnings(boundary_benchmark)

# Bisection boundary cost per point (PCR3BP with drag and the ball), secant and plain search:
#   build/release/tests/benchmarks/bisection_benchmark --benchmark_counters_tabular=true
add_executable(bisection_benchmark bisection_benchmark.cpp)
target_link_libraries(bisection_benchmark PRIVATE escape::manifolds benchmark::benchmark)
target_include_directories(bisection_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core
                                                       ${CMAKE_CURRENT_SOURCE_DIR}/../manifolds)
escape_set_warnings(bisection_benchmark)

# The Sun-Jupiter L1 Lyapunov family, its cost and its periods against AUTO-07p's
# (tests/benchmarks/data/auto07p_sj_l1_lyapunov.csv, docs/continuation.md):
#   build/release/tests/benchmarks/lyapunov_benchmark --benchmark_counters_tabular=true
add_executable(lyapunov_benchmark lyapunov_benchmark.cpp)
target_link_libraries(lyapunov_benchmark PRIVATE escape::manifolds benchmark::benchmark)
target_compile_definitions(
  lyapunov_benchmark
  PRIVATE ESCAPE_AUTO_TABLE="${CMAKE_CURRENT_SOURCE_DIR}/data/auto07p_sj_l1_lyapunov.csv")
escape_set_warnings(lyapunov_benchmark)

# The N-DOF boundaries over S^3 (spatial CR3BP, 1024 directions), bisection and stable manifold,
# points per second on one thread and on all (docs/nonlinear.md "N degrees of freedom"):
#   build/release/tests/benchmarks/boundary_n_benchmark --benchmark_counters_tabular=true
add_executable(boundary_n_benchmark boundary_n_benchmark.cpp)
target_link_libraries(boundary_n_benchmark PRIVATE escape::manifolds benchmark::benchmark)
escape_set_warnings(boundary_n_benchmark)

# The fixed-size 2-DOF kernels against the N-DOF ones on the same 2-DOF problems (vector field,
# saddle, one classification, bisection and manifold boundaries):
#   build/release/tests/benchmarks/stack_benchmark --benchmark_counters_tabular=true
add_executable(stack_benchmark stack_benchmark.cpp)
target_link_libraries(stack_benchmark PRIVATE escape::manifolds benchmark::benchmark)
# The planar form of a transit problem (manifolds/src/planar_transit.hpp), internal to the
# kernels: the benchmark times the fixed-size system behind it.
target_include_directories(stack_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../manifolds/src)
escape_set_warnings(stack_benchmark)
