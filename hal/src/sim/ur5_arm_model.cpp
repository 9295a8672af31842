#include "cgrasp/hal/sim/ur5_arm_model.hpp"

#include <array>
#include <cmath>

#include "cgrasp/hal/ur/ur_kinematics.hpp"

namespace cgrasp::hal::sim {
namespace {

// UR's published UR5 link masses [kg], links 1..6.
constexpr std::array<double, 6> kMassKg{3.7, 8.393, 2.275, 1.219, 1.219, 0.1879};
constexpr double kGravityM_s2 = 9.81;
// Velocities by a central difference over this time step [s]: exact to O(h^2) for the FK's
// smooth trigonometry, far below the model's own resolution.
constexpr double kStepS = 1e-6;

lib::Isometry3 dh_chain(const lib::Vector6& q, int n) noexcept { return ur::dh_frame(ur::UrDhTable::ur5(), q, n); }

}  // namespace

lib::Vector6 ur5_holding_torque_nm(const lib::Vector6& q_rad) noexcept {
  // Frame origins p_i and joint axes: joint i+1 turns about z of DH frame i.
  std::array<lib::Vector3, 7> origin;
  std::array<lib::Vector3, 7> axis;
  for (int i = 0; i <= 6; ++i) {
    const lib::Isometry3 x = dh_chain(q_rad, i);
    origin[i] = x.translation();
    axis[i] = x.linear().col(2);
  }
  lib::Vector6 tau = lib::Vector6::Zero();
  const lib::Vector3 g(0.0, 0.0, -kGravityM_s2);
  for (int link = 0; link < 6; ++link) {
    const lib::Vector3 centre = 0.5 * (origin[link] + origin[link + 1]);
    const lib::Vector3 weight = kMassKg[link] * g;
    // Every joint up to this link carries its weight; the motor cancels gravity's moment.
    for (int j = 0; j <= link; ++j) tau[j] -= axis[j].dot((centre - origin[j]).cross(weight));
  }
  return tau;
}

lib::Vector6 ur5_tcp_pose(const lib::Vector6& q_rad) noexcept { return ur::to_pose_vector(dh_chain(q_rad, 6)); }

lib::Matrix3 ur5_tcp_rotation(const lib::Vector6& q_rad) noexcept { return dh_chain(q_rad, 6).linear(); }

lib::Vector6 ur5_tcp_speed(const lib::Vector6& q_rad, const lib::Vector6& qd_rad_s) noexcept {
  const lib::Isometry3 a = dh_chain(q_rad - qd_rad_s * kStepS, 6);
  const lib::Isometry3 b = dh_chain(q_rad + qd_rad_s * kStepS, 6);
  lib::Vector6 v;
  // omega in B: the rotation from a to b, expressed in B, over the interval.
  v << (b.translation() - a.translation()) / (2 * kStepS),
      ur::to_pose_vector(lib::Isometry3(b.linear() * a.linear().transpose())).tail<3>() / (2 * kStepS);
  return v;
}

lib::Vector3 ur5_elbow_position(const lib::Vector6& q_rad) noexcept { return dh_chain(q_rad, 2).translation(); }

lib::Vector3 ur5_elbow_velocity(const lib::Vector6& q_rad, const lib::Vector6& qd_rad_s) noexcept {
  return (ur5_elbow_position(q_rad + qd_rad_s * kStepS) - ur5_elbow_position(q_rad - qd_rad_s * kStepS)) / (2 * kStepS);
}

}  // namespace cgrasp::hal::sim
