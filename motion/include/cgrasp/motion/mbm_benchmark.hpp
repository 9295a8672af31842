// Plans MotionBenchMaker problems (mbm_problem.hpp) the way `cgrasp plan mbm` and
// tests/bench/motion/mbm_bench.cpp report them: per problem, build the scene's checker (its
// primitives as exact collision objects, or in voxel mode an octree of them), check the start
// and goal under our geometry (colliding ones make the problem invalid, named with the reason:
// counted, not failures), plan with the named planner, simplify, and time both.
// Init/per-request code: allocates (scene, OMPL).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/batch_collision_checker.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/mbm_problem.hpp"
#include "cgrasp/motion/planner.hpp"
#include "cgrasp/motion/planning_scene.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::motion {

// The model with its solid `fingers` block (which fills the space between the fingers, where a
// grasped object sits) replaced by two finger pads of pad_m thickness whose outer faces keep
// the block's outer extent along the block's x axis. MotionBenchMaker goals hold the open
// gripper around an object; with the solid block every table_pick goal collides. The pads
// inherit the block's self-collision pairs. Unchanged when there is no body named "fingers".
[[nodiscard]] CollisionModel with_open_fingers(const CollisionModel& model, double pad_m = 0.02);

// A checker of the robot against the scene's primitives themselves as collision objects (boxes,
// cylinders, spheres; no octree, no voxel growth).
// For telling invalid problems that the voxels make invalid from those the robot model makes
// invalid. Init time: allocates.
[[nodiscard]] lib::Result<CollisionChecker> exact_checker(const RobotModel& robot, const CollisionModel& model,
                                                          const MbmScene& scene);

struct MbmRunConfig {
  bool open_fingers = true;  // use with_open_fingers(model)
  PlannerConfig planner;     // planner name, resolution, state cap
  // RRTConnect's "range" (rad), unless planner.params sets one. OMPL's own choice, 0.2 of the
  // space's extent (3.08 rad for the URDF's +-pi joints), makes most extensions long motions
  // that fail in these scenes; 0.5 rad halves the checks and leaves none unsolved on
  // table_pick (docs/motion-planning.md, "RRTConnect's range"). BiTRRT's automatic range here
  // is 0.539 rad.
  double rrtconnect_range_rad = 0.5;
  // BiTRRT's and RRTConnect's trees in FlatNearestNeighbors (PlannerConfig::nearest_neighbors
  // kFlat) instead of OMPL's GNAT, unless planner.nearest_neighbors is already kFlat: the
  // nearest-neighbour queries are the largest part of a slow cage plan, and the flat scan costs
  // less per tree node (docs/motion-planning.md, "Nearest neighbours").
  bool flat_nearest_neighbors = true;
  PlanOptions plan;  // time limit, simplification
  // The scene's primitives as collision objects, checked exactly (the default); true: as an
  // octree of scene.voxel_m voxels (PlanningScene), which grows every obstacle by up to a voxel.
  bool voxel = false;
  PlanningSceneConfig scene;  // voxel size (voxel mode)
  // Segment steps scaled by how far the arm moves (PlannerConfig::sweep_radius_m from the
  // robot and its bodies); off = steps of motion_resolution_rad in joint space.
  bool sweep_steps = true;
  // Also the checker's margin checks (planner.hpp MarginValidity; needs sweep_steps); never
  // answered for the plain FCL baseline.
  bool margin_checks = false;
  double max_margin_m = 0.05;
  // Motion validation with certified free stretches (CollisionChecker::free_stretch on the
  // scene's clearance grid; planner.hpp FreeStretchFn); not with margin_checks.
  bool free_stretches = true;
  // Objects mode: every step of a motion checked by the batch check, eight states per packet
  // spread along it (BatchCollisionChecker::segment_free; planner.hpp SegmentFreeFn), instead
  // of free stretches. The plain FCL baseline then checks the same steps one by one.
  bool batch_segments = true;
};

struct MbmOutcome {
  std::string name;
  bool valid = false;  // start and goal free under our geometry
  // Exact mode: "start: in self-collision (forearm_tube - wrist_3)", "goal: against a collision
  // object (finger_left - Cube_3)". Voxel mode:
  //   "goal: against the map (finger_left); free against the exact primitives (voxel growth)",
  //   "goal: in self-collision (forearm_tube - wrist_3); exact primitives: ..." (same states
  //   checked against the scene's primitives themselves, exact_checker()).
  std::string invalid_reason;
  bool invalid_exact = false;  // start or goal collides with the exact primitives too
  lib::Status status;          // of plan() when valid
  double plan_time_s = 0.0;
  double simplify_time_s = 0.0;
  double call_wall_s = 0.0;         // the whole plan() call (straight segment, search, simplify)
  double call_cpu_s = 0.0;          // its CPU time, every thread (racing searches included)
  std::size_t checks = 0;           // exact state checks of the query (PlanResult::validity_checks)
  std::size_t simplify_checks = 0;  // of which the simplification's
  std::size_t peak_states = 0;      // live OMPL states at the end of the search (its trees)
  double length_rad = 0.0;
  std::size_t waypoints = 0;
  JointPath path;              // the simplified plan when solved
  bool direct = false;         // the straight start-goal segment was free (no search)
  double scene_build_s = 0.0;  // octree + checker (not part of planning time)
};

// Runs problems one after another with one Planner (its OMPL setup reused; the validity
// function reads the current problem's checker). Not thread-safe.
class MbmRunner {
 public:
  // Errors: the planner config refused (planner.hpp).
  static lib::Result<std::unique_ptr<MbmRunner>> create(const RobotModel& robot, const CollisionModel& model,
                                                        const MbmRunConfig& config);
  // One problem. Errors only for what stops the run (the scene could not be built); planning
  // failures are in MbmOutcome::status.
  [[nodiscard]] lib::Result<MbmOutcome> run(const MbmProblem& problem);
  // As run(), checking with the plain FCL baseline instead (CollisionChecker::is_valid_plain_fcl).
  [[nodiscard]] lib::Result<MbmOutcome> run_plain_fcl(const MbmProblem& problem);

 private:
  MbmRunner(const RobotModel& robot, const CollisionModel& model, const MbmRunConfig& config)
      : robot_(robot), model_(model), config_(config) {}
  lib::Result<MbmOutcome> run_with(const MbmProblem& problem, bool plain_fcl);
  RobotModel robot_;
  CollisionModel model_;
  MbmRunConfig config_;
  std::unique_ptr<Planner> planner_;
  const CollisionChecker* current_ = nullptr;
  const BatchCollisionChecker* current_batch_ = nullptr;  // objects mode with batch_segments
  bool plain_fcl_ = false;
};

// Summary of a family: counts and time percentiles over the solved valid problems.
struct MbmSummary {
  std::size_t problems = 0;
  std::size_t valid = 0;
  std::size_t solved = 0;
  double plan_median_ms = 0.0;
  double plan_p95_ms = 0.0;
  double total_median_ms = 0.0;  // plan + simplify
  double total_p95_ms = 0.0;
  double call_wall_median_ms = 0.0;  // the whole plan() call, wall
  double call_cpu_median_ms = 0.0;   // the whole plan() call, thread CPU
  double call_cpu_p95_ms = 0.0;
  double checks_median = 0.0;
  double simplify_checks_median = 0.0;
  double length_median_rad = 0.0;
};
[[nodiscard]] MbmSummary summarize(const std::vector<MbmOutcome>& outcomes);

// The percentile p in [0, 1] of values (nearest rank); 0 for an empty list.
[[nodiscard]] double percentile(std::vector<double> values, double p);

}  // namespace cgrasp::motion
