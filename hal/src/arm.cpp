#include "cgrasp/hal/arm.hpp"

#include <algorithm>
#include <cmath>

namespace cgrasp::hal {

using lib::ErrorCode;
using lib::Status;

std::string_view to_string(ArmSafety s) noexcept {
  switch (s) {
    case ArmSafety::kNormal: return "normal";
    case ArmSafety::kReduced: return "reduced";
    case ArmSafety::kProtectiveStop: return "protective_stop";
    case ArmSafety::kSafeguardStop: return "safeguard_stop";
    case ArmSafety::kEmergencyStop: return "emergency_stop";
    case ArmSafety::kFault: return "fault";
    case ArmSafety::kUnknown: return "unknown";
  }
  return "unknown";
}

void JointLimitGuard::reset(const lib::Vector6& q_rad) noexcept {
  last_q_ = q_rad;
  last_v_.setZero();
  seeded_ = true;
}

Status JointLimitGuard::check(const lib::Vector6& q) const noexcept {
  if (!seeded_) return Status(ErrorCode::kFailedPrecondition, "limit guard not seeded with the measured position");
  if (!q.allFinite()) return Status(ErrorCode::kInvalidArgument, "target has a non-finite joint angle");
  // A tiny relative slack so that a trajectory parameterised exactly at the limit passes.
  constexpr double kSlack = 1.0 + 1e-9;
  for (int j = 0; j < kArmJoints; ++j) {
    if (q[j] < limits_.position_min_rad[j] || q[j] > limits_.position_max_rad[j]) {
      return lib::make_error(ErrorCode::kOutOfRange, "joint %d: position %.6f rad outside [%.6f, %.6f]", j, q[j],
                             limits_.position_min_rad[j], limits_.position_max_rad[j]);
    }
    const double v = (q[j] - last_q_[j]) / period_s_;
    if (std::abs(v) > limits_.velocity_max_rad_s[j] * kSlack) {
      return lib::make_error(ErrorCode::kOutOfRange, "joint %d: velocity %.4f rad/s beyond %.4f", j, v,
                             limits_.velocity_max_rad_s[j]);
    }
    const double a = (v - last_v_[j]) / period_s_;
    if (std::abs(a) > limits_.acceleration_max_rad_s2[j] * kSlack) {
      return lib::make_error(ErrorCode::kOutOfRange, "joint %d: acceleration %.3f rad/s^2 beyond %.3f", j, a,
                             limits_.acceleration_max_rad_s2[j]);
    }
  }
  return Status::ok_status();
}

void JointLimitGuard::accept(const lib::Vector6& q) noexcept {
  last_v_ = (q - last_q_) / period_s_;
  last_q_ = q;
}

lib::Vector6 JointLimitGuard::braking_target() const noexcept {
  lib::Vector6 q = last_q_;
  for (int j = 0; j < kArmJoints; ++j) {
    const double dv = limits_.acceleration_max_rad_s2[j] * period_s_;
    const double v = last_v_[j] > 0.0 ? std::max(0.0, last_v_[j] - dv) : std::min(0.0, last_v_[j] + dv);
    q[j] = std::clamp(last_q_[j] + v * period_s_, limits_.position_min_rad[j], limits_.position_max_rad[j]);
  }
  return q;
}

TargetWatchdog::Verdict TargetWatchdog::tick() noexcept {
  if (cycles_since_fed_ < config_.stop_after_cycles) ++cycles_since_fed_;
  if (cycles_since_fed_ >= config_.stop_after_cycles) return Verdict::kStop;
  if (cycles_since_fed_ >= config_.hold_after_cycles) return Verdict::kHold;
  return Verdict::kFresh;
}

}  // namespace cgrasp::hal
