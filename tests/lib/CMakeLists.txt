cgrasp_add_test(test_lib
  SOURCES status_test.cpp arena_test.cpp fixed_vector_test.cpp time_test.cpp stage_stats_test.cpp
          counters_test.cpp alloc_probe_test.cpp frames_test.cpp config_test.cpp invariant_test.cpp
          cpu_time_test.cpp joint_limits_test.cpp cleanup_status_test.cpp
  LIBS cgrasp::lib cgrasp::alloc_probe)
