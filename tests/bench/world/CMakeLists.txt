cgrasp_add_bench(bench_world SOURCES world_bench.cpp LIBS cgrasp::world_bench cgrasp::camera_sim)
# --known-objects builds its meshes with the world tests' box_mesh (tests/world/table_scene.hpp).
target_include_directories(bench_world PRIVATE ${PROJECT_SOURCE_DIR}/tests/world)
