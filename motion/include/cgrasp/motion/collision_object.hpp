// CollisionObject: a known solid of the planning scene (a table, a shelf board, a post), posed
// in W and checked exactly against the arm's collision bodies (CollisionChecker::add_object),
// never voxelised. Shapes as in moveit_msgs/SolidPrimitive: a box of full edge lengths centred
// on O, a cylinder of a radius and a length along O's z centred on O, a sphere centred on O.
//
// Frames: W world, O the object's frame (X_WO). Units: metres.
// Limits: sizes in (0, kMaxObjectSizeM], the position within kMaxObjectPositionM of W's origin,
// the rotation orthonormal (to 1e-6). Plain data; validate() allocates nothing.
// In a YAML file (a cell's collision_objects, read_collision_object) an object is a map with its
// name and exactly one shape:
//   {name: table, box: {size_m: [x, y, z], xyz_m: [x, y, z], rpy_rad: [r, p, y]}}
//   {name: post, cylinder: {radius_m: r, length_m: l, xyz_m: [..], rpy_rad: [..]}}
//   {name: ball, sphere: {radius_m: r, xyz_m: [..]}}
// xyz_m and rpy_rad (fixed axes, R = Rz Ry Rx) give X_WO and default to zero.
#pragma once

#include <cstdint>
#include <string>

#include "cgrasp/lib/config.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/status.hpp"

namespace cgrasp::motion {

inline constexpr double kMaxObjectSizeM = 100.0;
inline constexpr double kMaxObjectPositionM = 1000.0;

struct CollisionObject {
  enum class Shape : std::uint8_t { kBox, kCylinder, kSphere };
  std::string name;
  Shape shape = Shape::kBox;
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  lib::Vector3 size_m = lib::Vector3::Zero();  // box: full edge lengths
  double radius_m = 0.0;                       // cylinder, sphere
  double length_m = 0.0;                       // cylinder, along O's z

  static CollisionObject box(std::string name, const lib::Isometry3& X_WO, const lib::Vector3& size_m);
  static CollisionObject cylinder(std::string name, const lib::Isometry3& X_WO, double radius_m, double length_m);
  static CollisionObject sphere(std::string name, const lib::Vector3& p_WO, double radius_m);

  // kInvalidArgument naming the object and the cause: a size outside (0, kMaxObjectSizeM], a
  // pose that is not finite, not rigid or farther than kMaxObjectPositionM.
  [[nodiscard]] lib::Status validate() const;
};

// Reads one object in the YAML form above from reader's map into object (sizes and positions
// range-checked as read, then validate()); errors are the reader's, naming the key. Init time
// (allocates).
void read_collision_object(lib::ConfigReader& reader, CollisionObject& object);

}  // namespace cgrasp::motion
