# fuzz_config_readers: libFuzzer over lib's ConfigReader and the config loaders that read
# through it (world, grasp, gripper, robot YAML, pick cell), so that their range checks are
# fuzzed too. Seeds in corpus/ are copies of the repository's own config files (by hand:
# fuzz_config_readers -max_len=4096 -max_total_time=60 corpus/). The loaders' sources are
# compiled here, with the fuzzer's coverage flags, rather than linking the modules' libraries,
# which pull PCL, OMPL and FCL; tests/fuzz/motion's fuzzers link this library too (the URDF and
# robot description sources are in it once).
set(src ${PROJECT_SOURCE_DIR})
add_library(cgrasp_fuzz_config STATIC
  ${src}/lib/src/status.cpp ${src}/lib/src/log.cpp ${src}/lib/src/frames.cpp ${src}/lib/src/config.cpp
  ${src}/lib/src/input_file.cpp ${src}/lib/src/joint_limits.cpp ${src}/world/src/world_config.cpp ${src}/grasp/src/grasp_config.cpp
  ${src}/grasp/src/gripper_description.cpp ${src}/motion/src/robot_yaml.cpp ${src}/motion/src/robot_model.cpp
  ${src}/motion/src/collision_model.cpp ${src}/motion/src/collision_object.cpp ${src}/motion/src/mesh_file.cpp
  ${src}/motion/src/joint_types.cpp ${src}/motion/src/ur_kinematics.cpp
  ${src}/motion/src/urdf_robot.cpp ${src}/pipeline/src/pick_config.cpp ${src}/pipeline/src/sim_cell_config.cpp)
target_include_directories(cgrasp_fuzz_config PUBLIC ${src}/lib/include ${src}/world/include ${src}/grasp/include
                           ${src}/motion/include ${src}/motion/src ${src}/pipeline/include)
target_compile_features(cgrasp_fuzz_config PUBLIC cxx_std_20)
target_link_libraries(cgrasp_fuzz_config PUBLIC Eigen3::Eigen yaml-cpp urdfdom::urdfdom Threads::Threads)

cgrasp_add_fuzzer(config_readers SOURCES fuzz_config_readers.cpp LIBS cgrasp_fuzz_config)
# A grasp config names its gripper file relative to its folder: the repository's grasp/config.
target_compile_definitions(fuzz_config_readers PRIVATE CGRASP_GRASP_CONFIG_DIR="${src}/grasp/config")
