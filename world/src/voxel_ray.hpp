// The voxels a ray crosses, as OcTree::computeRayKeys enumerates them (Amanatides & Woo, "A Fast
// Voxel Traversal Algorithm for Ray Tracing", Eurographics 1987): from the origin's voxel up to,
// not including, the end's voxel, stopping early if rounding carries the walk past the end.
// Written as a callback so the keys go straight into a bitmap with no intermediate buffer.
// Precondition: both keys valid (coordToKeyChecked succeeded). Real-time safe.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <octomap/OcTree.h>
#include <Eigen/Core>

namespace cgrasp::world::detail {

template <typename Visit>
void for_each_ray_voxel(const octomap::OcTree& tree, const Eigen::Vector3f& origin,
                        const octomap::OcTreeKey& key_origin, const Eigen::Vector3f& end,
                        const octomap::OcTreeKey& key_end, Visit&& visit) {
  if (key_origin == key_end) return;
  visit(key_origin);
  Eigen::Vector3f direction = end - origin;
  const float length = direction.norm();
  direction /= length;
  const double resolution = tree.getResolution();
  int step[3];
  double t_max[3];
  double t_delta[3];
  octomap::OcTreeKey key = key_origin;
  for (int i = 0; i < 3; ++i) {
    step[i] = direction[i] > 0.0f ? 1 : (direction[i] < 0.0f ? -1 : 0);
    if (step[i] != 0) {
      const double border = tree.keyToCoord(key[i]) + static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (border - origin[i]) / direction[i];
      t_delta[i] = resolution / std::fabs(direction[i]);
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  for (;;) {
    const int dim = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    key[dim] = static_cast<octomap::key_type>(key[dim] + step[dim]);
    t_max[dim] += t_delta[dim];
    if (key == key_end) return;
    if (std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length) return;
    visit(key);
  }
}

}  // namespace cgrasp::world::detail
