// Test scene for the collision checker: a UR5 at the world origin beside a table with a shelf
// and clutter, inserted as occupied points into an octomap at 2 cm (how a depth camera fills the
// map), wrapped for FCL. Shared by tests/motion and tests/bench/motion.
#pragma once

#include <memory>
#include <random>

#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>

#include "cgrasp/motion/collision_checker.hpp"

namespace cgrasp::motion::test {

// Occupied points on the surface of the box [lo, hi], spaced step_m apart.
inline void insert_box_surface(octomap::OcTree& tree, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                               double step_m) {
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += step_m) {
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += step_m) {
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += step_m) {
        const bool on_surface = x - lo.x() < step_m || hi.x() - x < step_m || y - lo.y() < step_m ||
                                hi.y() - y < step_m || z - lo.z() < step_m || hi.z() - z < step_m;
        if (on_surface) tree.updateNode(octomap::point3d(float(x), float(y), float(z)), true);
      }
    }
  }
}

// Bounds of every occupied leaf cube (the world/ view carries the same box).
inline Eigen::AlignedBox3d occupied_bounds(const octomap::OcTree& tree) {
  Eigen::AlignedBox3d box;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    box.extend(c - Eigen::Vector3d::Constant(h));
    box.extend(c + Eigen::Vector3d::Constant(h));
  }
  return box;
}

inline OctreeObstacles wrap(std::shared_ptr<octomap::OcTree> tree) {
  tree->updateInnerOccupancy();
  OctreeObstacles o;
  o.occupied_bounds_W = occupied_bounds(*tree);
  o.octree = tree;
  o.geometry = std::make_shared<fcl::OcTree<double>>(std::shared_ptr<const octomap::OcTree>(tree));
  return o;
}

// Table top (z 0 down to -0.04) around the base, a shelf with three boards in front of the
// arm, a wall of bins on one side and random boxes on the table.
inline OctreeObstacles cluttered_octree(double resolution_m = 0.02, unsigned seed = 7) {
  auto tree = std::make_shared<octomap::OcTree>(resolution_m);
  const double step = 0.5 * resolution_m;
  using V = Eigen::Vector3d;
  // Table in four pieces leaving the base's footprint free.
  insert_box_surface(*tree, V(-1.0, -1.0, -0.04), V(1.0, -0.12, -0.005), step);
  insert_box_surface(*tree, V(-1.0, 0.12, -0.04), V(1.0, 1.0, -0.005), step);
  insert_box_surface(*tree, V(-1.0, -0.12, -0.04), V(-0.12, 0.12, -0.005), step);
  insert_box_surface(*tree, V(0.12, -0.12, -0.04), V(1.0, 0.12, -0.005), step);
  // Shelf: sides, back, three boards.
  insert_box_surface(*tree, V(0.55, -0.45, 0.0), V(0.85, -0.43, 0.9), step);
  insert_box_surface(*tree, V(0.55, 0.43, 0.0), V(0.85, 0.45, 0.9), step);
  insert_box_surface(*tree, V(0.83, -0.45, 0.0), V(0.85, 0.45, 0.9), step);
  for (double z : {0.3, 0.6, 0.9}) insert_box_surface(*tree, V(0.55, -0.45, z), V(0.85, 0.45, z + 0.02), step);
  // Bins along -y.
  insert_box_surface(*tree, V(-0.4, -0.75, 0.0), V(0.3, -0.55, 0.25), step);
  // Clutter.
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-0.7, 0.5);
  std::uniform_real_distribution<double> uy(-0.5, 0.7);
  std::uniform_real_distribution<double> us(0.04, 0.15);
  for (int i = 0; i < 12; ++i) {
    const V c(ux(rng), uy(rng), 0.0);
    if (c.head<2>().norm() < 0.3) continue;  // keep the base clear
    const V s(us(rng), us(rng), 2.0 * us(rng));
    insert_box_surface(*tree, V(c.x() - s.x() / 2, c.y() - s.y() / 2, 0.0),
                       V(c.x() + s.x() / 2, c.y() + s.y() / 2, s.z()), step);
  }
  return wrap(tree);
}

// A post and a beam as static FCL obstacles (what a MoveIt scene adds as primitives).
inline void add_static_obstacles(CollisionChecker& checker) {
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  X_WO.translation() = lib::Vector3(-0.6, 0.55, 0.5);
  (void)checker.add_static_cylinder(X_WO, 0.05, 1.0);
  X_WO = lib::Isometry3::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.4, lib::Vector3::UnitZ()).toRotationMatrix();
  X_WO.translation() = lib::Vector3(0.0, 0.5, 1.1);
  (void)checker.add_static_box(X_WO, lib::Vector3(1.2, 0.1, 0.1));
}

inline JointVector random_state(const JointLimits& l, std::mt19937_64& rng) {
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) {
    q[j] = std::uniform_real_distribution<double>(l.position_min_rad[j], l.position_max_rad[j])(rng);
  }
  return q;
}

}  // namespace cgrasp::motion::test
