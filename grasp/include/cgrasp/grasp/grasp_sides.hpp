// The two grasp sides of a C-shape candidate, their local geometry (Lei, Meijer, Wisse 2017,
// III.H) and force balance (III.I).
//
// Input: the enveloped points projected on the XOY plane of the grasp frame G (x along the
// C-shape axis, y the closing direction). The x range [-w/2, w/2] is cut into bins of side_bin;
// in each bin the point of largest y is on the +y side and the one of smallest y on the -y
// side. A line y = k x + b is fitted to each side (least squares); the variance is
// v = sum of the side points' distances to their line (both sides), and the force balance
// sigma = |atan k1| + |atan k2|: 0 when both sides run parallel to x_G, growing as they tilt.
// Real-time safety: stack buffers only, no allocation.
#pragma once

#include <Eigen/Core>
#include <span>

namespace cgrasp::grasp {

inline constexpr int kMaxSideBins = 128;

struct SideLine {
  float k = 0.f;           // slope dy/dx
  float b = 0.f;           // y at x = 0, metres
  float variance_m = 0.f;  // sum of point-to-line distances
  int points = 0;
};

// Least-squares y = k x + b; points = 0 when fewer than 2 points or all at one x.
[[nodiscard]] SideLine fit_side_line(std::span<const Eigen::Vector2f> xy) noexcept;

// sigma = |atan k1| + |atan k2|, radians.
[[nodiscard]] float force_balance_sigma(float k1, float k2) noexcept;

struct GraspSides {
  SideLine plus_y;
  SideLine minus_y;
  float variance_m = 0.f;  // plus_y.variance_m + minus_y.variance_m
  float sigma = 0.f;
  float width_m = 0.f;  // largest y minus smallest y over the enveloped points
  bool valid = false;   // both sides hold at least min_bins points
};

// xy: enveloped points in G's XOY plane. half_width_m = w/2.
[[nodiscard]] GraspSides analyse_sides(std::span<const Eigen::Vector2f> xy, float half_width_m, float bin_m,
                                       int min_bins) noexcept;

}  // namespace cgrasp::grasp
