// CollisionObject: a known solid of the planning scene (a table, a shelf board, a post), posed
// in W and checked exactly against the arm's collision bodies (CollisionChecker::add_object),
// never voxelised. Shapes as in moveit_msgs/SolidPrimitive: a box of full edge lengths centred
// on O, a cylinder of a radius and a length along O's z centred on O, a sphere centred on O; and
// as in shape_msgs/Mesh a triangle mesh, vertices in O and triangles as index triples (a
// surface: a body wholly inside a closed mesh without touching a triangle does not collide
// with it, as in FCL and MoveIt).
//
// Frames: W world, O the object's frame (X_WO). Units: metres.
// Limits: sizes in (0, kMaxObjectSizeM], the position within kMaxObjectPositionM of W's origin,
// the rotation orthonormal (to 1e-6). A mesh: 1..kMaxMeshVertices vertices with finite
// coordinates within kMaxObjectPositionM of O's origin, 1..kMaxMeshTriangles triangles of
// indices in range, at least one of them of area above kMinTriangleAreaM2. Plain data (a mesh
// is shared, immutable, between copies); validate() allocates nothing.
// In a YAML file (a cell's collision_objects, read_collision_object) an object is a map with its
// name and exactly one shape:
//   {name: table, box: {size_m: [x, y, z], xyz_m: [x, y, z], rpy_rad: [r, p, y]}}
//   {name: post, cylinder: {radius_m: r, length_m: l, xyz_m: [..], rpy_rad: [..]}}
//   {name: ball, sphere: {radius_m: r, xyz_m: [..]}}
//   {name: bracket, mesh: {file: bracket.stl, scale: 0.001, xyz_m: [..], rpy_rad: [..]}}
// xyz_m and rpy_rad (fixed axes, R = Rz Ry Rx) give X_WO and default to zero. A mesh's file is
// an STL (binary or ASCII) or OBJ read by load_mesh_file (mesh_file.hpp, by its extension),
// relative to the YAML file's folder unless absolute; its vertices are in O, times scale (the
// file's unit in metres, in (0, kMaxMeshScale], default 1: 0.001 for a file in millimetres).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cgrasp/lib/config.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/status.hpp"

namespace cgrasp::motion {

inline constexpr double kMaxObjectSizeM = 100.0;
inline constexpr double kMaxObjectPositionM = 1000.0;
// Mesh caps: a binary STL's three vertices per triangle fit a mesh of kMaxMeshTriangles.
inline constexpr std::size_t kMaxMeshTriangles = std::size_t{1} << 20;
inline constexpr std::size_t kMaxMeshVertices = 3 * kMaxMeshTriangles;
inline constexpr double kMinTriangleAreaM2 = 1e-12;

struct TriangleMesh {
  std::vector<lib::Vector3> vertices_O;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into vertices_O
  // The vertices' axis-aligned box in O (empty for no vertex).
  [[nodiscard]] Eigen::AlignedBox3d bounds_O() const noexcept;
};

struct CollisionObject {
  enum class Shape : std::uint8_t { kBox, kCylinder, kSphere, kMesh };
  std::string name;
  Shape shape = Shape::kBox;
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  lib::Vector3 size_m = lib::Vector3::Zero();  // box: full edge lengths
  double radius_m = 0.0;                       // cylinder, sphere
  double length_m = 0.0;                       // cylinder, along O's z
  std::shared_ptr<const TriangleMesh> mesh;    // kMesh

  static CollisionObject box(std::string name, const lib::Isometry3& X_WO, const lib::Vector3& size_m);
  static CollisionObject cylinder(std::string name, const lib::Isometry3& X_WO, double radius_m, double length_m);
  static CollisionObject sphere(std::string name, const lib::Vector3& p_WO, double radius_m);
  static CollisionObject triangle_mesh(std::string name, const lib::Isometry3& X_WO,
                                       std::shared_ptr<const TriangleMesh> mesh);

  // kInvalidArgument naming the object and the cause: a size outside (0, kMaxObjectSizeM], a
  // pose that is not finite, not rigid or farther than kMaxObjectPositionM, a mesh outside the
  // limits above (no mesh, too many vertices or triangles, a coordinate, an index, all
  // triangles degenerate: the first offender named).
  [[nodiscard]] lib::Status validate() const;
  // The shape's box in O (centre and half edges; a mesh's the box of its vertices), and that
  // box posed in W, axis-aligned: what the checkers' culls test before the exact test.
  [[nodiscard]] Eigen::AlignedBox3d local_bounds_O() const noexcept;
  [[nodiscard]] Eigen::AlignedBox3d world_bounds_W() const noexcept;
};

// Reads one object in the YAML form above from reader's map into object (sizes and positions
// range-checked as read, then validate()); a mesh file is resolved against base_dir (the YAML
// file's folder). Errors are the reader's, naming the key; a mesh file that cannot be read
// names the file and the mesh reader's reason ("collision_objects[2].mesh.file: 'x.stl':
// /cell/x.stl: no such file (mesh)"). Init time (allocates; reads the mesh file).
void read_collision_object(lib::ConfigReader& reader, CollisionObject& object, const std::filesystem::path& base_dir);

}  // namespace cgrasp::motion
