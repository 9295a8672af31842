#include "cgrasp/hal/camera/pcd_replay.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "cgrasp/lib/alloc_probe.hpp"
#include "test_data.hpp"

namespace cgrasp::hal {
namespace {

namespace fs = std::filesystem;
using lib::ErrorCode;

class PcdReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cgrasp_replay_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    for (int i = 0; i < 3; ++i) {
      std::vector<Eigen::Vector3f> pts(4 * 2, Eigen::Vector3f(0.1f * i, 0, 1));
      pts[1] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
      lib::Isometry3 vp = lib::Isometry3::Identity();
      vp.translation() = lib::Vector3(0, 0, 0.01 * i);
      char name[16];
      std::snprintf(name, sizeof(name), "f%d.pcd", i);  // (GCC 12 warns falsely on string + here)
      files_.push_back(dir_ / name);
      ASSERT_TRUE(save_pcd(files_.back(), pts, {}, 4, 2, vp).ok());
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::vector<fs::path> files_;
};

TEST_F(PcdReplayTest, PlaysFilesInOrderThenEnds) {
  PcdReplay replay({files_, false, std::nullopt, {}, std::nullopt});
  ASSERT_TRUE(replay.configure().ok());
  EXPECT_EQ(replay.frame_count(), 3u);
  EXPECT_EQ(replay.intrinsics().width, 4);
  EXPECT_EQ(replay.intrinsics().height, 2);
  CameraFrame frame(replay.max_points());
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(replay.read(frame).ok());
    EXPECT_EQ(frame.width, 4);
    EXPECT_EQ(frame.height, 2);
    EXPECT_EQ(frame.sequence, static_cast<std::uint64_t>(i));
    EXPECT_FLOAT_EQ(frame.points_C[0].x(), 0.1f * i);
    EXPECT_TRUE(std::isnan(frame.points_C[1].x()));
    EXPECT_NEAR(frame.p_CV.z(), 0.01 * i, 1e-9);
    EXPECT_FALSE(frame.X_WC.has_value());
  }
  const lib::Status end = replay.read(frame);
  EXPECT_EQ(end.code(), ErrorCode::kUnavailable);
  EXPECT_NE(end.message().find("end of stream"), std::string_view::npos);
}

TEST_F(PcdReplayTest, LoopsWhenAskedAndSetsTheMountPose) {
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
  X_WC.translation() = lib::Vector3(1, 2, 3);
  PcdReplay replay({files_, true, X_WC, {}, std::nullopt});
  ASSERT_TRUE(replay.configure().ok());
  CameraFrame frame(8);
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(replay.read(frame).ok());
    EXPECT_FLOAT_EQ(frame.points_C[0].x(), 0.1f * (i % 3));
    ASSERT_TRUE(frame.X_WC.has_value());
    EXPECT_EQ(frame.X_WC->translation(), X_WC.translation());
  }
}

TEST_F(PcdReplayTest, ReadAllocatesNothing) {
  PcdReplay replay({files_, true, std::nullopt, {}, std::nullopt});
  ASSERT_TRUE(replay.configure().ok());
  CameraFrame frame(replay.max_points());
  ASSERT_TRUE(replay.read(frame).ok());
  lib::AllocationProbe probe;
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(replay.read(frame).ok());
  EXPECT_EQ(probe.allocations(), 0u);
}

TEST_F(PcdReplayTest, ErrorsAreTyped) {
  CameraFrame frame(8);
  PcdReplay none({{}, false, std::nullopt, {}, std::nullopt});
  EXPECT_EQ(none.read(frame).code(), ErrorCode::kFailedPrecondition);
  EXPECT_EQ(none.configure().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(none.state(), LifecycleState::kError);
  PcdReplay missing({{files_[0], dir_ / "absent.pcd"}, false, std::nullopt, {}, std::nullopt});
  const lib::Status s = missing.configure();
  EXPECT_EQ(s.code(), ErrorCode::kNotFound);
  EXPECT_NE(s.message().find("absent.pcd"), std::string_view::npos);
  std::ofstream(dir_ / "bad.pcd") << "not a cloud\n";
  PcdReplay bad({{dir_ / "bad.pcd"}, false, std::nullopt, {}, std::nullopt});
  EXPECT_EQ(bad.configure().code(), ErrorCode::kParseError);
  PcdReplay small({files_, false, std::nullopt, {}, std::nullopt});
  ASSERT_TRUE(small.configure().ok());
  CameraFrame tiny(3);
  EXPECT_EQ(small.read(tiny).code(), ErrorCode::kCapacityExceeded);
  ASSERT_TRUE(small.read(frame).ok());  // the stream position was kept
  EXPECT_FLOAT_EQ(frame.points_C[0].x(), 0.0f);
}

TEST_F(PcdReplayTest, ACaptureNotInItsSensorsFrameIsReExpressedInIt) {
  lib::Isometry3 X_CF = lib::Isometry3::Identity();
  X_CF.translation() = lib::Vector3(0.5, -0.25, 2.0);
  PcdReplay replay({files_, false, std::nullopt, {}, X_CF});
  ASSERT_TRUE(replay.configure().ok());
  CameraFrame frame;
  ASSERT_TRUE(replay.read(frame).ok());
  ASSERT_TRUE(replay.read(frame).ok());  // f1: points at (0.1, 0, 1), viewpoint (0, 0, 0.01)
  EXPECT_TRUE(frame.points_C[0].isApprox(Eigen::Vector3f(0.6f, -0.25f, 3.0f)));
  EXPECT_FALSE(frame.points_C[1].allFinite());  // the hole stays a hole
  EXPECT_TRUE(frame.p_CV.isZero());             // the sensor is C's origin
  lib::Isometry3 sheared = lib::Isometry3::Identity();
  sheared.linear()(0, 1) = 0.5;
  PcdReplay bad({files_, false, std::nullopt, {}, sheared});
  EXPECT_EQ(bad.configure().code(), ErrorCode::kInvalidArgument);
}

TEST(PcdReplayRealClouds, ReplaysTheOrganizedRealCaptures) {
  CGRASP_REQUIRE_DATA(mug, "clouds/pcl__table_scene_mug_stereo_textured.pcd");
  CGRASP_REQUIRE_DATA(milk, "clouds/pcl__milk_cartoon_all_small_clorox.pcd");
  PcdReplay replay({{mug, milk}, false, std::nullopt, {}, std::nullopt});
  ASSERT_TRUE(replay.configure().ok());
  CameraFrame frame;  // 640 x 480 by default
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(replay.read(frame).ok());
    EXPECT_TRUE(frame.organized());
    EXPECT_EQ(frame.points_C.size(), 640u * 480u);
  }
  EXPECT_EQ(replay.read(frame).code(), ErrorCode::kUnavailable);
}

}  // namespace
}  // namespace cgrasp::hal
