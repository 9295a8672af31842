// AttachedBody: a solid the arm carries (the object in the hand, a tool it picked up): a
// CollisionObject's shape fixed to one of the link frames, so that it moves with the arm in
// every check of a CollisionChecker it is attached to (CollisionChecker::attach), as MoveIt's
// attached collision objects do.
//
// The body is checked against every collision object, the octree (the checker's own, or the
// one it holds for attached bodies: CollisionChecker::set_attached_octree; not at all when
// check_octree is false) and every arm body except those named in allowed_contacts (the fingers holding it,
// the palm it rests on): contact with those is allowed, as MoveIt's touch links. Two attached
// bodies are not checked against each other.
// Frames: W world, Li the link frame (robot_model.hpp, 0..6; 6 carries the flange and the tool),
// O the body's own frame (collision_object.hpp gives the shapes in O), T the tool frame.
// Units: metres. Plain data; validate() allocates nothing.
#pragma once

#include <string>
#include <vector>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/collision_object.hpp"
#include "cgrasp/motion/joint_types.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::motion {

// The link of the flange and the tool.
inline constexpr int kToolLink = kNumLinkFrames - 1;

// The names of model's bodies on link (in model order): the default allowed contacts of a body
// attached to that link, as MoveIt's touch links (the link's own geometry may touch what it
// carries). Allocates.
[[nodiscard]] std::vector<std::string> touch_links(const CollisionModel& model, int link);

struct AttachedBody {
  // Name, shape and sizes; object.X_WO is where the body was in W when it was attached.
  CollisionObject object;
  int link = kToolLink;
  lib::Isometry3 X_LO = lib::Isometry3::Identity();
  // Names of the arm's collision bodies (CollisionModel::bodies) it may touch.
  std::vector<std::string> allowed_contacts;
  // false: not tested against any octree (collision objects and the arm's bodies only).
  bool check_octree = true;

  // object_W (posed in W) held by the tool as it is when the tool is at X_WT: on link 6 with
  // X_LO = X_6T X_WT^-1 X_WO. kInvalidArgument for a pose X_WT that is not finite and rigid.
  static lib::Result<AttachedBody> held_by_tool(const RobotModel& robot, const CollisionObject& object_W,
                                                const lib::Isometry3& X_WT, std::vector<std::string> allowed_contacts);

  // Where the body is at joint state q, as a collision object in W (what detaching leaves).
  [[nodiscard]] CollisionObject in_world(const RobotModel& robot, const JointVector& q) const;

  // kInvalidArgument naming the body and the cause: the shape's sizes (CollisionObject::
  // validate), a link outside 0..6, an X_LO that is not finite or not rigid, an allowed contact
  // that names no body of model.
  [[nodiscard]] lib::Status validate(const CollisionModel& model) const;
};

}  // namespace cgrasp::motion
