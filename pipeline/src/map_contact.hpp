// MapContact: what an arm body meets in the planner's collision view at a joint state, told
// apart by what the map says about those cells: observed occupied (the table top, another
// object) or never observed (unknown space the workspace policy fills). For the plan stage's
// failure reasons only, so a reader can see whether a pre-grasp hits the table, the object's
// neighbourhood or a shadow.
//
// The body's volume is sampled on a grid of half a voxel (the body grown by half a voxel, so
// a cell it only grazes is still found); counts are samples, not voxels. Frames: W.
// Per-request code: not real-time (called only on a failed goal).
#pragma once

#include <string>

#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/robot_model.hpp"
#include "cgrasp/world/world_model.hpp"

namespace cgrasp::pipeline::detail {

struct MapContact {
  int occupied = 0;                     // samples in colliding cells the map holds as occupied
  int unknown = 0;                      // samples in colliding cells the map never observed
  double z_min_m = 0.0, z_max_m = 0.0;  // height range (W) of those samples
  [[nodiscard]] bool any() const noexcept { return occupied + unknown > 0; }
};

[[nodiscard]] MapContact map_contact(const motion::RobotModel& robot, const motion::CollisionBody& body,
                                     const motion::JointVector& q, const world::WorldModel& world,
                                     const world::OctreeCollisionView& view);

// "2 occupied + 5 unknown samples at z 0.001..0.019 m", or "no sampled cell" when the sampling
// found none (the body only touches a cell's face).
[[nodiscard]] std::string describe(const MapContact& contact);

}  // namespace cgrasp::pipeline::detail
