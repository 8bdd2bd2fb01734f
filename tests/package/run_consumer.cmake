# Package test: install the built project into a fresh prefix, then configure, build and
# run the out-of-tree consumer project in consumer/ against that prefix only, with the
# generator, compiler, build type and flags of the project under test.
#
#   cmake -DESCAPE_BINARY_DIR=... -DCONSUMER_SOURCE_DIR=... -DWORK_DIR=... -DCONFIG=...
#         -DGENERATOR=... [-DMAKE_PROGRAM=...] -DCXX_COMPILER=... [-DCXX_FLAGS=...]
#         [-DEXE_LINKER_FLAGS=...] -DCHECK=<script> -P run_consumer.cmake
#
# CHECK is included after the build, with `prefix`, `build` and run_step() defined, and
# checks what the project built.
cmake_minimum_required(VERSION 3.22)

foreach(var ESCAPE_BINARY_DIR CONSUMER_SOURCE_DIR WORK_DIR CONFIG GENERATOR CXX_COMPILER CHECK)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# Runs a command; on failure prints its output and stops with an error.
function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "package test: ${name} failed (exit ${rc})\n"
                        "command: ${command}\n${out}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

message(STATUS "installing ${ESCAPE_BINARY_DIR} into ${prefix}")
run_step(install "${CMAKE_COMMAND}" --install "${ESCAPE_BINARY_DIR}" --prefix "${prefix}"
         --config "${CONFIG}")

set(configure_args
  -S "${CONSUMER_SOURCE_DIR}" -B "${build}" -G "${GENERATOR}"
  "-DCMAKE_BUILD_TYPE=${CONFIG}"
  "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
  "-DCMAKE_CXX_FLAGS=${CXX_FLAGS} -Wall -Wextra -Wpedantic -Werror"
  "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}"
  "-DCMAKE_PREFIX_PATH=${prefix}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
if(MAKE_PROGRAM)
  list(APPEND configure_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
message(STATUS "configuring the consumer project")
run_step(configure "${CMAKE_COMMAND}" ${configure_args})

# The package must come from the fresh prefix, not from the build tree or the system.
file(STRINGS "${build}/CMakeCache.txt" escape_dir_line REGEX "^escape_DIR:")
string(REGEX REPLACE "^escape_DIR:[A-Z]+=" "" escape_dir "${escape_dir_line}")
string(FIND "${escape_dir}" "${prefix}/" where)
if(NOT where EQUAL 0)
  message(FATAL_ERROR "package test: escape was found in '${escape_dir}', not under ${prefix}")
endif()
message(STATUS "escape_DIR = ${escape_dir}")

message(STATUS "building the consumer project")
run_step(build "${CMAKE_COMMAND}" --build "${build}" --config "${CONFIG}")

include("${CHECK}")
