cgrasp_add_test(test_world
  SOURCES world_model_test.cpp octree_batch_test.cpp world_io_test.cpp collision_view_test.cpp
    known_object_filter_test.cpp known_mesh_filter_test.cpp
  LIBS cgrasp::world cgrasp::alloc_probe)
target_include_directories(test_world PRIVATE ${PROJECT_SOURCE_DIR}/world/src)
