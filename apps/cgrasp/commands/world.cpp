// `cgrasp world`: integrate PCD frames into the octree world model, and benchmark integration
// against stock OctoMap.
//
//   cgrasp world integrate FILE.pcd... [--camera-pose x y z qx qy qz qw] [--resolution M]
//                          [--config world.yaml] [--workspace xmin ymin zmin xmax ymax zmax]
//                          [--out map.bt] [--json]
//   cgrasp world bench [--runs N] [--stock-runs M] [--resolution M] [--data DIR] [--json]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cgrasp/hal/camera/pcd_file.hpp"
#include "cgrasp/hal/camera/pcd_replay.hpp"
#include "cgrasp/hal/camera/sim_scene.hpp"
#include "cgrasp/hal/camera/simulated_xtion.hpp"
#include "cgrasp/world/integration_bench.hpp"
#include "cgrasp/world/world_model.hpp"
#include "cli_numbers.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"

namespace {

using namespace cgrasp;

struct IntegrateOptions {
  std::vector<std::string> files;
  std::vector<double> camera_pose;  // x y z qx qy qz qw
  std::vector<double> workspace;    // xmin ymin zmin xmax ymax zmax
  double resolution_m = 0.0;        // 0: the config's
  std::string config_file;
  std::string out;
  bool json = false;
};

struct BenchCliOptions {
  int runs = 30;
  int stock_runs = 5;
  double resolution_m = 0.0;  // 0: both 2 cm and 1 cm
  std::string data_dir;
  bool json = false;
};

nlohmann::json stats_json(const world::IntegrationStats& s) {
  return {{"points", s.points_in},
          {"nan", s.nan},
          {"infinite", s.infinite},
          {"behind_camera", s.behind_camera},
          {"self_filtered", s.self_filtered},
          {"known_object_filtered", s.known_object_filtered},
          {"beyond_range", s.beyond_range},
          {"outside_workspace", s.outside_workspace},
          {"endpoints", s.endpoints},
          {"endpoint_voxels", s.endpoint_voxels},
          {"rays", s.rays},
          {"free_voxels", s.free_voxels},
          {"predicted_bytes", s.predicted_bytes},
          {"tree_bytes_delta", s.tree_bytes_delta},
          {"cast_ms", s.cast_ms},
          {"predict_ms", s.predict_ms},
          {"apply_ms", s.apply_ms},
          {"total_ms", s.total_ms}};
}

// run_integrate()'s steps.

// The world config: the file's (or the defaults), then --resolution and --workspace.
lib::Result<world::WorldConfig> integrate_config(const IntegrateOptions& o) {
  world::WorldConfig config;
  if (!o.config_file.empty()) {
    CGRASP_ASSIGN_OR_RETURN(config, world::load_world_config(o.config_file));
  }
  if (o.resolution_m > 0.0) config.resolution_m = o.resolution_m;
  if (!o.workspace.empty()) {
    if (o.workspace.size() != 6)
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "--workspace takes 6 numbers");
    for (int axis = 0; axis < 3; ++axis) {
      if (!(o.workspace[axis] < o.workspace[axis + 3])) {
        return lib::make_error(lib::ErrorCode::kInvalidArgument, "--workspace: %c min %g is not below %c max %g",
                               'x' + axis, o.workspace[axis], 'x' + axis, o.workspace[axis + 3]);
      }
    }
    config.workspace_min_W = lib::Vector3(o.workspace[0], o.workspace[1], o.workspace[2]);
    config.workspace_max_W = lib::Vector3(o.workspace[3], o.workspace[4], o.workspace[5]);
  }
  return config;
}

// X_WC from --camera-pose; identity without it.
lib::Result<lib::Isometry3> integrate_camera_pose(const IntegrateOptions& o) {
  if (o.camera_pose.empty()) return lib::Isometry3(lib::Isometry3::Identity());
  if (o.camera_pose.size() != 7) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "--camera-pose takes 7 numbers: x y z qx qy qz qw");
  }
  auto pose =
      lib::pose_from_position_quaternion(lib::Vector3(o.camera_pose[0], o.camera_pose[1], o.camera_pose[2]),
                                         o.camera_pose[3], o.camera_pose[4], o.camera_pose[5], o.camera_pose[6]);
  if (!pose.ok()) {
    return lib::make_error(pose.status().code(), "--camera-pose: %s", std::string(pose.status().message()).c_str());
  }
  return *pose;
}

void print_frame_stats(const std::string& file, const world::IntegrationStats& s) {
  std::printf(
      "%s: %llu points (%llu NaN, %llu infinite, %llu behind camera, %llu beyond range, %llu outside the "
      "workspace), %llu occupied + %llu free voxels in %.2f ms (cast %.2f, predict %.2f, apply %.2f)\n",
      file.c_str(), (unsigned long long)s.points_in, (unsigned long long)s.nan, (unsigned long long)s.infinite,
      (unsigned long long)s.behind_camera, (unsigned long long)s.beyond_range, (unsigned long long)s.outside_workspace,
      (unsigned long long)s.endpoint_voxels, (unsigned long long)s.free_voxels, s.total_ms, s.cast_ms, s.predict_ms,
      s.apply_ms);
}

int run_integrate(const IntegrateOptions& o) {
  const char* cmd = "world integrate";
  const lib::Result<world::WorldConfig> configured = integrate_config(o);
  if (!configured.ok()) return app::report_error(cmd, configured.status(), o.json);
  const world::WorldConfig& config = *configured;
  const lib::Result<lib::Isometry3> camera_pose = integrate_camera_pose(o);
  if (!camera_pose.ok()) return app::report_error(cmd, camera_pose.status(), o.json);
  const lib::Isometry3 X_WC = *camera_pose;
  auto model = world::WorldModel::create(config);
  if (!model.ok()) return app::report_error(cmd, model.status(), o.json);

  hal::PcdReplayConfig replay_config;
  for (const std::string& f : o.files) replay_config.files.emplace_back(f);
  replay_config.X_WC = X_WC;
  hal::PcdReplay replay(replay_config);
  if (const lib::Status st = replay.configure(); !st.ok()) return app::report_error(cmd, st, o.json);
  hal::CameraFrame frame(std::max<std::size_t>(replay.max_points(), 1));
  nlohmann::json frames = nlohmann::json::array();
  for (std::size_t i = 0; i < replay.frame_count(); ++i) {
    if (const lib::Status st = replay.read(frame); !st.ok()) return app::report_error(cmd, st, o.json);
    const lib::Status st = (*model)->integrate(frame.points_C, frame.X_WC.value_or(X_WC));
    if (!st.ok()) return app::report_error(cmd, st, o.json);
    const world::IntegrationStats& s = (*model)->last_stats();
    nlohmann::json entry = stats_json(s);
    entry["file"] = o.files[i];
    frames.push_back(entry);
    if (!o.json) print_frame_stats(o.files[i], s);
  }
  const octomap::OcTree& tree = (*model)->octree();
  std::size_t occupied = 0, free = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) (tree.isNodeOccupied(*it) ? occupied : free) += 1;
  if (!o.out.empty()) {
    if (const lib::Status st = (*model)->save_bt(o.out); !st.ok()) return app::report_error(cmd, st, o.json);
  }
  if (o.json) {
    app::print_json({{"status", "ok"},
                     {"resolution_m", config.resolution_m},
                     {"frames", frames},
                     {"map",
                      {{"nodes", tree.size()},
                       {"occupied_leaves", occupied},
                       {"free_leaves", free},
                       {"tree_bytes", (*model)->tree_bytes()},
                       {"buffer_bytes", (*model)->buffer_bytes()},
                       {"memory_cap_bytes", config.memory_cap_bytes}}},
                     {"out", o.out}});
  } else {
    std::printf("map: %zu nodes, %zu occupied and %zu free leaves, %zu bytes of tree + %zu of buffers (cap %zu)%s%s\n",
                tree.size(), occupied, free, (*model)->tree_bytes(), (*model)->buffer_bytes(), config.memory_cap_bytes,
                o.out.empty() ? "" : ", written to ", o.out.c_str());
  }
  return 0;
}

nlohmann::json timing_json(const world::Timing& t) {
  return {{"method", t.method},
          {"runs", t.runs},
          {"median_ms", t.median_ms},
          {"p99_ms", t.p99_ms},
          {"min_ms", t.min_ms},
          {"median_cpu_ms", t.median_cpu_ms},
          {"median_caller_cpu_ms", t.median_caller_cpu_ms}};
}

int run_bench(const BenchCliOptions& o) {
  const char* cmd = "world bench";
  world::BenchOptions options;
  options.runs = o.runs;
  options.stock_runs = o.stock_runs;
  if (o.resolution_m > 0.0) options.resolutions_m = {o.resolution_m};
  std::vector<world::BenchInput> inputs;
  {
    auto scene = hal::sim::make_named_scene("default");
    if (!scene.ok()) return app::report_error(cmd, scene.status(), o.json);
    hal::SimulatedXtionConfig cam_config;
    cam_config.X_WC = hal::default_camera_pose(*scene);
    hal::SimulatedXtion camera(std::move(scene).value(), cam_config);
    if (const lib::Status st = camera.configure(); !st.ok()) return app::report_error(cmd, st, o.json);
    world::BenchInput input;
    input.name = "sim xtion (mug on table)";
    input.config.workspace_min_W = lib::Vector3(-0.3, -0.8, -0.3);
    input.config.workspace_max_W = lib::Vector3(1.2, 0.8, 1.0);
    hal::CameraFrame frame;
    for (int i = 0; i < 30; ++i) {
      if (const lib::Status st = camera.read(frame); !st.ok()) return app::report_error(cmd, st, o.json);
      input.frames.push_back({frame.points_C, frame.X_WC.value_or(cam_config.X_WC)});
    }
    inputs.push_back(std::move(input));
  }
  std::string data = o.data_dir;
  if (data.empty()) {
    if (const char* env = std::getenv("CGRASP_DATA_DIR")) data = env;
  }
  if (data.empty()) {
    std::fprintf(stderr, "cgrasp world bench: no --data or CGRASP_DATA_DIR: simulated frames only\n");
  } else {
    for (const char* name : {"pcl__table_scene_mug_stereo_textured.pcd", "pcl__milk_cartoon_all_small_clorox.pcd"}) {
      const std::filesystem::path path = std::filesystem::path(data) / "clouds" / name;
      auto cloud = hal::load_pcd(path);
      if (!cloud.ok()) return app::report_error(cmd, cloud.status(), o.json);
      world::BenchInput input;
      input.name = std::string(name).substr(5, 23);
      input.config.workspace_min_W = lib::Vector3(-1.0, -1.0, 0.0);
      input.config.workspace_max_W = lib::Vector3(1.0, 1.0, 2.0);
      input.frames.push_back({cloud->points, lib::Isometry3::Identity()});
      inputs.push_back(std::move(input));
    }
  }
  auto rows = world::run_integration_bench(inputs, options);
  if (!rows.ok()) return app::report_error(cmd, rows.status(), o.json);
  if (!o.json) {
    world::print_bench_table(*rows);
    return 0;
  }
  nlohmann::json out = nlohmann::json::array();
  for (const world::BenchRow& r : *rows) {
    nlohmann::json timings = nlohmann::json::array();
    for (const world::Timing& t : r.timings) timings.push_back(timing_json(t));
    const auto confusion = [](const world::Confusion& c) {
      nlohmann::json m = nlohmann::json::array();
      for (const auto& row : c.counts) m.push_back({row[0], row[1], row[2]});
      return nlohmann::json{{"rows_stock_cols_ours_occupied_free_unknown", m},
                            {"occupied_agreement_of_stock", c.occupied_agreement_of_stock()},
                            {"occupied_agreement_of_ours", c.occupied_agreement_of_ours()}};
    };
    out.push_back(
        {{"input", r.input},
         {"resolution_m", r.resolution_m},
         {"points", r.points},
         {"endpoint_voxels", r.endpoint_voxels},
         {"free_voxels", r.free_voxels},
         {"timings", timings},
         {"speedup", r.speedup()},
         {"phase_ms", {{"cast", r.phase_cast_ms}, {"predict", r.phase_predict_ms}, {"apply", r.phase_apply_ms}}},
         {"view_build_ms", r.view_build_ms},
         {"bytes",
          {{"ours_tree", r.ours_tree_bytes},
           {"stock_tree", r.stock_tree_bytes},
           {"ours_buffers", r.ours_buffer_bytes},
           {"steady_tree", r.steady_tree_bytes}}},
         {"confusion_vs_stock", confusion(r.vs_stock)},
         {"confusion_vs_stock_discretized", confusion(r.vs_stock_discretized)}});
  }
  app::print_json({{"status", "ok"}, {"rows", out}});
  return 0;
}

const cgrasp::app::CommandRegistration kWorld{
    "world", [](CLI::App& root) {
      auto* cmd = root.add_subcommand("world", "The octree world model: integrate PCD frames, benchmark integration");
      cmd->require_subcommand(1);

      auto in = std::make_shared<IntegrateOptions>();
      auto* i =
          cmd->add_subcommand("integrate", "Integrate PCD frames (camera frame) into an OctoMap; optionally write .bt");
      i->add_option("files", in->files, "PCD files, integrated in order")->required();
      i->add_option("--camera-pose", in->camera_pose, "Camera pose X_WC: x y z qx qy qz qw (default identity)")
          ->expected(7)
          ->check(cgrasp::app::number_in(-1000.0, 1000.0));
      i->add_option("--resolution", in->resolution_m, "Voxel edge, m (default 0.02 or the config's)")
          ->check(cgrasp::app::number_in(0.001, 1.0));
      i->add_option("--config", in->config_file, "WorldConfig YAML (keys as docs/world.md)");
      i->add_option("--workspace", in->workspace, "Workspace box in W: xmin ymin zmin xmax ymax zmax, m")
          ->expected(6)
          ->check(cgrasp::app::number_in(-1000.0, 1000.0));
      i->add_option("--out", in->out, "Write the map as OctoMap binary (.bt, opens in octovis)");
      i->add_flag("--json", in->json, "Print per-frame statistics and the map summary as JSON");
      i->callback([in] { cgrasp::app::set_exit_code(run_integrate(*in)); });

      auto bench = std::make_shared<BenchCliOptions>();
      auto* b = cmd->add_subcommand("bench", "Integration speed and map agreement vs stock OcTree::insertPointCloud");
      b->add_option("--runs", bench->runs, "Runs of ours per input and resolution")
          ->check(cgrasp::app::integer_in(1, 10000))
          ->capture_default_str();
      b->add_option("--stock-runs", bench->stock_runs, "Runs of each stock variant (slow)")
          ->check(cgrasp::app::integer_in(0, 10000))
          ->capture_default_str();
      b->add_option("--resolution", bench->resolution_m, "One resolution, m (default: 0.02 and 0.01)")
          ->check(cgrasp::app::number_in(0.001, 1.0));
      b->add_option("--data", bench->data_dir, "Shared data folder with clouds/ (default $CGRASP_DATA_DIR)");
      b->add_flag("--json", bench->json, "Print the results as JSON");
      b->callback([bench] { cgrasp::app::set_exit_code(run_bench(*bench)); });
    }};

}  // namespace
