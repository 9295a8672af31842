#include "cgrasp/motion/collision_object.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "cgrasp/motion/mesh_file.hpp"
#include "robot_yaml.hpp"

namespace cgrasp::motion {

CollisionObject CollisionObject::box(std::string name, const lib::Isometry3& X_WO, const lib::Vector3& size_m) {
  CollisionObject o;
  o.name = std::move(name);
  o.shape = Shape::kBox;
  o.X_WO = X_WO;
  o.size_m = size_m;
  return o;
}

CollisionObject CollisionObject::cylinder(std::string name, const lib::Isometry3& X_WO, double radius_m,
                                          double length_m) {
  CollisionObject o;
  o.name = std::move(name);
  o.shape = Shape::kCylinder;
  o.X_WO = X_WO;
  o.radius_m = radius_m;
  o.length_m = length_m;
  return o;
}

CollisionObject CollisionObject::sphere(std::string name, const lib::Vector3& p_WO, double radius_m) {
  CollisionObject o;
  o.name = std::move(name);
  o.shape = Shape::kSphere;
  o.X_WO.setIdentity();
  o.X_WO.translation() = p_WO;
  o.radius_m = radius_m;
  return o;
}

CollisionObject CollisionObject::triangle_mesh(std::string name, const lib::Isometry3& X_WO,
                                               std::shared_ptr<const TriangleMesh> mesh) {
  CollisionObject o;
  o.name = std::move(name);
  o.shape = Shape::kMesh;
  o.X_WO = X_WO;
  o.mesh = std::move(mesh);
  return o;
}

Eigen::AlignedBox3d TriangleMesh::bounds_O() const noexcept {
  Eigen::AlignedBox3d box;
  for (const lib::Vector3& v : vertices_O) box.extend(v);
  return box;
}

namespace {

lib::Status mesh_error(const std::string& name, const char* cause) {
  return lib::make_error(lib::ErrorCode::kInvalidArgument, "collision object '%s': mesh %s", name.c_str(), cause);
}

// The limits of collision_object.hpp, the first offender named.
lib::Status validate_mesh(const std::string& name, const TriangleMesh* mesh) {
  if (mesh == nullptr) return mesh_error(name, "is missing");
  const std::size_t nv = mesh->vertices_O.size();
  const std::size_t nt = mesh->triangles.size();
  if (nv == 0 || nv > kMaxMeshVertices || nt == 0 || nt > kMaxMeshTriangles) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "collision object '%s': mesh has %zu vertices and %zu triangles, need 1..%zu and 1..%zu",
                           name.c_str(), nv, nt, kMaxMeshVertices, kMaxMeshTriangles);
  }
  for (std::size_t i = 0; i < nv; ++i) {
    const lib::Vector3& v = mesh->vertices_O[i];
    if (!v.allFinite() || !(v.cwiseAbs().maxCoeff() <= kMaxObjectPositionM)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "collision object '%s': mesh vertex %zu (%g, %g, %g) is not finite or beyond %g m of O",
                             name.c_str(), i, v.x(), v.y(), v.z(), kMaxObjectPositionM);
    }
  }
  bool has_area = false;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& tri = mesh->triangles[t];
    for (std::uint32_t index : tri) {
      if (index >= nv) {
        return lib::make_error(lib::ErrorCode::kInvalidArgument,
                               "collision object '%s': mesh triangle %zu names vertex %u of %zu", name.c_str(), t,
                               index, nv);
      }
    }
    const lib::Vector3& a = mesh->vertices_O[tri[0]];
    has_area = has_area ||
               0.5 * (mesh->vertices_O[tri[1]] - a).cross(mesh->vertices_O[tri[2]] - a).norm() > kMinTriangleAreaM2;
  }
  if (!has_area) return mesh_error(name, "has only degenerate triangles (no area above 1e-12 m^2)");
  return lib::Status::ok_status();
}

}  // namespace

Eigen::AlignedBox3d CollisionObject::local_bounds_O() const noexcept {
  lib::Vector3 half = lib::Vector3::Zero();
  switch (shape) {
    case Shape::kBox: half = 0.5 * size_m; break;
    case Shape::kCylinder: half = lib::Vector3(radius_m, radius_m, 0.5 * length_m); break;
    case Shape::kSphere: half = lib::Vector3::Constant(radius_m); break;
    case Shape::kMesh: return mesh ? mesh->bounds_O() : Eigen::AlignedBox3d();
  }
  return Eigen::AlignedBox3d(-half, half);
}

Eigen::AlignedBox3d CollisionObject::world_bounds_W() const noexcept {
  const Eigen::AlignedBox3d local = local_bounds_O();
  if (local.isEmpty()) return local;
  const lib::Vector3 center = X_WO * local.center();
  const lib::Vector3 extent = X_WO.linear().cwiseAbs() * (0.5 * local.sizes());
  return Eigen::AlignedBox3d(center - extent, center + extent);
}

lib::Status CollisionObject::validate() const {
  const auto size_ok = [](double s) { return s > 0.0 && s <= kMaxObjectSizeM; };
  bool sizes = false;
  switch (shape) {
    case Shape::kBox: sizes = size_ok(size_m.x()) && size_ok(size_m.y()) && size_ok(size_m.z()); break;
    case Shape::kCylinder: sizes = size_ok(radius_m) && size_ok(length_m); break;
    case Shape::kSphere: sizes = size_ok(radius_m); break;
    case Shape::kMesh:
      CGRASP_RETURN_IF_ERROR(validate_mesh(name, mesh.get()));
      sizes = true;
      break;
  }
  if (!sizes) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "collision object '%s': sizes must lie in (0, %g] m",
                           name.c_str(), kMaxObjectSizeM);
  }
  const lib::Matrix3 R = X_WO.linear();
  if (!X_WO.matrix().allFinite() || !(X_WO.translation().norm() <= kMaxObjectPositionM)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "collision object '%s': pose must be finite and within %g m of W's origin", name.c_str(),
                           kMaxObjectPositionM);
  }
  if (!((R.transpose() * R - lib::Matrix3::Identity()).cwiseAbs().maxCoeff() <= 1e-6) || !(R.determinant() > 0.0)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "collision object '%s': rotation is not a rotation",
                           name.c_str());
  }
  return lib::Status::ok_status();
}

void read_collision_object(lib::ConfigReader& reader, CollisionObject& object, const std::filesystem::path& base_dir) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  reader.required("name", object.name);
  const int shapes =
      int(reader.has("box")) + int(reader.has("cylinder")) + int(reader.has("sphere")) + int(reader.has("mesh"));
  reader.check(shapes == 1, "box|cylinder|sphere|mesh", "give exactly one of box, cylinder, sphere or mesh");
  if (reader.failed()) return;
  lib::Vector3 xyz = lib::Vector3::Zero();
  lib::Vector3 rpy = lib::Vector3::Zero();
  const auto read_pose = [&](lib::ConfigReader& s, bool with_rotation) {
    s.optional_in("xyz_m", xyz, -kMaxObjectPositionM, kMaxObjectPositionM);
    if (with_rotation) s.optional_in("rpy_rad", rpy, -kTwoPi, kTwoPi);
  };
  const char* shape_key = "box";
  if (reader.has("box")) {
    object.shape = CollisionObject::Shape::kBox;
    reader.section("box", [&](lib::ConfigReader& s) {
      s.required_in("size_m", object.size_m, 1e-6, kMaxObjectSizeM);
      read_pose(s, true);
    });
  } else if (reader.has("cylinder")) {
    shape_key = "cylinder";
    object.shape = CollisionObject::Shape::kCylinder;
    reader.section("cylinder", [&](lib::ConfigReader& s) {
      s.required_in("radius_m", object.radius_m, 1e-6, kMaxObjectSizeM)
          .required_in("length_m", object.length_m, 1e-6, kMaxObjectSizeM);
      read_pose(s, true);
    });
  } else if (reader.has("sphere")) {
    shape_key = "sphere";
    object.shape = CollisionObject::Shape::kSphere;
    reader.section("sphere", [&](lib::ConfigReader& s) {
      s.required_in("radius_m", object.radius_m, 1e-6, kMaxObjectSizeM);
      read_pose(s, false);
    });
  } else {
    shape_key = "mesh";
    object.shape = CollisionObject::Shape::kMesh;
    reader.section("mesh", [&](lib::ConfigReader& s) {
      std::string file;
      double scale = 1.0;
      s.required("file", file)
          .optional_in("scale", scale, 0.0, kMaxMeshScale)
          .check(scale > 0.0, "scale", "must be > 0 (the file's unit in metres, e.g. 0.001 for millimetres)");
      read_pose(s, true);
      if (s.failed()) return;
      const std::filesystem::path relative(file);
      const std::filesystem::path path = relative.is_absolute() ? relative : (base_dir / relative).lexically_normal();
      lib::Result<TriangleMesh> mesh = load_mesh_file(path, scale);
      s.check(mesh.ok(), "file", mesh.ok() ? "" : "'" + file + "': " + std::string(mesh.status().message()));
      if (mesh.ok()) object.mesh = std::make_shared<const TriangleMesh>(std::move(mesh).value());
    });
  }
  if (reader.failed()) return;
  object.X_WO = detail::pose_from_xyz_rpy(xyz, rpy);
  const lib::Status valid = object.validate();
  reader.check(valid.ok(), shape_key, valid.message());
}

}  // namespace cgrasp::motion
