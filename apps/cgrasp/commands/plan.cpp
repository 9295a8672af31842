// `cgrasp plan`: plan once (--from Q --to Q | --grasp POSE), plan MotionBenchMaker problems
// (`plan mbm DIR`), generate them from MotionBenchMaker's configs (`plan mbm-generate`), run the
// paper's planner comparison (`plan bench`), or draw its plots from OMPL benchmark logs
// (`plan plot LOG...`).
#include <ompl/util/Console.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cgrasp/motion/benchmark_log.hpp"
#include "cgrasp/motion/benchmark_plots.hpp"
#include "cgrasp/motion/grasp_motion.hpp"
#include "cgrasp/motion/mbm_benchmark.hpp"
#include "cgrasp/motion/mbm_generator.hpp"
#include "cgrasp/motion/planner_benchmark.hpp"
#include "cgrasp/motion/planner_registry.hpp"
#include "cgrasp/motion/time_parameterization.hpp"
#include "cli_numbers.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"

namespace {

using namespace cgrasp;
using namespace cgrasp::motion;
using nlohmann::json;

std::string default_robot() { return std::string(CGRASP_MOTION_ROBOTS_DIR) + "/ur5.yaml"; }

// "a,b,c,..." -> n numbers; kInvalidArgument naming the option otherwise.
lib::Result<std::vector<double>> numbers(const std::string& text, std::size_t n, const char* option) {
  std::vector<double> out;
  // Every item between commas is a number: "1,2," and "1,,2" are refused, not read as two.
  for (std::size_t start = 0; !text.empty();) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item =
        std::string_view(text).substr(start, comma == std::string::npos ? comma : comma - start);
    CGRASP_ASSIGN_OR_RETURN(const double value,
                            app::parse_number(item, -kMaxJointPositionRad, kMaxJointPositionRad, option));
    out.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != n) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "%s: expected %zu comma-separated numbers, got %zu",
                           option, n, out.size());
  }
  return out;
}

json joints(const JointVector& q) { return json::array({q[0], q[1], q[2], q[3], q[4], q[5]}); }

struct OnceOptions {
  std::string from;
  std::string to;
  std::string grasp;
  std::string robot = default_robot();
  std::string scene = "none";
  std::string planner = "BiTRRT";
  double time_limit_s = 1.0;
  int searches = 1;
  double voxel_m = 0.01;
  double period_s = 0.008;
  double pre_grasp_m = 0.10;
  bool no_free_stretches = false;
  bool json = false;
};

// The world: empty, a comparison scene, or an MBM scene file's primitives.
lib::Result<std::vector<ScenePrimitive>> scene_primitives(const OnceOptions& o, const RobotModel& robot,
                                                          const CollisionModel& model) {
  if (o.scene == "narrow" || o.scene == "long") {
    CGRASP_ASSIGN_OR_RETURN(auto s, make_comparison_scene(o.scene, robot, model, o.voxel_m));
    return s.primitives;
  }
  if (o.scene != "none") {
    CGRASP_ASSIGN_OR_RETURN(auto s, load_mbm_scene(o.scene));
    return s.primitives;
  }
  return std::vector<ScenePrimitive>{};
}

// The planner over the scene's checker; `stretches` says whether it uses the checker's
// certified free stretches (from the clearance grid PlanningScene builds).
lib::Result<std::unique_ptr<Planner>> make_planner(const OnceOptions& o, const RobotModel& robot,
                                                   const CollisionChecker& checker, bool stretches) {
  PlannerConfig pc;
  pc.planner = o.planner;
  pc.parallel_searches = o.searches;
  pc.sweep_radius_m = checker.sweep_radius_m();
  if (stretches) {
    pc.free_stretch = [&checker](const JointVector& q, const JointVector& d, double cap, double floor) {
      return checker.free_stretch(q, d, cap, floor);
    };
  }
  const StateValidityFn is_valid = [&checker](const JointVector& q) { return checker.is_valid(q); };
  return Planner::create(robot.limits(), is_valid, pc);
}

// The path planned to --to or, through a pre-grasp, to --grasp; `extra` holds the grasp's joints.
struct PlannedPath {
  JointPath path;
  PlanResult transit;
  json extra = json::object();
};

lib::Result<PlannedPath> plan_path(const OnceOptions& o, Planner& planner, const RobotModel& robot,
                                   const JointVector& start) {
  PlanOptions po;
  po.time_limit_s = o.time_limit_s;
  PlannedPath planned;
  if (!o.to.empty()) {
    CGRASP_ASSIGN_OR_RETURN(const auto to, numbers(o.to, 6, "--to"));
    CGRASP_ASSIGN_OR_RETURN(planned.transit, planner.plan(start, Eigen::Map<const JointVector>(to.data()), po));
    planned.path = planned.transit.path;
    return planned;
  }
  CGRASP_ASSIGN_OR_RETURN(const auto v, numbers(o.grasp, 7, "--grasp"));
  CGRASP_ASSIGN_OR_RETURN(const auto X_WT,
                          lib::pose_from_position_quaternion({v[0], v[1], v[2]}, v[3], v[4], v[5], v[6]));
  GraspApproach approach;
  approach.pre_grasp_distances_m = {o.pre_grasp_m};
  CGRASP_ASSIGN_OR_RETURN(auto g, plan_to_grasp(planner, robot, start, X_WT, approach, po));
  planned.path = g.path;
  planned.extra = {
      {"pre_grasp", joints(g.pre_grasp)}, {"grasp", joints(g.grasp)}, {"approach_deviation_m", g.approach_deviation_m}};
  planned.transit = std::move(g.transit);
  return planned;
}

void print_plan_json(const OnceOptions& o, const PlannedPath& planned, const Trajectory& traj, bool stretches) {
  const JointPath& path = planned.path;
  const PlanResult& transit = planned.transit;
  json waypoints = json::array();
  for (const auto& q : path) waypoints.push_back(joints(q));
  json doc = {{"status", "ok"},
              {"planner", o.planner},
              {"plan_time_ms", transit.plan_time_s * 1e3},
              {"simplify_time_ms", transit.simplify_time_s * 1e3},
              {"raw_length_rad", transit.raw_length_rad},
              {"length_rad", path_length_rad(path)},
              {"validity_checks", transit.validity_checks},
              {"free_stretches", stretches},
              {"stretch_checks", transit.stretch_checks},
              {"margin_checks", transit.margin_checks},
              {"direct", transit.direct},
              {"peak_states", transit.peak_states},
              {"waypoints", waypoints},
              {"trajectory", {{"period_s", traj.period_s}, {"duration_s", traj.duration_s}, {"samples", traj.size()}}}};
  doc.update(planned.extra);
  app::print_json(doc);
}

void print_plan_text(const OnceOptions& o, const PlannedPath& planned, const Trajectory& traj) {
  const JointPath& path = planned.path;
  const PlanResult& transit = planned.transit;
  std::printf(
      "%s: %zu waypoints, %.3f rad, plan %.2f ms + simplify %.2f ms, %zu checks (%zu free stretches) + "
      "%zu margin checks%s\n",
      o.planner.c_str(), path.size(), path_length_rad(path), transit.plan_time_s * 1e3, transit.simplify_time_s * 1e3,
      transit.validity_checks, transit.stretch_checks, transit.margin_checks,
      transit.direct ? " (straight segment)" : "");
  for (const auto& q : path) {
    std::printf("  %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f\n", q[0], q[1], q[2], q[3], q[4], q[5]);
  }
  std::printf("trajectory: %.3f s, %zu samples at %.0f Hz\n", traj.duration_s, traj.size(), 1.0 / traj.period_s);
}

int plan_once(const OnceOptions& o) {
  const char* cmd = "plan";
  auto robot = RobotModel::from_yaml(o.robot);
  if (!robot.ok()) return app::report_error(cmd, robot.status(), o.json);
  auto model = CollisionModel::from_yaml(o.robot);
  if (!model.ok()) return app::report_error(cmd, model.status(), o.json);
  auto from = numbers(o.from, 6, "--from");
  if (!from.ok()) return app::report_error(cmd, from.status(), o.json);
  if (o.to.empty() == o.grasp.empty()) {
    return app::report_error(cmd, lib::Status(lib::ErrorCode::kInvalidArgument, "give exactly one of --to and --grasp"),
                             o.json);
  }
  auto primitives = scene_primitives(o, *robot, *model);
  if (!primitives.ok()) return app::report_error(cmd, primitives.status(), o.json);
  PlanningSceneConfig sc;
  sc.voxel_m = o.voxel_m;
  auto scene = PlanningScene::create(*robot, *model, *primitives, sc);
  if (!scene.ok()) return app::report_error(cmd, scene.status(), o.json);
  const CollisionChecker& checker = (*scene)->checker();
  const bool stretches = !o.no_free_stretches && checker.has_clearance();
  auto planner = make_planner(o, *robot, checker, stretches);
  if (!planner.ok()) return app::report_error(cmd, planner.status(), o.json);
  const JointVector start = Eigen::Map<const JointVector>(from->data());
  auto planned = plan_path(o, **planner, *robot, start);
  if (!planned.ok()) return app::report_error(cmd, planned.status(), o.json);
  TimeParameterizationOptions to;
  to.period_s = o.period_s;
  auto traj = time_parameterize(planned->path, robot->limits(), to);
  if (!traj.ok()) return app::report_error(cmd, traj.status(), o.json);
  if (o.json) {
    print_plan_json(o, *planned, *traj, stretches);
  } else {
    print_plan_text(o, *planned, *traj);
  }
  return 0;
}

struct MbmOptions {
  std::string dir;
  std::string urdf;
  std::string collision = default_robot();
  std::string planner = "BiTRRT";
  bool voxel = false;  // --voxel given: the octree of the primitives instead of the primitives
  double voxel_m = 0.01;
  double time_limit_s = 2.0;
  double restart_after_s = 0.0;
  int searches = 1;
  double range_rad = 0.0;           // 0: MbmRunConfig's choice for the planner
  std::vector<std::string> params;  // NAME=VALUE, OMPL parameters by name
  bool gnat = false;                // --gnat: OMPL's GNAT trees instead of FlatNearestNeighbors
  bool json = false;
};

int plan_mbm(const MbmOptions& o) {
  const char* cmd = "plan mbm";
  std::filesystem::path dir = std::filesystem::absolute(o.dir).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "family/" -> "family"
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return app::report_error(cmd,
                             lib::make_error(lib::ErrorCode::kNotFound,
                                             "%s: no such directory (a MotionBenchMaker family: sceneNNNN.yaml and "
                                             "requestNNNN.yaml)",
                                             o.dir.c_str()),
                             o.json);
  }
  const std::filesystem::path urdf =
      o.urdf.empty() ? dir.parent_path() / "ur5_robotiq85.urdf" : std::filesystem::path(o.urdf);
  auto robot = RobotModel::from_urdf(urdf, "base_link", "tool0");
  if (!robot.ok() && o.urdf.empty()) {
    const lib::Status& s = robot.status();
    return app::report_error(cmd,
                             lib::make_error(s.code(), "%.*s (the robot beside the family by default; give --urdf)",
                                             static_cast<int>(s.message().size()), s.message().data()),
                             o.json);
  }
  if (!robot.ok()) return app::report_error(cmd, robot.status(), o.json);
  auto model = CollisionModel::from_yaml(o.collision);
  if (!model.ok()) return app::report_error(cmd, model.status(), o.json);
  auto problems = load_mbm_family(dir);
  if (!problems.ok()) return app::report_error(cmd, problems.status(), o.json);
  MbmRunConfig config;
  config.planner.planner = o.planner;
  config.planner.parallel_searches = o.searches;
  config.plan.time_limit_s = o.time_limit_s;
  config.plan.restart_after_s = o.restart_after_s;
  if (o.range_rad > 0.0) {
    config.planner.bitrrt.range = o.range_rad;
    config.rrtconnect_range_rad = o.range_rad;
  }
  for (const std::string& p : o.params) {
    const std::size_t eq = p.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == p.size()) {
      return app::report_error(
          cmd, lib::make_error(lib::ErrorCode::kInvalidArgument, "--param %s: expected NAME=VALUE", p.c_str()), o.json);
    }
    config.planner.params.emplace_back(p.substr(0, eq), p.substr(eq + 1));
  }
  config.flat_nearest_neighbors = !o.gnat;
  config.voxel = o.voxel;
  config.scene.voxel_m = o.voxel_m;
  auto runner = MbmRunner::create(*robot, *model, config);
  if (!runner.ok()) return app::report_error(cmd, runner.status(), o.json);
  std::vector<MbmOutcome> outcomes;
  json rows = json::array();
  for (const MbmProblem& p : *problems) {
    auto r = (*runner)->run(p);
    if (!r.ok()) return app::report_error(cmd, r.status(), o.json);
    json row = {{"problem", r->name}, {"valid", r->valid}};
    if (!r->valid) {
      row["invalid"] = r->invalid_reason;
      if (!o.json) std::printf("%s: invalid (%s)\n", r->name.c_str(), r->invalid_reason.c_str());
    } else if (!r->status.ok()) {
      row["status"] = std::string(lib::to_string(r->status.code()));
      row["error"] = std::string(r->status.message());
      if (!o.json) std::printf("%s: %s\n", r->name.c_str(), r->status.to_string().c_str());
    } else {
      row.update({{"status", "ok"},
                  {"plan_ms", r->plan_time_s * 1e3},
                  {"simplify_ms", r->simplify_time_s * 1e3},
                  {"length_rad", r->length_rad},
                  {"waypoints", r->waypoints},
                  {"checks", r->checks},
                  {"simplify_checks", r->simplify_checks},
                  {"peak_states", r->peak_states}});
      if (!o.json) {
        std::printf("%s: plan %.2f ms + simplify %.2f ms, %.3f rad, %zu waypoints\n", r->name.c_str(),
                    r->plan_time_s * 1e3, r->simplify_time_s * 1e3, r->length_rad, r->waypoints);
      }
    }
    rows.push_back(row);
    outcomes.push_back(std::move(*r));
  }
  const MbmSummary s = summarize(outcomes);
  if (o.json) {
    app::print_json({{"status", "ok"},
                     {"planner", o.planner},
                     {"scene", o.voxel ? "voxel" : "objects"},
                     {"voxel_m", o.voxel ? json(o.voxel_m) : json(nullptr)},
                     {"problems", s.problems},
                     {"valid", s.valid},
                     {"invalid", s.problems - s.valid},
                     {"solved", s.solved},
                     {"plan_median_ms", s.plan_median_ms},
                     {"plan_p95_ms", s.plan_p95_ms},
                     {"total_median_ms", s.total_median_ms},
                     {"total_p95_ms", s.total_p95_ms},
                     {"runs", rows}});
  } else {
    std::printf(
        "%s: %zu problems, %zu invalid under our geometry (not counted), %zu/%zu valid solved; plan median "
        "%.2f ms p95 %.2f ms; plan+simplify median %.2f ms p95 %.2f ms\n",
        o.voxel ? "octree of the primitives" : "primitives as exact collision objects", s.problems,
        s.problems - s.valid, s.solved, s.valid, s.plan_median_ms, s.plan_p95_ms, s.total_median_ms, s.total_p95_ms);
  }
  return 0;
}

struct GenerateOptions {
  std::string config_dir;
  std::string family;
  std::string out;
  std::string urdf;
  std::string tip_link = "ee_link";
  std::string collision = default_robot();
  int samples = 0;  // 0: the problems file's
  std::int64_t seed = 1;
  int max_scenes = 1000;
  double solvable_within_s = 0.0;  // 0: keep every problem with a free start and goal
  bool force = false;
  bool json = false;
};

// OUT must not exist, be an empty folder, or (with --force) a folder whose problems are replaced.
lib::Status prepare_output(const std::filesystem::path& out, bool force) {
  std::error_code ec;
  if (std::filesystem::exists(out, ec)) {
    if (!std::filesystem::is_directory(out, ec)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "%s: not a folder", out.c_str());
    }
    const bool empty = std::filesystem::is_empty(out, ec);
    if (!empty && !force) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "%s: not empty (--force replaces its problems)",
                             out.c_str());
    }
    for (const auto& entry : std::filesystem::directory_iterator(out, ec)) {
      const std::string name = entry.path().filename().string();
      const bool problem_file = (name.starts_with("scene") || name.starts_with("request")) && name.ends_with(".yaml");
      if (problem_file && !std::filesystem::remove(entry.path(), ec)) {
        return lib::make_error(lib::ErrorCode::kIoError, "%s: %s", entry.path().c_str(), ec.message().c_str());
      }
    }
  }
  std::filesystem::create_directories(out, ec);
  if (ec) return lib::make_error(lib::ErrorCode::kIoError, "%s: %s", out.c_str(), ec.message().c_str());
  return {};
}

int plan_mbm_generate(const GenerateOptions& o) {
  const char* cmd = "plan mbm-generate";
  // The queries place the planning group's tip (the SRDF's manipulator chain ends at ee_link).
  auto robot = RobotModel::from_urdf(o.urdf, "base_link", o.tip_link);
  if (!robot.ok()) return app::report_error(cmd, robot.status(), o.json);
  auto model = CollisionModel::from_yaml(o.collision);
  if (!model.ok()) return app::report_error(cmd, model.status(), o.json);
  auto family = load_mbm_family_config(o.config_dir, o.family, robot->X_WB());
  if (!family.ok()) return app::report_error(cmd, family.status(), o.json);
  const int samples = o.samples > 0 ? o.samples : family->samples;
  if (samples > 9999) {
    return app::report_error(
        cmd, lib::make_error(lib::ErrorCode::kInvalidArgument, "%d samples: at most 9999 (sceneNNNN)", samples),
        o.json);
  }
  MbmGeneratorOptions go;
  go.seed = static_cast<std::uint64_t>(o.seed);
  go.max_scenes = o.max_scenes;
  auto generator = MbmGenerator::create(*robot, *model, std::move(*family), go);
  if (!generator.ok()) return app::report_error(cmd, generator.status(), o.json);
  const std::filesystem::path out(o.out);
  const lib::Status prepared = prepare_output(out, o.force);
  if (!prepared.ok()) return app::report_error(cmd, prepared, o.json);
  // MBM keeps only problems its planner (RRTConnect, 60 s) solves; --solvable-within does the
  // same with our RRTConnect under the checker `plan mbm` uses.
  std::unique_ptr<MbmRunner> filter;
  if (o.solvable_within_s > 0.0) {
    MbmRunConfig rc;
    rc.planner.planner = "RRTConnect";
    rc.plan.time_limit_s = o.solvable_within_s;
    auto runner = MbmRunner::create(*robot, *model, rc);
    if (!runner.ok()) return app::report_error(cmd, runner.status(), o.json);
    filter = std::move(*runner);
  }
  std::size_t scenes = 0;
  std::size_t unsolved = 0;
  for (int i = 1; i <= samples;) {
    auto problem = generator->next();
    if (!problem.ok()) return app::report_error(cmd, problem.status(), o.json);
    scenes += static_cast<std::size_t>(problem->scenes_sampled);
    if (filter) {
      MbmProblem candidate{o.family + "/candidate", problem->scene, {}};
      candidate.request.start_rad = problem->start_rad;
      candidate.request.goal_rad = problem->goal_rad;
      auto outcome = filter->run(candidate);
      if (!outcome.ok()) return app::report_error(cmd, outcome.status(), o.json);
      if (!outcome->valid || !outcome->status.ok()) {
        ++unsolved;
        continue;
      }
    }
    const lib::Status written = write_mbm_problem(out, i, *problem, generator->family(), robot->name());
    if (!written.ok()) return app::report_error(cmd, written, o.json);
    std::fprintf(stderr, "\r%s: %d/%d problems (%zu scenes sampled, %zu problems unsolved and dropped)",
                 o.family.c_str(), i, samples, scenes, unsolved);
    ++i;
  }
  std::fprintf(stderr, "\n");
  if (o.json) {
    app::print_json({{"status", "ok"},
                     {"family", o.family},
                     {"problems", samples},
                     {"scenes_sampled", scenes},
                     {"unsolved_dropped", unsolved},
                     {"seed", o.seed},
                     {"out", out.string()}});
  } else {
    std::printf("%s: %d problems in %s (seed %lld, %zu scenes sampled, %zu problems unsolved and dropped)\n",
                o.family.c_str(), samples, out.c_str(), static_cast<long long>(o.seed), scenes, unsolved);
  }
  return 0;
}

struct BenchOptions {
  std::string planners = "all";
  int runs = 30;
  double time_limit_s = 3.0;
  std::string scene = "narrow,long";
  std::string out = "plan_bench";
  std::string robot = default_robot();
  double voxel_m = 0.01;
  bool json = false;
};

int plan_bench(const BenchOptions& o) {
  const char* cmd = "plan bench";
  auto robot = RobotModel::from_yaml(o.robot);
  if (!robot.ok()) return app::report_error(cmd, robot.status(), o.json);
  auto model = CollisionModel::from_yaml(o.robot);
  if (!model.ok()) return app::report_error(cmd, model.status(), o.json);
  ComparisonConfig config;
  config.runs = o.runs;
  config.time_limit_s = o.time_limit_s;
  if (o.planners == "all") {
    for (const auto n : geometric_planner_names()) config.planners.emplace_back(n);
  } else if (o.planners == "moveit") {
    for (const auto n : moveit_planner_names()) config.planners.emplace_back(n);
  } else {
    std::stringstream ss(o.planners);
    for (std::string n; std::getline(ss, n, ',');) config.planners.push_back(n);
  }
  json scenes = json::array();
  std::stringstream ss(o.scene);
  for (std::string name; std::getline(ss, name, ',');) {
    auto scene = (name == "narrow" || name == "long") ? make_comparison_scene(name, *robot, *model, o.voxel_m)
                                                      : comparison_scene_from_mbm(name, *robot, *model, o.voxel_m);
    if (!scene.ok()) return app::report_error(cmd, scene.status(), o.json);
    auto result = run_comparison(*scene, *robot, config, o.out);
    if (!result.ok()) return app::report_error(cmd, result.status(), o.json);
    const lib::Status plots = write_comparison_plots(*result, o.out);
    if (!plots.ok()) std::fprintf(stderr, "cgrasp plan bench: warning: %s\n", plots.to_string().c_str());
    json rows = json::array();
    if (!o.json) {
      std::printf("scene %s (log %s)\n%-18s %7s %10s %10s %10s\n", result->scene.c_str(), result->log_file.c_str(),
                  "planner", "solved", "time_med", "len_med", "simp_len");
    }
    for (const PlannerRuns& p : result->planners) {
      const double t = percentile(p.time_s, 0.5);
      const double l = percentile(p.length_rad, 0.5);
      const double sl = percentile(p.simplified_length_rad, 0.5);
      rows.push_back({{"planner", p.planner},
                      {"solved_percent", p.solved_percent()},
                      {"time_median_s", t},
                      {"length_median_rad", l},
                      {"simplified_length_median_rad", sl}});
      if (!o.json) {
        std::printf("%-18s %6.0f%% %8.2fms %8.2frad %8.2frad\n", p.planner.c_str(), p.solved_percent(), t * 1e3, l, sl);
      }
    }
    scenes.push_back(
        {{"scene", result->scene}, {"log", result->log_file.string()}, {"plots", plots.ok()}, {"planners", rows}});
  }
  if (o.json)
    app::print_json({{"status", "ok"}, {"runs", o.runs}, {"time_limit_s", o.time_limit_s}, {"scenes", scenes}});
  return 0;
}

struct PlotOptions {
  std::vector<std::string> logs;
  std::string out = ".";
  bool json = false;
};

// Fig. 5's plots of OMPL benchmark logs (ours, or any other tool's, e.g. MoveIt's benchmark).
int plan_plot(const PlotOptions& o) {
  const char* cmd = "plan plot";
  std::vector<ComparisonResult> logs;
  for (const std::string& file : o.logs) {
    auto log = read_benchmark_log(file);
    if (!log.ok()) return app::report_error(cmd, log.status(), o.json);
    logs.push_back(std::move(*log));
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec)
    return app::report_error(
        cmd, lib::make_error(lib::ErrorCode::kIoError, "%s: %s", o.out.c_str(), ec.message().c_str()), o.json);
  json scenes = json::array();
  for (const ComparisonResult& scene : merge_benchmark_logs(std::move(logs))) {
    const lib::Status plots = write_comparison_plots(scene, o.out);
    if (!plots.ok()) return app::report_error(cmd, plots, o.json);
    json files = json::array();
    if (!o.json) std::printf("%s: %zu planners ->", scene.scene.c_str(), scene.planners.size());
    for (const char* kind : {"solved", "time", "length"}) {
      files.push_back((std::filesystem::path(o.out) / (plot_file_stem(scene.scene) + "_" + kind + ".png")).string());
      if (!o.json) std::printf(" %s", files.back().get<std::string>().c_str());
    }
    if (!o.json) std::printf("\n");
    scenes.push_back({{"scene", scene.scene}, {"planners", scene.planners.size()}, {"plots", files}});
  }
  if (o.json) app::print_json({{"status", "ok"}, {"scenes", scenes}});
  return 0;
}

const cgrasp::app::CommandRegistration kPlan{
    "plan", [](CLI::App& root) {
      auto* cmd = root.add_subcommand("plan", "Plan arm motions with OMPL (BiTRRT by default) against the octree");
      auto once = std::make_shared<OnceOptions>();
      cmd->add_option("--from", once->from, "Start joint state: 6 comma-separated angles (rad)");
      cmd->add_option("--to", once->to, "Goal joint state: 6 comma-separated angles (rad)");
      cmd->add_option("--grasp", once->grasp, "Grasp tool pose in W: x,y,z,qx,qy,qz,qw (m; unit quaternion)");
      cmd->add_option("--robot", once->robot, "Robot YAML (kinematics, limits, collision model)");
      cmd->add_option("--scene", once->scene, "World: none, narrow, long, or an MBM sceneNNNN.yaml");
      cmd->add_option("--planner", once->planner, "OMPL planner name");
      cmd->add_option("--time-limit", once->time_limit_s, "Planning time limit (s)")
          ->check(app::number_in(0.001, 3600.0));
      cmd->add_option("--searches", once->searches, "Searches racing on their own threads (the first path wins)")
          ->check(app::integer_in(1, kMaxParallelSearches));
      cmd->add_option("--voxel", once->voxel_m, "Octree voxel size (m)")->check(app::number_in(0.001, 1.0));
      cmd->add_option("--period", once->period_s, "Trajectory sample period (s): 0.008 = 125 Hz, 0.002 = 500 Hz")
          ->check(app::number_in(1e-4, 1.0));
      cmd->add_option("--pre-grasp", once->pre_grasp_m, "Pre-grasp distance along the approach (m)")
          ->check(app::number_in(0.0, 1.0));
      cmd->add_flag("--no-free-stretches", once->no_free_stretches,
                    "Check every resolution step exactly (no certified free stretches from the clearance grid)");
      cmd->add_flag("--json", once->json, "Print as JSON on stdout");

      auto* mbm = cmd->add_subcommand("mbm", "Plan every MotionBenchMaker problem of a family folder");
      auto mo = std::make_shared<MbmOptions>();
      mbm->add_option("dir", mo->dir, "Family folder with sceneNNNN.yaml / requestNNNN.yaml")->required();
      mbm->add_option("--urdf", mo->urdf, "Robot URDF (default: DIR/../ur5_robotiq85.urdf)");
      mbm->add_option("--collision", mo->collision, "Robot YAML whose collision section models the arm");
      mbm->add_option("--planner", mo->planner, "OMPL planner name");
      auto* voxel = mbm->add_option("--voxel", mo->voxel_m,
                                    "Plan against an octree of the primitives at this voxel size (m) instead of the "
                                    "primitives themselves")
                        ->check(app::number_in(0.001, 1.0));
      mbm->add_option("--time-limit", mo->time_limit_s, "Planning time limit per problem (s)")
          ->check(app::number_in(0.001, 3600.0));
      mbm->add_option("--searches", mo->searches, "Searches racing on their own threads (the first path wins)")
          ->check(app::integer_in(1, kMaxParallelSearches));
      mbm->add_option("--restart-after", mo->restart_after_s,
                      "Start a search that found nothing again after this long (s), doubling each time (0 = never)")
          ->check(app::number_in(0.0, 3600.0));
      mbm->add_option("--range", mo->range_rad,
                      "Longest extension step (rad) of BiTRRT or RRTConnect (default: BiTRRT's own, RRTConnect 0.5)")
          ->check(app::number_in(0.001, 10.0));
      mbm->add_option("--param", mo->params, "OMPL planner parameter NAME=VALUE (repeatable), e.g. goal_bias=0.1");
      mbm->add_flag("--gnat", mo->gnat,
                    "BiTRRT / RRTConnect trees in OMPL's GNAT instead of a flat scan of their coordinates");
      mbm->add_flag("--json", mo->json, "Print as JSON on stdout");
      mbm->callback([mo, voxel] {
        mo->voxel = voxel->count() > 0;
        cgrasp::app::set_exit_code(plan_mbm(*mo));
      });

      auto* gen = cmd->add_subcommand("mbm-generate", "Generate MotionBenchMaker problems from its generator configs");
      auto go = std::make_shared<GenerateOptions>();
      gen->add_option("out", go->out, "Output family folder for sceneNNNN.yaml / requestNNNN.yaml")->required();
      gen->add_option("--config-dir", go->config_dir,
                      "MotionBenchMaker's configs/ folder (package://motion_bench_maker/configs/ maps to it)")
          ->required();
      gen->add_option("--family", go->family, "Problems file stem: DIR/problems/NAME.yaml (e.g. cage_ur5)")->required();
      gen->add_option("--samples", go->samples, "Problems to write (default: the problems file's samples)")
          ->check(app::integer_in(1, 9999));
      gen->add_option("--seed", go->seed, "Seed of the sampling (the same seed writes the same files)")
          ->check(app::integer_in(0, std::numeric_limits<std::int64_t>::max()));
      gen->add_option("--urdf", go->urdf, "Robot URDF the problems are for")->required();
      gen->add_option("--tip-link", go->tip_link, "URDF link the queries place (the planning group's tip)");
      gen->add_option("--collision", go->collision, "Robot YAML whose collision section models the arm");
      gen->add_option("--max-scenes", go->max_scenes, "Scenes drawn for one problem before giving up")
          ->check(app::integer_in(1, 1000000));
      gen->add_option("--solvable-within", go->solvable_within_s,
                      "Keep only problems RRTConnect solves within this long (s) under our checker, as MBM keeps "
                      "those its planner solves (0 = keep every free start and goal)")
          ->check(app::number_in(0.0, 3600.0));
      gen->add_flag("--force", go->force, "Replace the problems of a non-empty OUT");
      gen->add_flag("--json", go->json, "Print as JSON on stdout");
      gen->callback([go] { cgrasp::app::set_exit_code(plan_mbm_generate(*go)); });

      auto* bench = cmd->add_subcommand("bench", "The paper's planner comparison (OMPL benchmark log + PNG plots)");
      auto bo = std::make_shared<BenchOptions>();
      bench->add_option("--planners", bo->planners, "all, moveit (the paper's 23), or comma-separated names");
      bench->add_option("--runs", bo->runs, "Runs per planner")->check(app::integer_in(1, 10000));
      bench->add_option("--time-limit", bo->time_limit_s, "Time cap per run (s)")->check(app::number_in(0.001, 3600.0));
      bench->add_option("--scene", bo->scene, "Comma-separated: narrow, long, or MBM sceneNNNN.yaml files");
      bench->add_option("--out", bo->out, "Output folder for <scene>.log and PNG plots");
      bench->add_option("--robot", bo->robot, "Robot YAML");
      bench->add_option("--voxel", bo->voxel_m, "Octree voxel size (m)")->check(app::number_in(0.001, 1.0));
      bench->add_flag("--json", bo->json, "Print as JSON on stdout");
      bench->callback([bo] { cgrasp::app::set_exit_code(plan_bench(*bo)); });

      auto* plot = cmd->add_subcommand("plot", "PNG plots like Fig. 5 from OMPL benchmark logs (ours or MoveIt's)");
      auto po = std::make_shared<PlotOptions>();
      plot->add_option("logs", po->logs, "OMPL benchmark logs; a <scene>_<suffix> experiment joins <scene>'s plots")
          ->required();
      plot->add_option("--out", po->out, "Output folder for <scene>_solved.png, _time.png, _length.png");
      plot->add_flag("--json", po->json, "Print as JSON on stdout");
      plot->callback([po] { cgrasp::app::set_exit_code(plan_plot(*po)); });

      cmd->callback([cmd, mbm, gen, bench, plot, once] {
        if (mbm->parsed() || gen->parsed() || bench->parsed() || plot->parsed()) return;
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        cgrasp::app::set_exit_code(plan_once(*once));
      });
      mbm->preparse_callback([](std::size_t) { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
      gen->preparse_callback([](std::size_t) { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
      bench->preparse_callback([](std::size_t) { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
    }};

}  // namespace
