#include "cgrasp/motion/collision_object.hpp"

#include <cmath>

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

}  // namespace cgrasp::motion
