// Forward kinematics of a Universal Robots arm from its DH table, and UR's pose vectors.
//
// The flange pose X_BE in the controller's base frame B (DH frame 0: z up along joint 1, x as
// UR's base frame) by standard DH, Rz(theta) Tz(d) Tx(a) Rx(alpha) per joint, with the
// maker's published nominal table (a robot's factory calibration moves its real TCP by up to
// a few millimetres from it). A pose vector is UR's [x, y, z, rx, ry, rz] (m; rotation vector
// = axis times angle, angle in [0, pi]), as RTDE's actual_TCP_pose and URScript's p[...].
// Real-time safety: allocation-free, never throws.
#pragma once

#include <array>

#include "cgrasp/lib/frames.hpp"

namespace cgrasp::hal::ur {

struct UrDhTable {
  std::array<double, 6> d_m{};
  std::array<double, 6> a_m{};
  std::array<double, 6> alpha_rad{};
  [[nodiscard]] static UrDhTable ur5() noexcept;  // Universal Robots' published UR5 table
};

// X_B_Li: DH frame `joints` (0..6; 6 is the flange E) at q.
[[nodiscard]] lib::Isometry3 dh_frame(const UrDhTable& dh, const lib::Vector6& q_rad, int joints = 6) noexcept;
[[nodiscard]] lib::Vector6 to_pose_vector(const lib::Isometry3& X) noexcept;
[[nodiscard]] lib::Isometry3 from_pose_vector(const lib::Vector6& pose) noexcept;

}  // namespace cgrasp::hal::ur
