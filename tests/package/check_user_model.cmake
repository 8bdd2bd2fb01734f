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
string(JSON area GET "${step_output}" trace volume)
if(NOT kind STREQUAL "ellipsoid" OR NOT area GREATER 0)
  message(FATAL_ERROR "package test: transition:\n${step_output}")
endif()

run_step(boundary ${escape} boundary --method bisection --model quartic_saddle --set c=0.2
         --energy 0.01 --section dx=-0.1 --rays 16 --tol 1e-8 --compact --quiet)
string(JSON rays_ok GET "${step_output}" summary rays_ok)
string(JSON distance GET "${step_output}" comparison relative_hausdorff)
if(NOT rays_ok EQUAL 16 OR NOT distance LESS 0.05)
  message(FATAL_ERROR "package test: boundary:\n${step_output}")
endif()
message(STATUS "quartic_saddle under the installed escape: lambda = ${lambda}, "
               "omega_p = ${omega_p}, trace area (volume) ${area}, boundary vs linear ${distance}")

# The installed Python module, as Debian's /usr/bin/python3 imports it from the prefix's
# dist-packages (for the default prefix /usr/local that directory is on its sys.path), on
# the same plugin model.
file(GLOB python_dirs "${prefix}/lib/python3*/dist-packages")
if(NOT python_dirs)
  message(STATUS "package test: no Python module installed (ESCAPE_BUILD_PYTHON off)")
  return()
endif()
list(GET python_dirs 0 python_dir)
if(NOT EXISTS "${python_dir}/escape/__init__.py")
  message(FATAL_ERROR "package test: ${python_dir}/escape/__init__.py was not installed")
endif()
run_step(python_path /usr/bin/python3 -c "import sys\nfor p in sys.path: print(p)")
get_filename_component(python_version_dir "${python_dir}" DIRECTORY)
get_filename_component(python_version "${python_version_dir}" NAME)
if(NOT step_output MATCHES "/usr/local/lib/${python_version}/dist-packages")
  message(FATAL_ERROR "package test: /usr/bin/python3 does not search "
                      "/usr/local/lib/${python_version}/dist-packages:\n${step_output}")
endif()
run_step(python ${CMAKE_COMMAND} -E env PYTHONPATH=${python_dir} /usr/bin/python3 -c
         "import escape\nescape.load_plugin('${plugin}')\nd = escape.linearize('quartic_saddle')\nprint(d['lambda'], d['omegas'][0])")
separate_arguments(values UNIX_COMMAND "${step_output}")
list(GET values 0 lambda)
list(GET values 1 omega)
if(lambda LESS 0.999999999999 OR lambda GREATER 1.000000000001 OR
   omega LESS 1.499999999999 OR omega GREATER 1.500000000001)
  message(FATAL_ERROR "package test: the installed Python module gave ${step_output}")
endif()
