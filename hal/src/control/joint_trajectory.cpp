#include "cgrasp/hal/control/joint_trajectory.hpp"

#include <cmath>

namespace cgrasp::hal::control {

using lib::ErrorCode;
using lib::Status;

Status validate(const JointTrajectoryView& t) noexcept {
  if (t.positions_rad.empty()) return Status(ErrorCode::kInvalidArgument, "trajectory has no points");
  if (!(t.period_s > 0.0) || !std::isfinite(t.period_s)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "trajectory period %g s must be > 0", t.period_s);
  }
  if (!t.velocities_rad_s.empty() && t.velocities_rad_s.size() != t.positions_rad.size()) {
    return lib::make_error(ErrorCode::kInvalidArgument, "trajectory has %zu velocities for %zu positions",
                           t.velocities_rad_s.size(), t.positions_rad.size());
  }
  for (std::size_t i = 0; i < t.positions_rad.size(); ++i) {
    const bool finite =
        t.positions_rad[i].allFinite() && (t.velocities_rad_s.empty() || t.velocities_rad_s[i].allFinite());
    if (!finite) return lib::make_error(ErrorCode::kInvalidArgument, "trajectory point %zu is not finite", i);
  }
  return Status::ok_status();
}

lib::Vector6 sample_position(const JointTrajectoryView& t, double t_s) noexcept {
  const std::size_t n = t.positions_rad.size();
  if (t_s <= 0.0 || n == 1) return t.positions_rad.front();
  const double x = t_s / t.period_s;
  const auto i = static_cast<std::size_t>(x);
  if (i + 1 >= n) return t.positions_rad.back();
  const double f = x - static_cast<double>(i);
  return (1.0 - f) * t.positions_rad[i] + f * t.positions_rad[i + 1];
}

}  // namespace cgrasp::hal::control
