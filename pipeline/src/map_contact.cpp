#include "map_contact.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace cgrasp::pipeline::detail {
namespace {

// Samples from -half to +half inclusive (the faces are sampled) at about step_m.
int samples_over(double half_m, double step_m) {
  return std::max(1, static_cast<int>(std::ceil(2.0 * half_m / step_m)));
}

}  // namespace

MapContact map_contact(const motion::RobotModel& robot, const motion::CollisionBody& body, const motion::JointVector& q,
                       const world::WorldModel& world, const world::OctreeCollisionView& view) {
  MapContact contact;
  if (!view.octree) return contact;
  motion::LinkPoses X_WL;
  robot.link_poses(q, X_WL, robot.X_WB());
  const lib::Isometry3 X_WS = X_WL[static_cast<std::size_t>(body.link)] * body.X_LS;
  const bool capsule = body.shape == motion::CollisionBody::Shape::kCapsule;
  const lib::Vector3 half = capsule ? lib::Vector3(body.radius_m, body.radius_m, 0.5 * body.length_m + body.radius_m)
                                    : lib::Vector3(0.5 * body.size_m);
  // A quarter voxel: a body that overlaps a cell by less than that may go unsampled.
  const double step_m = 0.25 * view.resolution_m;
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = samples_over(half[a], step_m);
  double z_min = std::numeric_limits<double>::infinity();
  double z_max = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n[0]; ++i) {
    for (int j = 0; j <= n[1]; ++j) {
      for (int k = 0; k <= n[2]; ++k) {
        const lib::Vector3 p_S(-half.x() + 2.0 * half.x() * i / n[0], -half.y() + 2.0 * half.y() * j / n[1],
                               -half.z() + 2.0 * half.z() * k / n[2]);
        if (capsule) {
          const double h = 0.5 * body.length_m;
          const lib::Vector3 on_axis(0.0, 0.0, std::clamp(p_S.z(), -h, h));
          if ((p_S - on_axis).norm() > body.radius_m) continue;
        }
        const lib::Vector3 p_W = X_WS * p_S;
        const octomap::OcTreeNode* cell =
            view.octree->search(octomap::point3d(float(p_W.x()), float(p_W.y()), float(p_W.z())));
        if (cell == nullptr || !view.octree->isNodeOccupied(cell)) continue;
        if (world.occupancy(p_W) == world::Occupancy::kOccupied) {
          ++contact.occupied;
        } else {
          ++contact.unknown;
        }
        z_min = std::min(z_min, p_W.z());
        z_max = std::max(z_max, p_W.z());
      }
    }
  }
  if (contact.any()) {
    contact.z_min_m = z_min;
    contact.z_max_m = z_max;
  }
  return contact;
}

std::string describe(const MapContact& c) {
  if (!c.any()) return "no sampled cell";
  char text[128];
  std::snprintf(text, sizeof text, "%d occupied + %d unknown samples at z %.3f..%.3f m", c.occupied, c.unknown,
                c.z_min_m, c.z_max_m);
  return text;
}

}  // namespace cgrasp::pipeline::detail
