# An outside project that builds its own pick cell from the installed cgrasp package:
#   cmake -S examples/pick_controller -B build/pc -DCMAKE_PREFIX_PATH=<cgrasp prefix>
# cgrasp::cgrasp is the runtime (what a robot's controller links); camera_sim and gripper_sim
# are the stand-ins for the camera and the gripper's firmware node, and the arm's stand-in is
# the separate `cgrasp ur sim` process, so ur_sim is not linked.
cmake_minimum_required(VERSION 3.25)
# C is enabled because PCL's config (pulled in by cgrasp's) needs MPI::MPI_C through VTK.
project(pick_controller LANGUAGES C CXX)
find_package(cgrasp 0.1 REQUIRED COMPONENTS camera_sim gripper_sim)
add_executable(pick_controller main.cpp pick_cell.cpp)
target_link_libraries(pick_controller PRIVATE cgrasp::cgrasp cgrasp::camera_sim cgrasp::gripper_sim)
target_compile_features(pick_controller PRIVATE cxx_std_20)
# The defaults of --config and --data-dir: this folder's cell file, the package's data folder.
target_compile_definitions(pick_controller PRIVATE
  PICK_CONTROLLER_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/pick_controller.yaml"
  PICK_CONTROLLER_DATA_DIR="${cgrasp_DATA_DIR}")
