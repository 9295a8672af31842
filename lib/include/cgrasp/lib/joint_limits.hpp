// JointLimits: the position, velocity and acceleration limits of a 6-joint arm, joint by joint
// in the robot's order (UR: base, shoulder, elbow, wrist 1, wrist 2, wrist 3). One definition
// for the robot description that trajectories are parameterised within (motion/robot_model.hpp)
// and the arm's JointLimitGuard that refuses targets beyond them (hal/arm.hpp), so that a cell
// sets its guard from its description by assignment.
//
// Units: positions in rad, velocities in rad/s, accelerations in rad/s^2.
// Real-time safety: every function here is allocation-free and noexcept (an error message is
// formatted into Status's fixed buffer).
#pragma once

#include <numbers>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/status.hpp"

namespace cgrasp::lib {

// Bounds of any joint limit a robot description may give: two turns either way (a UR joint
// turns +-2 pi), and rates far above any arm's.
inline constexpr double kMaxJointPositionRad = 4.0 * std::numbers::pi;
inline constexpr double kMaxJointVelocityRadS = 100.0;
inline constexpr double kMaxJointAccelerationRadS2 = 10000.0;

struct JointLimits {
  Vector6 position_min_rad = Vector6::Constant(-2.0 * std::numbers::pi);
  Vector6 position_max_rad = Vector6::Constant(2.0 * std::numbers::pi);
  Vector6 velocity_max_rad_s = Vector6::Constant(std::numbers::pi);
  Vector6 acceleration_max_rad_s2 = Vector6::Constant(15.0);

  // The defaults: a UR5 (CB3 and e-Series), every joint +-360 deg, 180 deg/s. UR publishes no
  // joint acceleration limit; 15 rad/s^2 is the magnitude its drivers use for stopj/servoj.
  [[nodiscard]] static JointLimits ur5() noexcept { return {}; }

  // True when q is finite and min <= q_i <= max for every joint.
  [[nodiscard]] bool contains(const Vector6& q) const noexcept;

  // Maps angle onto the representative angle + 2 pi k that lies within joint i's range,
  // choosing the one closest to `near` when several do (e.g. joints with +-2 pi range).
  // Returns false when no representative lies within the range.
  [[nodiscard]] bool wrap_into(int joint, double angle_rad, double near_rad, double& wrapped_rad) const noexcept;
};

// ok when min < max within +-kMaxJointPositionRad, velocity in (0, kMaxJointVelocityRadS],
// acceleration in (0, kMaxJointAccelerationRadS2] (a NaN fails); kInvalidArgument naming the
// joint otherwise.
[[nodiscard]] Status validate(const JointLimits& limits) noexcept;

// ok when actual equals expected joint by joint (relative tolerance 1e-12); otherwise
// kInvalidArgument naming the first joint and quantity that differ and both values.
[[nodiscard]] Status check_same_limits(const JointLimits& actual, const JointLimits& expected) noexcept;

}  // namespace cgrasp::lib
