// A sphere against a collision view's octree, by plain fcl::collide: the world tests' judge of
// what a view holds, independent of the planner's own checks. An empty view holds nothing.
#pragma once

#include <memory>

#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/world/octree_collision_view.hpp"

namespace cgrasp::test {

inline bool collides(const world::OctreeCollisionView& view, const lib::Vector3& centre_W, double radius_m) {
  if (view.empty()) return false;
  auto tree_geometry = std::const_pointer_cast<fcl::OcTree<double>>(view.geometry);
  fcl::CollisionObjectd tree_object(tree_geometry, fcl::Transform3d::Identity());
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = centre_W;
  fcl::CollisionObjectd probe(std::make_shared<fcl::Sphered>(radius_m), pose);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&tree_object, &probe, request, result);
  return result.isCollision();
}

}  // namespace cgrasp::test
