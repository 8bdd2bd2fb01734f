# The Python module, imported from the build tree by Debian's interpreter.
add_test(NAME python.module
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
          ESCAPE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          ESCAPE_TILTED_SADDLE_3D_PLUGIN=$<TARGET_FILE:tilted_saddle_3d_plugin>
          /usr/bin/python3 -m unittest -v test_escape_module
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.module PROPERTIES LABELS python TIMEOUT 300)
