#include "stages/reach_filter.hpp"

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "stages/grasp_checkers.hpp"
#include "stages/held_box.hpp"

namespace cgrasp::pipeline::detail {
namespace {

// The box of the object's points and of its unseen part (the grasp search's rays behind the
// silhouette, in C), grown by margin_m except downward: it stops at the object's lowest
// observed point, so the space under the object's foot (the table) is not the object's.
Eigen::AlignedBox3d shadow_box_W(std::span<const Eigen::Vector3f> object_W, std::span<const Eigen::Vector3f> unseen_C,
                                 const Eigen::Isometry3f& X_WC, double margin_m) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& p : object_W) box.extend(p.cast<double>());
  const double floor_z = box.min().z();
  for (const Eigen::Vector3f& p : unseen_C) box.extend((X_WC * p).cast<double>());
  box.min().array() -= margin_m;
  box.max().array() += margin_m;
  box.min().z() = std::max(box.min().z(), floor_z);
  return box;
}

// The held object's box starts this far above the object's foot: the object standing on its
// support does not touch it at the grasp.
constexpr double kHeldFootClearanceM = 0.005;
// How far the held box stays from the voxels the camera saw beside the object: more than the
// 2 mm pad of a planned lift (grasp_checkers.cpp), with room for the straight lift's sideways
// deviation from the vertical, so that neither meets the voxels the box was moved off.
constexpr double kHeldObservedClearanceM = 0.005;

// The highest top of the cell's collision objects under box (overlapping it in x-y, their top
// at most reach_m above its floor): the support the object stands on, -inf when none. A
// capture placed without a table of its own stands its lowest point on the cell's table, so
// its foot is that top and not a known-object margin below its lowest point.
double support_top_z(const std::vector<motion::CollisionObject>& objects, const Eigen::AlignedBox3d& box,
                     double reach_m) {
  double top = -std::numeric_limits<double>::infinity();
  for (const motion::CollisionObject& o : objects) {
    const Eigen::AlignedBox3d b = o.world_bounds_W();
    const bool under = b.min().x() <= box.max().x() && b.max().x() >= box.min().x() && b.min().y() <= box.max().y() &&
                       b.max().y() >= box.min().y() && b.max().z() <= box.min().z() + reach_m;
    if (under) top = std::max(top, b.max().z());
  }
  return top;
}

}  // namespace

lib::Status ReachFilter::begin_object(std::span<const Eigen::Vector3f> object_F,
                                      std::span<const Eigen::Vector3f> unseen_F) {
  const PickConfig& c = context_.config;
  world::WorldModel& world = *context_.parts.world;
  ++objects_begun_;
  accepted_.clear();
  // The object's points in W: the collision view leaves them (and a margin) out, and the
  // never-observed part of the box around them and their unseen part (pick_config.hpp).
  const Eigen::Isometry3f X_WCf = context_.X_WC.cast<float>();
  object_W_.clear();
  object_W_.reserve(object_F.size());
  for (const Eigen::Vector3f& p : object_F) object_W_.push_back(X_WCf * p);
  CGRASP_RETURN_IF_ERROR(world.set_target_points(object_W_, c.target_margin_m));
  Eigen::AlignedBox3d held = shadow_box_W(object_W_, unseen_F, X_WCf, c.target_margin_m);
  if (c.target_shadow) CGRASP_RETURN_IF_ERROR(world.set_target_shadow_box(held));
  // What the hand will hold: the same box, from just above the object's foot. The map leaves out
  // the points within known_object_margin_m of a known object (the table), so the foot of an
  // object standing on one lies up to that much below its lowest observed point, but not
  // below the top of what it stands on.
  const double margin_m = world.config().known_object_margin_m;
  const double foot_z =
      std::max(held.min().z() - margin_m, support_top_z(context_.parts.collision_objects, held, margin_m));
  held.min().z() = std::min(foot_z + kHeldFootClearanceM, held.max().z() - kHeldFootClearanceM);
  CGRASP_RETURN_IF_ERROR(build_grasp_checkers(context_));
  // Its unseen part stops short of what the camera saw beside the object (held_box.hpp).
  Eigen::AlignedBox3d points_W;
  for (const Eigen::Vector3f& p : object_W_) points_W.extend(p.cast<double>());
  held = clear_of_observed(held, points_W, *context_.planning.held_view, kHeldObservedClearanceM);
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  X_WO.translation() = held.center();
  context_.target_W = motion::CollisionObject::box("target", X_WO, held.sizes());
  if (!context_.planning.checker->is_valid(context_.arm_state.q_rad)) {
    return lib::Status(lib::ErrorCode::kFailedPrecondition, "the arm's measured joints are in collision with the map");
  }
  views_ = grasp_motion_views(context_);
  approach_ = grasp_approach(c);
  return lib::Status::ok_status();
}

bool ReachFilter::accepts(const grasp::Grasp& grasp) {
  const motion::JointVector& q_start = context_.arm_state.q_rad;
  const lib::Isometry3 X_WT = context_.X_WC * grasp.X_FG * context_.config.X_GT;
  const lib::Status held = hold_target(context_, X_WT);
  if (!held.ok()) {
    rejections_.push_back(held);
    return false;
  }
  auto goals = motion::find_grasp_goals(*context_.parts.robot, views_, q_start, X_WT, approach_);
  if (!goals.ok()) {
    rejections_.push_back(goals.status());
    return false;
  }
  accepted_.push_back(CandidateGoals{grasp.X_FG, q_start, std::move(goals).value()});
  return true;
}

}  // namespace cgrasp::pipeline::detail
