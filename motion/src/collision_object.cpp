#include "cgrasp/motion/collision_object.hpp"

#include <cmath>
#include <numbers>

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

lib::Status CollisionObject::validate() const {
  const auto size_ok = [](double s) { return s > 0.0 && s <= kMaxObjectSizeM; };
  bool sizes = false;
  switch (shape) {
    case Shape::kBox: sizes = size_ok(size_m.x()) && size_ok(size_m.y()) && size_ok(size_m.z()); break;
    case Shape::kCylinder: sizes = size_ok(radius_m) && size_ok(length_m); break;
    case Shape::kSphere: sizes = size_ok(radius_m); break;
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

void read_collision_object(lib::ConfigReader& reader, CollisionObject& object) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  reader.required("name", object.name);
  const int shapes = int(reader.has("box")) + int(reader.has("cylinder")) + int(reader.has("sphere"));
  reader.check(shapes == 1, "box|cylinder|sphere", "give exactly one of box, cylinder or sphere");
  if (reader.failed()) return;
  lib::Vector3 xyz = lib::Vector3::Zero();
  lib::Vector3 rpy = lib::Vector3::Zero();
  const auto read_pose = [&](lib::ConfigReader& s, bool with_rotation) {
    s.optional_in("xyz_m", xyz, -kMaxObjectPositionM, kMaxObjectPositionM);
    if (with_rotation) s.optional_in("rpy_rad", rpy, -kTwoPi, kTwoPi);
  };
  if (reader.has("box")) {
    object.shape = CollisionObject::Shape::kBox;
    reader.section("box", [&](lib::ConfigReader& s) {
      s.required_in("size_m", object.size_m, 1e-6, kMaxObjectSizeM);
      read_pose(s, true);
    });
  } else if (reader.has("cylinder")) {
    object.shape = CollisionObject::Shape::kCylinder;
    reader.section("cylinder", [&](lib::ConfigReader& s) {
      s.required_in("radius_m", object.radius_m, 1e-6, kMaxObjectSizeM)
          .required_in("length_m", object.length_m, 1e-6, kMaxObjectSizeM);
      read_pose(s, true);
    });
  } else {
    object.shape = CollisionObject::Shape::kSphere;
    reader.section("sphere", [&](lib::ConfigReader& s) {
      s.required_in("radius_m", object.radius_m, 1e-6, kMaxObjectSizeM);
      read_pose(s, false);
    });
  }
  if (reader.failed()) return;
  object.X_WO = detail::pose_from_xyz_rpy(xyz, rpy);
  const lib::Status valid = object.validate();
  reader.check(valid.ok(),
               object.shape == CollisionObject::Shape::kBox        ? "box"
               : object.shape == CollisionObject::Shape::kCylinder ? "cylinder"
                                                                   : "sphere",
               valid.message());
}

}  // namespace cgrasp::motion
