// The UR5 as the simulated controller reports it over RTDE. Kinematics: the TCP pose
// and speed in the controller's base frame B (DH frame 0: z up along joint 1, x as UR's base
// frame) the way UR's controller gives them, position [m] then rotation vector [rad] (axis times
// angle, angle in [0, pi]), and the elbow position. The TCP is the flange (UR's tool0: no TCP
// offset configured). DH parameters: Universal Robots' published UR5 table. Statics: the joint
// torques that hold the arm against gravity, from point masses (UR's published link masses, each
// at the middle of its link's DH segment): a simple model for the currents and moments RTDE reports.
//
// Frames: B base, E flange/TCP, L2 DH frame 2 (its origin lies on joint 3's axis: the elbow).
// Real-time safety: allocation-free, never throws.
#pragma once

#include "cgrasp/lib/frames.hpp"

namespace cgrasp::hal::sim {

// X_BE as [x, y, z, rx, ry, rz] (m, rad): UR's pose vector.
[[nodiscard]] lib::Vector6 ur5_tcp_pose(const lib::Vector6& q_rad) noexcept;
// The TCP's linear [m/s] and angular [rad/s] velocity in B at q moving at qd.
[[nodiscard]] lib::Vector6 ur5_tcp_speed(const lib::Vector6& q_rad, const lib::Vector6& qd_rad_s) noexcept;
// p_BL2: the elbow's position [m].
[[nodiscard]] lib::Vector3 ur5_elbow_position(const lib::Vector6& q_rad) noexcept;
// The elbow's velocity [m/s] in B.
[[nodiscard]] lib::Vector3 ur5_elbow_velocity(const lib::Vector6& q_rad, const lib::Vector6& qd_rad_s) noexcept;
// R_BE: the flange's orientation (for what a tool-mounted sensor measures).
[[nodiscard]] lib::Matrix3 ur5_tcp_rotation(const lib::Vector6& q_rad) noexcept;
// The torque [N m] each joint applies to hold the arm still at q (gravity along -z of B).
[[nodiscard]] lib::Vector6 ur5_holding_torque_nm(const lib::Vector6& q_rad) noexcept;

}  // namespace cgrasp::hal::sim
