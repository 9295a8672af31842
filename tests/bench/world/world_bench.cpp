// World model benchmark: WorldModel::integrate vs stock OcTree::insertPointCloud on full
// 640x480 frames (the simulated Xtion's mug scene and two organized real captures), at 2 cm
// and 1 cm, with the confusion tables of the maps and memory. Prints tables (docs/world.md).
// --known-objects instead: integrate() of the simulated Xtion's frames with the scene's table
// as a known object (world_model.hpp set_known_objects), given as its box, as its 12
// triangles and as a finely gridded mesh, against no known object, the cases taking turns run
// by run so that the machine's load falls on all alike.
//
//   bench_world [--runs N] [--stock-runs M] [--resolution M] [--known-objects]
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cgrasp/hal/camera/pcd_file.hpp"
#include "cgrasp/hal/camera/sim_scene.hpp"
#include "cgrasp/hal/camera/simulated_xtion.hpp"
#include "cgrasp/world/integration_bench.hpp"
#include "cgrasp/world/world_model.hpp"
#include "table_scene.hpp"
#include "test_data.hpp"

namespace {

using namespace cgrasp;

int fail(const lib::Status& st, const char* what) {
  std::fprintf(stderr, "bench_world: %s: %s\n", what, st.to_string().c_str());
  return 1;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The known-object filter's cost: first frames into a cleared 2 cm map of the simulated Xtion's
// frames, per known-object case; prints one table with medians and ratios to the box.
int run_known_object_bench(const world::BenchInput& input, int runs) {
  const hal::sim::TableSpec spec;  // the simulated scenes' table
  world::KnownObject box;
  box.name = "table";
  box.shape = world::KnownObject::Shape::kBox;
  box.X_WO.translation() = spec.top_centre_W - lib::Vector3(0.0, 0.0, 0.5 * spec.thickness_m);
  box.size_m = lib::Vector3(spec.length_x_m, spec.width_y_m, spec.thickness_m);
  struct Case {
    std::string name;
    std::vector<world::KnownObject> objects;
    std::size_t triangles = 0;
    std::unique_ptr<world::WorldModel> model;
    std::vector<double> total_ms, cast_ms;
    std::uint64_t filtered = 0;
  };
  std::vector<Case> cases;
  cases.push_back({"no known object", {}, 0, nullptr, {}, {}, 0});
  cases.push_back({"table as a box", {box}, 0, nullptr, {}, {}, 0});
  for (const int grid : {1, 64}) {
    world::KnownObject mesh = box;
    mesh.shape = world::KnownObject::Shape::kMesh;
    mesh.mesh = test::box_mesh(box.size_m, grid);
    const std::size_t triangles = mesh.mesh->triangles.size();
    cases.push_back(
        {"table as a mesh, " + std::to_string(triangles) + " triangles", {mesh}, triangles, nullptr, {}, {}, 0});
  }
  world::WorldConfig config = input.config;
  config.resolution_m = 0.02;
  for (Case& c : cases) {
    auto model = world::WorldModel::create(config);
    if (!model.ok()) return fail(model.status(), "world model");
    c.model = std::move(model).value();
    if (const lib::Status st = c.model->set_known_objects(c.objects); !st.ok()) return fail(st, c.name.c_str());
  }
  for (int r = 0; r < runs; ++r) {
    const world::BenchFrame& frame = input.frames[static_cast<std::size_t>(r) % input.frames.size()];
    for (Case& c : cases) {
      c.model->clear();
      if (const lib::Status st = c.model->integrate(frame.points_C, frame.X_WC); !st.ok())
        return fail(st, c.name.c_str());
      const world::IntegrationStats& s = c.model->last_stats();
      c.total_ms.push_back(s.total_ms);
      c.cast_ms.push_back(s.cast_ms);
      c.filtered = std::max(c.filtered, s.known_object_filtered);
    }
  }
  const double box_total = median_of(cases[1].total_ms);
  const double box_cast = median_of(cases[1].cast_ms);
  std::printf(
      "\nKnown objects: %s, %zu frames of %zu points, 2 cm, first frame into a cleared map, %d runs per case "
      "(taking turns), 2 threads, margin %.3f m\n",
      input.name.c_str(), input.frames.size(), input.frames[0].points_C.size(), runs, config.known_object_margin_m);
  std::printf(
      "| known objects | filtered points (max of runs) | integrate median ms | cast median ms | integrate / box | cast "
      "/ box |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    const double total = median_of(c.total_ms);
    const double cast = median_of(c.cast_ms);
    std::printf("| %s | %llu | %.2f | %.2f | %.2fx | %.2fx |\n", c.name.c_str(),
                static_cast<unsigned long long>(c.filtered), total, cast, total / box_total, cast / box_cast);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  world::BenchOptions options;
  bool known_objects = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) {
      options.runs = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--stock-runs") && i + 1 < argc) {
      options.stock_runs = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc) {
      options.resolutions_m = {std::atof(argv[++i])};
    } else if (!std::strcmp(argv[i], "--known-objects")) {
      known_objects = true;
    } else {
      std::fprintf(stderr, "usage: bench_world [--runs N] [--stock-runs M] [--resolution M] [--known-objects]\n");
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
  if (known_objects) {
    double load[3] = {0, 0, 0};
    getloadavg(load, 3);
    std::printf("machine load average at start: %.2f %.2f %.2f on %u hardware threads (wall times under load)\n",
                load[0], load[1], load[2], std::thread::hardware_concurrency());
    const int status = run_known_object_bench(inputs[0], options.runs);
    getloadavg(load, 3);
    std::printf("\nmachine load average at end: %.2f %.2f %.2f\n", load[0], load[1], load[2]);
    return status;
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
