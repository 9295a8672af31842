# The cgrasp tool: one file per subcommand under cgrasp/commands/, each registering itself.
file(GLOB CGRASP_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cgrasp/commands/*.cpp)
add_executable(cgrasp_tool cgrasp/main.cpp cgrasp/command_registry.cpp cgrasp/cli_output.cpp
               cgrasp/picture.cpp cgrasp/grasp_picture.cpp cgrasp/pick_outputs.cpp cgrasp/cli_numbers.cpp
               ${CGRASP_COMMAND_SOURCES})
set_target_properties(cgrasp_tool PROPERTIES OUTPUT_NAME cgrasp)
target_include_directories(cgrasp_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cgrasp)
# The tool runs the simulators and the benchmarks beside the runtime.
target_link_libraries(cgrasp_tool PRIVATE cgrasp::cgrasp cgrasp::sim_cell cgrasp::camera_sim
                      cgrasp::ur_sim cgrasp::gripper_sim cgrasp::world_bench cgrasp::motion_bench
                      CLI11::CLI11 nlohmann_json::nlohmann_json
                      ${PCL_COMMON_LIBRARIES} octomap fcl ompl::ompl)
target_include_directories(cgrasp_tool SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# The tool counts the pick's allocations per stage with the allocation probe.
target_link_libraries(cgrasp_tool PRIVATE cgrasp::alloc_probe PkgConfig::CAIRO)
target_compile_definitions(cgrasp_tool PRIVATE CGRASP_VERSION="${PROJECT_VERSION}"
  CGRASP_SOURCE_DATADIR="${PROJECT_SOURCE_DIR}"
  CGRASP_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/cgrasp")
cgrasp_set_warnings(cgrasp_tool)
install(TARGETS cgrasp_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tool)
