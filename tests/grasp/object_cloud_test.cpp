#include "cgrasp/grasp/object_cloud.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <span>
#include <vector>

#include "synthetic_cloud.hpp"

namespace cgrasp::grasp {
namespace {

const Eigen::Vector3f kCamera(0.f, -0.5f, 0.6f);

TEST(ObjectCloud, RemovesTheTableAndKeepsTheCylinder) {
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  GraspConfig config;
  ObjectCloud oc(config);
  ASSERT_TRUE(oc.crop(cloud, kCamera, lib::Deadline::never()).ok());
  ASSERT_TRUE(oc.downsample().ok());
  auto planes = oc.remove_planes(kCamera, true, lib::Deadline::never());
  ASSERT_TRUE(planes.ok()) << planes.status().to_string();
  ASSERT_GE(*planes, 1);
  EXPECT_NEAR(std::fabs(oc.planes()[0].n_F.z()), 1.f, 1e-3f);
  EXPECT_GT(oc.planes()[0].signed_distance(kCamera), 0.f);
  ASSERT_TRUE(oc.cluster(lib::Deadline::never()).ok());
  auto object = oc.select(0);
  ASSERT_TRUE(object.ok()) << object.status().to_string();
  ASSERT_GT(object->size(), 100u);
  for (const auto& p : *object) EXPECT_TRUE(cyl.contains(p, 0.005f)) << p.transpose();
}

TEST(ObjectCloud, NoTableMeansAlreadySegmented) {
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, false);
  GraspConfig config;
  ObjectCloud oc(config);
  ASSERT_TRUE(oc.crop(cloud, kCamera, lib::Deadline::never()).ok());
  ASSERT_TRUE(oc.downsample().ok());
  auto planes = oc.remove_planes(kCamera, true, lib::Deadline::never());
  ASSERT_TRUE(planes.ok());
  EXPECT_EQ(*planes, 0);  // the flat top (60 mm) is narrower than a table
  ASSERT_TRUE(oc.cluster(lib::Deadline::never()).ok());
  auto object = oc.select(0);
  ASSERT_TRUE(object.ok());
  EXPECT_GT(object->size(), 100u);
}

TEST(ObjectCloud, TargetPicksTheNearerCluster) {
  test::Cylinder a, b;
  b.cx = 0.15f;
  b.radius_m = 0.02f;
  auto cloud = test::cylinder_scene(a, kCamera, false);
  const auto second = test::cylinder_scene(b, kCamera, false);
  cloud.insert(cloud.end(), second.begin(), second.end());
  GraspConfig config;
  ObjectCloud oc(config);
  ASSERT_TRUE(oc.crop(cloud, kCamera, lib::Deadline::never()).ok());
  ASSERT_TRUE(oc.downsample().ok());
  ASSERT_TRUE(oc.remove_planes(kCamera, true, lib::Deadline::never()).ok());
  auto objects = oc.cluster(lib::Deadline::never());
  ASSERT_TRUE(objects.ok());
  EXPECT_EQ(*objects, 2u);
  auto object = oc.select(oc.nearest_cluster(Eigen::Vector3f(0.15f, 0.f, 0.05f)));
  ASSERT_TRUE(object.ok());
  for (const auto& p : *object) EXPECT_TRUE(b.contains(p, 0.005f));
}

TEST(ObjectCloud, ObjectsThatFitTheHandComeFirstAndNeighboursAreTheOthersNearby) {
  // A 200 mm box (more points, wider than the hand opens) and a 60 mm cylinder 0.3 m away.
  test::Cylinder cyl;
  cyl.cx = 0.3f;
  auto cloud = test::box_view({0.f, 0.f, 0.1f}, {0.1f, 0.1f, 0.1f}, kCamera);
  const auto second = test::cylinder_scene(cyl, kCamera, false);
  cloud.insert(cloud.end(), second.begin(), second.end());
  GraspConfig config;
  ObjectCloud oc(config);
  ASSERT_TRUE(oc.crop(cloud, kCamera, lib::Deadline::never()).ok());
  ASSERT_TRUE(oc.downsample().ok());
  ASSERT_TRUE(oc.remove_planes(kCamera, true, lib::Deadline::never()).ok());
  ASSERT_EQ(oc.cluster(lib::Deadline::never()).value_or(0), 2u);
  const std::span<const Cluster> objects = oc.clusters();
  EXPECT_TRUE(objects[0].fits_hand);
  EXPECT_FALSE(objects[1].fits_hand);
  EXPECT_GT(objects[1].points, objects[0].points);
  EXPECT_NEAR(objects[0].centroid_F.x(), 0.3f, 0.03f);
  // The box lies 0.14 m from the cylinder's bounds: out of reach at 0.1 m, within it at 0.2 m.
  ASSERT_TRUE(oc.gather_neighbours(0, 0.1f).ok());
  EXPECT_TRUE(oc.neighbours().empty());
  ASSERT_TRUE(oc.gather_neighbours(0, 0.2f).ok());
  EXPECT_GT(oc.neighbours().size(), 50u);
  for (const auto& p : oc.neighbours()) EXPECT_LT(p.x(), 0.11f);
}

TEST(ObjectCloud, WithoutAMeasuredCameraUpIsTheSideHoldingThePoints) {
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  GraspConfig config;
  ObjectCloud oc(config);
  const Eigen::Vector3f below(0.f, 0.f, -0.5f);  // a frame origin under the table
  ASSERT_TRUE(oc.crop(cloud, below, lib::Deadline::never()).ok());
  ASSERT_TRUE(oc.downsample().ok());
  ASSERT_TRUE(oc.remove_planes(below, false, lib::Deadline::never()).ok());
  ASSERT_GE(oc.planes().size(), 1u);
  EXPECT_GT(oc.planes()[0].n_F.z(), 0.99f);
  EXPECT_LT(oc.planes()[0].signed_distance(below), 0.f);
  EXPECT_GT(oc.view_cone_resultant(kCamera), 0.9f);
  EXPECT_LT(oc.view_cone_resultant(Eigen::Vector3f(0.f, 0.f, 0.07f)), 0.7f);  // inside the cylinder
}

// Nine boxes of equal height on a 3 x 3 grid: their tops lie in one plane whose inliers span
// 0.36 m, wider than a table must be, but they are nine separate patches, not a surface.
TEST(ObjectCloud, CoplanarTopsOfSeparateObjectsAreNotATable) {
  std::vector<Eigen::Vector3f> cloud;
  for (float x = -0.4f; x <= 0.4f; x += 0.004f) {
    for (float y = -0.4f; y <= 0.4f; y += 0.004f) cloud.emplace_back(x, y, 0.f);
  }
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      const auto box = test::box_view({0.15f * static_cast<float>(i), 0.15f * static_cast<float>(j), 0.025f},
                                      {0.03f, 0.03f, 0.025f}, kCamera);
      cloud.insert(cloud.end(), box.begin(), box.end());
    }
  }
  GraspConfig config;
  ASSERT_GE(config.max_planes, 2);
  ObjectCloud oc(config);
  ASSERT_TRUE(oc.crop(cloud, kCamera, lib::Deadline::never()).ok());
  ASSERT_TRUE(oc.downsample().ok());
  auto planes = oc.remove_planes(kCamera, true, lib::Deadline::never());
  ASSERT_TRUE(planes.ok()) << planes.status().to_string();
  EXPECT_EQ(*planes, 1);
  EXPECT_NEAR(oc.planes()[0].d, 0.f, 0.005f);
  auto objects = oc.cluster(lib::Deadline::never());
  ASSERT_TRUE(objects.ok()) << objects.status().to_string();
  EXPECT_EQ(*objects, 9u);
}

TEST(ObjectCloud, TypedErrors) {
  GraspConfig config;
  config.max_input_points = 100;
  ObjectCloud oc(config);
  const std::vector<Eigen::Vector3f> big(101, Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(oc.crop(big, Eigen::Vector3f::Zero(), lib::Deadline::never()).status().code(),
            lib::ErrorCode::kCapacityExceeded);
  const std::vector<Eigen::Vector3f> nan(50, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(oc.crop(nan, Eigen::Vector3f::Zero(), lib::Deadline::never()).status().code(),
            lib::ErrorCode::kInvalidArgument);
  const std::vector<Eigen::Vector3f> far(50, Eigen::Vector3f(0, 0, 9));
  EXPECT_EQ(oc.crop(far, Eigen::Vector3f::Zero(), lib::Deadline::never()).status().code(), lib::ErrorCode::kNotFound);
}

TEST(ObjectCloud, OnlyATableLeavesNothing) {
  std::vector<Eigen::Vector3f> table;
  for (float x = -0.3f; x <= 0.3f; x += 0.005f) {
    for (float y = -0.3f; y <= 0.3f; y += 0.005f) table.emplace_back(x, y, 0.f);
  }
  GraspConfig config;
  ObjectCloud oc(config);
  ASSERT_TRUE(oc.crop(table, kCamera, lib::Deadline::never()).ok());
  ASSERT_TRUE(oc.downsample().ok());
  EXPECT_EQ(oc.remove_planes(kCamera, true, lib::Deadline::never()).status().code(), lib::ErrorCode::kNotFound);
}

}  // namespace
}  // namespace cgrasp::grasp
