// The paper's two planning scenes (narrow passage, long motion; planner_benchmark.hpp).
//
// Default (`bitrrt`): BiTRRT through Planner::plan (straight segment tried first, search,
// simplification), runs per variant, wall and CPU time (every thread) of the whole call and wall time
// of the search alone, exact checks, path length raw / simplified:
//   BiTRRT           our checker, steps scaled by the arm's motion, certified free stretches
//                    (CollisionChecker::free_stretch on the scene's clearance grid): the default
//   BiTRRT_race2     the default with two searches racing on two threads (parallel_searches 2)
//   BiTRRT_nostretch our checker and sweep steps, every step checked (the previous default)
//   BiTRRT_plainFCL  plain FCL checks (every body against the whole fcl::OcTree), joint steps
//                    of 0.01 rad: the baseline, same run
// Targets (issue 5): 100% solved, median <= 20 ms (narrow) and <= 5 ms (long).
// `all` or a comma list of planner names: the paper's comparison through ompl::tools::Benchmark
// (OMPL's log format, solve time only), every planner in a child process of its own, so that a
// planner that crashes inside libompl is reported (signal) instead of ending the table; each
// child's OMPL log is in out_dir/<planner>/<scene>.log (the plain FCL baseline's in
// out_dir/BiTRRT_plainFCL/<scene>_plainFCL.log), and Fig. 5's PNG plots of every scene, drawn
// from those logs, in out_dir/<scene>_{solved,time,length}.png.
// Usage: bench_motion_plan [runs=30] [bitrrt|all|NAMES] [out_dir=/tmp/cgrasp_plan_bench]
//                          [time_limit_s=3] [scenes=narrow,long] [variants=all, e.g. BiTRRT]
// CGRASP_BENCH_SEED=N fixes OMPL's random seed.
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/SimpleSetup.h>

#include "cgrasp/lib/cpu_time.hpp"
#include "cgrasp/lib/time.hpp"
#include "cgrasp/motion/benchmark_log.hpp"
#include "cgrasp/motion/benchmark_plots.hpp"
#include "cgrasp/motion/mbm_benchmark.hpp"
#include "cgrasp/motion/planner_benchmark.hpp"
#include "cgrasp/motion/planner_registry.hpp"
#include "load_average.hpp"

using cgrasp::test::load_average;

using namespace cgrasp;
using namespace cgrasp::motion;

namespace {

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct Variant {
  const char* name;
  bool plain_fcl;
  bool sweep_steps;
  bool stretches;
  int searches = 1;  // PlannerConfig::parallel_searches
};

struct Row {
  int solved = 0;
  std::vector<double> search_ms, wall_ms, cpu_ms, checks, raw_len, len;
};

Row run_variant(const ComparisonScene& scene, const RobotModel& robot, const Variant& v, int runs,
                double time_limit_s) {
  const CollisionChecker& checker = scene.scene->checker();
  PlannerConfig pc;
  pc.parallel_searches = v.searches;
  if (v.sweep_steps) pc.sweep_radius_m = checker.sweep_radius_m();
  if (v.stretches) {
    pc.free_stretch = [&checker](const JointVector& q, const JointVector& d, double cap, double floor) {
      return checker.free_stretch(q, d, cap, floor);
    };
  }
  StateValidityFn fn = v.plain_fcl
                           ? StateValidityFn([&checker](const JointVector& q) { return checker.is_valid_plain_fcl(q); })
                           : StateValidityFn([&checker](const JointVector& q) { return checker.is_valid(q); });
  Row row;
  auto planner = Planner::create(robot.limits(), fn, pc);
  if (!planner.ok()) {
    std::printf("error: %s\n", planner.status().to_string().c_str());
    return row;
  }
  PlanOptions options;
  options.time_limit_s = time_limit_s;
  for (int r = 0; r < runs; ++r) {
    const double c0 = cgrasp::lib::process_cpu_ms();  // every thread: racing searches run on their own
    const lib::TimePoint w0 = lib::SteadyClock::now();
    auto res = (*planner)->plan(scene.start, scene.goal, options);
    const double wall_ms = std::chrono::duration<double, std::milli>(lib::SteadyClock::now() - w0).count();
    const double cpu_ms = cgrasp::lib::process_cpu_ms() - c0;
    if (std::getenv("CGRASP_BENCH_VERBOSE")) {
      const auto& mv = (*planner)->simple_setup().getSpaceInformation()->getMotionValidator();
      std::printf(
          "  run %d: %s, motions valid %u invalid %u, checks %zu, stretch checks %zu, search %.2f ms, "
          "simplify %.2f ms\n",
          r, res.ok() ? "ok" : "failed", mv->getValidMotionCount(), mv->getInvalidMotionCount(),
          res.ok() ? res->validity_checks : 0, res.ok() ? res->stretch_checks : 0,
          res.ok() ? res->plan_time_s * 1e3 : 0.0, res.ok() ? res->simplify_time_s * 1e3 : 0.0);
      mv->resetMotionCounter();
    }
    if (!res.ok()) continue;
    ++row.solved;
    row.search_ms.push_back(res->plan_time_s * 1e3);
    row.wall_ms.push_back(wall_ms);
    row.cpu_ms.push_back(cpu_ms);
    row.checks.push_back(double(res->validity_checks));
    row.raw_len.push_back(res->raw_length_rad);
    row.len.push_back(res->length_rad);
  }
  return row;
}

int run_bitrrt(const RobotModel& robot, const CollisionModel& model, int runs, double time_limit_s,
               const std::vector<std::string>& scenes, const std::vector<std::string>& only) {
  const Variant variants[] = {{"BiTRRT", false, true, true},
                              {"BiTRRT_race2", false, true, true, 2},
                              {"BiTRRT_nostretch", false, true, false},
                              {"BiTRRT_plainFCL", true, false, false}};
  std::printf("%-7s %-17s %6s %15s %15s %15s %8s %13s\n", "scene", "variant", "solved", "search_wall ms",
              "call_wall ms", "call_cpu ms", "checks", "len raw/simp");
  std::printf("%-7s %-17s %6s %15s %15s %15s %8s %13s\n", "", "", "", "median/p95", "median/p95", "median/p95",
              "median", "median rad");
  for (const std::string& name : scenes) {
    auto scene = make_comparison_scene(name, robot, model, 0.01);
    if (!scene.ok()) {
      std::printf("error: %s\n", scene.status().to_string().c_str());
      return 1;
    }
    double ours_cpu = 0, ours_wall = 0;
    for (const Variant& v : variants) {
      if (!only.empty() && std::find(only.begin(), only.end(), v.name) == only.end()) continue;
      const Row row = run_variant(*scene, robot, v, runs, time_limit_s);
      const double cpu = percentile(row.cpu_ms, 0.5);
      const double wall = percentile(row.wall_ms, 0.5);
      std::printf("%-7s %-17s %5.0f%% %7.2f/%7.2f %7.2f/%7.2f %7.2f/%7.2f %8.0f %6.2f/%6.2f\n", name.c_str(), v.name,
                  100.0 * row.solved / runs, percentile(row.search_ms, 0.5), percentile(row.search_ms, 0.95), wall,
                  percentile(row.wall_ms, 0.95), cpu, percentile(row.cpu_ms, 0.95), percentile(row.checks, 0.5),
                  percentile(row.raw_len, 0.5), percentile(row.len, 0.5));
      if (&v == &variants[0]) {
        ours_cpu = cpu;
        ours_wall = wall;
      } else if (ours_cpu > 0) {
        std::printf("%-7s   %s / BiTRRT: %.1fx call CPU, %.1fx call wall\n", name.c_str(), v.name, cpu / ours_cpu,
                    wall / ours_wall);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}

// The OMPL log a child of the isolated comparison writes for planner index k of a scene (k ==
// planners.size(): the plain FCL baseline, in a folder of its own so that it does not
// overwrite the BiTRRT child's log; run_comparison writes its rows to <scene>_plainFCL.log).
std::filesystem::path child_log(const std::filesystem::path& out, const std::string& scene,
                                const std::vector<std::string>& planners, std::size_t k) {
  if (k == planners.size()) return out / "BiTRRT_plainFCL" / (scene + "_plainFCL.log");
  return out / planners[k] / (scene + ".log");
}

// Fig. 5's plots of one scene (<out>/<scene>_solved.png, _time.png, _length.png) from the logs
// of its children, in the table's order (merge_benchmark_logs names the baseline's planner
// BiTRRT_plainFCL from its experiment, <scene>_plainFCL); a planner without a readable log (its
// child crashed or failed) is left out, and said so.
void plot_scene(const std::filesystem::path& out, const std::string& scene, const std::vector<std::string>& planners) {
  std::vector<ComparisonResult> logs;
  for (std::size_t k = 0; k <= planners.size(); ++k) {
    auto log = read_benchmark_log(child_log(out, scene, planners, k));
    if (!log.ok()) {
      std::printf("%-7s %-22s left out of the plots: %s\n", scene.c_str(),
                  k == planners.size() ? "BiTRRT_plainFCL" : planners[k].c_str(), log.status().to_string().c_str());
      continue;
    }
    logs.push_back(std::move(*log));
  }
  for (const ComparisonResult& merged : merge_benchmark_logs(std::move(logs))) {
    const lib::Status plots = write_comparison_plots(merged, out);
    if (!plots.ok()) {
      std::printf("%-7s plots: %s\n", merged.scene.c_str(), plots.to_string().c_str());
      continue;
    }
    for (const char* kind : {"solved", "time", "length"}) {
      std::printf("%-7s plot: %s\n", merged.scene.c_str(), (out / (merged.scene + "_" + kind + ".png")).c_str());
    }
  }
}

// One planner of the comparison in a child process: its rows come back through a pipe, its
// OMPL log stays in <out>/<planner>/; the plots of each scene are drawn from those logs.
int run_comparison_isolated(const RobotModel& robot, const CollisionModel& model, int runs, double time_limit_s,
                            const std::vector<std::string>& planners, const std::vector<std::string>& scenes,
                            const std::filesystem::path& out) {
  std::printf("%-7s %-22s %7s %10s %10s %10s %12s\n", "scene", "planner", "solved", "time_med", "time_p95", "len_med",
              "simp_len_med");
  for (const std::string& scene_name : scenes) {
    for (std::size_t k = 0; k <= planners.size(); ++k) {
      // k == planners.size(): the plain FCL baseline (BiTRRT), once per scene.
      const bool baseline = k == planners.size();
      // A log left by an earlier run must not stand in for a child that crashes now.
      std::error_code ignored;
      std::filesystem::remove(child_log(out, scene_name, planners, k), ignored);
      int fds[2];
      if (pipe(fds) != 0) return 1;
      std::fflush(stdout);
      // CGRASP_BENCH_NO_FORK: in this process (for a debugger); a crash then ends the run.
      const pid_t pid = std::getenv("CGRASP_BENCH_NO_FORK") ? 0 : fork();
      if (pid == 0) {
        close(fds[0]);
        auto scene = make_comparison_scene(scene_name, robot, model, 0.01);
        std::string text;
        if (!scene.ok()) {
          text = "error: " + scene.status().to_string() + "\n";
        } else {
          ComparisonConfig config;
          config.runs = runs;
          config.time_limit_s = time_limit_s;
          // The baseline child runs BiTRRT with our checker too (run_comparison always does)
          // and reports only the plain FCL rows.
          config.planners = {baseline ? std::string("BiTRRT") : planners[k]};
          config.plain_fcl_baseline = baseline;
          auto result = run_comparison(*scene, robot, config, child_log(out, scene_name, planners, k).parent_path());
          if (!result.ok()) {
            text = "error: " + result.status().to_string() + "\n";
          } else {
            char line[256];
            for (const PlannerRuns& p : result->planners) {
              const bool plain = p.planner.size() > 9 && p.planner.compare(p.planner.size() - 9, 9, "_plainFCL") == 0;
              if (plain != baseline) continue;
              std::snprintf(line, sizeof line, "%-7s %-22s %6.0f%% %8.1fms %8.1fms %8.2frad %10.2frad\n",
                            scene_name.c_str(), p.planner.c_str(), p.solved_percent(), percentile(p.time_s, 0.5) * 1e3,
                            percentile(p.time_s, 0.95) * 1e3, percentile(p.length_rad, 0.5),
                            percentile(p.simplified_length_rad, 0.5));
              text += line;
            }
          }
        }
        if (std::getenv("CGRASP_BENCH_NO_FORK")) {
          close(fds[1]);
          close(fds[0]);
          std::fputs(text.c_str(), stdout);
          continue;
        }
        (void)!write(fds[1], text.data(), text.size());
        close(fds[1]);
        _exit(0);
      }
      close(fds[1]);
      std::string text;
      char buf[512];
      for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
      close(fds[0]);
      int status = 0;
      waitpid(pid, &status, 0);
      const std::string name = baseline ? "BiTRRT_plainFCL" : planners[k];
      if (WIFSIGNALED(status)) {
        std::printf("%-7s %-22s crashed: signal %d (%s) inside the planner's solve; not in the table\n",
                    scene_name.c_str(), name.c_str(), WTERMSIG(status), strsignal(WTERMSIG(status)));
      } else {
        std::fputs(text.c_str(), stdout);
      }
      std::fflush(stdout);
    }
    plot_scene(out, scene_name, planners);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  // CGRASP_BENCH_SEED fixes OMPL's seed (same sequence of random states in every build).
  if (const char* seed = std::getenv("CGRASP_BENCH_SEED")) ompl::RNG::setSeed(std::strtoul(seed, nullptr, 10));
  const int runs = argc > 1 ? std::atoi(argv[1]) : 30;
  const std::string mode = argc > 2 ? argv[2] : "bitrrt";
  const std::filesystem::path out = argc > 3 ? argv[3] : "/tmp/cgrasp_plan_bench";
  const double time_limit_s = argc > 4 ? std::atof(argv[4]) : 3.0;
  const std::vector<std::string> scenes = split(argc > 5 ? argv[5] : "narrow,long");
  const std::string robots = CGRASP_MOTION_ROBOTS_DIR;
  auto robot = RobotModel::from_yaml(robots + "/ur5.yaml");
  auto model = CollisionModel::from_yaml(robots + "/ur5.yaml");
  if (!robot.ok() || !model.ok()) {
    std::printf("error: %s %s\n", robot.status().to_string().c_str(), model.status().to_string().c_str());
    return 1;
  }
  std::printf(
      "UR5 (motion/robots/ur5.yaml), octree 1 cm, %d runs, %.1f s cap, motion resolution 0.01 rad "
      "(2.1 cm of arm motion per step); load average at start: %s\n",
      runs, time_limit_s, load_average().c_str());
  int rc = 0;
  if (mode == "bitrrt") {
    rc = run_bitrrt(*robot, *model, runs, time_limit_s, scenes, split(argc > 6 ? argv[6] : ""));
  } else {
    std::vector<std::string> planners;
    if (mode == "all") {
      for (const auto n : geometric_planner_names()) planners.emplace_back(n);
    } else {
      planners = split(mode);
    }
    rc = run_comparison_isolated(*robot, *model, runs, time_limit_s, planners, scenes, out);
  }
  std::printf("load average at end: %s\n", load_average().c_str());
  return rc;
}
