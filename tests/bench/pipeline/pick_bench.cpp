// Timing-budget benchmark of the whole pick on the embedded default cell: N picks over varied
// scenes (every named synthetic scene, then the real clouds of the shared data, then random
// scenes of every object kind), per stage median / p99 / max against the stage's budget, and
// perceive-to-trajectory (integrate + grasp + plan + parameterise, issue #7's definition).
// It also counts which ranked grasp the plan stage reached and why picks failed. Then clutter
// scenes (hal::sim::make_clutter_scene, seeds 2000, 2001, ...: 3 to 6 objects of random kinds),
// in a table and summary of their own: a clutter pick counts only when the fingers close on
// exactly one true object and the gripper holds it after the lift.
// Every synthetic pick that planned is judged against the scene's truth (TrueObstacleCheck): the
// transit may meet no true object, the approach and the lift none but the one the fingers hold.
// Usage: bench_pipeline_pick [picks (default 56)] [cell file ("" = the shipped one)]
//                            [rtde timeout cycles] [--clutter=N (default 10)]
//                            [--unknown-policy=occupied_in_workspace|occupied_in_shadows|free]
//                            [--shadow-depth-m=D]
// The last two override the cell's world (world_config.hpp), for the unknown-space study.
// The timeout overrides the cell's RTDE link timeout (2 cycles in the shipped cell, the spec's
// value): on a loaded shared machine a scheduling stall longer than two periods ends the link,
// which measures the machine, not the pick; the table says which value ran.
// Environment: CGRASP_BENCH_ONLY=TEXT runs only the picks whose label contains TEXT (e.g.
// "sphere"); CGRASP_BENCH_PLAN_ONLY=1 stops each pick after parameterise (a dry run: the arm
// does not move; success then means "planned"); CGRASP_BENCH_NO_STRETCHES=1 turns the planner's
// certified free stretches off (pick.free_stretches: false), for a same-binary comparison.
// The clearance row is the plan stage's CollisionChecker::build_clearance per frame (part of
// the plan stage's time), the checks row the planner's exact checks of the planned picks.
// The arm moves in real time, so a pick takes a few seconds. Clouds come from
// $CGRASP_DATA_DIR/clouds (tests/common/test_data.hpp); without them the scenes are synthetic.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "cgrasp/hal/camera/sim_objects.hpp"
#include "cgrasp/hal/camera/sim_scene.hpp"
#include "cgrasp/lib/stage_stats.hpp"
#include "cgrasp/pipeline/sim_cell.hpp"
#include "cgrasp/pipeline/true_obstacle_check.hpp"
#include "load_average.hpp"
#include "test_data.hpp"

using cgrasp::test::load_average;

namespace {

using cgrasp::lib::quantile_of_sorted;
namespace pipeline = cgrasp::pipeline;

struct Column {
  std::vector<double> ms;
  std::vector<double> process_cpu_ms;
  std::vector<double> thread_cpu_ms;
  double budget_ms = 0.0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return quantile_of_sorted(v.data(), v.size(), 0.5);
}

// Wall median / p99 / max against the budget, then CPU medians (process, stage thread).
void print_row(const char* name, std::vector<double> v, double budget_ms, const std::vector<double>& process_cpu,
               const std::vector<double>& thread_cpu) {
  if (v.empty()) return;
  std::sort(v.begin(), v.end());
  std::printf("%-16s %6zu %10.2f %10.2f %10.2f %10.0f %10.2f %10.2f\n", name, v.size(),
              quantile_of_sorted(v.data(), v.size(), 0.5), quantile_of_sorted(v.data(), v.size(), 0.99), v.back(),
              budget_ms, median(process_cpu), median(thread_cpu));
}

// The i-th scene: the named ones ("default" once: "mug" is the same scene), the real clouds,
// then random scenes cycling through the object kinds.
pipeline::CellInput scene_for(int i, const std::vector<std::filesystem::path>& clouds, std::string& label) {
  pipeline::CellInput input;
  std::vector<std::string> named;
  for (std::string_view n : cgrasp::hal::sim::named_scenes()) {
    if (n != "mug") named.emplace_back(n);
  }
  const int n_named = static_cast<int>(named.size());
  const int n_clouds = static_cast<int>(clouds.size());
  if (i < n_named) {
    input.scene_name = named[static_cast<std::size_t>(i)];
    label = "scene " + input.scene_name;
  } else if (i < n_named + n_clouds) {
    input.cloud_file = clouds[static_cast<std::size_t>(i - n_named)];
    label = "cloud " + input.cloud_file->filename().string();
  } else {
    const auto kind =
        cgrasp::hal::sim::kAllObjectKinds[static_cast<std::size_t>(i) % std::size(cgrasp::hal::sim::kAllObjectKinds)];
    input.kind = kind;
    input.seed = 1000 + static_cast<std::uint64_t>(i);
    label = std::string(cgrasp::hal::sim::to_string(kind)) + " seed " + std::to_string(input.seed);
  }
  return input;
}

// The k-th clutter scene.
pipeline::CellInput clutter_for(int k, std::string& label) {
  pipeline::CellInput input;
  input.clutter = cgrasp::hal::sim::ClutterRandomization{};
  input.seed = 2000 + static_cast<std::uint64_t>(k);
  label = "clutter seed " + std::to_string(input.seed);
  return input;
}

// One table's worth of picks.
struct Tally {
  std::map<std::string, Column> stages;
  std::vector<std::string> order;
  std::vector<double> perceive_to_trajectory_ms;
  std::vector<double> perceive_to_trajectory_cpu_ms;
  std::vector<double> clearance_ms;
  std::vector<double> validity_checks, stretch_checks;
  int ran = 0;
  int succeeded = 0;
  int judged = 0;  // synthetic picks that planned, judged against the truth
  int through_true_obstacle = 0;
  std::map<std::string, int> failures;  // stage: count
  std::map<int, int> ranks;             // rank planned to: count
  std::vector<std::string> failure_lines;
};

struct Bench {
  pipeline::SimCellConfig config;
  std::optional<cgrasp::motion::RobotModel> robot;
  std::optional<cgrasp::motion::CollisionModel> collision_model;
  bool plan_only = false;
};

// The planned path against the scene's truth: the transit (every segment but the approach)
// against every object, the approach and the lift against all but the object held.
std::optional<std::string> true_obstacle_met(const Bench& bench, const pipeline::SimCell& cell,
                                             const pipeline::PickReport& r) {
  const cgrasp::hal::sim::Scene& scene = *cell.scene();
  const pipeline::TrueObstacleCheck check(scene, *bench.robot, *bench.collision_model);
  const auto describe = [&scene](const char* part, const pipeline::TrueObstacleHit& hit) {
    return std::string(part) + " segment " + std::to_string(hit.segment) + " at " +
           std::to_string(hit.fraction).substr(0, 4) + ": " + hit.body + " in object " + std::to_string(hit.object) +
           " (" + std::string(cgrasp::hal::sim::to_string(scene.objects()[hit.object].truth.kind)) + ")";
  };
  const cgrasp::motion::JointPath transit(r.path.begin(), r.path.end() - 1);
  if (auto hit = check.first_hit(transit, -1)) return describe("transit", *hit);
  cgrasp::motion::JointPath approach_and_lift = {r.path[r.path.size() - 2], r.path.back()};
  if (!r.lift.empty()) approach_and_lift.push_back(r.lift.positions.back());
  if (auto hit = check.first_hit(approach_and_lift, cell.held_object())) return describe("approach/lift", *hit);
  return std::nullopt;
}

void run_pick(const Bench& bench, const pipeline::CellInput& input, const std::string& label, Tally& t) {
  ++t.ran;
  auto cell = pipeline::SimCell::create(bench.config, input);
  if (!cell.ok()) {
    t.failure_lines.push_back(label + ": cell: " + cell.status().to_string());
    ++t.failures["cell"];
    return;
  }
  const pipeline::PickReport r =
      (*cell)->pipeline().run({}, {}, bench.plan_only ? pipeline::RunMode::kPlanOnly : pipeline::RunMode::kFull);
  bool planned = false;
  for (const auto& s : r.stages) {
    if (s.outcome == pipeline::StageOutcome::kSkipped) continue;
    if (!t.stages.count(s.name)) t.order.push_back(s.name);
    t.stages[s.name].ms.push_back(s.elapsed_ms);
    t.stages[s.name].process_cpu_ms.push_back(s.process_cpu_ms);
    t.stages[s.name].thread_cpu_ms.push_back(s.thread_cpu_ms);
    t.stages[s.name].budget_ms = s.budget_ms;
    if (s.name == "parameterise" && s.outcome != pipeline::StageOutcome::kFailed) planned = true;
  }
  if (r.clearance_built) t.clearance_ms.push_back(r.clearance_ms);
  if (planned) {
    t.validity_checks.push_back(static_cast<double>(r.validity_checks));
    t.stretch_checks.push_back(static_cast<double>(r.stretch_checks));
    t.perceive_to_trajectory_ms.push_back(r.perceive_to_trajectory_ms);
    t.perceive_to_trajectory_cpu_ms.push_back(r.perceive_to_trajectory_cpu_ms);
  }
  if (r.grasp_rank >= 0) ++t.ranks[r.grasp_rank];
  std::optional<std::string> through;
  if (planned && (*cell)->scene() != nullptr && r.path.size() >= 2) {
    ++t.judged;
    through = true_obstacle_met(bench, **cell, r);
    if (through) {
      ++t.through_true_obstacle;
      t.failure_lines.push_back(label + ": through a true obstacle: " + *through);
    }
  }
  // A synthetic scene's pick holds one true object between the fingers.
  const bool synthetic = (*cell)->scene() != nullptr;
  const std::size_t between = (*cell)->objects_between_fingers();
  const bool one_object = !synthetic || ((*cell)->held_object() >= 0 && between == 1);
  if (r.outcome.ok() && (bench.plan_only || r.gripper.object_detected) && one_object) {
    ++t.succeeded;
    return;
  }
  std::string stage = !r.outcome.ok() ? "?"
                      : !one_object   ? "fingers on " + std::to_string(between) + " objects"
                                      : "no object detected";
  for (const auto& s : r.stages) {
    if (s.outcome == pipeline::StageOutcome::kFailed) stage = s.name;
  }
  ++t.failures[stage];
  t.failure_lines.push_back(label + ": " + stage + ": " + r.outcome.to_string());
  // The reasons of the grasps the reach filter dropped, then each tried rank's own (the
  // outcome names only the first).
  for (std::size_t k = 0; k < r.grasp_failures.size(); ++k) {
    if (k < r.grasps_unreachable) {
      t.failure_lines.push_back("    dropped: " + r.grasp_failures[k].to_string());
      continue;
    }
    const std::size_t rank = k - r.grasps_unreachable;
    char where[96] = "";
    if (rank < r.ranked_X_WG.size()) {
      // The grasp centre's height and the approach z_G in W (down is z < 0).
      const auto& X = r.ranked_X_WG[rank];
      const auto z_G = X.linear().col(2);
      std::snprintf(where, sizeof where, "centre z %.3f m, approach (%.2f %.2f %.2f): ", X.translation().z(), z_G.x(),
                    z_G.y(), z_G.z());
    }
    t.failure_lines.push_back("    rank " + std::to_string(rank) + ": " + where + r.grasp_failures[k].to_string());
  }
}

void print_tally(const Tally& t, bool plan_only, bool free_stretches) {
  std::printf("%-16s %6s %10s %10s %10s %10s %10s %10s\n", "stage", "runs", "median ms", "p99 ms", "max ms",
              "budget ms", "cpu ms", "thread ms");
  for (const std::string& name : t.order) {
    const Column& col = t.stages.at(name);
    print_row(name.c_str(), col.ms, col.budget_ms, col.process_cpu_ms, col.thread_cpu_ms);
  }
  print_row("perceive..traj", t.perceive_to_trajectory_ms, 0.0, t.perceive_to_trajectory_cpu_ms, {});
  print_row("clearance", t.clearance_ms, 0.0, {}, {});
  std::printf("free stretches %s; planner checks per planned pick: median %.0f (of which free stretches %.0f)\n",
              free_stretches ? "on" : "off", median(t.validity_checks), median(t.stretch_checks));
  std::printf(
      "(perceive..traj = integrate + grasp + plan + parameterise of the picks that planned; target median "
      "<= 50 ms, p99 <= 150 ms; cpu = median process CPU time, every thread; thread = the pipeline "
      "thread's own)\n");
  std::printf("succeeded %d of %d (%s); failures by stage:", t.succeeded, t.ran,
              plan_only ? "dry run: planned, the arm did not move" : "object lifted, gripper reports it detected");
  for (const auto& [stage, n] : t.failures) std::printf(" %s %d", stage.c_str(), n);
  std::printf("\nthrough a true obstacle: %d of %d synthetic picks that planned\n", t.through_true_obstacle, t.judged);
  std::printf("grasp rank planned to:");
  for (const auto& [rank, n] : t.ranks) std::printf(" rank %d: %d", rank, n);
  std::printf("\n");
  for (const std::string& line : t.failure_lines) {
    std::printf(line.starts_with(' ') ? "  %s\n" : "  failed: %s\n", line.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  std::vector<std::string> args;
  int clutter_scenes = 10;
  std::optional<cgrasp::world::UnknownPolicy> unknown_policy;
  std::optional<double> shadow_depth_m;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.starts_with("--unknown-policy=")) {
      unknown_policy = cgrasp::world::unknown_policy_from_string(a.substr(17));
      if (!unknown_policy) {
        std::fprintf(stderr,
                     "bench_pipeline_pick: --unknown-policy takes occupied_in_workspace, "
                     "occupied_in_shadows or free, not '%s'\n",
                     a.c_str() + 17);
        return 1;
      }
    } else if (a.starts_with("--shadow-depth-m=")) {
      char* end = nullptr;
      const double d = std::strtod(a.c_str() + 17, &end);
      if (end == a.c_str() + 17 || *end != '\0' || !(d >= 0.01 && d <= 2.0)) {
        std::fprintf(stderr, "bench_pipeline_pick: --shadow-depth-m takes metres in [0.01, 2], not '%s'\n",
                     a.c_str() + 17);
        return 1;
      }
      shadow_depth_m = d;
    } else if (a.starts_with("--clutter=")) {
      char* end = nullptr;
      const long n = std::strtol(a.c_str() + 10, &end, 10);
      if (end == a.c_str() + 10 || *end != '\0' || n < 0 || n > 100000) {
        std::fprintf(stderr, "bench_pipeline_pick: --clutter=N takes a count 0..100000, not '%s'\n", a.c_str() + 10);
        return 1;
      }
      clutter_scenes = static_cast<int>(n);
    } else {
      args.push_back(a);
    }
  }
  const int picks = !args.empty() ? std::atoi(args[0].c_str()) : 56;
  const std::string cell_file =
      args.size() > 1 && !args[1].empty() ? args[1] : std::string(CGRASP_SOURCE_DIR) + "/pipeline/config/sim_cell.yaml";
  auto config = pipeline::load_sim_cell_config(cell_file);
  if (!config.ok()) {
    std::fprintf(stderr, "bench_pipeline_pick: %s\n", config.status().to_string().c_str());
    return 1;
  }
  if (args.size() > 2) config->rtde_timeout_cycles = std::max(1, std::atoi(args[2].c_str()));
  if (std::getenv("CGRASP_BENCH_NO_STRETCHES") != nullptr) config->pick.free_stretches = false;
  if (unknown_policy) config->world.unknown_policy = *unknown_policy;
  if (shadow_depth_m) config->world.shadow_depth_m = *shadow_depth_m;
  Bench bench;
  bench.config = *config;
  bench.plan_only = std::getenv("CGRASP_BENCH_PLAN_ONLY") != nullptr;
  auto robot = cgrasp::motion::RobotModel::from_yaml(config->robot_file);
  auto collision_model = cgrasp::motion::CollisionModel::from_yaml(config->robot_file);
  if (!robot.ok() || !collision_model.ok()) {
    std::fprintf(stderr, "bench_pipeline_pick: %s\n",
                 (robot.ok() ? collision_model.status() : robot.status()).to_string().c_str());
    return 1;
  }
  bench.robot.emplace(std::move(robot).value());
  bench.robot->set_base_mount(config->X_WB);
  bench.collision_model.emplace(std::move(collision_model).value());
  std::vector<std::filesystem::path> clouds;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(cgrasp::test::data_dir() / "clouds", ec)) {
    if (entry.path().extension() == ".pcd") clouds.push_back(entry.path());
  }
  std::sort(clouds.begin(), clouds.end());
  const std::string load_before = load_average();

  const char* only = std::getenv("CGRASP_BENCH_ONLY");
  Tally singles, clutter;
  for (int i = 0; i < picks; ++i) {
    std::string label;
    const pipeline::CellInput input = scene_for(i, clouds, label);
    if (only != nullptr && label.find(only) == std::string::npos) continue;
    run_pick(bench, input, label, singles);
  }
  for (int k = 0; k < clutter_scenes; ++k) {
    std::string label;
    const pipeline::CellInput input = clutter_for(k, label);
    if (only != nullptr && label.find(only) == std::string::npos) continue;
    run_pick(bench, input, label, clutter);
  }
  std::printf(
      "cgrasp pick benchmark: %d picks (%zu named scenes, %zu real clouds, then random kinds), %d clutter "
      "scenes, cell %s\n",
      singles.ran, cgrasp::hal::sim::named_scenes().size() - 1, clouds.size(), clutter.ran, cell_file.c_str());
  std::printf("load average before: %s, after: %s; RTDE link timeout %d cycles at %.0f Hz\n", load_before.c_str(),
              load_average().c_str(), config->rtde_timeout_cycles, config->control_rate_hz);
  std::printf("unknown space: %s", std::string(cgrasp::world::to_string(config->world.unknown_policy)).c_str());
  if (config->world.unknown_policy == cgrasp::world::UnknownPolicy::kOccupiedInShadows)
    std::printf(", shadow depth %.2f m", config->world.shadow_depth_m);
  std::printf("\n");
  if (singles.ran > 0) {
    std::printf("\nsingle objects and real clouds (%d picks)\n", singles.ran);
    print_tally(singles, bench.plan_only, config->pick.free_stretches);
  }
  if (clutter.ran > 0) {
    std::printf("\nclutter: 3 to 6 objects of random kinds (%d scenes, seeds 2000..%d)\n", clutter.ran,
                2000 + clutter_scenes - 1);
    print_tally(clutter, bench.plan_only, config->pick.free_stretches);
  }
  return 0;
}
