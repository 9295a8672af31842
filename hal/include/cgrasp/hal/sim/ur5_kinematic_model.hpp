// Kinematic UR5: six joints integrated at the controller period, tracking servo targets the
// way servoj does on the robot (reach the target within about one period when the limits
// allow) while never exceeding the joint velocity and acceleration limits and never leaving
// the position range. No dynamics, no gravity, no collisions: it is what the simulated
// controller moves so the same backend code runs against it.
//
// Units rad, rad/s, rad/s^2, s. Real-time safety: every member is allocation-free.
#pragma once

#include "cgrasp/hal/arm.hpp"
#include "cgrasp/lib/frames.hpp"

namespace cgrasp::hal::sim {

class Ur5KinematicModel {
 public:
  explicit Ur5KinematicModel(const JointLimits& limits = JointLimits::ur5(),
                             const lib::Vector6& q0_rad = lib::Vector6::Zero()) noexcept;

  // One period of servo tracking toward q_target_rad (clamped into the position range).
  void step_servo(const lib::Vector6& q_target_rad, double dt_s) noexcept;
  // One period of stopping at deceleration_rad_s2 (itself capped by the limit).
  void step_stop(double deceleration_rad_s2, double dt_s) noexcept;
  // Stops dead (a protective or emergency stop brakes the joints).
  void brake() noexcept {
    qd_.setZero();
    qdd_.setZero();
  }
  void set_position(const lib::Vector6& q_rad) noexcept {
    q_ = q_rad;
    qd_.setZero();
    qdd_.setZero();
  }

  [[nodiscard]] const lib::Vector6& q_rad() const noexcept { return q_; }
  [[nodiscard]] const lib::Vector6& qd_rad_s() const noexcept { return qd_; }
  [[nodiscard]] const lib::Vector6& qdd_rad_s2() const noexcept { return qdd_; }
  [[nodiscard]] const lib::Vector6& q_target_rad() const noexcept { return q_target_; }
  [[nodiscard]] const JointLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] bool moving() const noexcept { return qd_.cwiseAbs().maxCoeff() > 1e-9; }

 private:
  void integrate(const lib::Vector6& v_wanted, double dt_s) noexcept;
  JointLimits limits_;
  lib::Vector6 q_;
  lib::Vector6 qd_ = lib::Vector6::Zero();
  lib::Vector6 qdd_ = lib::Vector6::Zero();
  lib::Vector6 q_target_;
};

}  // namespace cgrasp::hal::sim
