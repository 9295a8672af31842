# One test binary per *_test.cpp file: test_motion_<stem>.
file(GLOB motion_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source IN LISTS motion_tests)
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_test$" "" stem ${stem})
  set(environment)
  if(stem STREQUAL "planner" OR stem STREQUAL "benchmark_log")
    # Under ASan: full stacks through OMPL, so that tests/sanitizers/lsan_suppressions.txt
    # can name the OMPL functions whose leaks it suppresses.
    set(environment ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")
  endif()
  set(libs cgrasp::motion cgrasp::alloc_probe)
  if(stem MATCHES "^(benchmark_log|grasp_motion|mbm_benchmark|mbm_generator|mbm_problem)$")
    list(APPEND libs cgrasp::motion_bench)  # scenes of primitives, MotionBenchMaker, logs
  endif()
  if(stem STREQUAL "benchmark_log")
    list(APPEND libs PkgConfig::CAIRO)  # it draws the plots of a log read back (benchmark_plots.hpp)
  endif()
  cgrasp_add_test(test_motion_${stem} ${environment} SOURCES ${source} LIBS ${libs})
endforeach()
