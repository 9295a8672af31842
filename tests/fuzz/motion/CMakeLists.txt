# libFuzzer targets over motion's readers of outside files: fuzz_benchmark_log (OMPL benchmark
# logs, benchmark_log.hpp), fuzz_urdf (UrdfChain and the UR description taken from it) and
# fuzz_mbm (MotionBenchMaker scene and request YAML, mbm_problem.hpp, with the collision objects
# it builds) and fuzz_mesh_file (STL and OBJ, mesh_file.hpp, with the triangle tree the checkers
# build of a valid mesh, mesh_tree.hpp). Seeds are in
# corpus/<target>/, written for this repository (by hand: fuzz_urdf -max_len=4096
# -max_total_time=60 corpus/urdf). The readers' sources are compiled here, with the fuzzer's
# coverage flags, rather than linking cgrasp_motion_bench; FCL and OctoMap give headers that
# benchmark_log.hpp includes.
# The robot description, URDF, collision object, mesh file and lib sources come with
# tests/fuzz/lib's cgrasp_fuzz_config.
add_library(cgrasp_fuzz_motion STATIC ${PROJECT_SOURCE_DIR}/motion/src/benchmark_log.cpp
            ${PROJECT_SOURCE_DIR}/motion/src/mbm_problem.cpp ${PROJECT_SOURCE_DIR}/motion/src/mbm_yaml.cpp
            ${PROJECT_SOURCE_DIR}/motion/src/mesh_tree.cpp
            ${PROJECT_SOURCE_DIR}/motion/src/exact_geometry.cpp)
target_link_libraries(cgrasp_fuzz_motion PUBLIC cgrasp_fuzz_config fcl octomap)

cgrasp_add_fuzzer(benchmark_log SOURCES fuzz_benchmark_log.cpp LIBS cgrasp_fuzz_motion)
cgrasp_add_fuzzer(urdf SOURCES fuzz_urdf.cpp LIBS cgrasp_fuzz_motion)
cgrasp_add_fuzzer(mbm SOURCES fuzz_mbm.cpp LIBS cgrasp_fuzz_motion)
cgrasp_add_fuzzer(mesh_file SOURCES fuzz_mesh_file.cpp LIBS cgrasp_fuzz_motion)
