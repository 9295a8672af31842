// Test scene of collision objects for the UR5 at the world origin: a table under the arm and a
// tilted box, cylinder and ball within its reach. Shared by the exact and the batch checks' tests.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "cgrasp/motion/collision_object.hpp"

namespace cgrasp::motion::test {

// The pose at p_W turned by angle_rad about axis.
inline lib::Isometry3 pose(const lib::Vector3& p_W, double angle_rad, const lib::Vector3& axis) {
  lib::Isometry3 X = lib::Isometry3::Identity();
  X.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  X.translation() = p_W;
  return X;
}

inline std::vector<CollisionObject> objects_within_reach() {
  return {CollisionObject::box("table", pose({0.4, 0.0, -0.03}, 0.0, {0, 0, 1}), {1.2, 1.0, 0.04}),
          CollisionObject::box("crate", pose({0.45, 0.3, 0.25}, 0.6, {1, 1, 0}), {0.2, 0.3, 0.15}),
          CollisionObject::cylinder("post", pose({-0.3, 0.45, 0.3}, 0.4, {1, 0, 0}), 0.05, 0.6),
          CollisionObject::sphere("ball", {0.1, -0.5, 0.35}, 0.12)};
}

// The surface of a box of full edge lengths size_m centred on O: 8 vertices, 12 triangles.
inline std::shared_ptr<const TriangleMesh> box_mesh(const lib::Vector3& size_m) {
  auto mesh = std::make_shared<TriangleMesh>();
  const lib::Vector3 h = 0.5 * size_m;
  for (int k = 0; k < 8; ++k) {
    mesh->vertices_O.emplace_back((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z());
  }
  mesh->triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                     {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

// A ball of radius_m about O as an icosahedron subdivided `levels` times (20 * 4^levels
// triangles), its vertices on the sphere.
inline std::shared_ptr<const TriangleMesh> ball_mesh(double radius_m, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<lib::Vector3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> middle;
    const auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto found = middle.find(key);
      if (found != middle.end()) return found->second;
      v.push_back(0.5 * (v[a] + v[b]));
      return middle[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (const auto& [a, b, c] : f) {
      const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    f = std::move(next);
  }
  auto mesh = std::make_shared<TriangleMesh>();
  for (const lib::Vector3& p : v) mesh->vertices_O.push_back(radius_m * p.normalized());
  mesh->triangles = std::move(f);
  return mesh;
}

}  // namespace cgrasp::motion::test
