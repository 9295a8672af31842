// World model benchmark: WorldModel::integrate vs stock OcTree::insertPointCloud on full
// 640x480 frames (the simulated Xtion's mug scene and two organized real captures), at 2 cm
// and 1 cm, with the confusion tables of the maps and memory. Prints tables (docs/world.md).
//
//   bench_world [--runs N] [--stock-runs M] [--resolution M]
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "cgrasp/hal/camera/pcd_file.hpp"
#include "cgrasp/hal/camera/sim_scene.hpp"
#include "cgrasp/hal/camera/simulated_xtion.hpp"
#include "cgrasp/world/integration_bench.hpp"
#include "test_data.hpp"

namespace {

using namespace cgrasp;

int fail(const lib::Status& st, const char* what) {
  std::fprintf(stderr, "bench_world: %s: %s\n", what, st.to_string().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  world::BenchOptions options;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      options.runs = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--stock-runs") && i + 1 < argc) {
      options.stock_runs = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc) {
      options.resolutions_m = {std::atof(argv[++i])};
    } else {
      std::fprintf(stderr, "usage: bench_world [--runs N] [--stock-runs M] [--resolution M]\n");
      return 2;
    }
  }
  std::vector<world::BenchInput> inputs;

  // Simulated Xtion: the default (mug) scene from the pipeline's camera pose; every frame has
  // its own depth noise.
  {
    auto scene = hal::sim::make_named_scene("default");
    if (!scene.ok()) return fail(scene.status(), "scene");
    hal::SimulatedXtionConfig cam_config;
    cam_config.X_WC = hal::default_camera_pose(*scene);
    hal::SimulatedXtion camera(std::move(scene).value(), cam_config);
    if (const lib::Status st = camera.configure(); !st.ok()) return fail(st, "simulated xtion");
    world::BenchInput input;
    input.name = "sim xtion (mug on table)";
    input.config.workspace_min_W = lib::Vector3(-0.3, -0.8, -0.3);
    input.config.workspace_max_W = lib::Vector3(1.2, 0.8, 1.0);
    hal::CameraFrame frame;
    for (int i = 0; i < 30; ++i) {
      if (const lib::Status st = camera.read(frame); !st.ok()) return fail(st, "simulated xtion read");
      input.frames.push_back({frame.points_C, frame.X_WC.value_or(cam_config.X_WC)});
    }
    inputs.push_back(std::move(input));
  }
  // Real organized captures, camera at the origin of their frame.
  for (const char* name : {"pcl__table_scene_mug_stereo_textured.pcd", "pcl__milk_cartoon_all_small_clorox.pcd"}) {
    const auto path = test::data_file(std::string("clouds/") + name);
    if (!path) {
      std::printf("skipping %s: not found under %s (set CGRASP_DATA_DIR)\n", name, test::data_dir().c_str());
      continue;
    }
    auto cloud = hal::load_pcd(*path);
    if (!cloud.ok()) return fail(cloud.status(), name);
    Eigen::AlignedBox3f bounds;
    for (const Eigen::Vector3f& p : cloud->points) {
      if (p.allFinite()) bounds.extend(p);
    }
    std::printf("%s: %dx%d, finite points span [%.2f %.2f %.2f] .. [%.2f %.2f %.2f] m\n", name, cloud->width,
                cloud->height, bounds.min().x(), bounds.min().y(), bounds.min().z(), bounds.max().x(), bounds.max().y(),
                bounds.max().z());
    world::BenchInput input;
    input.name = std::string(name).substr(5, 23);
    input.config.workspace_min_W = lib::Vector3(-1.0, -1.0, 0.0);
    input.config.workspace_max_W = lib::Vector3(1.0, 1.0, 2.0);
    input.frames.push_back({cloud->points, lib::Isometry3::Identity()});
    inputs.push_back(std::move(input));
  }
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::printf(
      "machine load average at start: %.2f %.2f %.2f on %u hardware threads (other jobs inflate wall "
      "times; see cpu med)\n",
      load[0], load[1], load[2], std::thread::hardware_concurrency());
  std::printf(
      "runs: ours %d per input and resolution (first-frame runs into a cleared map), stock %d (each "
      "variant; slow). Workspace boxes: sim [-0.3,-0.8,-0.3]..[1.2,0.8,1.0], real clouds "
      "[-1,-1,0]..[1,1,2] m; max range 3 m; 2 threads unless said.\n",
      options.runs, options.stock_runs);
  auto rows = world::run_integration_bench(inputs, options);
  if (!rows.ok()) return fail(rows.status(), "bench");
  world::print_bench_table(*rows);
  getloadavg(load, 3);
  std::printf("\nmachine load average at end: %.2f %.2f %.2f\n", load[0], load[1], load[2]);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf(
      "\npeak RSS of this benchmark process: %.1f MiB (getrusage ru_maxrss; includes the stock trees and "
      "all inputs)\n",
      usage.ru_maxrss / 1024.0);
  return 0;
}
