// The held box kept clear of what the camera saw beside the object (stages/held_box.hpp): a box
// whose unseen part reaches into a neighbour's voxels stops 5 mm short of them, and never moves
// into the object's own points.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include <octomap/OcTree.h>

#include "../../pipeline/src/stages/held_box.hpp"
#include "cgrasp/world/world_model.hpp"

namespace cgrasp::pipeline::detail {
namespace {

constexpr double kClearanceM = 0.005;

// Points on a grid of 5 mm filling box_W (what insert_occupied makes voxels of).
std::vector<Eigen::Vector3f> filled(const Eigen::AlignedBox3d& box_W) {
  std::vector<Eigen::Vector3f> points;
  for (double x = box_W.min().x(); x <= box_W.max().x() + 1e-9; x += 0.005) {
    for (double y = box_W.min().y(); y <= box_W.max().y() + 1e-9; y += 0.005) {
      for (double z = box_W.min().z(); z <= box_W.max().z() + 1e-9; z += 0.005) {
        points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      }
    }
  }
  return points;
}

// The target's points (x 0.405..0.445) and a neighbour behind it (from x 0.505, in the voxels
// from x 0.50), both 2 cm voxels of a map.
struct Scene {
  std::unique_ptr<world::WorldModel> world;
  Eigen::AlignedBox3d target_points{Eigen::Vector3d(0.405, -0.025, 0.005), Eigen::Vector3d(0.445, 0.025, 0.095)};
  Eigen::AlignedBox3d neighbour{Eigen::Vector3d(0.505, -0.045, 0.005), Eigen::Vector3d(0.555, 0.045, 0.115)};
  // The box of the points and an unseen part reaching 0.53, grown by 1 cm.
  Eigen::AlignedBox3d held{Eigen::Vector3d(0.395, -0.035, 0.0), Eigen::Vector3d(0.54, 0.035, 0.105)};
};

Scene scene(bool target_set) {
  Scene s;
  s.world = std::move(world::WorldModel::create(world::WorldConfig{})).value();
  const std::vector<Eigen::Vector3f> target = filled(s.target_points);
  EXPECT_TRUE(s.world->insert_occupied(target).ok());
  EXPECT_TRUE(s.world->insert_occupied(filled(s.neighbour)).ok());
  if (target_set) {
    EXPECT_TRUE(s.world->set_target_points(target, 0.01).ok());
  }
  return s;
}

// The distance from box to the nearest colliding cube of view (0 when one meets it).
double gap_to_view(const Eigen::AlignedBox3d& box, const world::OctreeCollisionView& view) {
  double gap = 1.0;
  for (auto it = view.octree->begin_leafs(); it != view.octree->end_leafs(); ++it) {
    if (!view.octree->isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const Eigen::Vector3d lo = c.array() - h;
    const Eigen::Vector3d hi = c.array() + h;
    gap = std::min(gap, (lo - box.max()).cwiseMax(box.min() - hi).cwiseMax(0.0).norm());
  }
  return gap;
}

TEST(HeldBox, AnUnseenPartReachingIntoANeighbourStopsShortOfItsVoxels) {
  const Scene s = scene(true);
  const world::OctreeCollisionView observed = s.world->collision_view(world::TargetInView::kLeftOutObservedOnly);
  ASSERT_FALSE(observed.empty());
  ASSERT_EQ(gap_to_view(s.held, observed), 0.0) << "the held box meets the neighbour's voxels";
  const Eigen::AlignedBox3d clear = clear_of_observed(s.held, s.target_points, observed, kClearanceM);
  // The far face moved to 5 mm before the neighbour's first voxels (x 0.50); nothing else moved.
  EXPECT_NEAR(clear.max().x(), 0.50 - kClearanceM, 1e-9);
  EXPECT_EQ(clear.min(), s.held.min());
  EXPECT_EQ(clear.max().y(), s.held.max().y());
  EXPECT_EQ(clear.max().z(), s.held.max().z());
  EXPECT_GE(gap_to_view(clear, observed), kClearanceM - 1e-9);
  EXPECT_TRUE(clear.contains(s.target_points));
}

TEST(HeldBox, TheObjectsOwnPointsAreNeverCutOff) {
  // Without the target left out of the view, its own voxels are there too: the box keeps them
  // (every move that clears them cuts into the points) and still stops short of the neighbour.
  const Scene s = scene(false);
  const world::OctreeCollisionView observed = s.world->collision_view(world::TargetInView::kLeftOutObservedOnly);
  const Eigen::AlignedBox3d clear = clear_of_observed(s.held, s.target_points, observed, kClearanceM);
  EXPECT_TRUE(clear.contains(s.target_points));
  EXPECT_NEAR(clear.max().x(), 0.50 - kClearanceM, 1e-9);
  EXPECT_EQ(gap_to_view(clear, observed), 0.0) << "the object's own voxels stay in the box";
}

TEST(HeldBox, AnEmptyViewLeavesTheBoxAsItIs) {
  const Scene s = scene(true);
  const Eigen::AlignedBox3d clear = clear_of_observed(s.held, s.target_points, world::OctreeCollisionView{}, 0.005);
  EXPECT_EQ(clear.min(), s.held.min());
  EXPECT_EQ(clear.max(), s.held.max());
}

}  // namespace
}  // namespace cgrasp::pipeline::detail
