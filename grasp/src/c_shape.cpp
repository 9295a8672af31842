#include "cgrasp/grasp/c_shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cgrasp::grasp {

CShape CShape::from(const GripperDescription& g) noexcept {
  return CShape{static_cast<float>(g.r1_m),
                static_cast<float>(g.r2_m),
                static_cast<float>(g.width_m),
                static_cast<float>(g.body_length_m),
                static_cast<float>(g.body_half_width_m),
                static_cast<float>(g.body_half_depth_m),
                static_cast<float>(g.body_front_m),
                static_cast<float>(g.wrist_radius_m),
                static_cast<float>(g.wrist_front_m),
                static_cast<float>(g.wrist_back_m)};
}

namespace {
bool has_body(const CShape& c) noexcept { return c.body_length_m > 0.f && c.body_half_width_m > 0.f; }
}  // namespace

float CShape::half_x_m() const noexcept {
  float h = 0.5f * width_m;
  if (has_body(*this)) h = std::max(h, body_half_depth_m);
  return std::max(h, wrist_radius_m);
}

float CShape::half_y_m() const noexcept {
  float h = r2_m;
  if (has_body(*this)) h = std::max(h, body_half_width_m);
  return std::max(h, wrist_radius_m);
}

float CShape::back_m() const noexcept {
  float b = r2_m;
  if (has_body(*this)) b = std::max(b, r2_m + body_length_m);
  if (wrist_radius_m > 0.f) b = std::max(b, wrist_back_m);
  return b;
}

bool CShape::in_c_c(float x, float y, float z) const noexcept {
  if (std::fabs(x) > 0.5f * width_m) return false;
  const float rho2 = y * y + z * z;
  const float r_in = r1_m + kContactToleranceM;
  if (rho2 > r2_m * r2_m || rho2 <= r_in * r_in) return false;  // outside C_out or inside C_in
  const bool in_red = std::fabs(y) <= r1_m && z >= 0.f && z <= r2_m;
  return !in_red;
}

bool CShape::in_body(float x, float y, float z) const noexcept {
  if (wrist_radius_m > 0.f && x * x + y * y <= wrist_radius_m * wrist_radius_m && z <= -wrist_front_m &&
      z >= -wrist_back_m) {
    return true;
  }
  if (!has_body(*this)) return false;
  if (std::fabs(x) > body_half_depth_m || std::fabs(y) > body_half_width_m) return false;
  if (z >= -body_front_m || z < -(r2_m + body_length_m)) return false;
  const float r_in = r1_m + kContactToleranceM;
  return y * y + z * z > r_in * r_in;
}

bool CShape::envelops(float x, float y, float z) const noexcept {
  const float r_in = r1_m + kContactToleranceM;
  return std::fabs(x) <= 0.5f * width_m && y * y + z * z <= r_in * r_in;
}

float centre_from_projected(std::span<const Eigen::Vector2f> points, float r1_m) noexcept {
  float best = std::numeric_limits<float>::infinity();
  for (const Eigen::Vector2f& v : points) best = std::min(best, contact_z(v.x(), v.y(), r1_m));
  return best;
}

}  // namespace cgrasp::grasp
