# Model plugins for the tests: the example of examples/user_model built in the tree, models
# that run every elementary function, have three or four degrees of freedom or misbehave, and
# libraries that the plugin loader must refuse, each for another reason.
escape_add_model(quartic_saddle_plugin
                 ${PROJECT_SOURCE_DIR}/examples/user_model/quartic_saddle.cpp)
set_target_properties(quartic_saddle_plugin PROPERTIES OUTPUT_NAME quartic_saddle)
escape_add_model(elementary_saddle_plugin elementary_saddle.cpp)
escape_add_model(tilted_saddle_3d_plugin tilted_saddle_3d.cpp)
escape_add_model(chain_saddle_4d_plugin chain_saddle_4d.cpp)
escape_add_model(misbehaving_models_plugin misbehaving_models.cpp)
escape_add_model(duplicate_ball_plugin duplicate_ball.cpp)
escape_add_model(duplicate_coordinates_plugin duplicate_coordinates.cpp)
add_library(not_a_model_plugin MODULE not_a_model.cpp)
foreach(name wrong_api null_models data_entry)
  add_library(${name}_plugin MODULE ${name}.cpp)
  target_link_libraries(${name}_plugin PRIVATE escape::core)
  set_target_properties(${name}_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden)
endforeach()

add_custom_target(test_plugins
  DEPENDS quartic_saddle_plugin elementary_saddle_plugin tilted_saddle_3d_plugin
          chain_saddle_4d_plugin
          misbehaving_models_plugin
          duplicate_ball_plugin duplicate_coordinates_plugin not_a_model_plugin
          wrong_api_plugin null_models_plugin data_entry_plugin)
# -D definitions with the plugins' paths, for the tests that load them.
set(ESCAPE_TEST_PLUGIN_DEFINITIONS
    ESCAPE_QUARTIC_PLUGIN="$<TARGET_FILE:quartic_saddle_plugin>"
    ESCAPE_ELEMENTARY_PLUGIN="$<TARGET_FILE:elementary_saddle_plugin>"
    ESCAPE_TILTED_SADDLE_3D_PLUGIN="$<TARGET_FILE:tilted_saddle_3d_plugin>"
    ESCAPE_CHAIN_SADDLE_4D_PLUGIN="$<TARGET_FILE:chain_saddle_4d_plugin>"
    ESCAPE_MISBEHAVING_PLUGIN="$<TARGET_FILE:misbehaving_models_plugin>"
    ESCAPE_DUPLICATE_PLUGIN="$<TARGET_FILE:duplicate_ball_plugin>"
    ESCAPE_DUPLICATE_COORDINATES_PLUGIN="$<TARGET_FILE:duplicate_coordinates_plugin>"
    ESCAPE_NOT_A_MODEL_PLUGIN="$<TARGET_FILE:not_a_model_plugin>"
    ESCAPE_WRONG_API_PLUGIN="$<TARGET_FILE:wrong_api_plugin>"
    ESCAPE_NULL_MODELS_PLUGIN="$<TARGET_FILE:null_models_plugin>"
    ESCAPE_DATA_ENTRY_PLUGIN="$<TARGET_FILE:data_entry_plugin>"
    ESCAPE_NOT_A_LIBRARY="${CMAKE_CURRENT_SOURCE_DIR}/not_a_model.cpp"
    PARENT_SCOPE)
