// The simulated controller's UR5 kinematics against an independent implementation (motion/'s
// RobotModel, built from the same published DH table by other code) and hand values.
#include "cgrasp/hal/sim/ur5_arm_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::hal::sim {
namespace {

const std::filesystem::path kRobots = CGRASP_MOTION_ROBOTS_DIR;

TEST(Ur5ArmModel, TcpPoseAtZeroIsUrsKnownPose) {
  // All joints at zero: the arm lies along -x of the base, TCP at (a2 + a3, -(d4 + d6), d1 - d5).
  const lib::Vector6 pose = ur5_tcp_pose(lib::Vector6::Zero());
  EXPECT_NEAR(pose[0], -0.81725, 1e-12);
  EXPECT_NEAR(pose[1], -0.19145, 1e-12);
  EXPECT_NEAR(pose[2], -0.005491, 1e-12);
}

TEST(Ur5ArmModel, TcpPoseAgreesWithMotionsForwardKinematicsWithinAMicrometre) {
  auto robot = motion::RobotModel::from_yaml(kRobots / "ur5.yaml");
  ASSERT_TRUE(robot.ok()) << robot.status().to_string();
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    lib::Vector6 q;
    for (int j = 0; j < 6; ++j) q[j] = angle(rng);
    const lib::Isometry3 x_be = robot->flange_pose(q);  // flange E (UR tool0) in the robot base B
    const lib::Vector6 pose = ur5_tcp_pose(q);
    EXPECT_LT((pose.head<3>() - x_be.translation()).norm(), 1e-6) << "q " << q.transpose();
    const lib::Matrix3 r = Eigen::AngleAxisd(pose.tail<3>().norm(), pose.tail<3>().normalized()).toRotationMatrix();
    EXPECT_LT((r - x_be.linear()).norm(), 1e-9);
    EXPECT_LE(pose.tail<3>().norm(), M_PI + 1e-12);  // UR's rotation vector: angle in [0, pi]
    EXPECT_LT((ur5_tcp_rotation(q) - x_be.linear()).norm(), 1e-9);
  }
}

TEST(Ur5ArmModel, SpeedsAreTheDerivativesOfThePoses) {
  const lib::Vector6 q = (lib::Vector6() << 0.3, -1.2, 1.4, -1.9, -1.5, 0.2).finished();
  const lib::Vector6 qd = (lib::Vector6() << 0.5, -0.2, 0.3, 0.1, -0.4, 0.6).finished();
  const double h = 1e-5;
  const lib::Vector6 v = ur5_tcp_speed(q, qd);
  const lib::Vector3 dp = (ur5_tcp_pose(q + qd * h).head<3>() - ur5_tcp_pose(q).head<3>()) / h;
  EXPECT_LT((v.head<3>() - dp).norm(), 1e-4);
  // omega: R(q + qd h) ~ (I + [omega]x h) R(q).
  const lib::Matrix3 dr = (ur5_tcp_rotation(q + qd * h) - ur5_tcp_rotation(q)) / h * ur5_tcp_rotation(q).transpose();
  EXPECT_LT((lib::Vector3(dr(2, 1), dr(0, 2), dr(1, 0)) - v.tail<3>()).norm(), 1e-4);
  const lib::Vector3 de = (ur5_elbow_position(q + qd * h) - ur5_elbow_position(q)) / h;
  EXPECT_LT((ur5_elbow_velocity(q, qd) - de).norm(), 1e-4);
  // The elbow: the end of the upper arm, 0.425 m from the shoulder joint's frame.
  EXPECT_NEAR((ur5_elbow_position(q) - lib::Vector3(0, 0, 0.089159)).norm(), 0.425, 1e-9);
}

TEST(Ur5ArmModel, HoldingTorqueIsLargestWithTheArmOutstretched) {
  const lib::Vector6 up = (lib::Vector6() << 0, -M_PI / 2, 0, -M_PI / 2, 0, 0).finished();
  const lib::Vector6 out = lib::Vector6::Zero();  // upper arm and forearm horizontal
  const lib::Vector6 tau_up = ur5_holding_torque_nm(up);
  const lib::Vector6 tau_out = ur5_holding_torque_nm(out);
  EXPECT_NEAR(tau_up[0], 0.0, 1e-9);  // gravity never turns the base
  EXPECT_NEAR(tau_out[0], 0.0, 1e-9);
  EXPECT_LT(std::abs(tau_up[1]), 1.0);  // upright: almost nothing to hold
  // Outstretched: the shoulder holds every link beyond it at up to 0.8 m, tens of N m.
  EXPECT_GT(std::abs(tau_out[1]), 40.0);
  EXPECT_LT(std::abs(tau_out[1]), 150.0);  // the UR5 shoulder's rated torque
  EXPECT_GT(std::abs(tau_out[1]), std::abs(tau_out[2]));
}

}  // namespace
}  // namespace cgrasp::hal::sim
