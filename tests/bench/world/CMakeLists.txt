cgrasp_add_bench(bench_world SOURCES world_bench.cpp LIBS cgrasp::world_bench cgrasp::camera_sim)
