// Builds the octree the collision view hands to FCL when it is not the live map itself:
// occupied voxels, plus never-observed voxels inside the workspace (kOccupiedInWorkspace) or
// the never-observed voxels of the shadow bitmap (kOccupiedInShadows), minus excluded regions
// (the target object's box, the never-observed voxels of its shadow box, and the robot's
// self-filter capsules). Large uniform regions become single coarse leaves, so the cost
// follows the map's node count, not the workspace volume. Also gives the tight bounds of the
// occupied voxels of a map. Allocates (a new tree); called when the map changed since the
// last view.
#pragma once

#include <optional>
#include <span>

#include <octomap/OcTree.h>
#include <Eigen/Geometry>

#include "frame_voxels.hpp"

namespace cgrasp::world::detail {

struct KeyBox {
  octomap::OcTreeKey min, max;  // inclusive
};

struct CapsuleF {
  Eigen::Vector3f a, ab;  // segment start and direction (b - a)
  float ab_squared = 0.0f;
  float radius = 0.0f;  // padding included
  Eigen::AlignedBox3f bounds;
  [[nodiscard]] float distance_squared(const Eigen::Vector3f& p) const noexcept {
    float t = ab_squared > 0.0f ? (p - a).dot(ab) / ab_squared : 0.0f;
    t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
    return (a + t * ab - p).squaredNorm();
  }
  [[nodiscard]] bool contains(const Eigen::Vector3f& p) const noexcept {
    return bounds.contains(p) && distance_squared(p) <= radius * radius;
  }
};

// A plain octomap::OcTree that can create its own root, so trees can be built top-down.
class BuildableOcTree : public octomap::OcTree {
 public:
  explicit BuildableOcTree(double resolution_m) : octomap::OcTree(resolution_m) {}
  octomap::OcTreeNode* ensure_root() {
    if (root == nullptr) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      size_changed = true;
    }
    return root;
  }
  void drop_empty_root() {
    if (root != nullptr && !nodeHasChildren(root)) clear();
  }
};

struct CollisionTreeSpec {
  const octomap::OcTree* map = nullptr;
  KeyBox workspace;
  bool unknown_occupied = true;
  std::optional<KeyBox> target;
  std::optional<KeyBox> unknown_target;  // only never-observed voxels in it are excluded
  std::span<const CapsuleF> capsules;
  const FrameVoxels* shadows = nullptr;  // its shadow voxels still unknown in map collide
};

// Fills out (empty, same resolution as the map) and returns the bounds of what collides.
Eigen::AlignedBox3d build_collision_tree(const CollisionTreeSpec& spec, BuildableOcTree& out);
// Tight bounds (W) of the map's occupied leaves; descends only branches holding one.
Eigen::AlignedBox3d occupied_bounds(const octomap::OcTree& map);

}  // namespace cgrasp::world::detail
