# Tests of the command-line tool. Most run the real `escape` executable (ESCAPE_EXE) and
# check its output, stderr and exit code; a few call the escape_cli library in-process.
# The suites are named cli* so that `ctest -R cli` selects them (ctest matches the
# discovered names Suite.Test, case-sensitively).
escape_add_test(cli_tests
  SOURCES
    run_escape.cpp
    boundary_command_test.cpp
    continue_command_test.cpp
    impulse_command_test.cpp
    cli_test.cpp
    json_test.cpp
    linearize_command_test.cpp
    lyapunov_command_test.cpp
    models_command_test.cpp
    plugin_test.cpp
    transition_command_test.cpp
    n_dof_commands_test.cpp
    output_file_test.cpp
    progress_reporter_test.cpp
    sweep_command_test.cpp
  LIBS escape_cli escape::core)
target_compile_definitions(cli_tests PRIVATE ESCAPE_EXE="$<TARGET_FILE:escape>"
                                             ${ESCAPE_TEST_PLUGIN_DEFINITIONS})
add_dependencies(cli_tests escape test_plugins)
if(ESCAPE_SWEEP_MPI)
  # The sweep under mpirun (cliSweepMpi.*): root needs --allow-run-as-root, and 2 ranks on
  # fewer cores need --oversubscribe.
  target_compile_definitions(cli_tests PRIVATE ESCAPE_SWEEP_MPIEXEC="${ESCAPE_SWEEP_MPIEXEC}")
endif()
