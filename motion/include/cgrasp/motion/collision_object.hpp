// CollisionObject: a known solid of the planning scene (a table, a shelf board, a post), posed
// in W and checked exactly against the arm's collision bodies (CollisionChecker::add_object),
// never voxelised. Shapes as in moveit_msgs/SolidPrimitive: a box of full edge lengths centred
// on O, a cylinder of a radius and a length along O's z centred on O, a sphere centred on O.
//
// Frames: W world, O the object's frame (X_WO). Units: metres.
// Limits: sizes in (0, kMaxObjectSizeM], the position within kMaxObjectPositionM of W's origin,
// the rotation orthonormal (to 1e-6). Plain data; validate() allocates nothing.
#pragma once

#include <cstdint>
#include <string>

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

}  // namespace cgrasp::motion
