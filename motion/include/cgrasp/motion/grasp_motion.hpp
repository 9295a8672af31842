// Planning to a grasp pose: every IK solution of the pre-grasp pose (the grasp pose backed off
// along its approach axis z) is a goal of one planner query (OMPL GoalStates); from the
// pre-grasp reached, a straight joint-space segment to the IK solution of the grasp pose on
// the same branch (the nearest one within max_branch_jump_rad) completes the motion. That
// approach segment is checked for collision, and the tool's deviation from the straight
// Cartesian line between the two poses is bounded (max_approach_deviation_m). Optionally a
// lift (lift_height_m straight up in W from the grasp) on the same branch must be free too, or,
// with GraspApproach::plan_blocked_lift, have free end states there for a planner query around
// what blocks it (plan_lift).
// The pre-grasp distances are tried in order; the first that gives at least one goal is
// planned to (a grasp near the robot may have its 10 cm pre-grasp in self-collision and a
// 5 cm one free). IK solutions are taken nearest the start for joints with more than 2 pi.
//
// One view (the first overload): the planner's own validity checks everything; the approach
// is checked with Planner::check_motion. Two views (GraspMotionViews): the transit (start to
// pre-grasp, and the pre-grasp state) is checked by the planner's validity, the approach, the
// grasp state and the lift by another checker: a pick plans its transit against the map with
// the target object as an obstacle and lets the fingers enter the object's box
// (world::TargetInView::kObstacle / kLeftOut). Its segments are checked in steps in which no
// arm point moves more than segment_step_m (CollisionChecker::displacement_bound_m).
//
// Frames: X_WT the tool frame T (RobotModel's, z = approach) at the grasp, in W.
// Errors: kInvalidArgument for a non-finite or non-rigid pose or a bad distance; kNoSolution
// "grasp pose unreachable" when IK has no solution within the limits for the grasp (also for
// the lift or every pre-grasp distance); when no IK solution of the grasp (or of a pre-grasp)
// is free: one view kInvalidArgument "... in collision", two views kNoSolution with how many
// meet the map and how many the arm itself, the body and (describe_contact) what it meets;
// kNoSolution when no branch has a free, straight approach (and lift); the planner's errors
// otherwise (from the first distance that gives goals: later distances are not tried then).
// Per-request code: allocates (OMPL, the goal lists).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/motion/planner.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::motion {

struct GraspApproach {
  // The hand stops this far back along the approach first (m, >= 0); tried in order.
  std::vector<double> pre_grasp_distances_m = {0.10};
  double lift_height_m = 0.0;              // > 0: a free straight lift this far up in W is required
  double max_approach_deviation_m = 0.01;  // tool off the straight line during the approach
  double max_branch_jump_rad = 1.0;        // grasp and pre-grasp solutions further apart are other branches
  // true: when no branch of a pre-grasp distance has a free straight lift, the branches whose
  // lift pose has free IK solutions within max_branch_jump_rad of the grasp are its goals, with
  // those solutions as GraspGoal::lift_goals, for plan_lift to plan the lift around what blocks
  // it (as a MoveIt user plans to a pose goal when the Cartesian path fails). false: such a
  // branch is no goal.
  bool plan_blocked_lift = false;
};

// One goal of a grasp pose: a free pre-grasp IK solution with the grasp and lift solutions on
// its branch, the approach between them free and straight.
struct GraspGoal {
  JointVector pre_grasp = JointVector::Zero();
  JointVector grasp = JointVector::Zero();
  // The straight lift's end (= grasp when no lift was asked for); with lift_goals, the nearest of them.
  JointVector lift = JointVector::Zero();
  double approach_deviation_m = 0.0;
  // Empty when the straight lift grasp-lift is free. Otherwise (GraspApproach::plan_blocked_lift)
  // the free IK solutions of the lift pose on the grasp's branch, nearest first: the goals of the
  // lift's planner query, and what meets what on the straight lift to the nearest (describe()).
  std::vector<JointVector> lift_goals;
  std::string straight_lift_contact;
};

// The goals of the first pre-grasp distance (GraspApproach::pre_grasp_distances_m, in order)
// that gives any: the planner's goal states for the transit.
struct GraspGoals {
  std::vector<GraspGoal> goals;
  double pre_grasp_distance_m = 0.0;
};

struct GraspMotion {
  JointPath path;  // start ... pre-grasp, grasp (the last segment is the approach)
  JointVector pre_grasp = JointVector::Zero();
  JointVector grasp = JointVector::Zero();
  JointVector lift = JointVector::Zero();  // = grasp when no lift was asked for
  double pre_grasp_distance_m = 0.0;       // of GraspApproach::pre_grasp_distances_m, the one used
  PlanResult transit;                      // the planner's part (start to pre-grasp)
  double approach_deviation_m = 0.0;
  // The chosen goal's (GraspGoal): not empty when the lift is to be planned (plan_lift).
  std::vector<JointVector> lift_goals;
  std::string straight_lift_contact;
};

// One view of the map for the two-view planning.
struct GraspCheckView {
  const CollisionChecker* checker = nullptr;
  // Optional: what a colliding body meets in this view (e.g. the map's cells there), appended
  // to the failure reason; called only on failure.
  std::function<std::string(const JointVector& q, const CheckResult& why)> describe_contact;
};

struct GraspMotionViews {
  // The checker the planner's validity function answers with (the same verdicts): pre-grasp
  // states are checked with it and its verdicts explain failures. Required.
  GraspCheckView transit;
  GraspCheckView approach;  // the approach segment and the grasp state (the lift too, without lift). Required.
  // Optional: the lift's states and segment, e.g. a checker carrying the object in the hand
  // (attached_body.hpp); the approach's checker when null. A lift it refuses is named in the
  // failure with what meets what there (describe()).
  GraspCheckView lift;
  double segment_step_m = 0.02;  // > 0: no arm point moves further between checked states
};

// Largest distance of the tool from the straight Cartesian line between its positions at a and
// b, sampled at 16 points of the joint-space segment a-b (m).
[[nodiscard]] double approach_deviation_m(const RobotModel& robot, const JointVector& a, const JointVector& b);

// True when every state along the straight joint segment a-b is valid for checker, checked in
// n = ceil(displacement_bound_m(a, b) / step_m) steps, both ends included. Const, no heap.
[[nodiscard]] bool segment_free(const CollisionChecker& checker, const JointVector& a, const JointVector& b,
                                double step_m) noexcept;

// One view: the planner's validity for every state.
[[nodiscard]] lib::Result<GraspMotion> plan_to_grasp(Planner& planner, const RobotModel& robot,
                                                     const JointVector& start, const lib::Isometry3& X_WT,
                                                     const GraspApproach& approach = {},
                                                     const PlanOptions& options = {});

// Two views, everything but the planner query: the goals of X_WT, or the error plan_to_grasp
// would give before planning. Cheap next to a plan (IK and the checks of a few segments), so a
// caller can rank or drop grasps by reachability first. Const on the checkers; allocates.
[[nodiscard]] lib::Result<GraspGoals> find_grasp_goals(const RobotModel& robot, const GraspMotionViews& views,
                                                       const JointVector& start, const lib::Isometry3& X_WT,
                                                       const GraspApproach& approach = {});

// The planner query from start to goals (as find_grasp_goals gave them for the same start and
// the planner's view): the transit path, then the approach to the chosen goal's grasp.
// kInvalidArgument for no goal; the planner's errors otherwise.
[[nodiscard]] lib::Result<GraspMotion> plan_to_grasp_goals(Planner& planner, const GraspGoals& goals,
                                                           const JointVector& start, const PlanOptions& options = {});

// The lift of a motion whose straight lift is blocked (motion.lift_goals not empty): a query of
// lift_planner, whose validity must be the lift view's (the checker with the object in the hand),
// from motion.grasp to any of motion.lift_goals; the path ends at the goal reached.
// kInvalidArgument when motion has no lift goals; otherwise the planner's error code with a
// message naming what blocks the straight lift ("lift: the straight lift collides (attached
// 'target' against a static obstacle 'plate') and the planner found no way around: ...").
[[nodiscard]] lib::Result<PlanResult> plan_lift(Planner& lift_planner, const GraspMotion& motion,
                                                const PlanOptions& options = {});

// Two views: transit (the planner's) and approach (views.approach), see the header comment;
// find_grasp_goals then plan_to_grasp_goals.
// kInvalidArgument when a view's checker is missing or segment_step_m is not > 0.
[[nodiscard]] lib::Result<GraspMotion> plan_to_grasp(Planner& planner, const RobotModel& robot,
                                                     const GraspMotionViews& views, const JointVector& start,
                                                     const lib::Isometry3& X_WT, const GraspApproach& approach = {},
                                                     const PlanOptions& options = {});

}  // namespace cgrasp::motion
