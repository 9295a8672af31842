// PickPipeline: one pick, as the user runs it: an ordered list of stages (pick_stage.hpp; by
// default perceive, integrate, grasp, plan, parameterise, execute, close, lift, pick_stages.hpp),
// every stage timed against its budget (StageRunner), the run stopped safely at the first
// failure (the arm is left holding, the gripper open). A controller replaces a stage (its own
// camera path for perceive), inserts one, or gives its own list to create().
//
// Data flow (frames in monogram notation): the camera frame's points p_C and X_WC go into
// the world model; the grasp planner works in C and returns X_CG; X_WG = X_WC X_CG, and the
// robot's tool target X_WT = X_WG X_GT (pick_config.hpp). The object's points (in W, grown by
// target_margin_m) and their never-observed shadow are left out of the collision view of the
// approach, the grasp and the lift, so that the fingers may close around it; the transit to the
// pre-grasp plans against the map with the object in it. The plan stage tries the grasp
// planner's ranked grasps best first and takes the first one it can reach (report.grasp_rank);
// on_grasp_chosen sees that one. Planning (motion::plan_to_grasp with two views,
// motion/grasp_motion.hpp): IK of the pre-grasp pose (X_WT moved back along z_T by the first
// of pregrasp_distances_m that works) gives the goals of BiTRRT from the arm's measured
// joints; the approach (pre-grasp to grasp) and the lift (lift_height_m up in W) are straight
// joint-space segments on the same IK branch, checked at the planner's motion resolution; a
// lift that the object in the hand blocks straight up is planned around (motion::plan_lift).
// With free_stretches the plan stage builds the transit checker's clearance grid for each map
// and the planner's motion validation certifies free stretches from it (planner.hpp). Both
// trajectories are parameterised within the robot's limits at the arm's control period and
// streamed by the CyclicExecutor.
// Limits: the arm's own guard (hal::Arm::limits()) must hold the robot description's joint
// limits (the same lib::JointLimits, set by assignment): create() refuses an arm whose guard
// differs, so the trajectories and the guard that checks them come from one source.
//
// The pipeline does not own its parts: PickParts points at devices and modules that the
// caller configured (sim_cell.hpp builds the embedded default). Not thread-safe; run() is a
// per-request path: it allocates (the report, OMPL's tree, the trajectories).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/hal/arm.hpp"
#include "cgrasp/hal/camera/depth_camera.hpp"
#include "cgrasp/hal/control/cyclic_executor.hpp"
#include "cgrasp/hal/gripper.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/collision_object.hpp"
#include "cgrasp/motion/planner.hpp"
#include "cgrasp/motion/robot_model.hpp"
#include "cgrasp/motion/trajectory.hpp"
#include "cgrasp/pipeline/pick_config.hpp"
#include "cgrasp/pipeline/pick_stage.hpp"
#include "cgrasp/pipeline/stage_runner.hpp"
#include "cgrasp/world/world_model.hpp"

namespace cgrasp::pipeline {

struct PickParts {
  hal::DepthCamera* camera = nullptr;
  hal::CameraFrame* frame = nullptr;   // reserved by the caller for the camera's frames
  std::optional<lib::Isometry3> X_WC;  // fixed mount; used when the frame carries none
  world::WorldModel* world = nullptr;
  grasp::GraspPlanner* grasp = nullptr;
  const motion::RobotModel* robot = nullptr;  // X_WB and the tool X_ET included
  const motion::CollisionModel* collision_model = nullptr;
  // The cell's known solids in W (the table, fixtures): every checker the pick builds (transit,
  // approach, grasp, lift) tests them exactly beside the map (CollisionChecker::add_object),
  // and the map leaves out the points sensed on them, meshes too (WorldModel::set_known_objects
  // at create(): a mesh's triangles count against world.max_known_triangles).
  std::vector<motion::CollisionObject> collision_objects;
  motion::PlannerConfig planner;
  // Configured, its limit guard set to robot's limits (UrRtdeConfig::limits = robot->limits());
  // activated around each motion.
  hal::Arm* arm = nullptr;
  hal::control::CyclicExecutor* executor = nullptr;
  hal::Gripper* gripper = nullptr;  // configured and active
  // Advances the gripper by dt_us (its driver's process(), or a co-simulation's step()).
  std::function<lib::Status(std::uint32_t dt_us)> step_gripper;
  // Called with the grasp in W before closing: a simulation places its object between the
  // fingers (sim_cell.hpp); empty for real hardware.
  std::function<void(const lib::Isometry3& X_WG, const grasp::Grasp& grasp)> on_grasp_chosen;
};

struct PickReport {
  std::vector<StageRecord> stages;
  // ok when the object was lifted with the gripper holding it (and then released, with
  // PickConfig::release_after_lift)
  lib::Status outcome;
  // Perception and grasp.
  std::size_t frame_points = 0;
  world::IntegrationStats integration;
  std::size_t octree_bytes = 0;
  // Its spans are cleared (they view planner buffers); grasp.grasp is the grasp planned to and
  // grasp.object_index its object's place in the search order.
  std::optional<grasp::GraspResult> grasp;
  std::vector<Eigen::Vector3f> object_C;     // the grasp's object (camera frame)
  std::vector<Eigen::Vector3f> enveloped_C;  // the points its best-ranked grasp envelops
  std::size_t objects_found = 0;             // objects the grasp planner found on the table
  std::size_t objects_tried = 0;             // of them, whose grasps were searched with the reach filter or planned to
  // Alternatives the grasp planner returned for the object (best first), each with free IK
  // solutions for its pre-grasp, approach and lift: the search's reach filter dropped the others.
  std::size_t grasps_ranked = 0;
  std::size_t grasps_unreachable = 0;       // grasps the reach filter dropped, over every object searched
  std::size_t grasps_tried = 0;             // grasps tried by the plan stage, over every object tried
  int grasp_rank = -1;                      // rank of the grasp planned to (0 = best); -1 when none
  std::vector<lib::Isometry3> ranked_X_WG;  // the object's ranked grasps in W, best first
  // Why each grasp the reach filter dropped, then each the plan stage tried before the one
  // planned to (or every one), was not reachable.
  std::vector<lib::Status> grasp_failures;
  lib::Isometry3 X_WG = lib::Isometry3::Identity();
  lib::Isometry3 X_WT = lib::Isometry3::Identity();
  double pregrasp_distance_m = 0.0;  // of PickConfig::pregrasp_distances_m, the one used
  // Motion.
  motion::JointPath path;  // measured start .. pre-grasp .. grasp
  double path_length_rad = 0.0;
  double plan_time_s = 0.0;
  std::size_t validity_checks = 0;  // the planner's exact checks (free stretches included)
  std::size_t stretch_checks = 0;   // of which free stretches (PickConfig::free_stretches)
  bool clearance_built = false;     // the transit checker's clearance grid was built
  double clearance_ms = 0.0;        // building it (wall, inside the plan stage)
  // The lift: planned around what the object in the hand meets on the straight lift (its path
  // has more than two states), and that query's planner time.
  bool lift_planned = false;
  double lift_plan_time_s = 0.0;
  // The target's shape the lift was checked with, in W at the grasp (PickContext::target_W).
  std::optional<motion::CollisionObject> held_W;
  // The release stage's (PickConfig::release_after_lift): the target detached where the arm
  // left it, a collision object of the pick's checkers from then on.
  std::optional<motion::CollisionObject> released_W;
  motion::Trajectory approach;
  motion::Trajectory lift;
  std::optional<hal::control::ExecutionReport> approach_execution;
  std::optional<hal::control::ExecutionReport> lift_execution;
  // Gripper at the end.
  hal::GripperStatus gripper;
  // From a frame in hand to trajectories: integrate + grasp + plan + parameterise (the camera's
  // own frame time is the perceive stage, reported beside it).
  double perceive_to_trajectory_ms = 0.0;
  double perceive_to_trajectory_cpu_ms = 0.0;  // the same stages' process CPU time (StageRecord)
  double total_ms = 0.0;
};

// kPlanOnly (a dry run) stops after parameterise: the arm and the gripper do not move, the
// report holds the trajectories and the execute, close and lift stages are not recorded.
// The stage kPlanOnly stops at is the first whose moves_hardware() is true.
enum class RunMode { kFull, kPlanOnly };

// A stage as the pipeline lists it.
struct PickStageInfo {
  std::string name;
  double budget_ms = 0.0;
  bool moves_hardware = false;
};

class PickPipeline {
 public:
  // kInvalidArgument for a missing part, an invalid config, an invalid collision object, a held
  // object contact that names no collision body (PickConfig::held_object_contacts), or an
  // arm whose limit guard does not hold the robot description's limits
  // (lib::check_same_limits); builds the planner once.
  // The default stages (default_pick_stages(config)).
  static lib::Result<std::unique_ptr<PickPipeline>> create(const PickConfig& config, PickParts parts);
  // The given stages, in order; kInvalidArgument for an empty slot or a budget not > 0.
  static lib::Result<std::unique_ptr<PickPipeline>> create(const PickConfig& config, PickParts parts,
                                                           std::vector<PickStageSlot> stages);
  ~PickPipeline();
  PickPipeline(const PickPipeline&) = delete;
  PickPipeline& operator=(const PickPipeline&) = delete;

  // Runs one pick. The report says how far it got; report.outcome is the first error.
  PickReport run(const StageRunner::ProgressCallback& on_stage_done = {},
                 const StageRunner::AllocationCounter& allocation_counter = {}, RunMode mode = RunMode::kFull);

  [[nodiscard]] std::vector<PickStageInfo> stages() const;
  // The stage named name gives way to stage, with the same budget; kNotFound without one.
  lib::Status replace_stage(std::string_view name, std::unique_ptr<PickStage> stage);
  // slot goes before the stage named before; kNotFound without one, kInvalidArgument for an
  // empty slot or a budget not > 0.
  lib::Status insert_stage(std::string_view before, PickStageSlot slot);

 private:
  PickPipeline(const PickConfig& config, PickParts parts);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgrasp::pipeline
