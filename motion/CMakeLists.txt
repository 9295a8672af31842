# motion/: UR kinematics, arm-vs-octree collision, OMPL planning. Every src/*.cpp is part of
# the module (several helpers add files here), so the source list is a glob; the benchmark
# support (MotionBenchMaker problems and runner, scenes of primitives, the planner benchmark,
# its logs and plots) is cgrasp::motion_bench, never part of the runtime cgrasp::motion.
file(GLOB motion_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
set(motion_bench_stems benchmark_log benchmark_plots mbm_benchmark mbm_generator mbm_problem planner_benchmark
                       planning_scene)
set(motion_bench_sources)
set(motion_bench_headers)
foreach(stem IN LISTS motion_bench_stems)
  list(APPEND motion_bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/${stem}.cpp)
  list(APPEND motion_bench_headers cgrasp/motion/${stem}.hpp)
endforeach()
# Internal to motion_bench (no public header): the YAML reading both MBM readers share.
list(APPEND motion_bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/mbm_yaml.cpp)
list(REMOVE_ITEM motion_sources ${motion_bench_sources})
cgrasp_add_module(motion
  SOURCES ${motion_sources}
  PUBLIC_DEPENDS cgrasp_lib cgrasp_world fcl ompl::ompl urdfdom::urdfdom octomap
  EXCLUDE_HEADERS ${motion_bench_headers})
# The batch check's clones for wider vector units must round as the baseline scalar check
# does (batch_collision_checker.cpp); its lane helpers are inlined, so their vector ABI is moot.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/batch_collision_checker.cpp PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
endif()
# Robot descriptions shipped with the module (ur5.yaml, ur10.yaml, ...).
target_compile_definitions(cgrasp_motion PUBLIC
  $<BUILD_INTERFACE:CGRASP_MOTION_ROBOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/robots">)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cgrasp/motion/robots
        COMPONENT runtime)
# The plots draw with cairo when its headers are there: binaries that call them link
# PkgConfig::CAIRO (benchmark_plots.cpp).
cgrasp_add_module(motion_bench COMPONENT motion_bench
  SOURCES ${motion_bench_sources} HEADERS ${motion_bench_headers}
  PUBLIC_DEPENDS cgrasp_motion)
