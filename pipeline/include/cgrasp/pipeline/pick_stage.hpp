// PickStage: one step of a pick (perceive, integrate, grasp, plan, ...) as an object that a
// controller can replace, insert or test alone. A stage runs on the pick's context under its
// budget and returns a Status; PickPipeline runs its ordered list of stages through a
// StageRunner (times, allocations, the first failure stops the rest). The default stages are
// in pick_stages.hpp.
//
// PickContext is what the stages share over one pick: the configuration and the parts (not
// owned), the planning state built once at PickPipeline::create(), the report being filled,
// and what one stage hands the next (the arm's joints at the frame, X_WC, the ranked grasps,
// the planned grasp and lift joints). A stage reads what earlier stages wrote and writes what
// it promises below; a replacement keeps the same promises.
// Not thread-safe: one pick at a time.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/hal/arm.hpp"
#include "cgrasp/lib/status.hpp"
#include "cgrasp/lib/time.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/motion/grasp_motion.hpp"
#include "cgrasp/motion/joint_types.hpp"
#include "cgrasp/motion/planner.hpp"
#include "cgrasp/pipeline/pick_config.hpp"
#include "cgrasp/world/octree_collision_view.hpp"

namespace cgrasp::pipeline {

struct PickParts;
struct PickReport;

// Built at PickPipeline::create() and kept across picks.
struct PickPlanningState {
  // The checker of the current pick (rebuilt once the map and the target are known); the
  // planner's validity and free-stretch functions read it through this member.
  std::optional<motion::CollisionChecker> checker;
  // The same map with the target left out: the approach, grasp and lift (grasp_motion.hpp).
  std::optional<motion::CollisionChecker> approach_checker;
  // The approach's map with the target held by the tool (PickContext::target_W attached, its
  // voxels left out as in the approach's): the lift, when PickConfig::attach_target. The held
  // target meets held_view, the arm the approach's map.
  std::optional<motion::CollisionChecker> lift_checker;
  std::shared_ptr<const world::OctreeCollisionView> transit_view;  // the checkers' maps
  std::shared_ptr<const world::OctreeCollisionView> approach_view;
  // The observed occupied voxels with the target box left out (TargetInView::kLeftOutObservedOnly).
  std::shared_ptr<const world::OctreeCollisionView> held_view;
  std::unique_ptr<motion::Planner> planner;
  // The planner's bound on how far an arm point moves between checked states, also used for
  // the approach and lift segments (m).
  double segment_step_m = 0.0;
  // The frame as the grasp search sees it: points outside the crop box set to NaN (same
  // layout, so an organized frame stays organized). Sized to the frame's capacity at create().
  std::vector<Eigen::Vector3f> grasp_points_C;
};

// A grasp candidate's goals (motion::find_grasp_goals) and what they were found for: the plan
// stage plans to them while the candidate's pose and the start are still these.
struct CandidateGoals {
  lib::Isometry3 X_FG = lib::Isometry3::Identity();
  motion::JointVector q_start = motion::JointVector::Zero();
  motion::GraspGoals goals;
};

struct PickContext {
  PickContext(const PickConfig& config_in, PickParts& parts_in, PickPlanningState& planning_in,
              PickReport& report_in) noexcept
      : config(config_in), parts(parts_in), planning(planning_in), report(report_in) {}

  const PickConfig& config;
  PickParts& parts;
  PickPlanningState& planning;
  PickReport& report;
  motion::JointLimits limits;  // the robot's, scaled by the config's velocity/acceleration scaling
  double period_s = 0.0;       // the arm's control period
  // perceive: the camera frame is in parts.frame; the arm's joints at it and the camera pose.
  hal::JointState arm_state;
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
  // grasp: the grasp planner's ranked grasps (in C, best first), each with free IK solutions
  // for its pre-grasp, approach and lift from arm_state (the search's reach filter), copied:
  // the planner's views last only until its next plan(). candidate_goals holds their goals
  // (motion::find_grasp_goals), in the same order.
  std::vector<grasp::Grasp> candidates;
  std::vector<CandidateGoals> candidate_goals;
  // grasp: moves on to the next object of the grasp planner's order that has a reachable
  // grasp, replacing candidates, the world's target and the report's grasp (kNotFound when no
  // object is left); the plan stage calls it once no candidate of the current object is
  // planned to. Empty: no other object is offered.
  std::function<lib::Status(PickContext&, lib::Deadline)> next_object;
  // grasp: the target's shape in W, a box from just above its foot up over its points and
  // unseen part (the world's target shadow box), named "target": what the hand holds once
  // the gripper closes (PickConfig::attach_target). Empty: the lift is checked with the hand empty.
  std::optional<motion::CollisionObject> target_W;
  // plan: the joints at the grasp and at the end of the lift (report.path ends at q_grasp), and
  // the lift's path from q_grasp to q_lift: the straight segment's two ends, or the path planned
  // around what the held object meets on it (motion::plan_lift); empty (a plan stage of the
  // controller's own): the straight segment.
  motion::JointVector q_grasp = motion::JointVector::Zero();
  motion::JointVector q_lift = motion::JointVector::Zero();
  motion::JointPath lift_path;
};

class PickStage {
 public:
  PickStage() = default;
  PickStage(const PickStage&) = delete;
  PickStage& operator=(const PickStage&) = delete;
  virtual ~PickStage() = default;

  // The stage's name in the report and the budget table.
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
  // Whether it moves the arm or the gripper: a plan-only run (RunMode::kPlanOnly) stops before
  // the first stage that does.
  [[nodiscard]] virtual bool moves_hardware() const noexcept { return false; }
  // An error stops the pick (the later stages are recorded as skipped). An anytime stage
  // returns its best within the budget; the runner judges an overrun (OverrunPolicy).
  virtual lib::Status run(PickContext& context, const lib::Budget& budget) = 0;
};

// A stage and its time budget, as the pipeline runs them in order.
struct PickStageSlot {
  std::unique_ptr<PickStage> stage;
  double budget_ms = 0.0;
};

// A stage from a callable, for a step that needs no state of its own (a user's extra check, a
// fake in a test).
using PickStageFunction = std::function<lib::Status(PickContext&, const lib::Budget&)>;
[[nodiscard]] std::unique_ptr<PickStage> make_stage(std::string name, PickStageFunction run,
                                                    bool moves_hardware = false);

}  // namespace cgrasp::pipeline
