# Control loop jitter at 500 Hz: in-memory arm vs the RTDE backend to the simulated controller.
cgrasp_add_bench(bench_control_loop_jitter SOURCES control_loop_jitter_bench.cpp
                 LIBS cgrasp::ur_sim cgrasp::alloc_probe)
