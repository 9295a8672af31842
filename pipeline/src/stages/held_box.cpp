#include "stages/held_box.hpp"

#include <limits>

#include <octomap/OcTree.h>

namespace cgrasp::pipeline::detail {
namespace {

// Each pass moves one face; a box has six, and a neighbour's voxels ask for one or two of them.
constexpr int kMaxFaceMoves = 64;

// The smallest face move of box that clears cube by clearance_m while box keeps points_W;
// false when none does.
bool clearing_move(Eigen::AlignedBox3d& box, const Eigen::AlignedBox3d& cube, const Eigen::AlignedBox3d& points_W,
                   double clearance_m) {
  double best_share = std::numeric_limits<double>::infinity();
  int best_axis = -1;
  bool best_max = false;
  double best_to = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double edge = box.max()[a] - box.min()[a];
    const double max_to = cube.min()[a] - clearance_m;  // the box's max face below the cube
    if (max_to >= points_W.max()[a] && max_to < box.max()[a] && (box.max()[a] - max_to) / edge < best_share) {
      best_share = (box.max()[a] - max_to) / edge;
      best_axis = a;
      best_max = true;
      best_to = max_to;
    }
    const double min_to = cube.max()[a] + clearance_m;  // the box's min face above the cube
    if (min_to <= points_W.min()[a] && min_to > box.min()[a] && (min_to - box.min()[a]) / edge < best_share) {
      best_share = (min_to - box.min()[a]) / edge;
      best_axis = a;
      best_max = false;
      best_to = min_to;
    }
  }
  if (best_axis < 0) return false;
  (best_max ? box.max() : box.min())[best_axis] = best_to;
  return true;
}

}  // namespace

Eigen::AlignedBox3d clear_of_observed(Eigen::AlignedBox3d held_W, const Eigen::AlignedBox3d& points_W,
                                      const world::OctreeCollisionView& observed, double clearance_m) {
  if (observed.empty()) return held_W;
  const octomap::OcTree& tree = *observed.octree;
  for (int move = 0; move < kMaxFaceMoves; ++move) {
    const Eigen::Vector3d lo = held_W.min().array() - clearance_m;
    const Eigen::Vector3d hi = held_W.max().array() + clearance_m;
    bool moved = false;
    const octomap::point3d bbx_lo(static_cast<float>(lo.x()), static_cast<float>(lo.y()), static_cast<float>(lo.z()));
    const octomap::point3d bbx_hi(static_cast<float>(hi.x()), static_cast<float>(hi.y()), static_cast<float>(hi.z()));
    for (auto it = tree.begin_leafs_bbx(bbx_lo, bbx_hi); it != tree.end_leafs_bbx() && !moved; ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      const double h = 0.5 * it.getSize();
      const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
      const Eigen::AlignedBox3d cube(c.array() - h, c.array() + h);
      // Within clearance_m of the box: the grown box and the cube overlap with some volume.
      const bool near = (cube.min().array() < hi.array()).all() && (cube.max().array() > lo.array()).all();
      moved = near && clearing_move(held_W, cube, points_W, clearance_m);
    }
    if (!moved) break;
  }
  return held_W;
}

}  // namespace cgrasp::pipeline::detail
