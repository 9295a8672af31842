#include "cgrasp/lib/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cgrasp::lib {
namespace {

TEST(RigidTransform, AcceptsARotationAndTranslation) {
  Isometry3 x = Isometry3::Identity();
  x.rotate(Eigen::AngleAxisd(0.3, Vector3(1, 2, 3).normalized()));
  x.translation() = Vector3(0.1, -0.2, 0.9);
  auto r = rigid_transform_from_matrix(x.matrix());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_TRUE(r->isApprox(x));
}

TEST(RigidTransform, RejectsNaNScaleReflectionAndBadLastRow) {
  Matrix4 m = Matrix4::Identity();
  m(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rigid_transform_from_matrix(m).status().code(), ErrorCode::kInvalidArgument);

  m = Matrix4::Identity();
  m(0, 0) = 2.0;
  EXPECT_NE(rigid_transform_from_matrix(m).status().message().find("orthonormal"), std::string_view::npos);

  m = Matrix4::Identity();
  m(2, 2) = -1.0;
  EXPECT_NE(rigid_transform_from_matrix(m).status().message().find("reflection"), std::string_view::npos);

  m = Matrix4::Identity();
  m(3, 0) = 0.5;
  EXPECT_NE(rigid_transform_from_matrix(m).status().message().find("last row"), std::string_view::npos);
}

TEST(PoseFromQuaternion, ChecksNormAndFiniteness) {
  auto ok = pose_from_position_quaternion(Vector3(1, 2, 3), 0, 0, std::sin(0.5), std::cos(0.5));
  ASSERT_TRUE(ok.ok());
  EXPECT_NEAR(Eigen::AngleAxisd(ok->linear()).angle(), 1.0, 1e-12);
  EXPECT_EQ(pose_from_position_quaternion(Vector3(0, 0, 0), 0, 0, 0, 2).status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(pose_from_position_quaternion(Vector3(0, std::nan(""), 0), 0, 0, 0, 1).status().code(),
            ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace cgrasp::lib
