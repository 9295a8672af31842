// PickConfig: the pick pipeline's own settings: per-stage budgets, what to do on an overrun,
// and the geometry of the pick (pre-grasp distance, lift height, grasp-to-tool frame).
//
// Units: milliseconds for budgets (names say _ms), metres, newtons, seconds. Loaded from the
// "pick" section of a cell file (sim_cell.hpp) with lib::ConfigReader.
#pragma once

#include <string>
#include <vector>

#include "cgrasp/lib/config.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/pipeline/stage_runner.hpp"

namespace cgrasp::pipeline {

struct StageBudgetsMs {
  double perceive = 50.0;      // one camera frame
  double integrate = 40.0;     // the frame into the octree
  double grasp = 20.0;         // C-shape search (its deadline)
  double plan = 100.0;         // IK, BiTRRT to the pre-grasp, approach and lift segments
  double parameterise = 10.0;  // time parameterisation of approach and lift
  double execute = 15000.0;    // streaming the approach to the arm (real time)
  double close = 3000.0;       // closing the gripper until it reports the object
  double lift = 10000.0;       // streaming the lift
  double release = 3000.0;     // opening the gripper after the lift (release_after_lift)
};

struct PickConfig {
  StageBudgetsMs budgets_ms;
  OverrunPolicy overrun_policy = OverrunPolicy::kKeepBestSoFar;
  // The hand stops this far back along the approach first; tried in order until one gives a
  // reachable pre-grasp (a grasp near the robot may have no 10 cm pre-grasp but a 5 cm one).
  std::vector<double> pregrasp_distances_m = {0.10, 0.07, 0.05};
  double lift_height_m = 0.10;  // straight up in W after closing
  double close_force_n = 20.0;
  double target_margin_m = 0.01;  // the object's box, grown by this, is left out of collision
  // The object's own shadow: never-observed voxels in the box of the object's points and the
  // grasp search's unseen part (grown by target_margin_m, not below the object's lowest
  // point) count as the object's hidden part for the planner; observed voxels there still
  // collide (world_model.hpp, set_target_shadow_box). false: unknown there counts like any other.
  bool target_shadow = true;
  // The target in the hand (docs/pipeline.md, "The object in the hand"): the box of the target's
  // points and unseen part (the shadow box above) is attached to the tool for the lift, so the
  // plan stage checks the planned lift, and the lift stage the lift from the measured joints,
  // with the object moving with the hand. false: the lift is checked with the hand empty.
  bool attach_target = true;
  // The robot's collision bodies the held target may touch. Empty (the default): every body on
  // the tool link, as MoveIt's touch links (motion::touch_links): they move rigidly with what
  // the hand holds, so a contact with them is the same in every state of a motion (the grasp
  // search tests the hand against the object where it grasps), and the box, grown over the
  // unseen part, can reach the coupling behind the gripper on a top grasp. PickPipeline::create
  // refuses a name the robot has no body for.
  std::vector<std::string> held_object_contacts;
  // true: the pick ends with a release stage after the lift (pick_stages.hpp): the gripper
  // opens and the target is detached where it is, left in the pick's checkers as a collision
  // object. false: the pick ends holding the object.
  bool release_after_lift = false;
  // The grasp search sees only the frame's points inside the world's workspace box grown by
  // grasp_crop_margin_m (the rest set to NaN); false: the whole frame.
  bool grasp_crop_to_workspace = true;
  double grasp_crop_margin_m = 0.05;
  double simplify_time_limit_s = 0.02;
  // Certified free stretches in the planner's motion validation (motion/planner.hpp), from a
  // clearance grid of the transit view built for each map (CollisionChecker::build_clearance:
  // cells of at least clearance_cell_m over the occupied bounds grown by clearance_margin_m).
  // Off by default: on the 56-pick benchmark building the grid per frame costs more than the
  // stretches save (docs/benchmarks.md, "Certified free stretches in the pick").
  bool free_stretches = false;
  double clearance_cell_m = 0.02;
  double clearance_margin_m = 0.3;
  double velocity_scaling = 1.0;  // of the robot's joint limits, in (0, 1]
  double acceleration_scaling = 1.0;
  std::uint32_t gripper_step_us = 1000;  // period at which the gripper is stepped while closing
  // The robot's tool frame T in the grasp frame G (grasp_planner.hpp): the tool's z is the
  // approach z_G and its fingers close along x_T, which is G's closing axis y_G.
  lib::Isometry3 X_GT = default_X_GT();

  [[nodiscard]] static lib::Isometry3 default_X_GT() noexcept;
};

// kInvalidArgument naming the field: budgets > 0, distances >= 0 (pre-grasp distances: at least
// one, each > 0), scalings in (0, 1].
[[nodiscard]] lib::Status validate(const PickConfig& config) noexcept;
// Reads the keys of PickConfig (budgets_ms: {perceive: ..}, overrun_policy: abort|keep_best_so_far).
[[nodiscard]] lib::Status read_pick_config(lib::ConfigReader& reader, PickConfig& config);

}  // namespace cgrasp::pipeline
