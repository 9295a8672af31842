// Where BiTRRT's time goes on the paper's two scenes (planner_benchmark.hpp), through
// Planner::plan (straight segment first, search, simplification): per configuration, runs
// solved, median wall and thread-CPU time of the search and of the simplification, median
// exact and margin checks per query. Configurations: joint-space steps (the baseline), steps
// scaled by the arm's motion (sweep radii), margin checks with two caps, BiTRRT's range set by
// its OMPL name (read back by Planner), a shorter simplification cap, certified free stretches.
// Usage: bench_motion_plan_tuning [runs=30] [time_limit_s=3]
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cgrasp/lib/cpu_time.hpp"
#include "cgrasp/motion/margin_validity.hpp"
#include "cgrasp/motion/mbm_benchmark.hpp"
#include "cgrasp/motion/planner_benchmark.hpp"

using namespace cgrasp;
using namespace cgrasp::motion;

namespace {

struct Variant {
  std::string name;
  bool sweep_steps;     // steps scaled by the arm's motion (else 0.01 rad in joint space)
  double max_margin_m;  // < 0: no margin checks
  double range_rad;     // 0: OMPL's automatic (0.2 x the space's extent)
  double simplify_s;
  bool stretches = false;  // certified free stretches (CollisionChecker::free_stretch)
  int passes = 64;         // simplification passes at most
};

}  // namespace

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(2026);
  const int runs = argc > 1 ? std::atoi(argv[1]) : 30;
  const double time_limit_s = argc > 2 ? std::atof(argv[2]) : 3.0;
  const std::string robots = CGRASP_MOTION_ROBOTS_DIR;
  auto robot = RobotModel::from_yaml(robots + "/ur5.yaml");
  auto model = CollisionModel::from_yaml(robots + "/ur5.yaml");
  if (!robot.ok() || !model.ok()) return 1;
  const std::vector<Variant> variants = {
      {"joint steps", false, -1.0, 0.0, 0.2},
      {"sweep steps", true, -1.0, 0.0, 0.2},
      {"sweep + margin 5cm", true, 0.05, 0.0, 0.2},
      {"sweep + stretches", true, -1.0, 0.0, 0.2, true},
      {"sweep + stretches, range 1", true, -1.0, 1.0, 0.2, true},
      {"sweep + stretches, range 2", true, -1.0, 2.0, 0.2, true},
      {"sweep + stretches, range 3.5", true, -1.0, 3.5, 0.2, true},
      {"sweep + stretches, range 10", true, -1.0, 10.0, 0.2, true},
      {"sweep + stretches, simp 20ms", true, -1.0, 0.0, 0.02, true},
      {"sweep + stretches, 1 pass", true, -1.0, 0.0, 0.2, true, 1},
      {"sweep + stretches, 2 passes", true, -1.0, 0.0, 0.2, true, 2},
      {"sweep + stretches, 4 passes", true, -1.0, 0.0, 0.2, true, 4},
  };

  std::printf("UR5, octree 1 cm, %d runs per row, %.1f s cap; times: median wall / median thread CPU (ms)\n", runs,
              time_limit_s);
  std::printf("%-7s %-29s %6s %17s %17s %10s %10s %8s\n", "scene", "variant", "solved", "search wall/cpu",
              "simplify wall/cpu", "checks", "margin_chk", "len");
  for (const char* name : {"narrow", "long"}) {
    auto scene = make_comparison_scene(name, *robot, *model, 0.01);
    if (!scene.ok()) return 1;
    const CollisionChecker& checker = scene->scene->checker();
    const JointVector r = checker.sweep_radius_m();
    std::printf("%s: sweep radii %.3f %.3f %.3f %.3f %.3f %.3f m, |r| x 0.01 rad = %.2f cm per step\n", name, r[0],
                r[1], r[2], r[3], r[4], r[5], r.norm());
    for (const Variant& v : variants) {
      PlannerConfig pc;
      if (v.sweep_steps) pc.sweep_radius_m = checker.sweep_radius_m();
      if (v.max_margin_m >= 0.0) pc.margin = margin_validity(checker, v.max_margin_m);
      if (v.range_rad > 0.0) pc.bitrrt.range = v.range_rad;
      if (v.stretches) {
        pc.free_stretch = [&checker](const JointVector& q, const JointVector& d, double cap, double floor) {
          return checker.free_stretch(q, d, cap, floor);
        };
      }
      auto planner = Planner::create(
          robot->limits(), [&](const JointVector& q) { return checker.is_valid(q); }, pc);
      if (!planner.ok()) {
        std::printf("error: %s\n", planner.status().to_string().c_str());
        return 1;
      }
      std::vector<double> wall, cpu, swall, scpu, checks, margins, len;
      int solved = 0;
      for (int run = 0; run < runs; ++run) {
        const double c0 = 1e-3 * cgrasp::lib::thread_cpu_ms();
        auto res = (*planner)->plan(
            scene->start, scene->goal,
            {.time_limit_s = time_limit_s, .simplify_time_limit_s = v.simplify_s, .simplify_passes = v.passes});
        const double c1 = 1e-3 * cgrasp::lib::thread_cpu_ms();
        if (!res.ok()) continue;
        ++solved;
        wall.push_back(res->plan_time_s * 1e3);
        swall.push_back(res->simplify_time_s * 1e3);
        // CPU split in the same proportion as wall (one thread does both).
        const double total_wall = res->plan_time_s + res->simplify_time_s;
        const double f = total_wall > 0 ? res->plan_time_s / total_wall : 1.0;
        cpu.push_back((c1 - c0) * 1e3 * f);
        scpu.push_back((c1 - c0) * 1e3 * (1 - f));
        checks.push_back(double(res->validity_checks));
        margins.push_back(double(res->margin_checks));
        len.push_back(res->length_rad);
      }
      if (v.range_rad == 0.0 && v.stretches && std::getenv("CGRASP_BENCH_VERBOSE")) {
        for (const auto& [key, value] : (*planner)->planner_params())
          std::printf("  %s = %s\n", key.c_str(), value.c_str());
      }
      std::printf("%-7s %-29s %5.0f%% %8.2f/%7.2f %8.2f/%7.2f %10.0f %10.0f %8.2f\n", name, v.name.c_str(),
                  100.0 * solved / runs, percentile(wall, 0.5), percentile(cpu, 0.5), percentile(swall, 0.5),
                  percentile(scpu, 0.5), percentile(checks, 0.5), percentile(margins, 0.5), percentile(len, 0.5));
      std::fflush(stdout);
    }
  }
  return 0;
}
