// The C-shape of Lei, Meijer and Wisse (AIM 2017) III.A and its centre point (III.F, eq. 6).
//
// Frame G (the grasp frame, right-handed, metres):
//   origin  the C-shape centre: the middle of the tube's axis;
//   x_G     the C-shape axis, along which the fingers have width w (|x| <= w/2);
//   y_G     the closing direction: the fingers sit at y < -r1 and y > +r1 and close along y;
//   z_G     the approach: the hand moves along +z_G into the object; the palm is at -z_G,
//           the opening of the C faces +z_G.
// The paper draws the same C with its opening toward -z (C_red at -r2 <= z <= 0). Its frame S
// is G turned half a turn about x: X_GS = RotX(pi), so y_S = -y_G and z_S = -z_G.
//
// Eq. 1 in G: C_c = C_out - C_in - C_red with
//   C_out = {|x| <= w/2, y^2 + z^2 <= r2^2},  C_in = {y^2 + z^2 <= r1^2},
//   C_red = {|x| <= w/2, |y| <= r1, 0 <= z <= r2}.
// A point of the inner surface (distance r1 from the axis) touches, it does not collide: C_in
// is widened by kContactToleranceM so that the contact point found by eq. 6 is free.
// Behind the C (not in the paper; gripper_description.hpp): the body box
//   {|x| <= body_half_depth, |y| <= body_half_width, -(r2 + body_length) <= z < -body_front,
//    outside C_in}
// and the wrist cylinder {x^2 + y^2 <= wrist_radius^2, -wrist_back <= z <= -wrist_front}.
// All functions are pure, allocation-free and real-time safe.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

#include "cgrasp/grasp/gripper_description.hpp"

namespace cgrasp::grasp {

inline constexpr float kContactToleranceM = 1e-4f;

struct CShape {
  float r1_m = 0.f;
  float r2_m = 0.f;
  float width_m = 0.f;
  float body_length_m = 0.f;
  float body_half_width_m = 0.f;
  float body_half_depth_m = 0.f;
  float body_front_m = 0.f;
  float wrist_radius_m = 0.f;
  float wrist_front_m = 0.f;
  float wrist_back_m = 0.f;

  static CShape from(const GripperDescription& g) noexcept;

  // p in G. Eq. 1: inside the solid of the fingers and palm.
  [[nodiscard]] bool in_c_c(float x, float y, float z) const noexcept;
  // Inside the hand body or the wrist behind the palm (zero sizes: never).
  [[nodiscard]] bool in_body(float x, float y, float z) const noexcept;
  // Eq. 1, the body or the wrist: the hand occupies p. The same tests as in_c_c() ||
  // in_body(), written without branches so that a loop over points vectorizes.
  [[nodiscard]] bool collides(float x, float y, float z) const noexcept {
    const float rho2 = y * y + z * z;
    const float r_in = r1_m + kContactToleranceM;
    const bool slab = std::fabs(x) <= 0.5f * width_m;
    const bool ring = (rho2 <= r2_m * r2_m) & (rho2 > r_in * r_in);
    const bool red = (std::fabs(y) <= r1_m) & (z >= 0.f) & (z <= r2_m);
    const bool body = (body_length_m > 0.f) & (body_half_width_m > 0.f) & (std::fabs(x) <= body_half_depth_m) &
                      (std::fabs(y) <= body_half_width_m) & (z < -body_front_m) & (z >= -(r2_m + body_length_m)) &
                      (rho2 > r_in * r_in);
    const bool wrist = (x * x + y * y <= wrist_radius_m * wrist_radius_m) & (wrist_radius_m > 0.f) &
                       (z <= -wrist_front_m) & (z >= -wrist_back_m);
    return (slab & ring & !red) | body | wrist;
  }
  // Bounds of the whole hand in G: |x| <= half_x_m(), |y| <= half_y_m(), z from -back_m() to r2.
  [[nodiscard]] float half_x_m() const noexcept;
  [[nodiscard]] float half_y_m() const noexcept;
  [[nodiscard]] float back_m() const noexcept;
  // Inside the finger slab and the inner cylinder: enveloped by the closing fingers.
  [[nodiscard]] bool envelops(float x, float y, float z) const noexcept;
  // collides() || envelops(), branch-free: what a closed hand holds or occupies (a point of
  // another object there would be squeezed or hit).
  [[nodiscard]] bool occupies_closed(float x, float y, float z) const noexcept {
    const float r_in = r1_m + kContactToleranceM;
    const bool inner = (std::fabs(x) <= 0.5f * width_m) & (y * y + z * z <= r_in * r_in);
    return collides(x, y, z) | inner;
  }
};

// Eq. 6 in G's z. The paper projects the enveloped points on YOZ, takes their convex hull, and
// for each hull vertex (y, z) with |y| <= r1 intersects the circle of radius r1 through it
// with the approach axis; the nearer crossing, z_c = z + sqrt(r1^2 - y^2) (the paper's
// min(Z1, Z2) with its sign of z), is where that vertex first meets the inner surface, and the
// centre is the first contact along the approach: the smallest z_c (the paper's max Z_c).
// z_c(y, z) is concave, so its minimum over a convex polygon lies at a vertex: the minimum
// over all the projected points is the same value, found here in one O(n) pass without the
// hull's sort (the unit test checks the equality against a hull). Points with |y| > r1 never
// meet the inner circle and are skipped. Returns +infinity when none qualifies.
[[nodiscard]] float centre_from_projected(std::span<const Eigen::Vector2f> points_yz, float r1_m) noexcept;

// One point's term of eq. 6: z + sqrt(r1^2 - y^2) for |y| <= r1, else +infinity (branch-free:
// the planner's loop over points vectorizes). The radicand is (r1 - |y|)(r1 + |y|): written as
// r1^2 - y^2, a fused multiply-subtract (aarch64) leaves y^2's rounding error, +-1e-10 at
// |y| = r1, whose square root moves the centre by 1e-5 m.
[[nodiscard]] inline float contact_z(float y, float z, float r1_m) noexcept {
  const float ay = std::fabs(y);
  const float zc = z + std::sqrt(std::max(0.f, (r1_m - ay) * (r1_m + ay)));
  return ay <= r1_m ? zc : std::numeric_limits<float>::infinity();
}

}  // namespace cgrasp::grasp
