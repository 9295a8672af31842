# One benchmark binary per *_bench.cpp file: bench_motion_<stem>.
file(GLOB motion_benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source IN LISTS motion_benches)
  get_filename_component(stem ${source} NAME_WE)
  string(REGEX REPLACE "_bench$" "" stem ${stem})
  cgrasp_add_bench(bench_motion_${stem} SOURCES ${source} LIBS cgrasp::motion_bench)
endforeach()
# The plan bench draws Fig. 5's plots of the isolated comparison (benchmark_plots.hpp: cairo).
target_link_libraries(bench_motion_plan PRIVATE PkgConfig::CAIRO)
