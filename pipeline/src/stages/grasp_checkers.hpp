// The pick's two views of the map and a collision checker over each (grasp_motion.hpp): the
// transit treats the target object and its shadow as obstacles, the approach, grasp and lift
// leave them out. The grasp stage builds them once the target is set, to check its candidates'
// reachability; the plan stage asks for them again, which rebuilds them only when the world's
// map or target changed since (WorldModel::generation()), so a replaced grasp stage need not
// build them. Per-request code: allocates (the checkers, when rebuilt).
#pragma once

#include <string>
#include <vector>

#include "cgrasp/lib/status.hpp"
#include "cgrasp/motion/grasp_motion.hpp"
#include "cgrasp/pipeline/pick_stage.hpp"

namespace cgrasp::pipeline::detail {

// context.planning's checker (transit), approach_checker and lift_checker, and their views,
// over the world's current map and target (kept when they already are), each with the cell's
// collision objects (PickParts::collision_objects). The lift checker's arm meets the approach
// view, what it holds the held view (the voxels the camera saw occupied, the target's left out).
[[nodiscard]] lib::Status build_grasp_checkers(PickContext& context);

// The views over the checkers build_grasp_checkers made (valid until the next build); a failure
// reason says what the colliding body meets in that view's map (map_contact.hpp). The lift's view
// is the lift checker when the target is held (hold_target), else the approach's.
[[nodiscard]] motion::GraspMotionViews grasp_motion_views(PickContext& context);

// context.target_W attached to the lift checker's tool as it is with the tool at X_WT (the
// grasp), replacing the one held before, touching held_object_contacts(); nothing when
// the config does not attach or the grasp stage gave no target shape. The attach's
// kInvalidArgument otherwise (a contact the robot has no body for). Allocates.
[[nodiscard]] lib::Status hold_target(PickContext& context, const lib::Isometry3& X_WT);
// The bodies the held target may touch: PickConfig::held_object_contacts, or when it is empty
// the bodies on the tool link (motion::touch_links). Allocates.
[[nodiscard]] std::vector<std::string> held_object_contacts(const PickConfig& config,
                                                            const motion::CollisionModel& model);
// Whether hold_target attaches anything in this context.
[[nodiscard]] bool holds_target(const PickContext& context) noexcept;

// The pick's approach request: the config's pre-grasp distances and lift height; a grasp whose
// straight lift is blocked keeps its goals for a planned lift (GraspApproach::plan_blocked_lift).
[[nodiscard]] motion::GraspApproach grasp_approach(const PickConfig& config);

// The lift of motion planned around what blocks its straight lift (motion::plan_lift), with the
// pipeline's planner configuration (PickParts::planner) over the lift view's checker: the lift
// checker holding the target when it is held, else the approach's. The planner is made for
// this query, its steps scaled by that checker's sweep radii, which cover the attached body.
// With the target held, the query checks it grown by a few millimetres, in steps in which none
// of its points moves more than twice that, so the target as held is clear all along the path
// (the lift checker holds it as held again afterwards). The planner's errors. Allocates.
[[nodiscard]] lib::Result<motion::PlanResult> plan_lift_around(PickContext& context, const motion::GraspMotion& motion,
                                                               const motion::PlanOptions& options);

}  // namespace cgrasp::pipeline::detail
