# After run_consumer.cmake has built consumer/: its saddle_example runs and prints the saddle, of
# the 2-DOF ball and of the 3-DOF spatial three-body problem, through the same code.
set(exe "${build}/saddle_example")
if(NOT EXISTS "${exe}" AND EXISTS "${build}/${CONFIG}/saddle_example")
  set(exe "${build}/${CONFIG}/saddle_example")  # multi-config generators
endif()
foreach(model_and_dof "ball;saddle;2" "cr3bp;L1;3")
  list(GET model_and_dof 0 model)
  list(GET model_and_dof 1 equilibrium)
  list(GET model_and_dof 2 dof)
  run_step(run "${exe}" ${model} ${equilibrium})
  message(STATUS "saddle_example ${model} says:\n${step_output}")
  if(NOT step_output MATCHES "${model}: ${dof} degrees of freedom"
     OR NOT step_output MATCHES "lambda = [0-9.eE+-]+, omega_p = [0-9.eE+-]+")
    message(FATAL_ERROR "package test: unexpected output of saddle_example ${model}:\n${step_output}")
  endif()
endforeach()
