// Timing-budget benchmark of the whole pick on the embedded default cell: N picks over varied
// scenes (every named synthetic scene, then the real clouds of the shared data, then random
// scenes of every object kind), per stage median / p99 / max against the stage's budget, and
// perceive-to-trajectory (integrate + grasp + plan + parameterise, issue #7's definition).
// It also counts which ranked grasp the plan stage reached and why picks failed.
// Usage: bench_pipeline_pick [picks (default 56)] [cell file] [rtde timeout cycles]
// The last overrides the cell's RTDE link timeout (2 cycles in the shipped cell, the spec's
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
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <ompl/util/Console.h>

#include "cgrasp/hal/camera/sim_objects.hpp"
#include "cgrasp/hal/camera/sim_scene.hpp"
#include "cgrasp/lib/stage_stats.hpp"
#include "cgrasp/pipeline/sim_cell.hpp"
#include "test_data.hpp"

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

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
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
    const auto kind = cgrasp::hal::sim::kAllObjectKinds[static_cast<std::size_t>(i) %
                                                        std::size(cgrasp::hal::sim::kAllObjectKinds)];
    input.kind = kind;
    input.seed = 1000 + static_cast<std::uint64_t>(i);
    label = std::string(cgrasp::hal::sim::to_string(kind)) + " seed " + std::to_string(input.seed);
  }
  return input;
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const int picks = argc > 1 ? std::atoi(argv[1]) : 56;
  const std::string cell_file =
      argc > 2 ? argv[2] : std::string(CGRASP_SOURCE_DIR) + "/pipeline/config/sim_cell.yaml";
  auto config = pipeline::load_sim_cell_config(cell_file);
  if (!config.ok()) {
    std::fprintf(stderr, "bench_pipeline_pick: %s\n", config.status().to_string().c_str());
    return 1;
  }
  if (argc > 3) config->rtde_timeout_cycles = std::max(1, std::atoi(argv[3]));
  if (std::getenv("CGRASP_BENCH_NO_STRETCHES") != nullptr) config->pick.free_stretches = false;
  std::vector<std::filesystem::path> clouds;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(cgrasp::test::data_dir() / "clouds", ec)) {
    if (entry.path().extension() == ".pcd") clouds.push_back(entry.path());
  }
  std::sort(clouds.begin(), clouds.end());
  const std::string load_before = load_average();

  std::map<std::string, Column> stages;
  std::vector<std::string> order;
  std::vector<double> perceive_to_trajectory_ms;
  std::vector<double> perceive_to_trajectory_cpu_ms;
  std::vector<double> clearance_ms;
  std::vector<double> validity_checks, stretch_checks;
  int succeeded = 0;
  std::map<std::string, int> failures;   // stage: count
  std::map<int, int> ranks;              // rank planned to: count
  std::vector<std::string> failure_lines;
  const char* only = std::getenv("CGRASP_BENCH_ONLY");
  const bool plan_only = std::getenv("CGRASP_BENCH_PLAN_ONLY") != nullptr;
  int ran = 0;
  for (int i = 0; i < picks; ++i) {
    std::string label;
    const pipeline::CellInput input = scene_for(i, clouds, label);
    if (only != nullptr && label.find(only) == std::string::npos) continue;
    ++ran;
    auto cell = pipeline::SimCell::create(*config, input);
    if (!cell.ok()) {
      failure_lines.push_back(label + ": cell: " + cell.status().to_string());
      ++failures["cell"];
      continue;
    }
    const pipeline::PickReport r =
        (*cell)->pipeline().run({}, {}, plan_only ? pipeline::RunMode::kPlanOnly : pipeline::RunMode::kFull);
    bool planned = false;
    for (const auto& s : r.stages) {
      if (s.outcome == pipeline::StageOutcome::kSkipped) continue;
      if (!stages.count(s.name)) order.push_back(s.name);
      stages[s.name].ms.push_back(s.elapsed_ms);
      stages[s.name].process_cpu_ms.push_back(s.process_cpu_ms);
      stages[s.name].thread_cpu_ms.push_back(s.thread_cpu_ms);
      stages[s.name].budget_ms = s.budget_ms;
      if (s.name == "parameterise" && s.outcome != pipeline::StageOutcome::kFailed) planned = true;
    }
    if (r.clearance_built) clearance_ms.push_back(r.clearance_ms);
    if (planned) {
      validity_checks.push_back(static_cast<double>(r.validity_checks));
      stretch_checks.push_back(static_cast<double>(r.stretch_checks));
      perceive_to_trajectory_ms.push_back(r.perceive_to_trajectory_ms);
      perceive_to_trajectory_cpu_ms.push_back(r.perceive_to_trajectory_cpu_ms);
    }
    if (r.grasp_rank >= 0) ++ranks[r.grasp_rank];
    if (r.outcome.ok() && (plan_only || r.gripper.object_detected)) {
      ++succeeded;
    } else {
      std::string stage = r.outcome.ok() ? "no object detected" : "?";
      for (const auto& s : r.stages) {
        if (s.outcome == pipeline::StageOutcome::kFailed) stage = s.name;
      }
      ++failures[stage];
      failure_lines.push_back(label + ": " + stage + ": " + r.outcome.to_string());
      // Each ranked grasp's own reason (the outcome names only the best one's).
      for (std::size_t k = 0; k < r.grasp_failures.size(); ++k) {
        char where[96] = "";
        if (k < r.ranked_X_WG.size()) {
          // The grasp centre's height and the approach z_G in W (down is z < 0).
          const auto& X = r.ranked_X_WG[k];
          const auto z_G = X.linear().col(2);
          std::snprintf(where, sizeof where, "centre z %.3f m, approach (%.2f %.2f %.2f): ", X.translation().z(),
                        z_G.x(), z_G.y(), z_G.z());
        }
        failure_lines.push_back("    rank " + std::to_string(k) + ": " + where + r.grasp_failures[k].to_string());
      }
    }
  }
  std::printf("cgrasp pick benchmark: %d picks (%zu named scenes, %zu real clouds, then random kinds), cell %s\n",
              ran, cgrasp::hal::sim::named_scenes().size() - 1, clouds.size(), cell_file.c_str());
  std::printf("load average before: %s, after: %s; RTDE link timeout %d cycles at %.0f Hz\n", load_before.c_str(),
              load_average().c_str(), config->rtde_timeout_cycles, config->control_rate_hz);
  std::printf("%-16s %6s %10s %10s %10s %10s %10s %10s\n", "stage", "runs", "median ms", "p99 ms", "max ms",
              "budget ms", "cpu ms", "thread ms");
  for (const std::string& name : order) {
    const Column& col = stages[name];
    print_row(name.c_str(), col.ms, col.budget_ms, col.process_cpu_ms, col.thread_cpu_ms);
  }
  print_row("perceive..traj", perceive_to_trajectory_ms, 0.0, perceive_to_trajectory_cpu_ms, {});
  print_row("clearance", clearance_ms, 0.0, {}, {});
  std::printf("free stretches %s; planner checks per planned pick: median %.0f (of which free stretches %.0f)\n",
              config->pick.free_stretches ? "on" : "off", median(validity_checks), median(stretch_checks));
  std::printf("(perceive..traj = integrate + grasp + plan + parameterise of the picks that planned; target median "
              "<= 50 ms, p99 <= 150 ms; cpu = median process CPU time, every thread; thread = the pipeline "
              "thread's own)\n");
  std::printf("succeeded %d of %d (%s); failures by stage:", succeeded, ran,
              plan_only ? "dry run: planned, the arm did not move" : "object lifted, gripper reports it detected");
  for (const auto& [stage, n] : failures) std::printf(" %s %d", stage.c_str(), n);
  std::printf("\ngrasp rank planned to:");
  for (const auto& [rank, n] : ranks) std::printf(" rank %d: %d", rank, n);
  std::printf("\n");
  for (const std::string& line : failure_lines) {
    std::printf(line.starts_with(' ') ? "  %s\n" : "  failed: %s\n", line.c_str());
  }
  return 0;
}
