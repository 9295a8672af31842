// The box the hand holds, kept clear of what the camera saw beside the object.
//
// The held box covers the object's points and the grasp search's unseen part (its hidden back,
// an estimate) grown by a margin. Where that estimate reaches into another object the camera
// saw (a neighbour standing behind the target), the box at the grasp already overlaps voxels
// the camera saw occupied, and every lift would start in collision. The object's hidden part
// cannot lie where the camera saw something else, so the box's faces beyond the object's points
// move in until it is clearance_m clear of every such voxel. Frames: W. Per-object code
// (allocates nothing, walks the view's leaves in the box).
#pragma once

#include <Eigen/Geometry>

#include "cgrasp/world/octree_collision_view.hpp"

namespace cgrasp::pipeline::detail {

// held_W with faces moved in, one at a time, the one whose move loses the smallest share of
// the box's edge along it first, until no colliding cube of observed (the map's observed
// occupied voxels, the target's points' box left out: world::TargetInView::kLeftOutObservedOnly)
// lies within clearance_m of it. A face moves only where it stays outside points_W (the box of
// the object's points): a cube that no such move clears stays in the box, and the lift's check
// then reports what the box meets. held_W as it is for an empty view.
[[nodiscard]] Eigen::AlignedBox3d clear_of_observed(Eigen::AlignedBox3d held_W, const Eigen::AlignedBox3d& points_W,
                                                    const world::OctreeCollisionView& observed, double clearance_m);

}  // namespace cgrasp::pipeline::detail
