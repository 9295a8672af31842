// Internal: a known object (world_model.hpp KnownObject) as the known-object filter tests camera
// points against it, in float like the self-filter's capsules: is p_W inside the solid or
// within margin of its surface (a mesh: within margin of its surface only)? Exact distances
// (box: to the box; cylinder: radial and axial excess; sphere: to the centre; mesh: to the
// nearest triangle, known_mesh_tree.hpp), after a bounds test. Real-time safe.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cgrasp/world/world_model.hpp"
#include "known_mesh_tree.hpp"

namespace cgrasp::world::detail {

struct KnownObjectF {
  KnownObject::Shape shape = KnownObject::Shape::kBox;
  Eigen::Matrix3f R_OW;  // W to the object's frame
  Eigen::Vector3f p_WO;
  Eigen::Vector3f half_m;  // box: half edges; cylinder: (radius, radius, half length)
  float radius_m = 0.0f;   // cylinder, sphere
  float margin_m = 0.0f;
  Eigen::AlignedBox3f bounds;             // the solid grown by margin_m, axis-aligned in W
  const KnownMeshTree* meshes = nullptr;  // mesh: the storage of its tree, rooted at mesh_root
  std::uint32_t mesh_root = 0;

  // A mesh whose triangles meshes->add() returned root for.
  static KnownObjectF mesh(const KnownMeshTree& meshes, std::uint32_t root, double margin_m) noexcept {
    KnownObjectF f;
    f.shape = KnownObject::Shape::kMesh;
    f.margin_m = static_cast<float>(margin_m);
    f.meshes = &meshes;
    f.mesh_root = root;
    const Eigen::AlignedBox3f& box = meshes.box(root);
    f.bounds = Eigen::AlignedBox3f(box.min().array() - f.margin_m, box.max().array() + f.margin_m);
    return f;
  }

  // A box, cylinder or sphere (a mesh: mesh()).
  static KnownObjectF from(const KnownObject& o, double margin_m) noexcept {
    KnownObjectF f;
    f.shape = o.shape;
    f.R_OW = o.X_WO.linear().transpose().cast<float>();
    f.p_WO = o.X_WO.translation().cast<float>();
    f.margin_m = static_cast<float>(margin_m);
    f.radius_m = static_cast<float>(o.radius_m);
    switch (o.shape) {
      case KnownObject::Shape::kBox: f.half_m = (0.5 * o.size_m).cast<float>(); break;
      case KnownObject::Shape::kCylinder:
        f.half_m = Eigen::Vector3f(f.radius_m, f.radius_m, static_cast<float>(0.5 * o.length_m));
        break;
      case KnownObject::Shape::kSphere: f.half_m = Eigen::Vector3f::Constant(f.radius_m); break;
      case KnownObject::Shape::kMesh: break;  // mesh() builds those
    }
    // The box of the grown solid in O, rotated into W: |R| times the half extents.
    const Eigen::Vector3f extent_W =
        o.X_WO.linear().cwiseAbs().cast<float>() * f.half_m + Eigen::Vector3f::Constant(f.margin_m);
    f.bounds = Eigen::AlignedBox3f(f.p_WO - extent_W, f.p_WO + extent_W);
    return f;
  }

  [[nodiscard]] bool contains(const Eigen::Vector3f& p_W) const noexcept {
    if (!bounds.contains(p_W)) return false;
    const float margin_sq = margin_m * margin_m;
    if (shape == KnownObject::Shape::kMesh) return meshes->within(mesh_root, p_W, margin_sq);
    const Eigen::Vector3f p_O = R_OW * (p_W - p_WO);
    switch (shape) {
      case KnownObject::Shape::kBox: return (p_O.cwiseAbs() - half_m).cwiseMax(0.0f).squaredNorm() <= margin_sq;
      case KnownObject::Shape::kCylinder: {
        const float radial = std::max(std::hypot(p_O.x(), p_O.y()) - radius_m, 0.0f);
        const float axial = std::max(std::fabs(p_O.z()) - half_m.z(), 0.0f);
        return radial * radial + axial * axial <= margin_sq;
      }
      case KnownObject::Shape::kSphere: {
        const float reach = radius_m + margin_m;
        return p_O.squaredNorm() <= reach * reach;
      }
      case KnownObject::Shape::kMesh: break;  // above
    }
    return false;
  }
};

}  // namespace cgrasp::world::detail
