# escape_set_warnings(<target>): the project's warning level for its own targets.
function(escape_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor -Wold-style-cast)
  # GCC 12 (Debian 12's 12.2) reports a false -Wrestrict on short std::string concatenations
  # ("L" + std::to_string(i)) once enough is inlined around them (GCC bug 105329); the model
  # systems flatten their evaluations (model_system.hpp), which makes it fire in test code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(ESCAPE_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
