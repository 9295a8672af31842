#include "cgrasp/pipeline/capture_placement.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "../grasp/synthetic_cloud.hpp"

namespace cgrasp::pipeline {
namespace {

const Eigen::Vector3f kCamera_S(0.f, -0.5f, 0.6f);  // in the scene frame S: table z = 0
const lib::Vector3 kTarget_W(0.5, 0.1, 0.08);
constexpr double kAzimuthRad = std::numbers::pi;

// A cylinder on a table seen from kCamera_S, expressed in a capture frame F = X_FS * S, with the
// file's viewpoint at viewpoint_F.
hal::PcdCloud capture(const lib::Isometry3& X_FS, const lib::Vector3& viewpoint_F, bool with_table) {
  grasp::test::Cylinder cyl;
  cyl.cx = 0.05f;
  hal::PcdCloud cloud;
  for (const Eigen::Vector3f& p : grasp::test::cylinder_scene(cyl, kCamera_S, with_table)) {
    cloud.points.push_back((X_FS.cast<float>() * p));
  }
  cloud.width = static_cast<int>(cloud.points.size());
  cloud.height = 1;
  cloud.viewpoint = Eigen::Translation3d(viewpoint_F);
  return cloud;
}

lib::Isometry3 tilted_capture_frame() {
  lib::Isometry3 X = lib::Isometry3::Identity();
  X.linear() = (Eigen::AngleAxisd(0.6, lib::Vector3::UnitX()) * Eigen::AngleAxisd(-1.1, lib::Vector3::UnitZ()))
                   .toRotationMatrix();
  X.translation() = lib::Vector3(0.3, -0.2, 1.1);
  return X;
}

void expect_table_at_z0_and_cylinder_at_target(const hal::PcdCloud& cloud, const CapturePlacement& placed) {
  ASSERT_TRUE(placed.has_table);
  std::size_t on_table = 0, above = 0;
  Eigen::Vector3d cyl_sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : cloud.points) {
    const lib::Vector3 p_W = placed.X_WF * p.cast<double>();
    if (std::fabs(p_W.z()) < 0.003) {
      ++on_table;
    } else {
      EXPECT_GT(p_W.z(), 0.0) << "a point below the table";
      cyl_sum += p_W;
      ++above;
    }
  }
  EXPECT_GT(on_table, 1000u);
  ASSERT_GT(above, 100u);
  const lib::Vector3 c_W = cyl_sum / static_cast<double>(above);
  EXPECT_NEAR(c_W.x(), kTarget_W.x(), 0.02);  // the seen half's centroid is near the axis
  EXPECT_NEAR(c_W.y(), kTarget_W.y(), 0.02);
  // The sensor above the table, looking from the azimuth.
  const lib::Vector3 sensor_W = placed.X_WC().translation();
  EXPECT_GT(sensor_W.z(), 0.2);
  const double azimuth = std::atan2(sensor_W.y() - kTarget_W.y(), sensor_W.x() - kTarget_W.x());
  EXPECT_NEAR(std::remainder(azimuth - kAzimuthRad, 2.0 * std::numbers::pi), 0.0, 0.15);
}

TEST(CapturePlacement, ATiltedCaptureLandsOnTheCellTableWithItsObjectAtTheTarget) {
  const lib::Isometry3 X_FS = tilted_capture_frame();
  const hal::PcdCloud cloud = capture(X_FS, X_FS * kCamera_S.cast<double>(), true);
  grasp::GraspConfig config;
  auto placed = place_capture(cloud, config, kTarget_W, kAzimuthRad);
  ASSERT_TRUE(placed.ok()) << placed.status().to_string();
  EXPECT_FALSE(placed->sensor_estimated);
  EXPECT_TRUE(placed->p_sensor_F.isApprox(X_FS * kCamera_S.cast<double>(), 1e-6));
  expect_table_at_z0_and_cylinder_at_target(cloud, *placed);
}

TEST(CapturePlacement, AViewpointBelowTheTableIsReplacedByAnEstimateAbove) {
  const lib::Isometry3 X_FS = tilted_capture_frame();
  const hal::PcdCloud cloud = capture(X_FS, X_FS * lib::Vector3(0.0, 0.0, -0.4), true);  // a robot base under the table
  grasp::GraspConfig config;
  auto placed = place_capture(cloud, config, kTarget_W, kAzimuthRad);
  ASSERT_TRUE(placed.ok()) << placed.status().to_string();
  EXPECT_TRUE(placed->sensor_estimated);
  EXPECT_NE(placed->why_not_sensor.find("below the support plane"), std::string::npos) << placed->why_not_sensor;
  EXPECT_NEAR(placed->X_WC().translation().z(), config.estimated_camera_distance_m, 0.1);
  std::size_t on_table = 0;
  for (const Eigen::Vector3f& p : cloud.points) on_table += std::fabs((placed->X_WF * p.cast<double>()).z()) < 0.003;
  EXPECT_GT(on_table, 1000u);
}

TEST(CapturePlacement, ASegmentedObjectRestsOnItsLowestPoints) {
  const hal::PcdCloud cloud = capture(lib::Isometry3::Identity(), kCamera_S.cast<double>(), false);
  auto placed = place_capture(cloud, grasp::GraspConfig{}, kTarget_W, kAzimuthRad);
  ASSERT_TRUE(placed.ok()) << placed.status().to_string();
  EXPECT_FALSE(placed->has_table);
  double lowest = 1e9;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : cloud.points) {
    const lib::Vector3 p_W = placed->X_WF * p.cast<double>();
    lowest = std::min(lowest, p_W.z());
    sum += p_W;
  }
  EXPECT_NEAR(lowest, 0.0, 1e-6);
  EXPECT_NEAR(sum.x() / static_cast<double>(cloud.points.size()), kTarget_W.x(), 0.01);
  EXPECT_NEAR(sum.y() / static_cast<double>(cloud.points.size()), kTarget_W.y(), 0.01);
}

TEST(CapturePlacement, AClosedCloudWithoutTableOrSensorIsRefused) {
  grasp::test::Cylinder cyl;
  hal::PcdCloud cloud;
  cloud.points = cyl.surface(0.004f);
  cloud.width = static_cast<int>(cloud.points.size());
  cloud.viewpoint = Eigen::Translation3d(0.0, 0.0, 0.07);
  auto placed = place_capture(cloud, grasp::GraspConfig{}, kTarget_W, kAzimuthRad);
  ASSERT_FALSE(placed.ok());
  EXPECT_EQ(placed.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(placed.status().message().find("nothing tells where its sensor was"), std::string_view::npos);
}

}  // namespace
}  // namespace cgrasp::pipeline
