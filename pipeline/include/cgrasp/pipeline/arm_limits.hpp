// The arm's limit guard from the robot description: the joint limits that trajectories are
// time-parameterised within (motion::JointLimits, from the robot YAML) are the limits the
// arm's JointLimitGuard refuses targets beyond (hal::JointLimits, hal/arm.hpp), so the two come
// from one file. A guard looser than the description would let through what the planner never
// meant; a stricter one would refuse trajectories parameterised within the description.
//
// Units: rad, rad/s, rad/s^2. Real-time safety: both functions are noexcept and allocation-free
// (the error message is formatted into Status's fixed buffer).
#pragma once

#include "cgrasp/hal/arm.hpp"
#include "cgrasp/lib/status.hpp"
#include "cgrasp/motion/joint_types.hpp"

namespace cgrasp::pipeline {

// The description's position, velocity and acceleration limits, joint by joint.
[[nodiscard]] hal::JointLimits arm_limits_from(const motion::JointLimits& description) noexcept;

// ok when guard equals description joint by joint (relative tolerance 1e-12); otherwise
// kInvalidArgument naming the first joint and quantity that differ and both values.
[[nodiscard]] lib::Status check_arm_limits(const hal::JointLimits& guard,
                                           const motion::JointLimits& description) noexcept;

}  // namespace cgrasp::pipeline
