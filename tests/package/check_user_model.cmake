# After run_consumer.cmake has built examples/user_model/ against the fresh install: the
# installed `escape` runs linearize, transition and boundary on the plugin's model, with the
# numbers of its closed form (the saddle's lambda = sqrt(alpha) = 1, omega_p = omega = 1.5).
set(plugin "${build}/quartic_saddle.so")
if(NOT EXISTS "${plugin}")
  message(FATAL_ERROR "package test: ${plugin} was not built")
endif()
set(escape "${prefix}/bin/escape" --plugin "${plugin}")

run_step(models ${escape} models --model quartic_saddle)
if(NOT step_output MATCHES "quartic_saddle: coupled quartic saddle" OR
   NOT step_output MATCHES "from: plugin ")
  message(FATAL_ERROR "package test: escape models:\n${step_output}")
endif()

run_step(linearize ${escape} linearize --model quartic_saddle --compact)
string(JSON lambda GET "${step_output}" lambda)
string(JSON omega_p GET "${step_output}" omega_p)
if(lambda LESS 0.999999999999 OR lambda GREATER 1.000000000001)
  message(FATAL_ERROR "package test: linearize gave lambda = ${lambda}, expected 1")
endif()
if(omega_p LESS 1.499999999999 OR omega_p GREATER 1.500000000001)
  message(FATAL_ERROR "package test: linearize gave omega_p = ${omega_p}, expected 1.5")
endif()

run_step(transition ${escape} transition --model quartic_saddle --set c=0.2 --energy 0.01
         --section dx=-0.1 --compact)
string(JSON kind GET "${step_output}" kind)
string(JSON area GET "${step_output}" trace area)
if(NOT kind STREQUAL "ellipsoid" OR NOT area GREATER 0)
  message(FATAL_ERROR "package test: transition:\n${step_output}")
endif()

run_step(boundary ${escape} boundary --method bisection --model quartic_saddle --set c=0.2
         --energy 0.01 --section dx=-0.1 --rays 16 --tol 1e-8 --compact)
string(JSON rays_ok GET "${step_output}" summary rays_ok)
string(JSON distance GET "${step_output}" comparison relative_hausdorff)
if(NOT rays_ok EQUAL 16 OR NOT distance LESS 0.05)
  message(FATAL_ERROR "package test: boundary:\n${step_output}")
endif()
message(STATUS "quartic_saddle under the installed escape: lambda = ${lambda}, "
               "omega_p = ${omega_p}, trace area ${area}, boundary vs linear ${distance}")
