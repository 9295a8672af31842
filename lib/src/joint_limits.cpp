#include "cgrasp/lib/joint_limits.hpp"

#include <algorithm>
#include <cmath>

namespace cgrasp::lib {

namespace {
constexpr int kJoints = 6;
}  // namespace

bool JointLimits::contains(const Vector6& q) const noexcept {
  for (int i = 0; i < kJoints; ++i) {
    // Written so that NaN fails: comparisons with NaN are false.
    if (!(q[i] >= position_min_rad[i] && q[i] <= position_max_rad[i])) return false;
  }
  return true;
}

bool JointLimits::wrap_into(int joint, double angle_rad, double near_rad, double& wrapped_rad) const noexcept {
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

Status validate(const JointLimits& l) noexcept {
  for (int i = 0; i < kJoints; ++i) {
    if (!(l.position_min_rad[i] >= -kMaxJointPositionRad && l.position_max_rad[i] <= kMaxJointPositionRad) ||
        !(l.position_min_rad[i] < l.position_max_rad[i])) {
      return make_error(ErrorCode::kInvalidArgument,
                        "joint %d: position range [%g, %g] rad is empty or outside [%g, %g]", i, l.position_min_rad[i],
                        l.position_max_rad[i], -kMaxJointPositionRad, kMaxJointPositionRad);
    }
    if (!(l.velocity_max_rad_s[i] > 0.0 && l.velocity_max_rad_s[i] <= kMaxJointVelocityRadS)) {
      return make_error(ErrorCode::kInvalidArgument, "joint %d: velocity limit %g rad/s must lie in (0, %g]", i,
                        l.velocity_max_rad_s[i], kMaxJointVelocityRadS);
    }
    if (!(l.acceleration_max_rad_s2[i] > 0.0 && l.acceleration_max_rad_s2[i] <= kMaxJointAccelerationRadS2)) {
      return make_error(ErrorCode::kInvalidArgument, "joint %d: acceleration limit %g rad/s^2 must lie in (0, %g]", i,
                        l.acceleration_max_rad_s2[i], kMaxJointAccelerationRadS2);
    }
  }
  return Status::ok_status();
}

Status check_same_limits(const JointLimits& actual, const JointLimits& expected) noexcept {
  struct Quantity {
    const char* name;
    const char* unit;
    const Vector6& actual;
    const Vector6& expected;
  };
  const Quantity quantities[] = {
      {"position min", "rad", actual.position_min_rad, expected.position_min_rad},
      {"position max", "rad", actual.position_max_rad, expected.position_max_rad},
      {"velocity max", "rad/s", actual.velocity_max_rad_s, expected.velocity_max_rad_s},
      {"acceleration max", "rad/s^2", actual.acceleration_max_rad_s2, expected.acceleration_max_rad_s2},
  };
  for (const Quantity& q : quantities) {
    for (int j = 0; j < kJoints; ++j) {
      const double a = q.actual[j];
      const double b = q.expected[j];
      if (!(std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)))) {
        return make_error(ErrorCode::kInvalidArgument, "joint %d %s %g vs %g %s", j, q.name, a, b, q.unit);
      }
    }
  }
  return Status::ok_status();
}

}  // namespace cgrasp::lib
