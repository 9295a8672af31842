cgrasp_add_module(lib
  SOURCES src/status.cpp src/arena.cpp src/stage_stats.cpp src/counters.cpp src/frames.cpp
          src/log.cpp src/config.cpp src/invariant.cpp src/cpu_time.cpp src/input_file.cpp
          src/joint_limits.cpp src/cleanup_status.cpp
  PUBLIC_DEPENDS Eigen3::Eigen yaml-cpp Threads::Threads)

# Test-only: replaces global operator new/delete so AllocationProbe can count. Never link it
# into production binaries.
add_library(cgrasp_alloc_probe STATIC src/alloc_probe.cpp)
add_library(cgrasp::alloc_probe ALIAS cgrasp_alloc_probe)
set_target_properties(cgrasp_alloc_probe PROPERTIES EXPORT_NAME alloc_probe)
target_link_libraries(cgrasp_alloc_probe PUBLIC cgrasp_lib)
cgrasp_set_warnings(cgrasp_alloc_probe)
install(TARGETS cgrasp_alloc_probe EXPORT cgraspTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        COMPONENT runtime)
