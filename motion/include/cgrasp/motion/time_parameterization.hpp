// Time parameterisation of a joint path within velocity and acceleration limits.
//
// Each straight segment of the path gets a trapezoidal (or triangular) velocity profile in its
// path parameter s in [0, 1], synchronised across joints: all joints start and stop together and
// the arm stays exactly on the segment the planner checked for collision (no blending, which
// would leave the checked segments). The slowest joint sets each segment's speed, so every
// joint i satisfies |qd_i| <= velocity_scaling * velocity_max_rad_s[i] and
// |qdd_i| <= acceleration_scaling * acceleration_max_rad_s2[i] at every instant. The arm stops
// at every waypoint: after shortcutting a planner path has few of them. The whole timing is then
// stretched (never compressed) so that the duration is a whole number of periods and the last
// sample lands on the goal; stretching by k >= 1 divides speeds by k and accelerations by k^2.
//
// Units: rad, rad/s, rad/s^2, s. Real-time safety: allocates the trajectory's vectors once;
// meant for the per-request path after planning, not for a control cycle.
#pragma once

#include <cstddef>

#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/joint_types.hpp"
#include "cgrasp/motion/trajectory.hpp"

namespace cgrasp::motion {

struct TimeParameterizationOptions {
  double period_s = 0.008;             // 125 Hz (UR CB3 RTDE); 0.002 for 500 Hz (e-Series)
  double velocity_scaling = 1.0;       // in (0, 1], as MoveIt's max_velocity_scaling_factor
  double acceleration_scaling = 1.0;   // in (0, 1]
  std::size_t max_samples = 1u << 20;  // cap on the trajectory's size (about 2.3 h at 125 Hz)
};

// The trajectory through every waypoint of path, at rest at each waypoint.
// Errors: kInvalidArgument for an empty path, a non-finite waypoint, a bad period or scaling,
// invalid limits; kOutOfRange for a waypoint outside the position limits; kCapacityExceeded
// when the trajectory would need more than max_samples samples. Repeated waypoints are skipped.
[[nodiscard]] lib::Result<Trajectory> time_parameterize(const JointPath& path, const JointLimits& limits,
                                                        const TimeParameterizationOptions& options = {});

}  // namespace cgrasp::motion
