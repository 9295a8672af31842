#include "cgrasp/hal/ur/ur_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cgrasp::hal::ur {
namespace {

// At q = 0 the UR5's flange lies at (a2 + a3, -(d4 + d6), d1 - d5) with its z along -y of the
// base: the published table's zero pose.
TEST(UrKinematics, Ur5ZeroPoseIsThePublishedOne) {
  const lib::Isometry3 X = dh_frame(UrDhTable::ur5(), lib::Vector6::Zero());
  EXPECT_NEAR(X.translation().x(), -0.81725, 1e-9);
  EXPECT_NEAR(X.translation().y(), -0.19145, 1e-9);
  EXPECT_NEAR(X.translation().z(), -0.005491, 1e-9);
  EXPECT_NEAR(X.linear().col(2).y(), -1.0, 1e-12);
}

// Joint 1 turns the whole arm about the base's z.
TEST(UrKinematics, TheFirstJointTurnsTheArmAboutZ) {
  lib::Vector6 q = lib::Vector6::Zero();
  q[0] = M_PI / 2;
  const lib::Vector3 p = dh_frame(UrDhTable::ur5(), q).translation();
  EXPECT_NEAR(p.x(), 0.19145, 1e-9);
  EXPECT_NEAR(p.y(), -0.81725, 1e-9);
}

TEST(UrKinematics, PoseVectorsRoundTrip) {
  lib::Vector6 q;
  q << 0.1, -1.2, 1.3, -0.4, 0.5, 0.6;
  const lib::Isometry3 X = dh_frame(UrDhTable::ur5(), q);
  const lib::Vector6 pose = to_pose_vector(X);
  EXPECT_LE(pose.tail<3>().norm(), M_PI + 1e-12);
  EXPECT_TRUE(from_pose_vector(pose).isApprox(X, 1e-12));
  EXPECT_TRUE(from_pose_vector(lib::Vector6::Zero()).isApprox(lib::Isometry3::Identity()));
}

}  // namespace
}  // namespace cgrasp::hal::ur
