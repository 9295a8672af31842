#include <gtest/gtest.h>

#include <vector>

#include <octomap/OcTree.h>

#include "cgrasp/world/world_model.hpp"
#include "sphere_probe.hpp"
#include "synthetic_scene.hpp"

namespace cgrasp::world {
namespace {

using test::collides;
using test::SyntheticScene;

std::unique_ptr<WorldModel> scene_model(UnknownPolicy policy, double shadow_depth_m = 0.3) {
  WorldConfig c;
  c.unknown_policy = policy;
  c.shadow_depth_m = shadow_depth_m;
  auto model = std::move(WorldModel::create(c)).value();
  const SyntheticScene scene = SyntheticScene::render();
  EXPECT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  return model;
}

TEST(CollisionView, FreePolicyWrapsTheLiveTree) {
  auto model = scene_model(UnknownPolicy::kFree);
  const OctreeCollisionView view = model->collision_view();
  ASSERT_FALSE(view.empty());
  EXPECT_EQ(view.octree.get(), &model->octree());
  EXPECT_FALSE(view.unknown_is_occupied);
  EXPECT_DOUBLE_EQ(view.resolution_m, 0.02);
  // Tight bounds: the sphere's front and the wall, not the 2^16-voxel root box.
  EXPECT_LT(view.occupied_bounds_W.min().x(), 0.06);
  EXPECT_GT(view.occupied_bounds_W.min().x(), 0.0);
  EXPECT_GT(view.occupied_bounds_W.max().x(), 0.9);
  EXPECT_LT(view.occupied_bounds_W.max().x(), 0.96);
  EXPECT_LT(view.occupied_bounds_W.sizes().maxCoeff(), 2.0);

  EXPECT_TRUE(collides(view, {0.05, 0.0, 0.6}, 0.02));   // sphere's visible surface
  EXPECT_FALSE(collides(view, {-0.3, 0.0, 0.6}, 0.05));  // free space in front
  EXPECT_FALSE(collides(view, {0.6, 0.0, 0.6}, 0.05));   // shadow: unknown counts as free here
  // Cached: the same view until the map changes.
  EXPECT_EQ(model->collision_view().geometry.get(), view.geometry.get());
}

TEST(CollisionView, UnknownInsideTheWorkspaceCollidesByDefault) {
  auto model = scene_model(UnknownPolicy::kOccupiedInWorkspace);
  const OctreeCollisionView view = model->collision_view();
  EXPECT_TRUE(view.unknown_is_occupied);
  EXPECT_NE(view.octree.get(), &model->octree());
  EXPECT_TRUE(collides(view, {0.05, 0.0, 0.6}, 0.02));   // occupied
  EXPECT_TRUE(collides(view, {0.6, 0.0, 0.6}, 0.03));    // shadow behind the sphere: unknown
  EXPECT_TRUE(collides(view, {-0.95, 0.0, 0.6}, 0.02));  // behind the camera, never seen
  EXPECT_FALSE(collides(view, {-0.3, 0.0, 0.6}, 0.05));  // observed free
  EXPECT_FALSE(collides(view, {0.5, 0.45, 0.6}, 0.03));  // observed free beside the sphere
  EXPECT_FALSE(collides(view, {1.5, 0.0, 0.6}, 0.1));    // unknown outside the workspace
  EXPECT_TRUE(view.occupied_bounds_W.contains(Eigen::Vector3d(0.6, 0.0, 0.6)));
  EXPECT_LE(view.occupied_bounds_W.max().x(), 1.0 + 0.02);

  // A change of the map rebuilds the view.
  const SyntheticScene scene = SyntheticScene::render(160, 120);
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_GT(model->collision_view().map_generation, view.map_generation);
}

TEST(CollisionView, TargetObjectAndItsShadowDoNotBlock) {
  auto model = scene_model(UnknownPolicy::kOccupiedInWorkspace);
  const Eigen::AlignedBox3d object(Eigen::Vector3d(0.03, -0.17, 0.43), Eigen::Vector3d(0.37, 0.17, 0.77));
  ASSERT_TRUE(model->set_target_box(object).ok());
  const OctreeCollisionView view = model->collision_view();
  EXPECT_FALSE(collides(view, {0.05, 0.0, 0.6}, 0.02));   // the object's own surface
  EXPECT_FALSE(collides(view, {0.2, 0.0, 0.6}, 0.1));     // its unseen inside
  EXPECT_TRUE(collides(view, {0.6, 0.0, 0.6}, 0.03));     // the rest of the shadow still blocks
  EXPECT_TRUE(collides(view, {0.905, 0.45, 0.6}, 0.01));  // the wall still blocks
  EXPECT_TRUE(model->in_target({0.2, 0.0, 0.6}));
  EXPECT_EQ(model->occupancy({0.055, 0.0, 0.6}), Occupancy::kOccupied);  // the map is unchanged

  model->clear_target();
  EXPECT_TRUE(collides(model->collision_view(), {0.05, 0.0, 0.6}, 0.02));

  std::vector<Eigen::Vector3f> points = {{0.05f, -0.1f, 0.5f}, {0.3f, 0.1f, 0.7f}};
  ASSERT_TRUE(model->set_target_points(points, 0.05).ok());
  EXPECT_FALSE(collides(model->collision_view(), {0.05, 0.0, 0.6}, 0.02));
  EXPECT_EQ(model->set_target_box(Eigen::AlignedBox3d()).code(), lib::ErrorCode::kInvalidArgument);
}

TEST(CollisionView, TargetShadowBoxClearsOnlyNeverObservedVoxels) {
  auto model = scene_model(UnknownPolicy::kOccupiedInWorkspace);
  // From the sphere's front to past the wall, wider than the sphere's shadow, its lower part.
  const Eigen::AlignedBox3d shadow(Eigen::Vector3d(0.03, -0.5, 0.43), Eigen::Vector3d(0.97, 0.5, 0.62));
  ASSERT_TRUE(model->set_target_shadow_box(shadow).ok());
  const OctreeCollisionView view = model->collision_view();
  EXPECT_FALSE(collides(view, {0.6, 0.0, 0.5}, 0.03));                // the sphere's shadow: unknown, the target's
  EXPECT_TRUE(collides(view, {0.05, 0.0, 0.6}, 0.02));                // the sphere's seen surface still blocks
  EXPECT_TRUE(collides(view, {0.905, 0.45, 0.6}, 0.01));              // the seen wall inside the box still blocks
  EXPECT_TRUE(collides(view, {0.6, 0.0, 0.72}, 0.02));                // the shadow above the box still blocks
  EXPECT_EQ(model->occupancy({0.6, 0.0, 0.5}), Occupancy::kUnknown);  // the map is unchanged

  model->clear_target();
  EXPECT_TRUE(collides(model->collision_view(), {0.6, 0.0, 0.5}, 0.03));
  EXPECT_EQ(model->set_target_shadow_box(Eigen::AlignedBox3d()).code(), lib::ErrorCode::kInvalidArgument);
}

TEST(CollisionView, TargetAsObstacleViewKeepsTheObjectAndItsShadow) {
  // The transit to a pre-grasp plans against this view: the object and its shadow block it.
  auto model = scene_model(UnknownPolicy::kOccupiedInWorkspace);
  const Eigen::AlignedBox3d object(Eigen::Vector3d(0.03, -0.17, 0.43), Eigen::Vector3d(0.37, 0.17, 0.77));
  const Eigen::AlignedBox3d shadow(Eigen::Vector3d(0.03, -0.5, 0.43), Eigen::Vector3d(0.97, 0.5, 0.62));
  ASSERT_TRUE(model->set_target_box(object).ok());
  ASSERT_TRUE(model->set_target_shadow_box(shadow).ok());
  const OctreeCollisionView left_out = model->collision_view(TargetInView::kLeftOut);
  const OctreeCollisionView obstacle = model->collision_view(TargetInView::kObstacle);
  EXPECT_NE(left_out.geometry.get(), obstacle.geometry.get());
  EXPECT_FALSE(collides(left_out, {0.05, 0.0, 0.6}, 0.02));  // the object's surface
  EXPECT_TRUE(collides(obstacle, {0.05, 0.0, 0.6}, 0.02));
  EXPECT_FALSE(collides(left_out, {0.6, 0.0, 0.5}, 0.03));  // its shadow
  EXPECT_TRUE(collides(obstacle, {0.6, 0.0, 0.5}, 0.03));
  EXPECT_TRUE(collides(obstacle, {0.905, 0.45, 0.6}, 0.01));  // the wall blocks in both
  EXPECT_TRUE(collides(left_out, {0.905, 0.45, 0.6}, 0.01));
  // Each view is cached on its own, and one built before a target change keeps its content.
  EXPECT_EQ(model->collision_view(TargetInView::kObstacle).geometry.get(), obstacle.geometry.get());
  EXPECT_EQ(model->collision_view(TargetInView::kLeftOut).geometry.get(), left_out.geometry.get());
  model->clear_target();
  EXPECT_FALSE(collides(left_out, {0.05, 0.0, 0.6}, 0.02));
  EXPECT_TRUE(collides(model->collision_view(TargetInView::kLeftOut), {0.05, 0.0, 0.6}, 0.02));
}

TEST(CollisionView, RobotShapesAreKeptOutOfTheUnknownFill) {
  auto model = scene_model(UnknownPolicy::kOccupiedInWorkspace);
  const Capsule forearm{{-0.9, 0.5, 0.2}, {-0.9, 0.5, 0.8}, 0.06};  // behind the camera: unknown
  EXPECT_TRUE(collides(model->collision_view(), {-0.9, 0.5, 0.5}, 0.03));
  ASSERT_TRUE(model->set_self_filter(std::span<const Capsule>(&forearm, 1)).ok());
  EXPECT_FALSE(collides(model->collision_view(), {-0.9, 0.5, 0.5}, 0.03));
  EXPECT_TRUE(collides(model->collision_view(), {-0.9, -0.5, 0.5}, 0.03));
}

TEST(CollisionView, EmptyMapWithFreePolicyIsEmpty) {
  WorldConfig c;
  c.unknown_policy = UnknownPolicy::kFree;
  auto model = std::move(WorldModel::create(c)).value();
  EXPECT_TRUE(model->collision_view().empty());
}

TEST(CollisionView, ShadowPolicyBlocksWhatObservedSurfacesHideUpToTheDepth) {
  auto model = scene_model(UnknownPolicy::kOccupiedInShadows, 0.3);
  EXPECT_GT(model->last_stats().shadow_voxels, 0u);
  const OctreeCollisionView view = model->collision_view();
  EXPECT_FALSE(view.unknown_is_occupied);
  EXPECT_NE(view.octree.get(), &model->octree());
  EXPECT_TRUE(collides(view, {0.05, 0.0, 0.6}, 0.02));    // the sphere's visible surface
  EXPECT_TRUE(collides(view, {0.2, 0.0, 0.6}, 0.03));     // its hidden inside, 0.15 m behind it
  EXPECT_FALSE(collides(view, {0.7, 0.0, 0.6}, 0.03));    // 0.65 m behind the front: past the depth
  EXPECT_TRUE(collides(view, {0.95, 0.45, 0.6}, 0.005));  // behind the wall
  EXPECT_FALSE(collides(view, {-0.95, 0.0, 0.6}, 0.02));  // behind the camera: no surface hides it
  EXPECT_FALSE(collides(view, {-0.3, 0.0, 0.6}, 0.05));   // observed free

  // The same frame again marks nothing new; clear() forgets the shadows with the map.
  const SyntheticScene scene = SyntheticScene::render();
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_EQ(model->last_stats().shadow_voxels, 0u);
  model->clear();
  EXPECT_TRUE(model->collision_view().empty());
}

TEST(CollisionView, ShadowSeenFreeFromAnotherViewpointNoLongerBlocks) {
  auto model = scene_model(UnknownPolicy::kOccupiedInShadows, 0.6);
  // Probes at voxel centres (odd multiples of 1 cm), so that each touches one voxel.
  EXPECT_TRUE(collides(model->collision_view(), {0.61, 0.01, 0.61}, 0.005));  // 0.56 m behind the front
  // A second camera at (0.61, -0.79, 0.61) looking along W +y sees a point at y = 0.51 through it.
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
  X_WC.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // C x = W x, C y = -W z, C z = W y
  X_WC.translation() = lib::Vector3(0.61, -0.79, 0.61);
  const std::vector<Eigen::Vector3f> points_C = {{0.0f, 0.0f, 1.3f}};
  ASSERT_TRUE(model->integrate(points_C, X_WC).ok());
  EXPECT_EQ(model->occupancy({0.61, 0.01, 0.61}), Occupancy::kFree);
  EXPECT_FALSE(collides(model->collision_view(), {0.61, 0.01, 0.61}, 0.005));
  EXPECT_TRUE(collides(model->collision_view(), {0.61, 0.61, 0.61}, 0.005));  // the new point's shadow
}

TEST(CollisionView, ShadowPolicyLeavesTheTargetsHiddenPartOut) {
  auto model = scene_model(UnknownPolicy::kOccupiedInShadows, 0.3);
  const Eigen::AlignedBox3d object(Eigen::Vector3d(0.03, -0.17, 0.43), Eigen::Vector3d(0.37, 0.17, 0.77));
  const Eigen::AlignedBox3d shadow(Eigen::Vector3d(0.03, -0.5, 0.43), Eigen::Vector3d(0.97, 0.5, 0.62));
  ASSERT_TRUE(model->set_target_box(object).ok());
  ASSERT_TRUE(model->set_target_shadow_box(shadow).ok());
  EXPECT_FALSE(collides(model->collision_view(TargetInView::kLeftOut), {0.2, 0.0, 0.6}, 0.03));
  EXPECT_FALSE(collides(model->collision_view(TargetInView::kLeftOut), {0.5, 0.0, 0.55}, 0.01));
  EXPECT_TRUE(collides(model->collision_view(TargetInView::kObstacle), {0.2, 0.0, 0.6}, 0.03));
  // Behind the wall, above the shadow box.
  EXPECT_TRUE(collides(model->collision_view(TargetInView::kLeftOut), {0.95, 0.45, 0.69}, 0.005));
}

TEST(CollisionView, ObservedOnlyViewHoldsWhatTheCameraSawOccupiedOutsideTheTarget) {
  // The object in the hand meets this view: sensed obstacles, never its own hidden part.
  auto model = scene_model(UnknownPolicy::kOccupiedInShadows, 0.3);
  const Eigen::AlignedBox3d object(Eigen::Vector3d(0.03, -0.17, 0.43), Eigen::Vector3d(0.37, 0.17, 0.77));
  const Eigen::AlignedBox3d shadow(Eigen::Vector3d(0.03, -0.5, 0.43), Eigen::Vector3d(0.97, 0.5, 0.62));
  ASSERT_TRUE(model->set_target_box(object).ok());
  ASSERT_TRUE(model->set_target_shadow_box(shadow).ok());
  const OctreeCollisionView observed = model->collision_view(TargetInView::kLeftOutObservedOnly);
  ASSERT_FALSE(observed.empty());
  EXPECT_FALSE(observed.unknown_is_occupied);
  EXPECT_FALSE(collides(observed, {0.05, 0.0, 0.6}, 0.02));  // the object's surface: the target box
  EXPECT_FALSE(collides(observed, {0.2, 0.0, 0.6}, 0.03));   // its hidden inside
  // The wall the camera saw, inside the shadow box and above it, collides; the never-observed
  // voxels behind it, which the approach view holds above the shadow box, do not.
  EXPECT_TRUE(collides(observed, {0.905, 0.3, 0.5}, 0.01));
  EXPECT_TRUE(collides(observed, {0.905, 0.45, 0.69}, 0.01));
  EXPECT_TRUE(collides(model->collision_view(TargetInView::kLeftOut), {0.95, 0.45, 0.69}, 0.005));
  EXPECT_FALSE(collides(observed, {0.95, 0.45, 0.69}, 0.005));
  // Every colliding cube is an occupied voxel of the map outside the target box.
  for (auto it = observed.octree->begin_leafs(); it != observed.octree->end_leafs(); ++it) {
    if (!observed.octree->isNodeOccupied(*it)) continue;
    const double h = 0.5 * it.getSize() - 1e-6;
    for (int k = 0; k < 8; ++k) {
      const lib::Vector3 p(it.getX() + ((k & 1) ? h : -h), it.getY() + ((k & 2) ? h : -h),
                           it.getZ() + ((k & 4) ? h : -h));
      ASSERT_EQ(model->occupancy(p), Occupancy::kOccupied) << p.transpose() << " in a cube of " << it.getSize();
      ASSERT_FALSE(object.contains(p)) << p.transpose();
    }
  }
  // Cached on its own, apart from the other two views.
  EXPECT_EQ(model->collision_view(TargetInView::kLeftOutObservedOnly).geometry.get(), observed.geometry.get());
  EXPECT_NE(model->collision_view(TargetInView::kLeftOut).geometry.get(), observed.geometry.get());
  EXPECT_NE(model->collision_view(TargetInView::kObstacle).geometry.get(), observed.geometry.get());
}

TEST(CollisionView, ObservedOnlyViewLeavesUnknownFreeUnderEveryPolicy) {
  auto model = scene_model(UnknownPolicy::kOccupiedInWorkspace);
  // Behind the camera: never observed, occupied for the planner's views.
  EXPECT_TRUE(collides(model->collision_view(), {-0.9, 0.5, 0.5}, 0.03));
  const OctreeCollisionView observed = model->collision_view(TargetInView::kLeftOutObservedOnly);
  EXPECT_FALSE(observed.unknown_is_occupied);
  EXPECT_FALSE(collides(observed, {-0.9, 0.5, 0.5}, 0.03));
  EXPECT_TRUE(collides(observed, {0.05, 0.0, 0.6}, 0.02));  // no target set: the sphere collides
  // With no target and no self-filter it is the live map itself.
  EXPECT_EQ(observed.octree.get(), &model->octree());
}

// With every observed voxel left out (the target's box) only shadow voxels collide: the view
// holds nothing else, however far from them (an empty first pass must not leave the tree's
// root to read as a pruned leaf, whose expansion would make every sibling cube occupied).
TEST(CollisionView, ShadowsAloneAddNoCubesBesideThem) {
  WorldConfig c;
  c.unknown_policy = UnknownPolicy::kOccupiedInShadows;
  c.shadow_depth_m = 0.3;
  auto model = std::move(WorldModel::create(c)).value();
  // One point 0.51 m in front of a camera at W's origin looking along +z.
  const std::vector<Eigen::Vector3f> points_C = {{0.01f, 0.01f, 0.51f}};
  ASSERT_TRUE(model->integrate(points_C, lib::Isometry3::Identity()).ok());
  ASSERT_GT(model->last_stats().shadow_voxels, 0u);
  ASSERT_TRUE(
      model->set_target_box(Eigen::AlignedBox3d(Eigen::Vector3d(0.0, 0.0, 0.5), Eigen::Vector3d(0.02, 0.02, 0.52)))
          .ok());
  const OctreeCollisionView view = model->collision_view(TargetInView::kLeftOut);
  ASSERT_FALSE(view.empty());
  EXPECT_TRUE(collides(view, {0.01, 0.01, 0.65}, 0.005));   // behind the point
  EXPECT_FALSE(collides(view, {0.01, 0.01, 0.51}, 0.005));  // the point itself: left out
  EXPECT_FALSE(collides(view, {0.01, 0.01, 0.95}, 0.005));  // past the shadow depth
  EXPECT_FALSE(collides(view, {0.11, 0.01, 0.65}, 0.005));  // beside the shadow
  EXPECT_FALSE(collides(view, {-0.5, -0.5, 0.2}, 0.005));   // another octant of the map
  // Every collidable cube is a shadow voxel or a merge of them, inside the view's bounds.
  for (auto it = view.octree->begin_leafs(); it != view.octree->end_leafs(); ++it) {
    if (!view.octree->isNodeOccupied(*it)) continue;
    const Eigen::Vector3d centre(it.getX(), it.getY(), it.getZ());
    EXPECT_TRUE(view.occupied_bounds_W.contains(centre))
        << "an occupied cube of " << it.getSize() << " m at " << centre.transpose() << " outside the shadows";
  }
}

}  // namespace
}  // namespace cgrasp::world
