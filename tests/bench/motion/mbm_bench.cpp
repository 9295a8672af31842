// MotionBenchMaker UR5 families (table_pick, bookshelf_small): valid problems under our
// geometry, solved %, median and p95 of planning and of plan + simplify time (wall), the whole
// plan() call in wall and CPU time (every thread), exact checks and path length, for BiTRRT and
// RRTConnect, each with the joint-step baseline (every 0.01 rad checked, search always), the
// default and the default with two searches racing on the two cores (race2). Default: sweep
// steps and the straight segment first; against the octree, certified free stretches on the
// scene's clearance grid ("stretch"); against the objects, every step checked by the batch
// check, eight states per packet ("batch", `cgrasp plan mbm`'s default), beside the free
// stretches on the same objects. The scene build (octree, clearance grid, checkers) is not
// planning time; its median is printed. Scenes: octree (the primitives voxelised), objects (the
// primitives as exact collision objects) and plain FCL (the same objects, every check by
// fcl::collide). Invalid problems (start or goal colliding under our geometry) are counted
// apart, split into those free against the exact primitives (the voxels' growth) and those the
// robot model itself refuses, which are named with their reason. RRTConnect runs with
// MbmRunConfig::rrtconnect_range_rad. CGRASP_BENCH_RETRY_S=T plans every unsolved problem of the
// default variants again with T seconds. Targets (objects): every valid problem solved, plan +
// simplify median <= 1 ms and p95 <= 10 ms on the 2-core machine. Reference (VAMP, RRT-Connect,
// SIMD spheres): 39 us / 111.5 us median on a Ryzen 9 7950X.
// Usage: bench_motion_mbm [voxel_m=0.01] [time_limit_s=2] [simplify_limit_s=0.2] [repeats=1]
// repeats > 1 plans every problem that many times (fresh random seeds): a family's median over
// 59 or 38 single runs moves by up to 30% between runs of the bench; the counts then cover
// every plan (valid = problems x repeats).
#include <ompl/util/Console.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cgrasp/motion/mbm_benchmark.hpp"
#include "load_average.hpp"
#include "test_data.hpp"

using cgrasp::test::load_average;

using namespace cgrasp;
using namespace cgrasp::motion;

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const double voxel_m = argc > 1 ? std::atof(argv[1]) : 0.01;
  const double time_limit_s = argc > 2 ? std::atof(argv[2]) : 2.0;
  const double simplify_limit_s = argc > 3 ? std::atof(argv[3]) : 0.2;
  const int repeats = argc > 4 ? std::max(1, std::atoi(argv[4])) : 1;
  const auto urdf = test::data_file("mbm_ur5/ur5_robotiq85.urdf");
  if (!urdf) {
    std::printf("SKIP: mbm_ur5/ur5_robotiq85.urdf not found under %s (set CGRASP_DATA_DIR)\n",
                test::data_dir().c_str());
    return 0;
  }
  auto robot = RobotModel::from_urdf(*urdf, "base_link", "tool0");
  auto model = CollisionModel::from_yaml(std::string(CGRASP_MOTION_ROBOTS_DIR) + "/ur5.yaml");
  if (!robot.ok() || !model.ok()) {
    std::printf("error: %s %s\n", robot.status().to_string().c_str(), model.status().to_string().c_str());
    return 1;
  }
  std::printf(
      "MotionBenchMaker UR5, voxel %.3f m, time limit %.1f s per problem, simplification on (cap %.3f s), "
      "%d run(s) per problem; load average at start: %s\n",
      voxel_m, time_limit_s, simplify_limit_s, repeats, load_average().c_str());
  std::printf(
      "joint: checks every 0.01 rad in joint space, search always (the baseline); stretch: steps scaled by\n"
      "the arm's motion (same bound on point motion), certified free stretches, straight segment first\n"
      "(direct = solved by it); batch: the same steps, every one checked by the batch check (objects only);\n"
      "race2: the default with two searches racing on two threads, the first path wins. Times over solved\n"
      "problems; plan/total = search / search + simplify (wall), call = the whole plan() call (wall, and CPU\n"
      "of every thread); checks = median exact checks of a query (both searches'), simpl = median of those\n"
      "the simplification made.\n");
  std::printf("%-20s %-10s %-7s %-9s %5s %6s %6s %5s %15s %15s %9s %15s %7s %6s %6s %7s\n", "family", "planner",
              "checks", "scene", "valid", "solved", "%", "direct", "plan med/p95", "total med/p95", "call wall",
              "call cpu med/p95", "checks", "simpl", "len", "build");
  for (const char* family : {"table_pick_ur5", "bookshelf_small_ur5"}) {
    const auto folder = test::data_file(std::string("mbm_ur5/") + family);
    if (!folder) continue;
    auto problems = load_mbm_family(*folder);
    if (!problems.ok()) {
      std::printf("error: %s\n", problems.status().to_string().c_str());
      return 1;
    }
    struct Variant {
      const char* planner;
      bool faster;             // sweep steps + straight segment first; off = the joint-step baseline
      int searches = 1;        // PlannerConfig::parallel_searches ("race2": two racing searches)
      bool voxel = true;       // the octree of the primitives; false: the primitives as collision objects
      bool plain_fcl = false;  // checks by plain fcl::collide (MbmRunner::run_plain_fcl)
      bool batch = true;       // objects: motions by the batch check at every step; false: free stretches
    };
    const Variant variants[] = {Variant{"BiTRRT", false},
                                Variant{"BiTRRT", true},
                                Variant{"BiTRRT", true, 1, false},
                                Variant{"BiTRRT", true, 1, false, false, false},
                                Variant{"BiTRRT", true, 1, false, true},
                                Variant{"BiTRRT", true, 2, false},
                                Variant{"RRTConnect", true},
                                Variant{"RRTConnect", true, 1, false},
                                Variant{"RRTConnect", true, 2, false}};
    for (const Variant& v : variants) {
      const char* planner = v.planner;
      MbmRunConfig config;
      config.planner.planner = planner;
      config.planner.parallel_searches = v.searches;
      config.plan.time_limit_s = time_limit_s;
      config.plan.simplify_time_limit_s = simplify_limit_s;
      config.plan.try_direct = v.faster;
      config.sweep_steps = v.faster;
      config.free_stretches = v.faster;
      config.batch_segments = v.batch;
      config.scene.voxel_m = voxel_m;
      config.voxel = v.voxel;
      auto runner = MbmRunner::create(*robot, *model, config);
      if (!runner.ok()) {
        std::printf("error: %s\n", runner.status().to_string().c_str());
        return 1;
      }
      std::vector<MbmOutcome> outcomes;
      std::vector<double> build_ms;
      std::size_t direct = 0;
      for (std::size_t k = 0; k < problems->size() * std::size_t(repeats); ++k) {
        const MbmProblem& p = (*problems)[k % problems->size()];
        const bool first_run = k < problems->size();
        auto o = v.plain_fcl ? (*runner)->run_plain_fcl(p) : (*runner)->run(p);
        if (!o.ok()) {
          std::printf("error: %s: %s\n", p.name.c_str(), o.status().to_string().c_str());
          return 1;
        }
        // Invalid for the robot model itself (not only for the voxels): always named, once per family.
        if (!o->valid && first_run &&
            ((o->invalid_exact && &v == &variants[2]) || std::getenv("CGRASP_BENCH_VERBOSE"))) {
          std::printf("  invalid %s: %s\n", o->name.c_str(), o->invalid_reason.c_str());
        }
        if (o->valid && !o->status.ok()) {
          std::printf("  unsolved %s: %s\n", o->name.c_str(), o->status.to_string().c_str());
          // CGRASP_BENCH_RETRY_S=T: is it only hard? The same problem with T seconds (default
          // variants only).
          if (const char* retry = std::getenv("CGRASP_BENCH_RETRY_S"); retry != nullptr && v.faster) {
            MbmRunConfig long_config = config;
            long_config.plan.time_limit_s = std::atof(retry);
            auto long_runner = MbmRunner::create(*robot, *model, long_config);
            if (long_runner.ok()) {
              auto again = (*long_runner)->run(p);
              if (again.ok()) {
                std::printf("    with %s s: %s (%.0f ms)\n", retry,
                            again->status.ok() ? "solved" : again->status.to_string().c_str(),
                            again->call_wall_s * 1e3);
              }
            }
          }
        }
        direct += o->valid && o->status.ok() && o->direct ? 1 : 0;
        build_ms.push_back(o->scene_build_s * 1e3);
        outcomes.push_back(std::move(*o));
      }
      const MbmSummary s = summarize(outcomes);
      if (&v == &variants[0]) {
        std::size_t exact = 0;
        for (const MbmOutcome& o : outcomes) exact += !o.valid && o.invalid_exact ? 1 : 0;
        const std::size_t r = std::size_t(repeats);  // validity does not depend on the run
        std::printf(
            "  %s: %zu of %zu invalid (start or goal collides, not counted): %zu only through the voxels' growth\n"
            "  (free against the exact primitives), %zu against the exact primitives too (named above)\n",
            family, (s.problems - s.valid) / r, s.problems / r, (s.problems - s.valid - exact) / r, exact / r);
      }
      if (&v == &variants[2]) {
        std::printf(
            "  %s, objects: %zu of %zu invalid (start or goal collides with the primitives or itself, named above)\n",
            family, (s.problems - s.valid) / std::size_t(repeats), s.problems / std::size_t(repeats));
      }
      std::printf(
          "%-20s %-10s %-7s %-9s %5zu %6zu %5.1f%% %5zu %7.2f/%7.1f %7.2f/%7.1f %8.2fms %7.2f/%7.1f %7.0f %6.0f %6.2f "
          "%5.0fms\n",
          family, planner,
          v.searches > 1        ? "race2"
          : !v.faster           ? "joint"
          : v.batch && !v.voxel ? "batch"
                                : "stretch",
          v.voxel       ? "octree"
          : v.plain_fcl ? "plain FCL"
                        : "objects",
          s.valid, s.solved, s.valid ? 100.0 * s.solved / s.valid : 0.0, direct, s.plan_median_ms, s.plan_p95_ms,
          s.total_median_ms, s.total_p95_ms, s.call_wall_median_ms, s.call_cpu_median_ms, s.call_cpu_p95_ms,
          s.checks_median, s.simplify_checks_median, s.length_median_rad, percentile(build_ms, 0.5));
      std::fflush(stdout);
    }
  }
  std::printf("reference VAMP (RRT-Connect, Ryzen 9 7950X): median plan 0.039 ms, plan+simplify 0.1115 ms\n");
  std::printf("load average at end: %s\n", load_average().c_str());
  return 0;
}
