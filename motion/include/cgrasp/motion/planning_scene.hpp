// PlanningScene: a robot, its collision model and a world of primitives (boxes, cylinders,
// spheres and triangle meshes in W) turned into an octree through world::WorldModel, with the CollisionChecker
// the planner uses. MotionBenchMaker scenes and the planner-comparison scenes are built this
// way, so they are planned against the same octree path as a camera-built map.
//
// The primitives' surfaces (a mesh's triangles) are sampled at half the voxel size and inserted as occupied
// voxels (world::WorldModel::insert_occupied); unknown space is free (the scene is fully
// known). Voxelisation grows each obstacle by up to one voxel, so a state that just clears a
// primitive may collide here: callers report such starts and goals as invalid problems.
// Init-time: allocates; the checker is then const and thread-safe (collision_checker.hpp).
#pragma once

#include <memory>
#include <span>

#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/mbm_problem.hpp"
#include "cgrasp/motion/robot_model.hpp"
#include "cgrasp/world/world_model.hpp"

namespace cgrasp::motion {

struct PlanningSceneConfig {
  double voxel_m = 0.02;
  double workspace_margin_m = 0.1;  // around the primitives' bounds and the robot's reach
  std::size_t memory_cap_bytes = 256u << 20;
  // The checker's clearance grid (CollisionChecker::build_clearance): cells of at least this
  // size (0: none), over the obstacles grown by clearance_margin_m.
  double clearance_cell_m = 0.02;
  double clearance_margin_m = 0.3;
  std::size_t clearance_max_cells = std::size_t{1} << 21;  // one byte each
};

class PlanningScene {
 public:
  // kInvalidArgument for a voxel outside [1 mm, 1 m]; the world's errors otherwise. An empty
  // primitive list gives an empty octree (everything but the robot itself is free).
  static lib::Result<std::unique_ptr<PlanningScene>> create(const RobotModel& robot, const CollisionModel& model,
                                                            std::span<const ScenePrimitive> primitives,
                                                            const PlanningSceneConfig& config = {});

  [[nodiscard]] const CollisionChecker& checker() const noexcept { return checker_; }
  [[nodiscard]] const world::WorldModel& world() const noexcept { return *world_; }
  [[nodiscard]] std::size_t surface_points() const noexcept { return surface_points_; }
  [[nodiscard]] std::size_t occupied_voxels() const noexcept { return occupied_voxels_; }

 private:
  PlanningScene(std::unique_ptr<world::WorldModel> world, CollisionChecker checker)
      : world_(std::move(world)), checker_(std::move(checker)) {}
  std::unique_ptr<world::WorldModel> world_;
  CollisionChecker checker_;
  std::size_t surface_points_ = 0;
  std::size_t occupied_voxels_ = 0;
};

}  // namespace cgrasp::motion
