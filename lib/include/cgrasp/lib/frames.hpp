// Frames and units.
//
// Monogram notation (as Drake): X_AB is the pose of frame B measured in frame A (so
// p_A = X_AB * p_B), p_AQ the position of point Q in frame A, R_AB a rotation, v_A a
// direction in A. Frames used across cgrasp:
//   W  world (robot base on the floor plate of the cell), C camera (optical: z forward,
//   x right, y down), E end effector flange (UR tool0), G grasp / C-shape frame (z is the
//   approach, x the C-shape axis), O object.
// Units are SI: metres, radians, seconds, newtons, unless a name says otherwise
// (period_us, budget_ms, width_mm).
#pragma once

#include <Eigen/Geometry>

#include "cgrasp/lib/result.hpp"

namespace cgrasp::lib {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix4 = Eigen::Matrix4d;
using Quaternion = Eigen::Quaterniond;
using Isometry3 = Eigen::Isometry3d;
using Vector3f = Eigen::Vector3f;

// True when every coefficient is finite (no NaN, no infinity).
template <typename Derived>
[[nodiscard]] bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  return m.allFinite();
}

// A 4x4 matrix as a rigid transform: finite, rotation block orthonormal with det +1 within
// tolerance, last row (0 0 0 1). kInvalidArgument names what failed.
[[nodiscard]] Result<Isometry3> rigid_transform_from_matrix(const Matrix4& m, double tolerance = 1e-6) noexcept;

// A pose from a position and a unit quaternion (x, y, z, w); the quaternion is checked to be
// finite and of norm 1 within tolerance (then renormalised).
[[nodiscard]] Result<Isometry3> pose_from_position_quaternion(const Vector3& p, double qx, double qy, double qz,
                                                              double qw, double tolerance = 1e-6) noexcept;

}  // namespace cgrasp::lib
