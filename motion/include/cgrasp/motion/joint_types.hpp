// Joint-space types of a 6-axis arm: a joint vector and the joint limits (lib::JointLimits).
//
// Units: positions in rad, velocities in rad/s, accelerations in rad/s^2. Joint i is the i-th
// joint from the base (UR order: shoulder pan, shoulder lift, elbow, wrist 1, wrist 2, wrist 3).
// Real-time safety: every function here is allocation-free and noexcept.
#pragma once

#include <Eigen/Core>

#include "cgrasp/lib/joint_limits.hpp"
#include "cgrasp/lib/status.hpp"

namespace cgrasp::motion {

inline constexpr int kNumJoints = 6;
using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

// The joint limits are lib's (lib/joint_limits.hpp), the same type as the arm's limit guard
// holds (hal/arm.hpp).
using lib::JointLimits;
using lib::kMaxJointAccelerationRadS2;
using lib::kMaxJointPositionRad;
using lib::kMaxJointVelocityRadS;

// kInvalidArgument naming the first non-finite joint, ok otherwise.
[[nodiscard]] lib::Status check_finite(const JointVector& q) noexcept;

// Step i of `steps` along the segment a-b: a + (b - a) i / steps, as OMPL's
// RealVectorStateSpace::interpolate computes it, and b itself at i = steps (a + (b - a) may
// round past a b that lies on a joint limit).
[[nodiscard]] inline JointVector segment_step(const JointVector& a, const JointVector& b, int i, int steps) noexcept {
  return i == steps ? b : JointVector(a + (b - a) * (static_cast<double>(i) / steps));
}

}  // namespace cgrasp::motion
