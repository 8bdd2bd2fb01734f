# After run_consumer.cmake has built consumer/: its saddle_example runs and prints the saddle.
set(exe "${build}/saddle_example")
if(NOT EXISTS "${exe}" AND EXISTS "${build}/${CONFIG}/saddle_example")
  set(exe "${build}/${CONFIG}/saddle_example")  # multi-config generators
endif()
run_step(run "${exe}")
message(STATUS "saddle_example says:\n${step_output}")
if(NOT step_output MATCHES "lambda = [0-9.eE+-]+, omega_p = [0-9.eE+-]+")
  message(FATAL_ERROR "package test: unexpected output of saddle_example:\n${step_output}")
endif()
