// Test helpers: single-view point clouds of simple solids, computed exactly (no sensor model),
// in a frame F with the table at z = 0 and the camera above and in front of the origin.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace cgrasp::grasp::test {

struct Cylinder {
  float radius_m = 0.03f;
  float height_m = 0.15f;  // standing on z = 0, axis along z through (cx, cy)
  float cx = 0.f, cy = 0.f;

  [[nodiscard]] bool contains(const Eigen::Vector3f& p, float margin = 0.f) const {
    const float dx = p.x() - cx, dy = p.y() - cy;
    return p.z() >= -margin && p.z() <= height_m + margin &&
           dx * dx + dy * dy <= (radius_m + margin) * (radius_m + margin);
  }
  // True when the segment from a to b passes through the cylinder (sampled).
  [[nodiscard]] bool blocks(const Eigen::Vector3f& a, const Eigen::Vector3f& b) const {
    for (int i = 1; i < 400; ++i) {
      if (contains(a + (b - a) * (static_cast<float>(i) / 400.f), -1e-4f)) return true;
    }
    return false;
  }
  // The full surface (hidden back included), spacing about step_m.
  [[nodiscard]] std::vector<Eigen::Vector3f> surface(float step_m) const {
    std::vector<Eigen::Vector3f> out;
    const int around = static_cast<int>(2.f * 3.14159265f * radius_m / step_m);
    for (float z = 0.f; z <= height_m; z += step_m) {
      for (int a = 0; a < around; ++a) {
        const float t = 2.f * 3.14159265f * static_cast<float>(a) / static_cast<float>(around);
        out.emplace_back(cx + radius_m * std::cos(t), cy + radius_m * std::sin(t), z);
      }
    }
    for (float x = -radius_m; x <= radius_m; x += step_m) {
      for (float y = -radius_m; y <= radius_m; y += step_m) {
        if (x * x + y * y <= radius_m * radius_m) out.emplace_back(cx + x, cy + y, height_m);
      }
    }
    return out;
  }
};

// Points of the cylinder's surface visible from the camera, and the table around it.
inline std::vector<Eigen::Vector3f> cylinder_scene(const Cylinder& cyl, const Eigen::Vector3f& camera, bool with_table,
                                                   float step_m = 0.003f) {
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3f& p : cyl.surface(step_m)) {
    Eigen::Vector3f n(p.x() - cyl.cx, p.y() - cyl.cy, 0.f);
    if (p.z() >= cyl.height_m - 1e-6f) n = Eigen::Vector3f::UnitZ();
    if (n.dot(camera - p) > 0.f) out.push_back(p);
  }
  if (with_table) {
    for (float x = -0.3f; x <= 0.3f; x += 0.005f) {
      for (float y = -0.3f; y <= 0.3f; y += 0.005f) {
        const Eigen::Vector3f q(x, y, 0.f);
        if (cyl.contains(q, 1e-3f) || cyl.blocks(camera, q)) continue;
        out.push_back(q);
      }
    }
  }
  return out;
}

// The camera-facing faces of an axis-aligned box centred at c with half sizes h.
inline std::vector<Eigen::Vector3f> box_view(const Eigen::Vector3f& c, const Eigen::Vector3f& h,
                                             const Eigen::Vector3f& camera, float step_m = 0.004f) {
  std::vector<Eigen::Vector3f> out;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n(axis) = static_cast<float>(sign);
      const Eigen::Vector3f face_c = c + n.cwiseProduct(h);
      if (n.dot(camera - face_c) <= 0.f) continue;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (float a = -h(u); a <= h(u); a += step_m) {
        for (float b = -h(v); b <= h(v); b += step_m) {
          Eigen::Vector3f p = face_c;
          p(u) += a;
          p(v) += b;
          out.push_back(p);
        }
      }
    }
  }
  return out;
}

// The camera-facing half of a sphere.
inline std::vector<Eigen::Vector3f> sphere_view(const Eigen::Vector3f& c, float radius_m, const Eigen::Vector3f& camera,
                                                float step_m = 0.004f) {
  std::vector<Eigen::Vector3f> out;
  const int rings = static_cast<int>(3.14159265f * radius_m / step_m);
  for (int i = 0; i <= rings; ++i) {
    const float theta = 3.14159265f * static_cast<float>(i) / static_cast<float>(rings);
    const int around = std::max(1, static_cast<int>(2.f * 3.14159265f * radius_m * std::sin(theta) / step_m));
    for (int a = 0; a < around; ++a) {
      const float phi = 2.f * 3.14159265f * static_cast<float>(a) / static_cast<float>(around);
      const Eigen::Vector3f n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const Eigen::Vector3f p = c + radius_m * n;
      if (n.dot(camera - p) > 0.f) out.push_back(p);
    }
  }
  return out;
}

}  // namespace cgrasp::grasp::test
