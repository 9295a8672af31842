# The cgrasp tool from the outside: exit codes, JSON on stdout, errors on stderr.
if(NOT TARGET cgrasp_tool)
  return()
endif()
# The tool inherits the test's environment: under ASan, full stacks so that the suppressions
# for shared libraries' initialisers (an OpenNI2 build's `camera grab`) can match.
cgrasp_add_test(test_apps_cgrasp_cli
  ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0"
  SOURCES cgrasp_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
# On a cross build the tool runs through the same emulator ctest uses for the tests.
list(JOIN CMAKE_CROSSCOMPILING_EMULATOR "' '" cgrasp_tool_launcher)
if(cgrasp_tool_launcher)
  set(cgrasp_tool_launcher "'${cgrasp_tool_launcher}' ")
endif()
target_compile_definitions(test_apps_cgrasp_cli PRIVATE
  CGRASP_TOOL="$<TARGET_FILE:cgrasp_tool>" CGRASP_TOOL_LAUNCHER="${cgrasp_tool_launcher}"
  CGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_apps_cgrasp_cli cgrasp_tool)
