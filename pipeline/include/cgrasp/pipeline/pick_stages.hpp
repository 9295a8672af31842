// The default stages of a pick, in the order default_pick_stages() gives them. Each says what
// it reads from and writes to the PickContext (pick_stage.hpp); a replacement keeps that.
//
//   perceive      parts.camera -> parts.frame; context.X_WC (the frame's, else parts.X_WC);
//                 context.arm_state (the arm's joints at the frame)
//   integrate     the frame into parts.world, self-filtered by the arm's capsules at
//                 arm_state; report.integration, report.octree_bytes
//   grasp         parts.grasp on the frame (cropped to the workspace box), object by object
//                 in its order until one has a grasp whose pre-grasp, approach and lift have
//                 free IK solutions from arm_state (motion::find_grasp_goals, inside this
//                 stage's budget): context.candidates (those, best first) and their goals;
//                 the object and its shadow set as the world's target, its box as
//                 context.target_W (held for the lift checks); report.grasp,
//                 report.ranked_X_WG, report.X_WG/X_WT of the best reachable
//   plan          the candidates in order until one is planned to (plan_stage.cpp):
//                 report.path, context.q_grasp, context.q_lift, report.grasp_rank, ...
//   parameterise  report.approach and report.lift from the path, at context.period_s
//   execute       opens the gripper, streams report.approach            (moves hardware)
//   close         closes the gripper until it reports the object, then attaches
//                 context.target_W to the lift checker's tool there       (moves hardware)
//   lift          streams the lift from the measured joints (checked with the target held),
//                 checks the hold                                          (moves hardware)
//   release       with PickConfig::release_after_lift: opens the gripper, detaches the
//                 target from the lift checker where the arm is and adds it to the transit
//                 and approach checkers as a collision object; report.released_W
//                                                                          (moves hardware)
#pragma once

#include <memory>
#include <vector>

#include "cgrasp/pipeline/pick_config.hpp"
#include "cgrasp/pipeline/pick_stage.hpp"

namespace cgrasp::pipeline {

[[nodiscard]] std::unique_ptr<PickStage> make_perceive_stage();
[[nodiscard]] std::unique_ptr<PickStage> make_integrate_stage();
[[nodiscard]] std::unique_ptr<PickStage> make_grasp_stage();
[[nodiscard]] std::unique_ptr<PickStage> make_plan_stage();
[[nodiscard]] std::unique_ptr<PickStage> make_parameterise_stage();
[[nodiscard]] std::unique_ptr<PickStage> make_execute_stage();
[[nodiscard]] std::unique_ptr<PickStage> make_close_stage();
[[nodiscard]] std::unique_ptr<PickStage> make_lift_stage();
[[nodiscard]] std::unique_ptr<PickStage> make_release_stage();

// The eight stages from perceive to lift with their budgets from config.budgets_ms, and release
// after them when config.release_after_lift.
[[nodiscard]] std::vector<PickStageSlot> default_pick_stages(const PickConfig& config);

}  // namespace cgrasp::pipeline
