# Model plugins for the tests: the example of examples/user_model built in the tree, and
# libraries that the plugin loader must refuse, each for another reason.
escape_add_model(quartic_saddle_plugin
                 ${PROJECT_SOURCE_DIR}/examples/user_model/quartic_saddle.cpp)
set_target_properties(quartic_saddle_plugin PROPERTIES OUTPUT_NAME quartic_saddle)
escape_add_model(duplicate_ball_plugin duplicate_ball.cpp)
add_library(not_a_model_plugin MODULE not_a_model.cpp)
add_library(wrong_api_plugin MODULE wrong_api.cpp)
target_link_libraries(wrong_api_plugin PRIVATE escape::core)
set_target_properties(wrong_api_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden)

add_custom_target(test_plugins DEPENDS quartic_saddle_plugin duplicate_ball_plugin
                                       not_a_model_plugin wrong_api_plugin)
# -D definitions with the plugins' paths, for the tests that load them.
set(ESCAPE_TEST_PLUGIN_DEFINITIONS
    ESCAPE_QUARTIC_PLUGIN="$<TARGET_FILE:quartic_saddle_plugin>"
    ESCAPE_DUPLICATE_PLUGIN="$<TARGET_FILE:duplicate_ball_plugin>"
    ESCAPE_NOT_A_MODEL_PLUGIN="$<TARGET_FILE:not_a_model_plugin>"
    ESCAPE_WRONG_API_PLUGIN="$<TARGET_FILE:wrong_api_plugin>"
    ESCAPE_NOT_A_LIBRARY="${CMAKE_CURRENT_SOURCE_DIR}/not_a_model.cpp"
    PARENT_SCOPE)
