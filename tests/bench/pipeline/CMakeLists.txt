cgrasp_add_bench(bench_pipeline_pick SOURCES pick_bench.cpp LIBS cgrasp::sim_cell)
