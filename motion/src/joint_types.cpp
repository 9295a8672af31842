#include "cgrasp/motion/joint_types.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cgrasp::motion {

bool JointLimits::contains(const JointVector& q) const noexcept {
  for (int i = 0; i < kNumJoints; ++i) {
    // Written so that NaN fails: comparisons with NaN are false.
    if (!(q[i] >= position_min_rad[i] && q[i] <= position_max_rad[i])) return false;
  }
  return true;
}

bool JointLimits::wrap_into(int joint, double angle_rad, double near_rad,
                            double& wrapped_rad) const noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  // Angles this close outside the range are its boundary (IK round-off at a +-2 pi limit).
  constexpr double kEdge_rad = 1e-12;
  if (!std::isfinite(angle_rad)) return false;
  const double lo = position_min_rad[joint];
  const double hi = position_max_rad[joint];
  const double k_min = std::ceil((lo - kEdge_rad - angle_rad) / kTwoPi);
  const double k_max = std::floor((hi + kEdge_rad - angle_rad) / kTwoPi);
  if (k_min > k_max) return false;
  double best = 0.0;
  for (double k = k_min; k <= k_max; k += 1.0) {
    const double a = std::clamp(angle_rad + kTwoPi * k, lo, hi);
    if (k == k_min || std::abs(a - near_rad) < std::abs(best - near_rad)) best = a;
  }
  wrapped_rad = best;
  return true;
}

lib::Status JointLimits::validate() const noexcept {
  for (int i = 0; i < kNumJoints; ++i) {
    if (!(position_min_rad[i] >= -kMaxJointPositionRad && position_max_rad[i] <= kMaxJointPositionRad) ||
        !(position_min_rad[i] < position_max_rad[i])) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "joint %d: position range [%g, %g] rad is empty or outside [%g, %g]", i,
                             position_min_rad[i], position_max_rad[i], -kMaxJointPositionRad, kMaxJointPositionRad);
    }
    if (!(velocity_max_rad_s[i] > 0.0 && velocity_max_rad_s[i] <= kMaxJointVelocityRadS)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "joint %d: velocity limit %g rad/s must lie in (0, %g]", i,
                             velocity_max_rad_s[i], kMaxJointVelocityRadS);
    }
    if (!(acceleration_max_rad_s2[i] > 0.0 && acceleration_max_rad_s2[i] <= kMaxJointAccelerationRadS2)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "joint %d: acceleration limit %g rad/s^2 must lie in (0, %g]", i,
                             acceleration_max_rad_s2[i], kMaxJointAccelerationRadS2);
    }
  }
  return lib::Status::ok_status();
}

lib::Status check_finite(const JointVector& q) noexcept {
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(q[i])) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "joint %d is not finite (%g)", i,
                             q[i]);
    }
  }
  return lib::Status::ok_status();
}

}  // namespace cgrasp::motion
