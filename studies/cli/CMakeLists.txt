# The command-line tool `escape`. Its logic is the static library escape_cli (one source
# per subcommand, plus the dispatcher and the shared option / JSON helpers), so the tests
# can also run it in-process; the executable is a one-line main().
add_library(escape_cli STATIC
  src/cli.cpp
  src/commands.cpp
  src/json.cpp
  src/options.cpp
  src/transition.cpp
  src/boundary_command.cpp
  src/boundary_json.cpp
  src/continue_command.cpp
  src/impulse_command.cpp
  src/linearize_command.cpp
  src/lyapunov_command.cpp
  src/models_command.cpp
  src/progress_reporter.cpp
  src/sweep_command.cpp
  src/transition_command.cpp)
add_library(escape::cli ALIAS escape_cli)
target_include_directories(escape_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(escape_cli PUBLIC escape::core escape::manifolds escape::continuation
                                        Boost::program_options
                                        nlohmann_json::nlohmann_json)
escape_set_warnings(escape_cli)

# `escape sweep` under mpirun: each rank runs its shard and rank 0 gathers (Boost.MPI on
# OpenMPI). Optional: without it the sweep still runs in shards (--shard, Slurm arrays).
option(ESCAPE_WITH_MPI "Build escape sweep's MPI mode (Boost.MPI), if found" ON)
set(ESCAPE_HAVE_MPI OFF)
if(ESCAPE_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  find_package(Boost 1.74 QUIET COMPONENTS mpi serialization)
  if(MPI_CXX_FOUND AND Boost_MPI_FOUND)
    set(ESCAPE_HAVE_MPI ON)
  endif()
endif()
if(ESCAPE_HAVE_MPI)
  message(STATUS "escape sweep: MPI mode built in (Boost.MPI, ${MPIEXEC_EXECUTABLE})")
  target_link_libraries(escape_cli PRIVATE Boost::mpi Boost::serialization MPI::MPI_CXX)
  set_property(SOURCE src/sweep_command.cpp APPEND PROPERTY COMPILE_DEFINITIONS ESCAPE_HAVE_MPI=1)
elseif(ESCAPE_WITH_MPI)
  message(STATUS "escape sweep: MPI mode not built in (Boost.MPI or MPI not found)")
else()
  message(STATUS "escape sweep: MPI mode not built in (ESCAPE_WITH_MPI is OFF)")
endif()
# For tests/cli: whether to test the sweep under mpirun, and with which mpirun.
set(ESCAPE_SWEEP_MPI ${ESCAPE_HAVE_MPI} CACHE INTERNAL "escape sweep has its MPI mode")
set(ESCAPE_SWEEP_MPIEXEC "${MPIEXEC_EXECUTABLE}" CACHE INTERNAL "mpirun for the sweep tests")

add_executable(escape src/main.cpp)
target_link_libraries(escape PRIVATE escape_cli)
escape_set_warnings(escape)

install(TARGETS escape RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
