#include "cgrasp/motion/attached_body.hpp"

#include <utility>

namespace cgrasp::motion {

std::vector<std::string> touch_links(const CollisionModel& model, int link) {
  std::vector<std::string> names;
  for (const CollisionBody& body : model.bodies) {
    if (body.link == link) names.push_back(body.name);
  }
  return names;
}

lib::Result<AttachedBody> AttachedBody::held_by_tool(const RobotModel& robot, const CollisionObject& object_W,
                                                     const lib::Isometry3& X_WT,
                                                     std::vector<std::string> allowed_contacts) {
  auto rigid = lib::rigid_transform_from_matrix(X_WT.matrix());
  if (!X_WT.matrix().allFinite() || !rigid.ok()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "attached body '%s': the tool pose is not finite and rigid", object_W.name.c_str());
  }
  const RobotModel::Description& d = robot.description();
  AttachedBody body;
  body.object = object_W;
  body.link = kToolLink;
  body.X_LO = d.X_6E * d.X_ET * X_WT.inverse() * object_W.X_WO;
  body.allowed_contacts = std::move(allowed_contacts);
  return body;
}

CollisionObject AttachedBody::in_world(const RobotModel& robot, const JointVector& q) const {
  LinkPoses X_WL;
  robot.link_poses(q, X_WL, robot.X_WB());
  CollisionObject o = object;
  o.X_WO = X_WL[static_cast<std::size_t>(link)] * X_LO;
  return o;
}

lib::Status AttachedBody::validate(const CollisionModel& model) const {
  CGRASP_RETURN_IF_ERROR(object.validate());
  if (object.shape == CollisionObject::Shape::kMesh) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "attached body '%s': a mesh cannot be attached (a box, cylinder or sphere can)",
                           object.name.c_str());
  }
  if (link < 0 || link >= kNumLinkFrames) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "attached body '%s': link %d does not exist (0..%d)",
                           object.name.c_str(), link, kNumLinkFrames - 1);
  }
  if (!X_LO.matrix().allFinite() || !lib::rigid_transform_from_matrix(X_LO.matrix()).ok() ||
      !(X_LO.translation().norm() <= kMaxObjectSizeM)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "attached body '%s': its pose on the link must be finite, rigid and within %g m",
                           object.name.c_str(), kMaxObjectSizeM);
  }
  for (const std::string& name : allowed_contacts) {
    if (model.find(name) < 0) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "attached body '%s': allowed contact '%s' is no body of the collision model",
                             object.name.c_str(), name.c_str());
    }
  }
  return lib::Status::ok_status();
}

}  // namespace cgrasp::motion
