cgrasp_add_bench(bench_camera_render SOURCES render_bench.cpp LIBS cgrasp::camera_sim)
