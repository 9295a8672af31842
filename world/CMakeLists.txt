# world/: the OctoMap world model (docs/world.md). The integration benchmark's support
# (integration_bench) is cgrasp::world_bench, never part of the runtime cgrasp::world.
cgrasp_add_module(world
  SOURCES src/world_config.cpp src/world_model.cpp src/frame_voxels.cpp src/octree_batch.cpp
          src/collision_tree.cpp src/bt_file.cpp src/worker_pair.cpp src/known_mesh_tree.cpp
  PUBLIC_DEPENDS cgrasp_lib octomap fcl Threads::Threads
  EXCLUDE_HEADERS cgrasp/world/integration_bench.hpp)
cgrasp_add_module(world_bench COMPONENT world_bench
  SOURCES src/integration_bench.cpp HEADERS cgrasp/world/integration_bench.hpp
  PUBLIC_DEPENDS cgrasp_world)
