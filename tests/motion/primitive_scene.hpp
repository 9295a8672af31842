// Test scene of collision objects for the UR5 at the world origin: a table under the arm and a
// tilted box, cylinder and ball within its reach. Shared by the exact and the batch checks' tests.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "cgrasp/motion/collision_object.hpp"

namespace cgrasp::motion::test {

// The pose at p_W turned by angle_rad about axis.
inline lib::Isometry3 pose(const lib::Vector3& p_W, double angle_rad, const lib::Vector3& axis) {
  lib::Isometry3 X = lib::Isometry3::Identity();
  X.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  X.translation() = p_W;
  return X;
}

inline std::vector<CollisionObject> objects_within_reach() {
  return {CollisionObject::box("table", pose({0.4, 0.0, -0.03}, 0.0, {0, 0, 1}), {1.2, 1.0, 0.04}),
          CollisionObject::box("crate", pose({0.45, 0.3, 0.25}, 0.6, {1, 1, 0}), {0.2, 0.3, 0.15}),
          CollisionObject::cylinder("post", pose({-0.3, 0.45, 0.3}, 0.4, {1, 0, 0}), 0.05, 0.6),
          CollisionObject::sphere("ball", {0.1, -0.5, 0.35}, 0.12)};
}

}  // namespace cgrasp::motion::test
