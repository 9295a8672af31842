// Closed-form kinematics of a Universal Robots type arm in its own DH frames.
//
// Geometry (standard Denavit-Hartenberg, A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)):
//   alpha = (+pi/2, 0, 0, +pi/2, -pi/2, 0), a = (0, a2, a3, 0, 0, 0), d = (d1, 0, 0, d4, d5, d6)
// Frame 0 is the DH base, frame 6 the flange. a2, a3 are signed (UR convention: negative).
// Inverse kinematics after K. Hawkins, "Analytic Inverse Kinematics for the Universal Robots
// UR-5/UR-10 Arms" (2013): shoulder pan from the wrist-centre offset d4, wrist 2 from the
// approach axis, wrist 3 from the flange axes, then a planar 2R for shoulder lift and elbow.
// Units: metres and radians. Real-time safety: allocation-free, noexcept.
#pragma once

#include <array>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/motion/joint_types.hpp"

namespace cgrasp::motion {

struct UrDhParameters {
  double d1_m = 0.0;
  double a2_m = 0.0;
  double a3_m = 0.0;
  double d4_m = 0.0;
  double d5_m = 0.0;
  double d6_m = 0.0;
};

// |sin(theta5)| below this is the wrist singularity: axes 2, 3, 4 and 6 are parallel and one
// of their angles is free; theta6 is then set to the caller's hint when the elbow reaches with
// it, otherwise to the sampled value (64 around the circle) with the most elbow margin.
inline constexpr double kWristSingularSin = 1e-10;

// X_Ai = X_A0 X_0i for i = 0..6 (frames[0] = X_A0) at DH angles theta.
void ur_dh_frames(const UrDhParameters& dh, const JointVector& theta_rad, std::array<lib::Isometry3, 7>& X_Ai,
                  const lib::Isometry3& X_A0 = lib::Isometry3::Identity()) noexcept;

// X_06 at DH angles theta.
[[nodiscard]] lib::Isometry3 ur_dh_forward(const UrDhParameters& dh, const JointVector& theta_rad) noexcept;

// Every DH solution theta in (-pi, pi] with X_06(theta) = X_06_target, up to 8; solutions that
// coincide (shoulder or elbow boundary, wrist singularity) are returned once. Returns the count
// (0 when the pose is out of reach or not finite).
[[nodiscard]] int ur_dh_inverse(const UrDhParameters& dh, const lib::Isometry3& X_06_target,
                                std::array<JointVector, 8>& theta_rad, double theta6_hint_rad = 0.0) noexcept;

}  // namespace cgrasp::motion
