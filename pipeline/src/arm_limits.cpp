#include "cgrasp/pipeline/arm_limits.hpp"

#include <algorithm>
#include <cmath>

namespace cgrasp::pipeline {

hal::JointLimits arm_limits_from(const motion::JointLimits& d) noexcept {
  hal::JointLimits l;
  l.position_min_rad = d.position_min_rad;
  l.position_max_rad = d.position_max_rad;
  l.velocity_max_rad_s = d.velocity_max_rad_s;
  l.acceleration_max_rad_s2 = d.acceleration_max_rad_s2;
  return l;
}

lib::Status check_arm_limits(const hal::JointLimits& guard, const motion::JointLimits& d) noexcept {
  struct Quantity {
    const char* name;
    const char* unit;
    const lib::Vector6& guard;
    const motion::JointVector& description;
  };
  const Quantity quantities[] = {
      {"position min", "rad", guard.position_min_rad, d.position_min_rad},
      {"position max", "rad", guard.position_max_rad, d.position_max_rad},
      {"velocity max", "rad/s", guard.velocity_max_rad_s, d.velocity_max_rad_s},
      {"acceleration max", "rad/s^2", guard.acceleration_max_rad_s2, d.acceleration_max_rad_s2},
  };
  for (const Quantity& q : quantities) {
    for (int j = 0; j < hal::kArmJoints; ++j) {
      const double a = q.guard[j];
      const double b = q.description[j];
      if (!(std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)))) {
        return lib::make_error(lib::ErrorCode::kInvalidArgument,
                               "arm limit guard differs from the robot description: joint %d %s %g vs %g %s", j,
                               q.name, a, b, q.unit);
      }
    }
  }
  return lib::Status();
}

}  // namespace cgrasp::pipeline
