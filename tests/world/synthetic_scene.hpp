// A synthetic depth frame with ground truth for the world tests: a pinhole camera (Xtion
// intrinsics, 640x480) looking along +x of W at a sphere in front of a wall, rendered by
// intersecting every pixel's ray with the two surfaces. Pixels that hit nothing are NaN.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "cgrasp/lib/frames.hpp"

namespace cgrasp::test {

struct SyntheticScene {
  lib::Vector3 sphere_centre_W{0.2, 0.0, 0.6};
  double sphere_radius_m = 0.15;
  double wall_x_W = 0.9;     // a plane x = wall_x_W
  double wall_half_m = 0.7;  // |y|, |z - 0.6| within this
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
  std::vector<Eigen::Vector3f> points_C;

  // Camera at (-0.8, 0, 0.6) with optical axis along W +x (C x = -W y, C y = -W z).
  static SyntheticScene render(int width = 640, int height = 480, double noise_m = 0.0, unsigned seed = 1) {
    SyntheticScene s;
    lib::Matrix3 R;
    R.col(0) = lib::Vector3(0, -1, 0);
    R.col(1) = lib::Vector3(0, 0, -1);
    R.col(2) = lib::Vector3(1, 0, 0);
    s.X_WC.linear() = R;
    s.X_WC.translation() = lib::Vector3(-0.8, 0.0, 0.6);
    const double fx = 570.3 * width / 640.0, fy = 570.3 * height / 480.0;
    const double cx = (width - 1) / 2.0, cy = (height - 1) / 2.0;
    const lib::Vector3 o = s.X_WC.translation();
    unsigned state = seed;
    const auto uniform = [&state] {
      state = state * 1664525u + 1013904223u;
      return (state >> 8) / double(1u << 24) - 0.5;
    };
    s.points_C.reserve(std::size_t(width) * height);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const lib::Vector3 d_C((u - cx) / fx, (v - cy) / fy, 1.0);  // z = 1: t is the depth
        const lib::Vector3 d_W = R * d_C;
        double t_hit = std::numeric_limits<double>::infinity();
        const lib::Vector3 oc = o - s.sphere_centre_W;
        const double a = d_W.squaredNorm(), b = 2 * oc.dot(d_W),
                     c = oc.squaredNorm() - s.sphere_radius_m * s.sphere_radius_m;
        const double disc = b * b - 4 * a * c;
        if (disc >= 0) t_hit = (-b - std::sqrt(disc)) / (2 * a);
        if (!std::isfinite(t_hit) && d_W.x() > 0) {
          const double t = (s.wall_x_W - o.x()) / d_W.x();
          const lib::Vector3 p = o + t * d_W;
          if (std::abs(p.y()) <= s.wall_half_m && std::abs(p.z() - 0.6) <= s.wall_half_m) t_hit = t;
        }
        if (std::isfinite(t_hit)) {
          const double depth = t_hit + noise_m * uniform();
          s.points_C.emplace_back((d_C * depth).cast<float>());
        } else {
          const float nan = std::numeric_limits<float>::quiet_NaN();
          s.points_C.emplace_back(nan, nan, nan);
        }
      }
    }
    return s;
  }
};

}  // namespace cgrasp::test
