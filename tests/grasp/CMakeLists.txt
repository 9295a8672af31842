cgrasp_add_test(test_grasp
  SOURCES c_shape_test.cpp grasp_sides_test.cpp normals_test.cpp point_grid_test.cpp
          unseen_part_test.cpp object_cloud_test.cpp gripper_description_test.cpp
          grasp_planner_test.cpp
  LIBS cgrasp::grasp cgrasp::alloc_probe)
cgrasp_add_test(test_grasp_real_scenes SOURCES real_scenes_test.cpp LIBS cgrasp::grasp cgrasp::hal)
