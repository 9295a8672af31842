// The pick cell's table with a box standing on it, rendered for the known-object filter's tests
// (tests/world), and the pick cell's map config.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/world/world_model.hpp"

namespace cgrasp::test {

// A box of full edges size_m centred on O as a mesh: each face a grid of n x n squares, two
// triangles each, facing out (n = 1: the box's 12 triangles).
inline std::shared_ptr<const world::KnownMesh> box_mesh(const lib::Vector3& size_m, int n = 1) {
  auto mesh = std::make_shared<world::KnownMesh>();
  const lib::Vector3 half = 0.5 * size_m;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      const int u = (axis + 1) % 3;
      const int v = (axis + 2) % 3;  // u x v is +axis: the grid faces out on the + side
      const auto first = static_cast<std::uint32_t>(mesh->vertices_O.size());
      for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
          lib::Vector3 p;
          p[axis] = side * half[axis];
          p[u] = (2.0 * i / n - 1.0) * half[u];
          p[v] = (2.0 * j / n - 1.0) * half[v];
          mesh->vertices_O.push_back(p);
        }
      }
      const auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * (n + 1) + i); };
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          if (side > 0.0) {
            mesh->triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            mesh->triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
          } else {
            mesh->triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
            mesh->triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
          }
        }
      }
    }
  }
  return mesh;
}

// A table top z = 0 (|x - 0.5| <= 0.5, |y| <= 0.6, 0.04 m thick) with a box standing on it
// (footprint 0.06 x 0.06 m about (0.5, 0), 0.08 m high), seen 45 deg from above from -x by an
// Xtion-like pinhole camera 0.9 m from (0.4, 0, 0.05); depth noise uniform in +-noise_m/2.
struct TableScene {
  Eigen::AlignedBox3d table_W{lib::Vector3(0.0, -0.6, -0.04), lib::Vector3(1.0, 0.6, 0.0)};
  Eigen::AlignedBox3d box_W{lib::Vector3(0.47, -0.03, 0.0), lib::Vector3(0.53, 0.03, 0.08)};
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
  std::vector<Eigen::Vector3f> points_C;

  static double slab_hit(const Eigen::AlignedBox3d& box, const lib::Vector3& o, const lib::Vector3& d) {
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      const double ta = (box.min()[a] - o[a]) / d[a], tb = (box.max()[a] - o[a]) / d[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
    return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
  }

  static TableScene render(double noise_m) {
    TableScene s;
    const lib::Vector3 target(0.4, 0.0, 0.05);
    const lib::Vector3 eye = target + 0.9 * lib::Vector3(-std::sqrt(0.5), 0.0, std::sqrt(0.5));
    const lib::Vector3 z_C = (target - eye).normalized();
    const lib::Vector3 x_C = lib::Vector3(0.0, -1.0, 0.0);
    s.X_WC.linear().col(0) = x_C;
    s.X_WC.linear().col(1) = z_C.cross(x_C);
    s.X_WC.linear().col(2) = z_C;
    s.X_WC.translation() = eye;
    unsigned state = 5;
    const auto uniform = [&state] {
      state = state * 1664525u + 1013904223u;
      return (state >> 8) / double(1u << 24) - 0.5;
    };
    const double f = 570.3, cx = 319.5, cy = 239.5;
    for (int v = 0; v < 480; ++v) {
      for (int u = 0; u < 640; ++u) {
        const lib::Vector3 d_C((u - cx) / f, (v - cy) / f, 1.0);
        const lib::Vector3 d_W = s.X_WC.linear() * d_C;
        const double t = std::min(slab_hit(s.table_W, eye, d_W), slab_hit(s.box_W, eye, d_W));
        if (!std::isfinite(t)) continue;
        s.points_C.emplace_back((d_C * (t + noise_m * uniform())).cast<float>());
      }
    }
    return s;
  }

  [[nodiscard]] world::KnownObject table() const {
    world::KnownObject k;
    k.shape = world::KnownObject::Shape::kBox;
    k.X_WO.translation() = table_W.center();
    k.size_m = table_W.sizes();
    return k;
  }
  // The same table as a mesh of its 12 triangles.
  [[nodiscard]] world::KnownObject table_mesh() const {
    world::KnownObject k;
    k.name = "table";
    k.shape = world::KnownObject::Shape::kMesh;
    k.X_WO.translation() = table_W.center();
    k.mesh = box_mesh(table_W.sizes());
    return k;
  }
};

inline world::WorldConfig cell_config() {
  world::WorldConfig c;  // the pick cell's map
  c.workspace_min_W = lib::Vector3(0.15, -0.45, -0.06);
  c.workspace_max_W = lib::Vector3(0.95, 0.45, 0.22);
  c.memory_cap_bytes = 64u << 20;
  c.unknown_policy = world::UnknownPolicy::kOccupiedInShadows;
  return c;
}

// Of the table region beside the box (the box's footprint grown by 2 voxels left out).
inline std::uint64_t occupied_beside_box(const world::WorldModel& model) {
  std::uint64_t occupied = 0;
  for (double x = 0.16; x < 0.95; x += 0.02) {
    for (double y = -0.44; y < 0.45; y += 0.02) {
      if (std::abs(x - 0.5) < 0.03 + 0.04 && std::abs(y) < 0.03 + 0.04) continue;
      for (double z = -0.05; z < 0.22; z += 0.02) {
        occupied += model.occupancy({x, y, z}) == world::Occupancy::kOccupied;
      }
    }
  }
  return occupied;
}

}  // namespace cgrasp::test
