# hal/camera: PCD files, simulated scenes, the simulated Xtion, PCD replay, the OpenNI2 grabber.
cgrasp_add_test(hal_camera_pcd_file_test SOURCES pcd_file_test.cpp
                LIBS cgrasp::hal ${PCL_IO_LIBRARIES} ${PCL_COMMON_LIBRARIES})
target_include_directories(hal_camera_pcd_file_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
cgrasp_add_test(hal_camera_sim_shapes_test SOURCES sim_shapes_test.cpp LIBS cgrasp::camera_sim)
cgrasp_add_test(hal_camera_sim_scene_test SOURCES sim_scene_test.cpp LIBS cgrasp::camera_sim)
cgrasp_add_test(hal_camera_simulated_xtion_test SOURCES simulated_xtion_test.cpp LIBS cgrasp::camera_sim cgrasp::alloc_probe)
cgrasp_add_test(hal_camera_pcd_replay_test SOURCES pcd_replay_test.cpp LIBS cgrasp::hal cgrasp::alloc_probe)
# Runs in both builds; with CGRASP_WITH_OPENNI2=ON (the asan preset) it checks the no-device
# error of the real grabber. Full stacks under ASan, so that the dl-init.c entry of
# tests/sanitizers/lsan_suppressions.txt can match the leaks of OpenNI2's unloaded drivers.
cgrasp_add_test(hal_camera_openni2_xtion_test
  ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0"
  SOURCES openni2_xtion_test.cpp LIBS cgrasp::hal)
