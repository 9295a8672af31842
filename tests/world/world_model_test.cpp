#include "cgrasp/world/world_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "cgrasp/lib/alloc_probe.hpp"
#include "synthetic_scene.hpp"

namespace cgrasp::world {
namespace {

using test::SyntheticScene;

WorldConfig scene_config(double resolution_m = 0.02) {
  WorldConfig c;
  c.resolution_m = resolution_m;
  c.workspace_min_W = lib::Vector3(-1.0, -1.0, -0.1);
  c.workspace_max_W = lib::Vector3(1.0, 1.0, 1.5);
  c.memory_cap_bytes = 256u << 20;
  return c;
}

std::unique_ptr<WorldModel> make(const WorldConfig& c) {
  auto model = WorldModel::create(c);
  EXPECT_TRUE(model.ok()) << model.status().to_string();
  return std::move(model).value();
}

TEST(WorldModel, SyntheticSceneGroundTruth) {
  const SyntheticScene scene = SyntheticScene::render();
  auto model = make(scene_config());
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  const IntegrationStats& s = model->last_stats();
  EXPECT_EQ(s.points_in, scene.points_C.size());
  EXPECT_GT(s.endpoint_voxels, 500u);

  // Every rendered point's voxel is occupied (the visible surfaces).
  std::size_t occupied = 0, total = 0;
  for (const Eigen::Vector3f& p_C : scene.points_C) {
    if (!p_C.allFinite()) continue;
    ++total;
    occupied += model->occupancy(scene.X_WC * p_C.cast<double>()) == Occupancy::kOccupied;
  }
  EXPECT_EQ(occupied, total);

  // On the optical axis: free from the camera to the sphere, unknown inside and behind it.
  const double front_x = scene.sphere_centre_W.x() - scene.sphere_radius_m;  // 0.05
  for (double x = -0.7; x < front_x - 0.05; x += 0.02) {
    EXPECT_EQ(model->occupancy({x, 0.0, 0.6}), Occupancy::kFree) << "x=" << x;
  }
  EXPECT_EQ(model->occupancy({front_x + 0.005, 0.0, 0.6}), Occupancy::kOccupied);
  for (double x = front_x + 0.05; x < scene.wall_x_W - 0.05; x += 0.02) {
    EXPECT_EQ(model->occupancy({x, 0.0, 0.6}), Occupancy::kUnknown) << "x=" << x;
  }
  // Beside the sphere the rays reach the wall: free in front of it, the wall occupied.
  EXPECT_EQ(model->occupancy({0.5, 0.45, 0.6}), Occupancy::kFree);
  EXPECT_EQ(model->occupancy({scene.wall_x_W + 0.005, 0.45, 0.6}), Occupancy::kOccupied);
  // Outside the camera's view (behind it) nothing is known.
  EXPECT_EQ(model->occupancy({-0.95, 0.0, 0.6}), Occupancy::kUnknown);

  const BoxOccupancy shadow =
      model->occupancy_in_box(Eigen::AlignedBox3d(Eigen::Vector3d(0.4, -0.04, 0.56), Eigen::Vector3d(0.8, 0.04, 0.64)));
  EXPECT_GT(shadow.unknown, 0u);
  EXPECT_EQ(shadow.free + shadow.occupied, 0u);
  EXPECT_TRUE(
      model->any_occupied_in_box(Eigen::AlignedBox3d(Eigen::Vector3d(0.0, -0.1, 0.5), Eigen::Vector3d(0.1, 0.1, 0.7))));
  EXPECT_FALSE(model->any_occupied_in_box(
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.6, -0.1, 0.5), Eigen::Vector3d(-0.2, 0.1, 0.7))));
}

TEST(WorldModel, MatchesStockInsertPointCloudOnOccupiedVoxels) {
  const SyntheticScene scene = SyntheticScene::render();
  WorldConfig c = scene_config();
  c.outside_points_clear = false;  // stock bounding-box semantics
  auto model = make(c);
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());

  octomap::OcTree stock(c.resolution_m);
  octomap::point3d bmin(-1.0f, -1.0f, -0.1f), bmax(1.0f, 1.0f, 1.5f);
  stock.setBBXMin(bmin);
  stock.setBBXMax(bmax);
  stock.useBBXLimit(true);
  octomap::Pointcloud cloud;
  for (const Eigen::Vector3f& p_C : scene.points_C) {
    if (!p_C.allFinite()) continue;
    const Eigen::Vector3d p = scene.X_WC * p_C.cast<double>();
    cloud.push_back(float(p.x()), float(p.y()), float(p.z()));
  }
  const lib::Vector3 o = scene.X_WC.translation();
  stock.insertPointCloud(cloud, octomap::point3d(float(o.x()), float(o.y()), float(o.z())), c.max_range_m,
                         /*lazy_eval=*/false, /*discretize=*/true);

  std::size_t stock_occupied = 0, both_occupied = 0, stock_free = 0, both_free = 0;
  for (auto it = stock.begin_leafs(); it != stock.end_leafs(); ++it) {
    // Pruned leaves cover several voxels: compare at their centre.
    const Occupancy ours = model->occupancy({it.getX(), it.getY(), it.getZ()});
    if (stock.isNodeOccupied(*it)) {
      ++stock_occupied;
      both_occupied += ours == Occupancy::kOccupied;
    } else {
      ++stock_free;
      both_free += ours == Occupancy::kFree;
    }
  }
  ASSERT_GT(stock_occupied, 500u);
  EXPECT_EQ(both_occupied, stock_occupied);
  EXPECT_GE(double(both_free) / double(stock_free), 0.99);
  std::size_t ours_occupied = 0;
  for (auto it = model->octree().begin_leafs(); it != model->octree().end_leafs(); ++it) {
    ours_occupied += model->octree().isNodeOccupied(*it);
  }
  EXPECT_EQ(ours_occupied, stock_occupied);
}

TEST(WorldModel, TracksOctomapMemoryUsageExactly) {
  auto model = make(scene_config());
  EXPECT_EQ(model->tree_bytes(), model->octree().memoryUsage());
  for (unsigned frame = 0; frame < 6; ++frame) {
    const SyntheticScene scene = SyntheticScene::render(640, 480, 0.01, frame + 1);
    ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
    EXPECT_EQ(model->tree_bytes(), model->octree().memoryUsage()) << "frame " << frame;
    EXPECT_GE(static_cast<std::int64_t>(model->last_stats().predicted_bytes), model->last_stats().tree_bytes_delta);
    EXPECT_LE(model->memory_usage_bytes(), model->config().memory_cap_bytes);
  }
}

TEST(WorldModel, RefusesAnUpdatePastTheMemoryCapAndKeepsTheMap) {
  const SyntheticScene scene = SyntheticScene::render();
  std::size_t buffers = 0, one_frame_tree = 0;
  {
    auto probe_model = make(scene_config());
    buffers = probe_model->buffer_bytes();
    ASSERT_TRUE(probe_model->integrate(scene.points_C, scene.X_WC).ok());
    one_frame_tree = probe_model->tree_bytes();
  }
  WorldConfig c = scene_config();
  c.memory_cap_bytes = buffers + one_frame_tree / 2;
  auto model = make(c);
  // A smaller frame (one row in eight) fits; the full one then would not.
  std::vector<Eigen::Vector3f> few(scene.points_C.begin() + 640 * 236, scene.points_C.begin() + 640 * 244);
  ASSERT_TRUE(model->integrate(few, scene.X_WC).ok());
  const std::size_t size_before = model->octree().size();
  const std::size_t bytes_before = model->memory_usage_bytes();
  const std::uint64_t generation_before = model->generation();
  const lib::Status refused = model->integrate(scene.points_C, scene.X_WC);
  EXPECT_EQ(refused.code(), lib::ErrorCode::kCapacityExceeded) << refused.to_string();
  EXPECT_EQ(model->octree().size(), size_before);
  EXPECT_EQ(model->memory_usage_bytes(), bytes_before);
  EXPECT_EQ(model->generation(), generation_before);
  EXPECT_LE(model->memory_usage_bytes(), c.memory_cap_bytes);
  EXPECT_EQ(model->tree_bytes(), model->octree().memoryUsage());
  // The refused frame left no marks behind: the small frame again gives the same result.
  ASSERT_TRUE(model->integrate(few, scene.X_WC).ok());
  EXPECT_EQ(model->occupancy(scene.X_WC * few[320].cast<double>()), Occupancy::kOccupied);
}

TEST(WorldModel, CapBelowItsOwnBuffersIsRefusedAtCreate) {
  WorldConfig c = scene_config();
  c.memory_cap_bytes = 1024;
  const auto model = WorldModel::create(c);
  EXPECT_EQ(model.status().code(), lib::ErrorCode::kCapacityExceeded);
}

TEST(WorldModel, BadPointsAreSkippedAndCounted) {
  auto model = make(scene_config());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<Eigen::Vector3f> points = {{nan, 0, 1}, {0, inf, 1},     {0, 0, -inf}, {0.1f, 0, -0.5f},
                                               {0, 0, 0},   {0, 0.1f, 0.8f}, {0, 0, 50.0f}};
  ASSERT_TRUE(model->integrate(points, lib::Isometry3::Identity()).ok());
  const IntegrationStats& s = model->last_stats();
  EXPECT_EQ(s.nan, 1u);
  EXPECT_EQ(s.infinite, 2u);
  EXPECT_EQ(s.behind_camera, 2u);
  EXPECT_EQ(s.beyond_range, 1u);
  EXPECT_EQ(s.endpoints, 1u);
  EXPECT_EQ(model->occupancy({0.0, 0.1, 0.8}), Occupancy::kOccupied);
  // The too-long ray is truncated at max_range but clears space inside the workspace.
  EXPECT_EQ(model->occupancy({0.0, 0.0, 1.0}), Occupancy::kFree);
}

TEST(WorldModel, EmptyFrameChangesNothing) {
  auto model = make(scene_config());
  const std::uint64_t generation = model->generation();
  EXPECT_TRUE(model->integrate({}, lib::Isometry3::Identity()).ok());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector3f> all_nan(100, Eigen::Vector3f(nan, nan, nan));
  EXPECT_TRUE(model->integrate(all_nan, lib::Isometry3::Identity()).ok());
  EXPECT_EQ(model->generation(), generation);
  EXPECT_EQ(model->octree().size(), 0u);
}

TEST(WorldModel, NonRigidPoseIsRejected) {
  auto model = make(scene_config());
  const std::vector<Eigen::Vector3f> points = {{0, 0, 1}};
  lib::Isometry3 scaled = lib::Isometry3::Identity();
  scaled.linear() *= 2.0;
  EXPECT_EQ(model->integrate(points, scaled).code(), lib::ErrorCode::kInvalidArgument);
  lib::Isometry3 sheared = lib::Isometry3::Identity();
  sheared.linear()(0, 1) = 0.3;
  EXPECT_EQ(model->integrate(points, sheared).code(), lib::ErrorCode::kInvalidArgument);
  lib::Isometry3 nan_pose = lib::Isometry3::Identity();
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(model->integrate(points, nan_pose).code(), lib::ErrorCode::kInvalidArgument);
  lib::Isometry3 far_away = lib::Isometry3::Identity();
  far_away.translation().x() = 1e6;
  EXPECT_EQ(model->integrate(points, far_away).code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(model->octree().size(), 0u);
}

TEST(WorldModel, FrameLargerThanConfiguredIsRefused) {
  WorldConfig c = scene_config();
  c.max_points_per_frame = 10;
  auto model = make(c);
  const std::vector<Eigen::Vector3f> points(11, Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(model->integrate(points, lib::Isometry3::Identity()).code(), lib::ErrorCode::kCapacityExceeded);
}

TEST(WorldModel, SelfFilterDropsRobotPointsButClearsTheirRays) {
  const SyntheticScene scene = SyntheticScene::render();
  auto model = make(scene_config());
  // A "link" covering the front of the sphere.
  const Capsule link{{0.1, 0.0, 0.5}, {0.1, 0.0, 0.7}, 0.12};
  ASSERT_TRUE(model->set_self_filter(std::span<const Capsule>(&link, 1)).ok());
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_GT(model->last_stats().self_filtered, 1000u);
  EXPECT_NE(model->occupancy({0.055, 0.0, 0.6}), Occupancy::kOccupied);
  EXPECT_EQ(model->occupancy({-0.3, 0.0, 0.6}), Occupancy::kFree);
  EXPECT_EQ(model->occupancy({scene.wall_x_W + 0.005, 0.45, 0.6}), Occupancy::kOccupied);

  std::vector<Capsule> too_many(model->config().max_robot_shapes + 1, link);
  EXPECT_EQ(model->set_self_filter(too_many).code(), lib::ErrorCode::kCapacityExceeded);
  const Capsule bad{{0, 0, 0}, {0, 0, 1}, -1.0};
  EXPECT_EQ(model->set_self_filter(std::span<const Capsule>(&bad, 1)).code(), lib::ErrorCode::kInvalidArgument);
}

TEST(WorldModel, SingleThreadGivesTheSameMap) {
  const SyntheticScene scene = SyntheticScene::render(640, 480, 0.005, 7);
  WorldConfig one = scene_config();
  one.threads = 1;
  auto a = make(one);
  auto b = make(scene_config());
  ASSERT_TRUE(a->integrate(scene.points_C, scene.X_WC).ok());
  ASSERT_TRUE(b->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_EQ(a->octree().size(), b->octree().size());
  std::size_t differ = 0;
  for (auto it = a->octree().begin_leafs(); it != a->octree().end_leafs(); ++it) {
    const octomap::OcTreeNode* n = b->octree().search(it.getKey(), it.getDepth());
    differ += n == nullptr || n->getLogOdds() != it->getLogOdds();
  }
  EXPECT_EQ(differ, 0u);
}

TEST(WorldModel, IntegratingMakesNoAllocationBesidesOctreeNodes) {
  const SyntheticScene scene = SyntheticScene::render(640, 480, 0.003, 3);
  auto model = make(scene_config());
  const Capsule link{{0.5, 0.5, 0.2}, {0.5, 0.5, 0.4}, 0.05};
  ASSERT_TRUE(model->set_self_filter(std::span<const Capsule>(&link, 1)).ok());
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  // Frame 2: the map grows (expansions of freshly pruned free space); every allocation is one
  // the octree reported making for its nodes.
  {
    lib::AllocationProbe probe(lib::AllocationProbe::Scope::kAllThreads);
    ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
    EXPECT_EQ(probe.allocations(), model->last_stats().octree_allocations);
  }
  // Once every voxel is saturated the same frame changes no structure: zero allocations.
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  lib::AllocationProbe probe(lib::AllocationProbe::Scope::kAllThreads);
  ASSERT_TRUE(model->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_EQ(model->last_stats().octree_allocations, 0u);
  EXPECT_EQ(probe.allocations(), 0u);
  EXPECT_GT(model->last_stats().free_voxels, 0u);
  // Queries and the self-filter setter do not allocate either.
  EXPECT_EQ(model->occupancy({0.0, 0.0, 0.6}), Occupancy::kFree);
  (void)model->occupancy_in_box(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0.2, 0.2, 0.7)));
  ASSERT_TRUE(model->set_self_filter(std::span<const Capsule>(&link, 1)).ok());
  EXPECT_EQ(probe.allocations(), 0u);
}

TEST(WorldModel, InsertOccupiedMarksKnownGeometryWithoutRays) {
  auto model = make(scene_config());
  std::vector<Eigen::Vector3f> box_face;
  for (float y = -0.2f; y <= 0.2f; y += 0.01f) {
    for (float z = 0.2f; z <= 0.6f; z += 0.01f) box_face.emplace_back(0.5f, y, z);
  }
  box_face.emplace_back(5.0f, 0.0f, 0.0f);  // outside the workspace
  ASSERT_TRUE(model->insert_occupied(box_face).ok());
  EXPECT_EQ(model->last_stats().outside_workspace, 1u);
  EXPECT_EQ(model->occupancy({0.5, 0.0, 0.4}), Occupancy::kOccupied);
  EXPECT_EQ(model->occupancy({0.3, 0.0, 0.4}), Occupancy::kUnknown);  // no ray cast
  EXPECT_EQ(model->tree_bytes(), model->octree().memoryUsage());
}

TEST(WorldConfig, RejectsBadValuesNamingTheField) {
  WorldConfig c;
  c.resolution_m = 0.0;
  EXPECT_NE(validate(c).message().find("resolution_m"), std::string_view::npos);
  c = WorldConfig{};
  c.workspace_min_W.x() = 2.0;
  EXPECT_EQ(validate(c).code(), lib::ErrorCode::kInvalidArgument);
  c = WorldConfig{};
  c.threads = 3;
  EXPECT_EQ(validate(c).code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_TRUE(validate(WorldConfig{}).ok());
}

TEST(WorldConfig, LoadsFromYaml) {
  auto reader = lib::ConfigReader::from_string(
      "resolution_m: 0.01\nworkspace_min_W: [-0.5, -0.5, 0]\nworkspace_max_W: [0.5, 0.5, 1]\n"
      "unknown_policy: free\nthreads: 1\n",
      "world.yaml");
  ASSERT_TRUE(reader.ok());
  WorldConfig c;
  ASSERT_TRUE(read_world_config(*reader, c).ok());
  EXPECT_DOUBLE_EQ(c.resolution_m, 0.01);
  EXPECT_EQ(c.unknown_policy, UnknownPolicy::kFree);
  EXPECT_EQ(c.threads, 1);
  auto bad = lib::ConfigReader::from_string("resolution_m: 0.01\nresolutoin: 3\n", "world.yaml");
  ASSERT_TRUE(bad.ok());
  EXPECT_FALSE(read_world_config(*bad, c).ok());
  auto bad_policy = lib::ConfigReader::from_string("unknown_policy: maybe\n", "world.yaml");
  ASSERT_TRUE(bad_policy.ok());
  const lib::Status st = read_world_config(*bad_policy, c);
  EXPECT_NE(st.message().find("unknown_policy"), std::string_view::npos) << st.to_string();
}

TEST(WorldConfig, ShadowPolicyAndDepthAreReadAndRangeChecked) {
  auto reader =
      lib::ConfigReader::from_string("unknown_policy: occupied_in_shadows\nshadow_depth_m: 0.2\n", "world.yaml");
  ASSERT_TRUE(reader.ok());
  WorldConfig c;
  ASSERT_TRUE(read_world_config(*reader, c).ok());
  EXPECT_EQ(c.unknown_policy, UnknownPolicy::kOccupiedInShadows);
  EXPECT_DOUBLE_EQ(c.shadow_depth_m, 0.2);
  EXPECT_EQ(to_string(c.unknown_policy), "occupied_in_shadows");
  auto too_deep = lib::ConfigReader::from_string("shadow_depth_m: 3\n", "world.yaml");
  ASSERT_TRUE(too_deep.ok());
  WorldConfig d;
  const lib::Status st = read_world_config(*too_deep, d);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("shadow_depth_m"), std::string_view::npos) << st.to_string();
}

}  // namespace
}  // namespace cgrasp::world
