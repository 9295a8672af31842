# The pick pipeline: perceive, integrate, grasp, plan, execute, close, lift under budgets
# (cgrasp::pipeline, runtime). The embedded default cell that builds it over the simulators
# (sim_cell), the placement of a recorded capture in it and the check of paths against a
# simulated scene's truth are cgrasp::sim_cell, never part of the runtime.
# One file per stage under src/stages/ (pick_stages.hpp).
file(GLOB_RECURSE CGRASP_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM CGRASP_PIPELINE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/sim_cell.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/sim_cell_config.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/capture_placement.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/true_obstacle_check.cpp)
cgrasp_add_module(pipeline
  SOURCES ${CGRASP_PIPELINE_SOURCES}
  PUBLIC_DEPENDS cgrasp_lib cgrasp_hal cgrasp_world cgrasp_grasp cgrasp_motion
  EXCLUDE_HEADERS cgrasp/pipeline/sim_cell.hpp cgrasp/pipeline/sim_cell_config.hpp
                  cgrasp/pipeline/capture_placement.hpp cgrasp/pipeline/true_obstacle_check.hpp)
target_include_directories(cgrasp_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
cgrasp_add_module(sim_cell COMPONENT sim_cell
  SOURCES src/sim_cell.cpp src/sim_cell_config.cpp src/capture_placement.cpp src/true_obstacle_check.cpp
  HEADERS cgrasp/pipeline/sim_cell.hpp cgrasp/pipeline/sim_cell_config.hpp cgrasp/pipeline/capture_placement.hpp
          cgrasp/pipeline/true_obstacle_check.hpp
  PUBLIC_DEPENDS cgrasp_pipeline cgrasp_camera_sim
  PRIVATE_DEPENDS cgrasp_ur_sim cgrasp_gripper_sim)
# The cell file names the other modules' files by relative path; installed data mirrors the
# source layout under share/cgrasp so those paths hold there too.
install(DIRECTORY config DESTINATION ${CMAKE_INSTALL_DATADIR}/cgrasp/pipeline COMPONENT sim_cell)
