// The known-object filter (WorldModel::set_known_objects): points on a known solid leave no
// occupied voxel and cast no shadow, points of what stands on it stay.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "cgrasp/world/world_model.hpp"
#include "known_object_filter.hpp"
#include "sphere_probe.hpp"
#include "synthetic_scene.hpp"
#include "table_scene.hpp"

namespace cgrasp::world {
namespace {

using test::cell_config;
using test::collides;
using test::occupied_beside_box;
using test::SyntheticScene;
using test::TableScene;

TEST(KnownObjectFilter, ATableTopLeavesNoOccupiedVoxelAndTheObjectOnItStays) {
  const TableScene scene = TableScene::render(0.004);
  ASSERT_GT(scene.points_C.size(), 100000u);

  // Without the filter the table top is a layer of occupied voxels.
  auto plain = std::move(WorldModel::create(cell_config())).value();
  ASSERT_TRUE(plain->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_GT(occupied_beside_box(*plain), 500u);
  EXPECT_EQ(plain->last_stats().known_object_filtered, 0u);

  auto model = std::move(WorldModel::create(cell_config())).value();
  const KnownObject table = scene.table();
  ASSERT_TRUE(model->set_known_objects(std::span<const KnownObject>(&table, 1)).ok());
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  const IntegrationStats& s = model->last_stats();
  EXPECT_EQ(occupied_beside_box(*model), 0u);
  // Every point within the margin (1 cm) of the table inside the workspace is counted, no other.
  std::uint64_t expected = 0;
  const Eigen::AlignedBox3d workspace(cell_config().workspace_min_W, cell_config().workspace_max_W);
  for (const Eigen::Vector3f& p_C : scene.points_C) {
    const lib::Vector3 p_W = scene.X_WC * p_C.cast<double>();
    if (workspace.contains(p_W) && p_W.z() <= 0.01 - 1e-5 && p_W.z() >= -0.05) ++expected;
  }
  EXPECT_NEAR(static_cast<double>(s.known_object_filtered), static_cast<double>(expected), 0.001 * expected);
  EXPECT_GT(s.known_object_filtered, 100000u);
  EXPECT_EQ(s.endpoints + s.known_object_filtered + s.outside_workspace + s.beyond_range + s.self_filtered + s.nan +
                s.infinite + s.behind_camera,
            s.points_in);

  // The box on the table: its faces seen from the camera stay occupied, down to its foot.
  EXPECT_EQ(model->occupancy({0.465, 0.0, 0.05}), Occupancy::kOccupied);   // front face (towards -x)
  EXPECT_EQ(model->occupancy({0.5, 0.0, 0.075}), Occupancy::kOccupied);    // top
  EXPECT_EQ(model->occupancy({0.465, 0.0, 0.015}), Occupancy::kOccupied);  // the foot's voxel
  // The rays to the table cleared the space above it.
  EXPECT_EQ(model->occupancy({0.3, 0.2, 0.05}), Occupancy::kFree);

  // In the planner's view (unknown collides in shadows): a 4 mm ball 6 mm above the table top
  // is free beside the box, the box itself and its hidden back still collide.
  const OctreeCollisionView view = model->collision_view(TargetInView::kObstacle);
  for (const lib::Vector3& p :
       {lib::Vector3(0.3, 0.2, 0.01), lib::Vector3(0.7, -0.3, 0.01), lib::Vector3(0.5, 0.3, 0.01)}) {
    EXPECT_FALSE(collides(view, p, 0.004)) << p.transpose();
  }
  EXPECT_TRUE(collides(view, {0.465, 0.0, 0.05}, 0.004));
  EXPECT_TRUE(collides(view, {0.51, 0.0, 0.04}, 0.004));  // inside the box: its unseen part, in its shadow
  const OctreeCollisionView plain_view = plain->collision_view(TargetInView::kObstacle);
  EXPECT_TRUE(collides(plain_view, {0.3, 0.2, 0.01}, 0.004));  // the voxel layer, without the filter
}

TEST(KnownObjectFilter, AFixturesSurfaceLeavesNoOccupiedVoxel) {
  // The wall of the synthetic scene as a known box fixture, 5 cm thick behind its face; the
  // sphere in front of it is sensed.
  const SyntheticScene scene = SyntheticScene::render(640, 480, 0.004, 3);
  WorldConfig c;
  c.workspace_min_W = lib::Vector3(-1.0, -1.0, -0.1);
  c.workspace_max_W = lib::Vector3(1.0, 1.0, 1.5);
  c.memory_cap_bytes = 256u << 20;
  auto model = std::move(WorldModel::create(c)).value();
  KnownObject wall;
  wall.shape = KnownObject::Shape::kBox;
  wall.X_WO.translation() = lib::Vector3(scene.wall_x_W + 0.025, 0.0, 0.6);
  wall.size_m = lib::Vector3(0.05, 2.0 * scene.wall_half_m, 2.0 * scene.wall_half_m);
  ASSERT_TRUE(model->set_known_objects(std::span<const KnownObject>(&wall, 1)).ok());
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_GT(model->last_stats().known_object_filtered, 50000u);
  const Eigen::AlignedBox3d around_wall(lib::Vector3(scene.wall_x_W - 0.04, -0.8, -0.1),
                                        lib::Vector3(scene.wall_x_W + 0.06, 0.8, 1.4));
  EXPECT_EQ(model->occupancy_in_box(around_wall).occupied, 0u);
  EXPECT_EQ(model->occupancy({0.055, 0.0, 0.6}), Occupancy::kOccupied);  // the sphere's front
  EXPECT_EQ(model->occupancy({0.5, 0.45, 0.6}), Occupancy::kFree);       // cleared up to the wall

  // Cleared, the filter keeps nothing out: the wall's voxels come back.
  model->clear_known_objects();
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_EQ(model->last_stats().known_object_filtered, 0u);
  EXPECT_GT(model->occupancy_in_box(around_wall).occupied, 1000u);
}

TEST(KnownObjectFilter, EachShapeHoldsItsSurfaceWithinTheMargin) {
  const double margin_m = 0.01;
  KnownObject box;
  box.X_WO = Eigen::Translation3d(1.0, 2.0, 3.0) * Eigen::AngleAxisd(0.7, lib::Vector3::UnitZ());
  box.size_m = lib::Vector3(0.2, 0.4, 0.1);
  const detail::KnownObjectF b = detail::KnownObjectF::from(box, margin_m);
  const auto in_box = [&](const lib::Vector3& p_O) { return b.contains((box.X_WO * p_O).cast<float>()); };
  EXPECT_TRUE(in_box({0.0, 0.0, 0.0}));
  EXPECT_TRUE(in_box({0.1 + 0.009, 0.0, 0.0}));
  EXPECT_FALSE(in_box({0.1 + 0.011, 0.0, 0.0}));
  EXPECT_TRUE(in_box({0.0, 0.2 + 0.009, 0.0}));
  EXPECT_FALSE(in_box({0.0, 0.2 + 0.011, 0.0}));
  // Past a corner the distance is to the corner: 7 mm out on two axes is 9.9 mm away.
  EXPECT_TRUE(in_box({0.107, 0.2, 0.05 + 0.007}));
  EXPECT_FALSE(in_box({0.108, 0.2, 0.05 + 0.008}));

  KnownObject post;
  post.shape = KnownObject::Shape::kCylinder;
  post.X_WO = Eigen::Translation3d(0.5, 0.0, 0.25) * Eigen::AngleAxisd(M_PI / 2, lib::Vector3::UnitX());
  post.radius_m = 0.03;
  post.length_m = 0.5;
  const detail::KnownObjectF c = detail::KnownObjectF::from(post, margin_m);
  const auto in_post = [&](const lib::Vector3& p_O) { return c.contains((post.X_WO * p_O).cast<float>()); };
  EXPECT_TRUE(in_post({0.0, 0.039, 0.2}));
  EXPECT_FALSE(in_post({0.0, 0.041, 0.2}));
  EXPECT_TRUE(in_post({0.0, 0.0, 0.259}));
  EXPECT_FALSE(in_post({0.0, 0.0, 0.261}));
  EXPECT_TRUE(in_post({0.028, 0.028, 0.0}));   // radius 39.6 mm
  EXPECT_FALSE(in_post({0.029, 0.029, 0.0}));  // radius 41.0 mm

  KnownObject ball;
  ball.shape = KnownObject::Shape::kSphere;
  ball.X_WO.translation() = lib::Vector3(-0.2, 0.1, 0.4);
  ball.radius_m = 0.05;
  const detail::KnownObjectF s = detail::KnownObjectF::from(ball, margin_m);
  EXPECT_TRUE(s.contains(Eigen::Vector3f(-0.2f, 0.1f, 0.459f)));
  EXPECT_FALSE(s.contains(Eigen::Vector3f(-0.2f, 0.1f, 0.461f)));
}

TEST(KnownObjectFilter, BadObjectsAndTooManyAreRefused) {
  auto model = std::move(WorldModel::create(cell_config())).value();
  KnownObject bad;
  bad.size_m = lib::Vector3(1.0, -1.0, 1.0);
  EXPECT_EQ(model->set_known_objects(std::span<const KnownObject>(&bad, 1)).code(), lib::ErrorCode::kInvalidArgument);
  KnownObject skewed;
  skewed.size_m = lib::Vector3::Ones();
  skewed.X_WO.linear()(0, 1) = 0.5;
  EXPECT_EQ(model->set_known_objects(std::span<const KnownObject>(&skewed, 1)).code(),
            lib::ErrorCode::kInvalidArgument);
  KnownObject far;
  far.size_m = lib::Vector3::Ones();
  far.X_WO.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(model->set_known_objects(std::span<const KnownObject>(&far, 1)).code(), lib::ErrorCode::kInvalidArgument);
  KnownObject good;
  good.size_m = lib::Vector3::Ones();
  const std::vector<KnownObject> too_many(model->config().max_known_objects + 1, good);
  EXPECT_EQ(model->set_known_objects(too_many).code(), lib::ErrorCode::kCapacityExceeded);

  WorldConfig c = cell_config();
  c.known_object_margin_m = 0.2;
  EXPECT_EQ(WorldModel::create(c).status().code(), lib::ErrorCode::kInvalidArgument);
  c = cell_config();
  c.max_known_objects = kMaxKnownObjects + 1;
  EXPECT_EQ(WorldModel::create(c).status().code(), lib::ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace cgrasp::world
