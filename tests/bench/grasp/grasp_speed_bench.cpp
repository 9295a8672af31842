// Speed of the C-shape grasp search, per stage: median and p99 over repeated plan() calls on
// every real cloud in the shared data folder and on simulated Xtion frames of every object kind,
// full frames and cropped to a workspace box around the object (<= 30k points), beside the
// same preprocessing done with PCL in the same run (pcl_baseline.hpp), plus the anytime budget
// overrun. Per cloud it prints the input size, the points after each step, each stage's CPU
// time (the planner thread's own clock: what the code costs while it holds a core) and wall
// time, and the totals in both. Prints tables; see docs/grasp.md for the figures.
//
//   bench_grasp_speed [runs=30] [pcl_runs=10]
//   env: CGRASP_BENCH_ONLY=name-part, CGRASP_BENCH_MAX_RANKED=n, CGRASP_BENCH_BUDGETS=0.5,2,5 (ms),
//        CGRASP_BENCH_OVERRUN_ONLY=1 (only the overrun table), CGRASP_BENCH_NO_OVERRUN=1 (none),
//        CGRASP_BENCH_POSES=1 (each cloud's grasp, to diff two builds)
#include <pthread.h>
#include <sched.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/hal/camera/pcd_file.hpp"
#include "cgrasp/lib/cpu_time.hpp"
#include "cgrasp/lib/stage_stats.hpp"
#include "pcl_baseline.hpp"
#include "sim_frame.hpp"
#include "test_data.hpp"

namespace {

using namespace cgrasp;

struct Case {
  std::string name;
  std::vector<Eigen::Vector3f> points;
  int width = 0, height = 1;
  lib::Vector3 camera = lib::Vector3::Zero();
  std::string camera_note;
  double max_range_m = 5.0;  // workspace crop: range from the camera
  bool boxed = false;        // workspace box around the object (F), else the whole frame
  lib::Vector3 box_min_F = lib::Vector3::Constant(-5.0), box_max_F = lib::Vector3::Constant(5.0);
};

// A workspace box this much larger than the object on every side; its table patch is then
// narrower than the default 0.25 m table rule, so boxed cases use this plane extent and remove
// one plane (a box around one object on a table holds one table).
constexpr double kBoxPad_m = 0.08;
constexpr double kBoxPlaneMinExtent_m = 0.12;

grasp::GraspConfig config_for(const Case& c) {
  grasp::GraspConfig config;
  config.max_range_m = c.max_range_m;
  config.max_input_points = std::max(config.max_input_points, c.points.size());
  // CGRASP_BENCH_MAX_RANKED=1: the paper's search alone (no ranked alternatives), to price them.
  if (const char* v = std::getenv("CGRASP_BENCH_MAX_RANKED"); v != nullptr) config.max_ranked_grasps = std::atoi(v);
  if (c.boxed) {
    config.workspace_min_F = c.box_min_F;
    config.workspace_max_F = c.box_max_F;
    config.plane_min_extent_m = kBoxPlaneMinExtent_m;
    config.max_planes = 1;
  }
  return config;
}

// CPU time of this thread: what plan() costs when the scheduler lets it run (the machine is
// shared, so wall time includes time spent preempted).
using lib::thread_cpu_ms;

struct PclRow {
  std::string name;
  double ours_ms, pcl_ms, ours_cpu_ms, pcl_cpu_ms;
  std::size_t voxels, object;
  int planes;
  bench::PclTimes pcl;
};
std::vector<PclRow> pcl_rows;
std::vector<std::string> wall_rows;  // per-stage wall times, printed after the CPU table

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return lib::quantile_of_sorted(v.data(), v.size(), q);
}

void run_case(const Case& c, int runs, int pcl_runs) {
  const grasp::GraspConfig config = config_for(c);
  auto planner = grasp::GraspPlanner::create(config);
  if (!planner.ok()) {
    std::printf("%-40s create failed: %s\n", c.name.c_str(), planner.status().to_string().c_str());
    return;
  }
  grasp::GraspInput in;
  in.points_F = c.points;
  in.width = c.width;
  in.height = c.height;
  in.p_camera_F = c.camera;
  constexpr int kStageCount = 7;
  std::array<std::vector<double>, kStageCount> stage_cpu, stage_wall;
  std::vector<double> total, cpu, pre;
  std::string outcome;
  for (int i = 0; i < runs + 2; ++i) {
    auto r = (*planner)->plan(in, lib::Deadline::after(std::chrono::seconds(2)));
    const grasp::GraspResult& s = (*planner)->last();
    if (i < 2) {  // warm-up: first touches of the buffers
      outcome = r.ok() ? "grasp" : std::string(lib::to_string(r.status().code()));
      continue;
    }
    const grasp::StageTimes& w = s.times;
    const grasp::StageTimes& u = s.cpu_times;
    const std::array<double, kStageCount> wall_ms = {w.crop_ms,   w.voxel_ms,   w.planes_ms, w.cluster_ms,
                                                     w.unseen_ms, w.normals_ms, w.search_ms};
    const std::array<double, kStageCount> cpu_ms = {u.crop_ms,   u.voxel_ms,   u.planes_ms, u.cluster_ms,
                                                    u.unseen_ms, u.normals_ms, u.search_ms};
    for (int k = 0; k < kStageCount; ++k) stage_wall[k].push_back(wall_ms[k]), stage_cpu[k].push_back(cpu_ms[k]);
    total.push_back(w.total_ms);
    cpu.push_back(u.total_ms);
    pre.push_back(w.crop_ms + w.voxel_ms + w.planes_ms + w.cluster_ms + w.normals_ms);
  }
  // The same preprocessing with PCL, interleaved in the same run (same load).
  std::vector<double> pcl_total, pcl_cpu;
  bench::PclTimes pt;
  for (int i = 0; i < pcl_runs; ++i) {
    const double cpu0 = thread_cpu_ms();
    pt = bench::pcl_preprocess(c.points, c.camera.cast<float>(), config, (*planner)->last().points.planes);
    pcl_cpu.push_back(thread_cpu_ms() - cpu0);
    pcl_total.push_back(pt.total_ms);
  }
  const grasp::GraspResult& s = (*planner)->last();
  if (std::getenv("CGRASP_BENCH_POSES") != nullptr && outcome == "grasp") {
    const lib::Vector3 p = s.grasp.X_FG.translation();
    const Eigen::Quaterniond q(s.grasp.X_FG.linear());
    std::printf("pose %s grasp %.6f %.6f %.6f %.5f %.5f %.5f %.5f sigma %.5f ranked %zu\n", c.name.c_str(), p.x(),
                p.y(), p.z(), q.x(), q.y(), q.z(), q.w(), s.grasp.score_sigma, s.ranked.size());
  }
  std::printf("%-34s %6zu %6zu %6zu %6zu %5zu %4zu %-9s", c.name.c_str(), s.points.input, s.points.finite,
              s.points.cropped, s.points.voxels, s.points.object, s.points.candidates, outcome.c_str());
  for (const auto& v : stage_cpu) std::printf(" %5.2f/%5.2f", quantile(v, 0.5), quantile(v, 0.99));
  std::printf(" | %6.2f %6.2f | %6.2f %6.2f %6.2f\n", quantile(cpu, 0.5), quantile(cpu, 0.99), quantile(total, 0.5),
              quantile(total, 0.99), *std::min_element(total.begin(), total.end()));
  char line[512];
  int at = std::snprintf(line, sizeof line, "%-34s", c.name.c_str());
  for (const auto& v : stage_wall) {
    at += std::snprintf(line + at, sizeof line - static_cast<std::size_t>(at), " %6.2f/%6.2f", quantile(v, 0.5),
                        quantile(v, 0.99));
  }
  std::snprintf(line + at, sizeof line - static_cast<std::size_t>(at), " | %5zu %5zu %5zu %6zu", s.search.normals_tried,
                s.search.rotations, s.search.valid, s.points.unseen);
  wall_rows.emplace_back(line);
  if (pcl_runs > 0) {
    pcl_rows.push_back({c.name, quantile(pre, 0.5), quantile(pcl_total, 0.5), quantile(cpu, 0.5),
                        quantile(pcl_cpu, 0.5), s.points.voxels, s.points.object, s.points.planes, pt});
  }
}

void print_pcl_rows() {
  std::printf(
      "\nPreprocessing (crop, voxel, planes, cluster, normals) against PCL in the same run: medians in ms;\n"
      "ours = the same five stages of plan() (wall), PCL = NaN/range filter + VoxelGrid + SACSegmentation x planes\n"
      "+ EuclideanClusterExtraction + NormalEstimation (wall); cpu: our whole plan() (search included) vs PCL's five "
      "stages\n");
  std::printf("%-34s %9s %9s %7s | %9s %9s %7s | %15s %15s\n", "cloud", "ours", "PCL", "ratio", "cpu ours", "cpu PCL",
              "ratio", "ours vox/obj/pl", "PCL vox/obj/pl");
  for (const PclRow& r : pcl_rows) {
    std::printf("%-34s %9.2f %9.2f %6.1fx | %9.2f %9.2f %6.1fx | %6zu/%5zu/%d %6zu/%5zu/%d\n", r.name.c_str(),
                r.ours_ms, r.pcl_ms, r.pcl_ms / std::max(r.ours_ms, 1e-6), r.ours_cpu_ms, r.pcl_cpu_ms,
                r.pcl_cpu_ms / std::max(r.ours_cpu_ms, 1e-6), r.voxels, r.object, r.planes, r.pcl.voxels, r.pcl.object,
                r.pcl.planes);
  }
}

// CPU time a thread spent past a deadline, measured by a watcher thread that sleeps until the
// deadline and reads the planner thread's CPU clock then. The watcher asks for SCHED_FIFO (it
// then preempts whatever runs, the planner included, and wakes within tens of microseconds;
// the planner itself stays under normal scheduling). It wakes `late` ms after the deadline, so
// the CPU past the deadline lies in [cpu_end - cpu_watch, cpu_end - cpu_watch + late] (and never
// above the wall overrun); a watcher that woke after plan() returned gives [0, wall overrun].
class CpuWatch {
 public:
  struct Past {
    double lo_ms = 0.0, hi_ms = 0.0, late_ms = 0.0;
  };
  CpuWatch(lib::Deadline deadline, clockid_t target)
      : deadline_(deadline), target_(target), thread_([this] { run(); }) {}
  // Call right after plan() returned, on the planner thread; joins the watcher.
  Past past_deadline(double wall_overrun_ms) {
    const double cpu_end = thread_cpu_ms();
    const lib::TimePoint t_end = lib::SteadyClock::now();
    thread_.join();
    if (wall_overrun_ms <= 0.0) return {};
    const double late_ms = lib::to_ms(t_watch_ - deadline_.time_point());
    if (t_watch_ > t_end) return {0.0, wall_overrun_ms, late_ms};
    const double lo = std::max(0.0, cpu_end - cpu_watch_ms_);
    return {std::min(lo, wall_overrun_ms), std::min(lo + late_ms, wall_overrun_ms), late_ms};
  }
  static bool realtime() noexcept { return realtime_; }

 private:
  void run() {
    sched_param param{};
    param.sched_priority = 10;
    realtime_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
    const auto ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(deadline_.time_point().time_since_epoch()).count();
    timespec at{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) != 0) {
    }
    timespec t{};
    clock_gettime(target_, &t);
    t_watch_ = lib::SteadyClock::now();
    cpu_watch_ms_ = 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
  }
  static inline bool realtime_ = false;
  lib::Deadline deadline_;
  clockid_t target_;
  lib::TimePoint t_watch_{};
  double cpu_watch_ms_ = 0.0;
  std::thread thread_;
};

constexpr const char* kStages[] = {"crop", "voxel", "planes", "cluster", "unseen", "normals", "search", "after"};
// Over every cloud and budget: the CPU past the deadline (lower bound) by the stage the deadline
// fell in. A stage that polls the deadline too rarely shows here as a large p99 or max.
std::array<std::vector<double>, 8> cpu_past_by_stage;

// Overrun of the anytime search past a budget: plan() with budgets well below the search's
// natural time. wall = time past the deadline when plan() returns; cpu = this thread's CPU time
// past the deadline (the code's share, CpuWatch: median, p99 and max of the lower bound, p99 of
// the upper bound, p99 of the watcher's lateness that separates them); wall - cpu is time the
// scheduler kept the thread off a core. "late" names the stage the deadline passed in most
// often, with the median of that stage's wall time past the deadline (from GraspResult::times;
// "after" = past the last stage's timer).
void budget_overrun(const Case& c, int runs, const std::vector<double>& budgets_ms) {
  const grasp::GraspConfig config = config_for(c);
  auto planner = grasp::GraspPlanner::create(config);
  if (!planner.ok()) return;
  grasp::GraspInput in;
  in.points_F = c.points;
  in.width = c.width;
  in.height = c.height;
  in.p_camera_F = c.camera;
  clockid_t self_clock{};
  if (pthread_getcpuclockid(pthread_self(), &self_clock) != 0) return;
  for (double budget_ms : budgets_ms) {
    std::vector<double> overrun, cpu_overrun, cpu_overrun_hi, watch_late;
    std::array<std::vector<double>, 8> late{};  // per stage: its time past the deadline
    int timeouts = 0, best_so_far = 0;
    for (int i = 0; i < runs; ++i) {
      const auto deadline = lib::Deadline::after(
          std::chrono::duration_cast<lib::Nanoseconds>(std::chrono::duration<double, std::milli>(budget_ms)));
      CpuWatch watch(deadline, self_clock);
      const lib::TimePoint t_call = lib::SteadyClock::now();
      auto r = (*planner)->plan(in, deadline);
      const double wall = std::max(0.0, lib::to_ms(lib::SteadyClock::now() - deadline.time_point()));
      const CpuWatch::Past past = watch.past_deadline(wall);
      overrun.push_back(wall);
      cpu_overrun.push_back(past.lo_ms);
      cpu_overrun_hi.push_back(past.hi_ms);
      if (!r.ok() && r.status().code() == lib::ErrorCode::kTimeout) ++timeouts;
      if (r.ok() && r->budget_expired) ++best_so_far;
      if (wall <= 0.0) continue;
      watch_late.push_back(past.late_ms);
      const grasp::StageTimes& t = (*planner)->last().times;
      const double budget_in_plan_ms = lib::to_ms(deadline.time_point() - t_call);  // the watcher's start came first
      const double stage_ms[] = {t.crop_ms,   t.voxel_ms,   t.planes_ms, t.cluster_ms,
                                 t.unseen_ms, t.normals_ms, t.search_ms};
      double end = 0.0;
      std::size_t k = 0;
      for (; k < 7; ++k) {
        end += stage_ms[k];
        if (end > budget_in_plan_ms) break;
      }
      if (k == 7) end = t.total_ms;
      late[k].push_back(end - budget_in_plan_ms);
      cpu_past_by_stage[k].push_back(past.lo_ms);
    }
    std::size_t worst = 0;
    for (std::size_t k = 1; k < late.size(); ++k) {
      if (late[k].size() > late[worst].size()) worst = k;
    }
    std::printf("%-34s %6.1f | %7.3f %7.3f %7.3f | %7.3f %7.3f %7.3f %7.3f %7.3f | %-8s %3zu %7.3f | %3d %3d %3d\n",
                c.name.c_str(), budget_ms, quantile(overrun, 0.5), quantile(overrun, 0.99),
                *std::max_element(overrun.begin(), overrun.end()), quantile(cpu_overrun, 0.5),
                quantile(cpu_overrun, 0.99), *std::max_element(cpu_overrun.begin(), cpu_overrun.end()),
                quantile(cpu_overrun_hi, 0.99), quantile(watch_late, 0.99), late[worst].empty() ? "-" : kStages[worst],
                late[worst].size(), quantile(late[worst], 0.5), timeouts, best_so_far, runs);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 30;
  const int pcl_runs = argc > 2 ? std::max(0, std::atoi(argv[2])) : 10;
  std::vector<Case> cases;
  // Real clouds. Sensor origins: the PCD VIEWPOINT where the cloud is in the camera frame;
  // rosi__table is in the work-cell frame and gpd__krylon has none (MANIFEST.md), so an
  // origin is assumed for them (printed).
  struct Real {
    const char* file;
    bool assume;
    lib::Vector3 camera;
    const char* note;
  };
  const Real reals[] = {
      {"pcl__table_scene_mug_stereo_textured.pcd", false, {}, "VIEWPOINT"},
      {"pcl__milk_cartoon_all_small_clorox.pcd", false, {}, "VIEWPOINT"},
      {"pcl__milk_color.pcd", false, {}, "VIEWPOINT"},
      {"gpd__table_mug.pcd", false, {}, "VIEWPOINT"},
      {"gpd__krylon.pcd", true, {0.0, 0.0, -0.5}, "assumed (0, 0, -0.5): 0.5 m below the can's -z end"},
      {"rosi__table.pcd", true, {0.0, 0.0, 0.0}, "assumed: see below"},
  };
  for (const Real& r : reals) {
    const auto path = test::data_file(std::string("clouds/") + r.file);
    if (!path) {
      std::printf("skip %s: not found under %s (set CGRASP_DATA_DIR)\n", r.file, test::data_dir().c_str());
      continue;
    }
    auto cloud = hal::load_pcd(*path);
    if (!cloud.ok()) {
      std::printf("skip %s: %s\n", r.file, cloud.status().to_string().c_str());
      continue;
    }
    Case c{r.file,
           cloud->points,
           cloud->organized() ? cloud->width : 0,
           cloud->organized() ? cloud->height : 1,
           r.assume ? r.camera : lib::Vector3(cloud->viewpoint.translation()),
           r.note};
    if (std::string(r.file) == "rosi__table.pcd") {
      // Work-cell frame, z up: place the sensor 1 m above the cloud's centre, looking down.
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
      for (const auto& p : c.points) {
        if (p.allFinite()) lo = lo.cwiseMin(p.cast<double>()), hi = hi.cwiseMax(p.cast<double>());
      }
      c.camera = 0.5 * (lo + hi) + lib::Vector3(0, 0, 1.0);
      std::printf(
          "rosi__table.pcd bounds [%.2f %.2f %.2f]..[%.2f %.2f %.2f]; assumed sensor %.2f %.2f %.2f (1 m above the "
          "centre)\n",
          lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z(), c.camera.x(), c.camera.y(), c.camera.z());
    }
    cases.push_back(std::move(c));
  }
  const std::size_t real_count = cases.size();
  // Simulated Xtion frames, one per object kind, camera 0.8 m away at 45 degrees.
  for (hal::sim::ObjectKind kind : hal::sim::kAllObjectKinds) {
    auto scene = hal::sim::make_scene(kind, 11);
    if (!scene.ok()) continue;
    auto frame = bench::render(*scene, hal::default_camera_pose(*scene), 11);
    if (!frame) continue;
    cases.push_back(
        {"sim " + std::string(hal::sim::to_string(kind)), frame->points_C, 640, 480, lib::Vector3::Zero(), "origin"});
    // The same frame cropped to a workspace box: the object's true bounds in the camera frame,
    // grown by kBoxPad_m (the cell's workspace around the part, as a pick cell would set it).
    Case boxed{"sim " + std::string(hal::sim::to_string(kind)) + " boxed",
               frame->points_C,
               640,
               480,
               lib::Vector3::Zero(),
               "origin"};
    boxed.boxed = true;
    const Eigen::Isometry3d X_CW = frame->X_WC.inverse();
    const hal::sim::Aabb& b = scene->object_bounds_W();
    boxed.box_min_F = lib::Vector3::Constant(1e9);
    boxed.box_max_F = -boxed.box_min_F;
    for (int corner = 0; corner < 8; ++corner) {
      const lib::Vector3 p_C = X_CW * b.corner(static_cast<hal::sim::Aabb::CornerType>(corner));
      boxed.box_min_F = boxed.box_min_F.cwiseMin(p_C);
      boxed.box_max_F = boxed.box_max_F.cwiseMax(p_C);
    }
    boxed.box_min_F.array() -= kBoxPad_m;
    boxed.box_max_F.array() += kBoxPad_m;
    cases.push_back(std::move(boxed));
  }
  // The real table-top frames cropped the same way around the object the full frame found
  // (its cluster's bounds, grown by kBoxPad_m).
  for (std::size_t i = 0; i < real_count; ++i) {
    const Case& c = cases[i];
    if (c.points.size() <= 30000) continue;  // already object-sized
    auto planner = grasp::GraspPlanner::create(config_for(c));
    if (!planner.ok()) continue;
    grasp::GraspInput in;
    in.points_F = c.points;
    in.width = c.width;
    in.height = c.height;
    in.p_camera_F = c.camera;
    (void)(*planner)->plan(in, lib::Deadline::after(std::chrono::seconds(2)));
    const auto object = (*planner)->last().object_F;
    if (object.empty()) continue;
    Case boxed = c;
    boxed.name += " boxed";
    boxed.boxed = true;
    Eigen::Vector3f lo = object[0], hi = object[0];
    for (const auto& p : object) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    boxed.box_min_F = lo.cast<double>().array() - kBoxPad_m;
    boxed.box_max_F = hi.cast<double>().array() + kBoxPad_m;
    cases.push_back(std::move(boxed));
  }
  std::printf(
      "\nC-shape grasp search, %d runs per cloud after 2 warm-up runs, budget 2 s; times in ms as median/p99.\n"
      "Points: input (incl. NaN), finite, after the crop, voxels, object cluster, candidate normals. Per stage: CPU\n"
      "time of the planner thread; totals: CPU, then wall (plan()'s steady clock; best = fastest run)\n",
      runs);
  std::printf("%-34s %6s %6s %6s %6s %5s %4s %-9s %11s %11s %11s %11s %11s %11s %11s | %6s %6s | %6s %6s %6s\n",
              "cloud", "input", "finite", "crop", "voxels", "obj", "cand", "outcome", "crop", "voxel", "planes",
              "cluster", "unseen", "normals", "search", "cpu", "p99", "wall", "p99", "best");
  // CGRASP_BENCH_ONLY=boxed runs the clouds whose name contains it.
  const char* only = std::getenv("CGRASP_BENCH_ONLY");
  if (only != nullptr) std::erase_if(cases, [&](const Case& c) { return c.name.find(only) == std::string::npos; });
  const bool overrun_only = std::getenv("CGRASP_BENCH_OVERRUN_ONLY") != nullptr;
  if (!overrun_only) {
    for (const Case& c : cases) run_case(c, runs, pcl_runs);
    std::printf(
        "\nThe same runs, per-stage wall time (median/p99, ms; wall - CPU = time the thread waited for a core);\n"
        "search work of the last run: normals tried, C-shape rotations tested, valid ones; unseen points\n");
    std::printf("%-34s %13s %13s %13s %13s %13s %13s %13s | %5s %5s %5s %6s\n", "cloud", "crop", "voxel", "planes",
                "cluster", "unseen", "normals", "search", "tried", "rot", "valid", "unseen");
    for (const std::string& row : wall_rows) std::printf("%s\n", row.c_str());
    if (pcl_runs > 0) print_pcl_rows();
  }
  if (std::getenv("CGRASP_BENCH_NO_OVERRUN") != nullptr) return 0;
  std::printf(
      "\nAnytime budget overrun, %d runs each, ms: wall = time past the deadline when plan() returns,\n"
      "cpu = plan()'s thread CPU time past the deadline (the code's share: median, p99 and max of a lower bound, p99\n"
      "of an upper bound; a watcher thread reads the CPU clock at the deadline, 'w late' = its wake-up delay, which\n"
      "separates the bounds), wall - cpu = time off a core (scheduling); late = the stage the deadline passed in most\n"
      "often (n runs, median of its wall time past the deadline); tmo = typed timeouts, bsf = best-so-far grasps\n",
      runs);
  std::printf("%-34s %6s | %7s %7s %7s | %7s %7s %7s %7s %7s | %-8s %3s %7s | %3s %3s %3s\n", "cloud", "budget", "wall",
              "p99", "max", "cpu", "p99", "max", "p99 hi", "w late", "late", "n", "past", "tmo", "bsf", "of");
  // CGRASP_BENCH_BUDGETS=0.5,2,5 (ms) sets the budget sweep.
  std::vector<double> budgets = {0.5, 2.0, 5.0};
  if (const char* v = std::getenv("CGRASP_BENCH_BUDGETS"); v != nullptr) {
    budgets.clear();
    for (const char* p = v; *p != '\0';) {
      char* end = nullptr;
      const double b = std::strtod(p, &end);
      if (end == p) break;
      if (b > 0.0) budgets.push_back(b);
      p = *end == ',' ? end + 1 : end;
    }
  }
  for (const Case& c : cases) budget_overrun(c, runs, budgets);
  std::printf("\nwatcher thread: %s; planner thread: %s\n",
              CpuWatch::realtime() ? "SCHED_FIFO 10 (wakes on time)"
                                   : "normal scheduling (SCHED_FIFO refused: bounds are looser)",
              sched_getscheduler(0) == SCHED_FIFO ? "SCHED_FIFO (e.g. chrt -f 5)" : "normal scheduling (CFS)");
  std::printf("CPU past the deadline (lower bound, ms) by the stage the deadline fell in, all clouds and budgets:\n");
  std::printf("%-8s %5s %7s %7s %7s\n", "stage", "n", "median", "p99", "max");
  for (std::size_t k = 0; k < cpu_past_by_stage.size(); ++k) {
    const auto& v = cpu_past_by_stage[k];
    if (v.empty()) continue;
    std::printf("%-8s %5zu %7.3f %7.3f %7.3f\n", kStages[k], v.size(), quantile(v, 0.5), quantile(v, 0.99),
                *std::max_element(v.begin(), v.end()));
  }
  std::printf(
      "\nReference figures (not measured here): Lei et al. 2017 report under 2 s per grasp on 2 cores at 2.9 GHz;\n"
      "GPD takes about 0.4-0.8 s per cloud on this machine (issue 3).\n");
  return 0;
}
