// Joint-space types of a 6-axis arm: a joint vector and the joint limits.
//
// Units: positions in rad, velocities in rad/s, accelerations in rad/s^2. Joint i is the i-th
// joint from the base (UR order: shoulder pan, shoulder lift, elbow, wrist 1, wrist 2, wrist 3).
// Real-time safety: every function here is allocation-free and noexcept.
#pragma once

#include <numbers>

#include <Eigen/Core>

#include "cgrasp/lib/status.hpp"

namespace cgrasp::motion {

inline constexpr int kNumJoints = 6;
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

// Bounds of any joint limit a robot description may give: two turns either way (a UR joint
// turns +-2 pi), and rates far above any arm's.
inline constexpr double kMaxJointPositionRad = 4.0 * std::numbers::pi;
inline constexpr double kMaxJointVelocityRadS = 100.0;
inline constexpr double kMaxJointAccelerationRadS2 = 10000.0;

struct JointLimits {
  JointVector position_min_rad = JointVector::Constant(-6.283185307179586);
  JointVector position_max_rad = JointVector::Constant(6.283185307179586);
  JointVector velocity_max_rad_s = JointVector::Constant(3.14159);
  JointVector acceleration_max_rad_s2 = JointVector::Constant(3.14159);

  // True when q is finite and min <= q_i <= max for every joint.
  [[nodiscard]] bool contains(const JointVector& q) const noexcept;

  // Maps angle onto the representative angle + 2 pi k that lies within joint i's range,
  // choosing the one closest to `near` when several do (e.g. joints with +-2 pi range).
  // Returns false when no representative lies within the range.
  [[nodiscard]] bool wrap_into(int joint, double angle_rad, double near_rad,
                               double& wrapped_rad) const noexcept;

  // ok when min < max within +-kMaxJointPositionRad, velocity in (0, kMaxJointVelocityRadS],
  // acceleration in (0, kMaxJointAccelerationRadS2]; kInvalidArgument otherwise.
  [[nodiscard]] lib::Status validate() const noexcept;
};

// kInvalidArgument naming the first non-finite joint, ok otherwise.
[[nodiscard]] lib::Status check_finite(const JointVector& q) noexcept;

}  // namespace cgrasp::motion
