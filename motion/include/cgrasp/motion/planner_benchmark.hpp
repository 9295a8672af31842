// The paper's planner comparison (section II.B, Fig. 4 and 5): every geometric planner of
// planner_registry.hpp on two scenes, N runs each under a time cap, through
// ompl::tools::Benchmark, so the log it writes is OMPL's benchmark format (read by
// ompl_benchmark_statistics.py and Planner Arena).
//
// Scenes (after Fig. 4, UR5 base at the W origin, z up, obstacles as primitives -> octree):
//   narrow: a shelf with three boards, side walls and a back wall in front of the robot; the
//     goal holds the gripper inside the middle compartment, between two cans, approaching
//     horizontally (a grasp between dense obstacles: a narrow passage);
//   long:   a table, and a tall wall behind the base that blocks the short way between a start
//     on the left and a goal on the right of the base: the arm sweeps about 270 degrees
//     around the base through the front (a long motion).
// Start and goal are the first collision-free IK solutions (in RobotModel's solution order)
// of fixed tool poses, so they depend on the robot and collision model only.
// Init/benchmark code: allocates, runs for minutes with all planners.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/mbm_problem.hpp"
#include "cgrasp/motion/planning_scene.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::motion {

struct ComparisonScene {
  std::string name;
  std::vector<ScenePrimitive> primitives;
  JointVector start = JointVector::Zero();
  JointVector goal = JointVector::Zero();
  std::unique_ptr<PlanningScene> scene;  // octree + checker of the primitives
};

// "narrow" or "long" (see above); kNotFound for another name, kNoSolution when no
// collision-free IK solution exists for the scene's start or goal pose with this robot.
[[nodiscard]] lib::Result<ComparisonScene> make_comparison_scene(const std::string& name, const RobotModel& robot,
                                                                 const CollisionModel& model, double voxel_m = 0.01);
// An MBM problem as a comparison scene (`--scene FILE` with FILE a sceneNNNN.yaml beside its
// requestNNNN.yaml). kInvalidArgument when its start or goal collides under our geometry.
[[nodiscard]] lib::Result<ComparisonScene> comparison_scene_from_mbm(const std::filesystem::path& scene_file,
                                                                     const RobotModel& robot,
                                                                     const CollisionModel& model,
                                                                     double voxel_m = 0.01);

struct ComparisonConfig {
  std::vector<std::string> planners;  // names from planner_registry.hpp
  int runs = 30;
  double time_limit_s = 3.0;
  double memory_limit_mb = 4096.0;
  bool simplify = true;            // OMPL's Benchmark simplifies each solution (reported apart)
  bool plain_fcl_baseline = true;  // also BiTRRT with plain FCL checks, as "BiTRRT_plainFCL"
  // With our checker: segment steps scaled by how far the arm moves (PlannerConfig::
  // sweep_radius_m), and optionally margin checks (MarginValidity). The plain FCL baseline
  // uses joint-space steps of motion_resolution_rad.
  bool sweep_steps = true;
  bool margin_checks = false;
  double max_margin_m = 0.05;
  // With our checker: certified free stretches (CollisionChecker::free_stretch; not with
  // margin_checks). Also run without them, as "BiTRRT_nostretch", when stretch_baseline is set.
  bool free_stretches = true;
  bool stretch_baseline = false;
  // Also BiTRRT with our checker and joint-space steps (no sweep steps, no margins), as
  // "BiTRRT_jointsteps".
  bool joint_steps_baseline = false;
  double motion_resolution_rad = 0.01;
};

// Per planner, per run: what Fig. 5 plots.
struct PlannerRuns {
  std::string planner;
  std::vector<bool> solved;                   // exact solution found
  std::vector<double> time_s;                 // planning time of each run
  std::vector<double> length_rad;             // solution length of solved runs (before simplification)
  std::vector<double> simplified_length_rad;  // after OMPL's simplification (solved runs)
  [[nodiscard]] double solved_percent() const;
};

struct ComparisonResult {
  std::string scene;
  std::vector<PlannerRuns> planners;
  std::filesystem::path log_file;  // OMPL benchmark log
};

// Runs the comparison on one scene and writes <out_dir>/<scene>.log (OMPL format).
[[nodiscard]] lib::Result<ComparisonResult> run_comparison(const ComparisonScene& scene, const RobotModel& robot,
                                                           const ComparisonConfig& config,
                                                           const std::filesystem::path& out_dir);

}  // namespace cgrasp::motion
