// OctreeCollisionView: what motion/ collides against, an fcl::OcTree over the world map.
//
// Frames: everything in W. geometry is an fcl::OcTree<double> whose cells are obstacles for the
// planner: occupied voxels, plus (UnknownPolicy::kOccupiedInWorkspace) every never-observed
// voxel inside the workspace box or (kOccupiedInShadows) every never-observed voxel in the
// shadow of an observed point, minus the target-object region and the current self-filter
// shapes (so the robot's own volume and the object being grasped do not block the plan).
// With kFree and no target region set, geometry wraps the live map itself (no derived tree).
// The observed-only view (TargetInView::kLeftOutObservedOnly) holds the occupied voxels alone,
// whatever the policy, minus the target box and the self-filter shapes.
//
// fcl::OcTree's own AABB spans the whole 2^16-voxel key space, so FCL's broadphase never culls
// it; occupied_bounds_W is a tight (conservative) box around every colliding cell: cull with
// it before calling fcl::collide. An empty box (isEmpty()) means nothing collides.
//
// Lifetime and threads: the view shares the trees (shared_ptr, no copy). It reflects the map at
// map_generation; mutating the WorldModel (integrate, insert, clear, load, target/self-filter
// changes) while a planner reads the view is a data race: the pipeline integrates and plans in
// sequence. Reading one view from several planner threads at once is fine (read-only).
#pragma once

#include <cstdint>
#include <memory>

#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>
#include <Eigen/Geometry>

namespace cgrasp::world {

struct OctreeCollisionView {
  std::shared_ptr<const fcl::OcTree<double>> geometry;  // cells that collide (see above)
  Eigen::AlignedBox3d occupied_bounds_W;                // tight box of geometry's colliding cells
  double resolution_m = 0.0;                            // leaf edge (fcl::OcTree has no getter)
  std::shared_ptr<const octomap::OcTree> octree;        // the octree geometry wraps
  std::uint64_t map_generation = 0;                     // WorldModel::generation() it reflects
  bool unknown_is_occupied = false;                     // true under kOccupiedInWorkspace

  [[nodiscard]] bool empty() const noexcept { return !geometry || occupied_bounds_W.isEmpty(); }
};

}  // namespace cgrasp::world
