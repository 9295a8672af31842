# hal/control: the fixed-rate executor, with an in-memory arm and with the RTDE backend against
# the simulated controller (drop mid-trajectory, limits, zero allocations per cycle).
cgrasp_add_test(hal_control_cyclic_executor_test SOURCES cyclic_executor_test.cpp
                LIBS cgrasp::ur_sim cgrasp::alloc_probe)
