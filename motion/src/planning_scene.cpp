#include "cgrasp/motion/planning_scene.hpp"

#include <vector>

namespace cgrasp::motion {

lib::Result<std::unique_ptr<PlanningScene>> PlanningScene::create(const RobotModel& robot, const CollisionModel& model,
                                                                  std::span<const ScenePrimitive> primitives,
                                                                  const PlanningSceneConfig& config) {
  if (!(config.voxel_m >= 0.001 && config.voxel_m <= 1.0)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "planning scene: voxel %g m outside [0.001, 1]",
                           config.voxel_m);
  }
  MbmScene scene;
  scene.primitives.assign(primitives.begin(), primitives.end());
  std::vector<Eigen::Vector3f> points_W;
  CGRASP_RETURN_IF_ERROR(sample_primitive_surfaces(scene, 0.5 * config.voxel_m, points_W));

  // The workspace: the robot's reach around its base, grown to hold every surface point.
  const lib::Vector3 base_W = robot.X_WB().translation();
  const double reach_m = std::abs(robot.dh().a2_m) + std::abs(robot.dh().a3_m) + robot.dh().d4_m + robot.dh().d5_m +
                         robot.dh().d6_m + robot.X_ET().translation().norm();
  Eigen::AlignedBox3d box_W(base_W - lib::Vector3::Constant(reach_m), base_W + lib::Vector3::Constant(reach_m));
  for (const auto& p : points_W) box_W.extend(p.cast<double>());
  world::WorldConfig wc;
  wc.resolution_m = config.voxel_m;
  wc.workspace_min_W = box_W.min() - lib::Vector3::Constant(config.workspace_margin_m);
  wc.workspace_max_W = box_W.max() + lib::Vector3::Constant(config.workspace_margin_m);
  wc.memory_cap_bytes = config.memory_cap_bytes;
  wc.max_points_per_frame = 1;  // no camera frames are integrated into a scene
  wc.threads = 1;
  wc.unknown_policy = world::UnknownPolicy::kFree;
  CGRASP_ASSIGN_OR_RETURN(std::unique_ptr<world::WorldModel> world, world::WorldModel::create(wc));
  if (!points_W.empty()) CGRASP_RETURN_IF_ERROR(world->insert_occupied(points_W));
  auto view = std::make_shared<const world::OctreeCollisionView>(world->collision_view());
  CGRASP_ASSIGN_OR_RETURN(CollisionChecker checker, CollisionChecker::create(robot, model, view));
  if (config.clearance_cell_m > 0.0) {
    checker.build_clearance(config.clearance_cell_m, config.clearance_margin_m, config.clearance_max_cells);
  }
  std::unique_ptr<PlanningScene> out(new PlanningScene(std::move(world), std::move(checker)));
  out->surface_points_ = points_W.size();
  out->occupied_voxels_ = out->world_->last_stats().endpoint_voxels;
  return out;
}

}  // namespace cgrasp::motion
