#include "cgrasp/hal/ur/ur_kinematics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace cgrasp::hal::ur {

UrDhTable UrDhTable::ur5() noexcept {
  UrDhTable t;
  t.d_m = {0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823};
  t.a_m = {0.0, -0.425, -0.39225, 0.0, 0.0, 0.0};
  t.alpha_rad = {std::numbers::pi / 2, 0.0, 0.0, std::numbers::pi / 2, -std::numbers::pi / 2, 0.0};
  return t;
}

lib::Isometry3 dh_frame(const UrDhTable& dh, const lib::Vector6& q, int joints) noexcept {
  lib::Isometry3 x = lib::Isometry3::Identity();
  for (int i = 0; i < std::clamp(joints, 0, 6); ++i) {
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    const double ca = std::cos(dh.alpha_rad[i]), sa = std::sin(dh.alpha_rad[i]);
    lib::Matrix4 m;
    m << ct, -st * ca, st * sa, dh.a_m[i] * ct,  //
        st, ct * ca, -ct * sa, dh.a_m[i] * st,   //
        0.0, sa, ca, dh.d_m[i],                  //
        0.0, 0.0, 0.0, 1.0;
    x = x * lib::Isometry3(m);
  }
  return x;
}

lib::Vector6 to_pose_vector(const lib::Isometry3& X) noexcept {
  const Eigen::AngleAxisd aa(X.linear());
  lib::Vector6 pose;
  pose << X.translation(), aa.axis() * aa.angle();
  return pose;
}

lib::Isometry3 from_pose_vector(const lib::Vector6& pose) noexcept {
  lib::Isometry3 X = lib::Isometry3::Identity();
  X.translation() = pose.head<3>();
  const lib::Vector3 r = pose.tail<3>();
  const double angle = r.norm();
  if (angle > 0.0) X.linear() = Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
  return X;
}

}  // namespace cgrasp::hal::ur
