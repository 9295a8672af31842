// bench_grasp_real_scenes [runs]: the grasp search on every real capture in the shared data
// (clouds/*.pcd), as `cgrasp grasp` takes them (the PCD VIEWPOINT may be replaced by an
// estimate), judged against the full-resolution points and their labels where the file has
// them (tests/common/grasp_judge.hpp). Per scene: objects found, the verdict, and the median
// and p99 wall time of plan() over the runs, stopping at the first object with a grasp (as a
// pick does), beside the same plan() searching every object (as the tool lists them). A second
// table gives the median CPU time of each stage of the first-object plan() (GraspPlanner's
// cpu_times: what a stage cost while it held a core, so it shows where the time goes also
// while other work shares the machine), its total and its wall total, and the medians over the
// full 640x480 frames of each scene's median (issue 13's speed target).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/hal/camera/pcd_file.hpp"
#include "grasp_judge.hpp"
#include "test_data.hpp"

namespace {

using namespace cgrasp;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 20;
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(test::data_dir() / "clouds", ec)) {
    if (e.path().extension() == ".pcd") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::printf("skip: no clouds/*.pcd under %s (set CGRASP_DATA_DIR)\n", test::data_dir().c_str());
    return 0;
  }
  std::printf("%d runs per scene after 1 warm-up; default config, Lacquey Fetch estimate, budget unlimited\n", runs);
  std::printf("%-42s %7s %5s %4s %-9s %9s %9s %10s %6s  %s\n", "scene", "points", "objs", "obj", "view", "med ms",
              "p99 ms", "every ms", "ratio", "verdict");
  std::size_t held = 0, labelled = 0, labelled_held = 0;
  std::vector<double> medians;
  struct StageRow {
    std::string scene;
    double crop, voxel, planes, cluster, unseen, normals, search, cpu, wall;
    bool full_frame;  // an organized 640x480 capture (issue 13's speed target is on these)
  };
  std::vector<StageRow> stage_rows;
  for (const auto& file : files) {
    auto cloud = hal::load_pcd(file);
    if (!cloud.ok()) {
      std::printf("%-42s load failed: %s\n", file.filename().c_str(), cloud.status().to_string().c_str());
      continue;
    }
    grasp::GraspConfig config;
    config.max_input_points = std::max(config.max_input_points, cloud->points.size());
    auto planner = grasp::GraspPlanner::create(config);
    if (!planner.ok()) return 1;
    grasp::GraspInput in;
    in.points_F = cloud->points;
    in.width = cloud->organized() ? cloud->width : 0;
    in.height = cloud->organized() ? cloud->height : 1;
    in.p_camera_F = cloud->viewpoint.translation();
    in.camera_is_measured = false;
    std::vector<double> first_ms, every_ms, cpu_ms;
    std::vector<double> crop_ms, voxel_ms, planes_ms, cluster_ms, unseen_ms, normals_ms, search_ms;
    bool first_found = false, every_found = false;
    for (int run = 0; run <= runs; ++run) {
      in.search_every_object = false;
      first_found = (*planner)->plan(in, lib::Deadline::never()).ok();
      if (run > 0) {
        const grasp::StageTimes& t = (*planner)->last().cpu_times;
        first_ms.push_back((*planner)->last().times.total_ms);
        cpu_ms.push_back(t.total_ms);
        crop_ms.push_back(t.crop_ms);
        voxel_ms.push_back(t.voxel_ms);
        planes_ms.push_back(t.planes_ms);
        cluster_ms.push_back(t.cluster_ms);
        unseen_ms.push_back(t.unseen_ms);
        normals_ms.push_back(t.normals_ms);
        search_ms.push_back(t.search_ms);
      }
      in.search_every_object = true;
      every_found = (*planner)->plan(in, lib::Deadline::never()).ok();  // the same grasp when found (re-searched)
      if (run > 0) every_ms.push_back((*planner)->last().times.total_ms);
    }
    in.search_every_object = false;
    auto r = (*planner)->plan(in, lib::Deadline::never());
    std::string verdict;
    bool ok = false;
    if (!r.ok()) {
      verdict = "no grasp: " + std::string(r.status().message().substr(0, 90));
    } else {
      const test::GraspVerdict v = test::judge_grasp(r->grasp, config.gripper, cloud->points, cloud->labels);
      ok = v.holds;
      verdict =
          v.holds ? (v.object_id >= 2 ? "holds object " + std::to_string(v.object_id) : "holds") : "fails: " + v.reason;
    }
    if (every_found != r.ok() || first_found != r.ok()) verdict += " (searching every object disagrees)";
    const grasp::GraspResult& last = (*planner)->last();
    const bool has_labels = !cloud->labels.empty();
    held += ok;
    labelled += has_labels;
    labelled_held += has_labels && ok;
    const double med = quantile(first_ms, 0.5), every = quantile(every_ms, 0.5);
    medians.push_back(med);
    stage_rows.push_back({file.filename().string(), quantile(crop_ms, 0.5), quantile(voxel_ms, 0.5),
                          quantile(planes_ms, 0.5), quantile(cluster_ms, 0.5), quantile(unseen_ms, 0.5),
                          quantile(normals_ms, 0.5), quantile(search_ms, 0.5), quantile(cpu_ms, 0.5), med,
                          cloud->organized() && cloud->width == 640 && cloud->height == 480});
    std::printf("%-42s %7zu %5zu %4s %-9s %9.2f %9.2f %10.2f %6.2f  %s%s\n", file.filename().c_str(),
                cloud->points.size(), last.objects.size(), r.ok() ? std::to_string(last.object_index).c_str() : "-",
                last.viewpoint.estimated ? "estimated" : "given", med, quantile(first_ms, 0.99), every,
                med > 0 ? every / med : 0.0, has_labels ? "[labelled] " : "", verdict.c_str());
  }
  std::printf(
      "\nmedian CPU ms per stage of the first-object plan() (unseen: unseen parts and obstacle index), its CPU and "
      "wall total\n");
  std::printf("%-42s %6s %6s %6s %6s %6s %6s %6s %7s %7s\n", "scene", "crop", "voxel", "planes", "clust", "unseen",
              "normal", "search", "cpu", "wall");
  for (const StageRow& s : stage_rows) {
    std::printf("%-42s %6.2f %6.2f %6.2f %6.2f %6.2f %6.2f %6.2f %7.2f %7.2f\n", s.scene.c_str(), s.crop, s.voxel,
                s.planes, s.cluster, s.unseen, s.normals, s.search, s.cpu, s.wall);
  }
  std::vector<double> cpu_medians, full_wall, full_cpu;
  for (const StageRow& s : stage_rows) {
    cpu_medians.push_back(s.cpu);
    if (!s.full_frame) continue;
    full_wall.push_back(s.wall);
    full_cpu.push_back(s.cpu);
  }
  std::printf("full 640x480 frames: %zu; median over them of each scene's median %.2f ms wall (CPU %.2f ms)\n",
              full_wall.size(), quantile(full_wall, 0.5), quantile(full_cpu, 0.5));
  std::printf(
      "held: %zu of %zu captures (%.0f%%), %zu of %zu labelled; median of the scene medians %.2f ms (CPU %.2f ms)\n",
      held, files.size(), 100.0 * static_cast<double>(held) / static_cast<double>(files.size()), labelled_held,
      labelled, quantile(medians, 0.5), quantile(cpu_medians, 0.5));
  return 0;
}
