#include "cgrasp/motion/planner_benchmark.hpp"

#include <algorithm>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include "cgrasp/motion/margin_validity.hpp"
#include "cgrasp/motion/planner.hpp"
#include "cgrasp/motion/planner_registry.hpp"

namespace cgrasp::motion {
namespace {

namespace ob = ompl::base;
using lib::ErrorCode;
using lib::make_error;

ScenePrimitive box(const char* id, const lib::Vector3& centre_W, const lib::Vector3& size_m) {
  ScenePrimitive p;
  p.object_id = id;
  p.shape = PrimitiveShape::kBox;
  p.size_m = size_m;
  p.X_WP = Eigen::Translation3d(centre_W) * lib::Isometry3::Identity();
  return p;
}

ScenePrimitive can(const char* id, const lib::Vector3& centre_W, double height_m, double radius_m) {
  ScenePrimitive p;
  p.object_id = id;
  p.shape = PrimitiveShape::kCylinder;
  p.size_m = {height_m, radius_m, 0.0};
  p.X_WP = Eigen::Translation3d(centre_W) * lib::Isometry3::Identity();
  return p;
}

// A tool pose from its position and its z (approach) and x axes in W.
lib::Isometry3 tool_pose(const lib::Vector3& p_W, const lib::Vector3& z_W, const lib::Vector3& x_W) {
  lib::Isometry3 X = lib::Isometry3::Identity();
  const lib::Vector3 z = z_W.normalized();
  const lib::Vector3 x = (x_W - x_W.dot(z) * z).normalized();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = p_W;
  return X;
}

// The first collision-free IK solution of any of the candidate poses (tried in order).
lib::Result<JointVector> first_free_ik(const RobotModel& robot, const CollisionChecker& checker,
                                       const std::vector<lib::Isometry3>& X_WT_candidates, const char* what) {
  for (const lib::Isometry3& X_WT : X_WT_candidates) {
    IkSolutions solutions;
    const int n = robot.inverse_kinematics(robot.X_WB().inverse() * X_WT, solutions);
    for (int i = 0; i < n; ++i) {
      if (checker.is_valid(solutions[static_cast<std::size_t>(i)])) return solutions[static_cast<std::size_t>(i)];
    }
  }
  return make_error(ErrorCode::kNoSolution, "comparison scene: no collision-free IK solution for the %s", what);
}

}  // namespace

lib::Result<ComparisonScene> make_comparison_scene(const std::string& name, const RobotModel& robot,
                                                   const CollisionModel& model, double voxel_m) {
  ComparisonScene out;
  out.name = name;
  std::vector<lib::Isometry3> starts;
  std::vector<lib::Isometry3> goals;
  const lib::Vector3 down(0, 0, -1);
  if (name == "narrow") {
    // Shelf 0.55..0.85 m in front (x), 0.8 m wide, boards at z = 0.0, 0.30, 0.62, 0.94.
    auto& p = out.primitives;
    p.push_back(box("back", {0.87, 0.0, 0.47}, {0.04, 0.84, 0.98}));
    p.push_back(box("side_left", {0.70, 0.42, 0.47}, {0.34, 0.04, 0.98}));
    p.push_back(box("side_right", {0.70, -0.42, 0.47}, {0.34, 0.04, 0.98}));
    for (const double z : {0.0, 0.30, 0.62, 0.94}) p.push_back(box("board", {0.70, 0.0, z}, {0.34, 0.84, 0.03}));
    // Dense clutter around the grasp in the middle compartment (the target itself is not an
    // obstacle: the world model leaves it out of the collision view).
    p.push_back(can("can_left", {0.72, 0.13, 0.38}, 0.14, 0.03));
    p.push_back(can("can_right", {0.72, -0.13, 0.38}, 0.14, 0.03));
    p.push_back(can("can_back", {0.80, 0.05, 0.38}, 0.14, 0.03));
    p.push_back(box("box_front_left", {0.60, 0.27, 0.40}, {0.08, 0.08, 0.16}));
    p.push_back(box("box_front_right", {0.60, -0.27, 0.40}, {0.08, 0.08, 0.16}));
    p.push_back(can("can_low", {0.66, 0.10, 0.085}, 0.14, 0.03));
    p.push_back(can("can_top", {0.66, -0.10, 0.705}, 0.14, 0.03));
    // Goal: tool inside the middle compartment, approaching along +x, fingers vertical.
    for (const double x : {0.68, 0.66, 0.64, 0.62, 0.60})
      goals.push_back(tool_pose({x, 0.0, 0.46}, {1, 0, 0}, {0, 0, 1}));
    // Start: above and to the left, tool pointing down.
    for (const double y : {0.45, 0.40, 0.50}) starts.push_back(tool_pose({0.15, y, 0.55}, down, {1, 0, 0}));
  } else if (name == "long") {
    auto& p = out.primitives;
    p.push_back(box("table", {0.0, 0.0, -0.10}, {1.8, 1.8, 0.04}));
    // A wall behind the base (-x), taller than the arm reaches, blocks the short way.
    p.push_back(box("wall", {-0.62, 0.0, 0.55}, {0.55, 0.10, 1.3}));
    p.push_back(box("bin_left", {-0.35, 0.50, -0.02}, {0.25, 0.25, 0.12}));
    p.push_back(box("bin_right", {-0.35, -0.50, -0.02}, {0.25, 0.25, 0.12}));
    for (const double z : {0.25, 0.30, 0.35}) {
      starts.push_back(tool_pose({-0.40, 0.35, z}, down, {1, 0, 0}));
      goals.push_back(tool_pose({-0.40, -0.35, z}, down, {1, 0, 0}));
    }
  } else {
    return make_error(ErrorCode::kNotFound, "comparison scene '%s': known scenes are narrow and long", name.c_str());
  }
  PlanningSceneConfig sc;
  sc.voxel_m = voxel_m;
  CGRASP_ASSIGN_OR_RETURN(out.scene, PlanningScene::create(robot, model, out.primitives, sc));
  CGRASP_ASSIGN_OR_RETURN(out.start, first_free_ik(robot, out.scene->checker(), starts, "start"));
  CGRASP_ASSIGN_OR_RETURN(out.goal, first_free_ik(robot, out.scene->checker(), goals, "goal"));
  return out;
}

lib::Result<ComparisonScene> comparison_scene_from_mbm(const std::filesystem::path& scene_file, const RobotModel& robot,
                                                       const CollisionModel& model, double voxel_m) {
  const std::string file = scene_file.filename().string();
  if (file.rfind("scene", 0) != 0) {
    return make_error(ErrorCode::kInvalidArgument, "%s: expected a sceneNNNN.yaml", scene_file.c_str());
  }
  const std::filesystem::path request = scene_file.parent_path() / ("request" + file.substr(5));
  CGRASP_ASSIGN_OR_RETURN(MbmScene mbm, load_mbm_scene(scene_file));
  CGRASP_ASSIGN_OR_RETURN(MbmRequest req, load_mbm_request(request));
  ComparisonScene out;
  out.name = scene_file.stem().string();
  out.primitives = std::move(mbm.primitives);
  out.start = req.start_rad;
  out.goal = req.goal_rad;
  PlanningSceneConfig sc;
  sc.voxel_m = voxel_m;
  CGRASP_ASSIGN_OR_RETURN(out.scene, PlanningScene::create(robot, model, out.primitives, sc));
  if (!out.scene->checker().is_valid(out.start) || !out.scene->checker().is_valid(out.goal)) {
    return make_error(ErrorCode::kInvalidArgument, "%s: start or goal collides under our geometry", scene_file.c_str());
  }
  return out;
}

double PlannerRuns::solved_percent() const {
  if (solved.empty()) return 0.0;
  return 100.0 * static_cast<double>(std::count(solved.begin(), solved.end(), true)) /
         static_cast<double>(solved.size());
}

namespace {

double number(const std::map<std::string, std::string>& run, const char* key, double fallback) {
  const auto it = run.find(key);
  if (it == run.end() || it->second.empty()) return fallback;
  return std::strtod(it->second.c_str(), nullptr);
}

void collect(const ompl::tools::Benchmark& bench, const std::string& rename_suffix, std::vector<PlannerRuns>& out) {
  for (const auto& exp : bench.getRecordedExperimentData().planners) {
    PlannerRuns runs;
    runs.planner = exp.name;
    // OMPL names experiments "geometric_<planner>".
    if (runs.planner.rfind("geometric_", 0) == 0) runs.planner = runs.planner.substr(10);
    runs.planner += rename_suffix;
    for (const auto& run : exp.runs) {
      const bool solved = number(run, "solved BOOLEAN", 0) != 0 && number(run, "approximate solution BOOLEAN", 0) == 0;
      runs.solved.push_back(solved);
      runs.time_s.push_back(number(run, "time REAL", 0));
      if (solved) {
        runs.length_rad.push_back(number(run, "solution length REAL", 0));
        runs.simplified_length_rad.push_back(number(run, "simplified solution length REAL", 0));
      }
    }
    out.push_back(std::move(runs));
  }
}

}  // namespace

lib::Result<ComparisonResult> run_comparison(const ComparisonScene& scene, const RobotModel& robot,
                                             const ComparisonConfig& config, const std::filesystem::path& out_dir) {
  if (config.runs <= 0 || !(config.time_limit_s > 0.0)) {
    return make_error(ErrorCode::kInvalidArgument, "comparison: runs %d and time limit %g s must be > 0", config.runs,
                      config.time_limit_s);
  }
  if (config.planners.empty()) return make_error(ErrorCode::kInvalidArgument, "comparison: no planner named");
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return make_error(ErrorCode::kIoError, "%s: %s", out_dir.c_str(), ec.message().c_str());
  const CollisionChecker& checker = scene.scene->checker();
  PlannerConfig pc;
  pc.motion_resolution_rad = config.motion_resolution_rad;
  ComparisonResult result;
  result.scene = scene.name;

  const auto run_one = [&](bool plain_fcl, bool sweep_steps, bool margins, bool stretches,
                           const std::vector<std::string>& names, const std::string& suffix,
                           const std::filesystem::path& log) -> lib::Status {
    StateValidityFn fn =
        plain_fcl ? StateValidityFn([&checker](const JointVector& q) { return checker.is_valid_plain_fcl(q); })
                  : StateValidityFn([&checker](const JointVector& q) { return checker.is_valid(q); });
    PlannerConfig run_pc = pc;
    if (sweep_steps || margins) run_pc.sweep_radius_m = checker.sweep_radius_m();
    if (margins) run_pc.margin = margin_validity(checker, config.max_margin_m);
    if (stretches && !margins) {
      run_pc.free_stretch = [&checker](const JointVector& q, const JointVector& delta, double cap, double floor) {
        return checker.free_stretch(q, delta, cap, floor);
      };
    }
    CGRASP_ASSIGN_OR_RETURN(std::unique_ptr<Planner> planner, Planner::create(robot.limits(), std::move(fn), run_pc));
    ompl::geometric::SimpleSetup& ss = planner->simple_setup();
    ob::ScopedState<> start(ss.getStateSpace());
    ob::ScopedState<> goal(ss.getStateSpace());
    for (int j = 0; j < kNumJoints; ++j) {
      start[static_cast<unsigned>(j)] = scene.start[j];
      goal[static_cast<unsigned>(j)] = scene.goal[j];
    }
    ss.setStartAndGoalStates(start, goal);
    ompl::tools::Benchmark bench(ss, scene.name + suffix);
    for (const std::string& name : names) {
      // No progress properties: Benchmark's unsynchronised sampling of them crashes BIT*
      // (planner_registry.hpp).
      CGRASP_ASSIGN_OR_RETURN(ob::PlannerPtr p, make_planner(name, ss.getSpaceInformation(), false));
      bench.addPlanner(p);
    }
    ompl::tools::Benchmark::Request request(config.time_limit_s, config.memory_limit_mb,
                                            static_cast<unsigned>(config.runs), 0.05, false, false, config.simplify);
    bench.benchmark(request);
    if (!bench.saveResultsToFile(log.c_str())) {
      return make_error(ErrorCode::kIoError, "%s: could not write the benchmark log", log.c_str());
    }
    collect(bench, suffix, result.planners);
    return lib::Status::ok_status();
  };
  result.log_file = out_dir / (scene.name + ".log");
  CGRASP_RETURN_IF_ERROR(run_one(false, config.sweep_steps, config.margin_checks, config.free_stretches,
                                 config.planners, "", result.log_file));
  if (config.stretch_baseline) {
    CGRASP_RETURN_IF_ERROR(run_one(false, config.sweep_steps, false, false, {"BiTRRT"}, "_nostretch",
                                   out_dir / (scene.name + "_nostretch.log")));
  }
  if (config.joint_steps_baseline) {
    CGRASP_RETURN_IF_ERROR(
        run_one(false, false, false, false, {"BiTRRT"}, "_jointsteps", out_dir / (scene.name + "_jointsteps.log")));
  }
  if (config.plain_fcl_baseline) {
    CGRASP_RETURN_IF_ERROR(
        run_one(true, false, false, false, {"BiTRRT"}, "_plainFCL", out_dir / (scene.name + "_plainFCL.log")));
  }
  return result;
}

}  // namespace cgrasp::motion
