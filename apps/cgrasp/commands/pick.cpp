// `cgrasp pick`: the main job. One pick on the embedded default cell (pipeline's
// SimCell: simulated Xtion, simulated UR5 controller over loopback RTDE, the gripper's
// firmware node over the virtual CAN bus), a progress line per stage on stderr, the budget
// table at the end, and with --out the grasp picture, the joint trajectory plot, the octree,
// the CAN log and the JSON report.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include <ompl/util/Console.h>

#include "cgrasp/hal/camera/sim_objects.hpp"
#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/pipeline/sim_cell.hpp"
#include "cli_numbers.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"
#include "pick_outputs.hpp"

namespace {

namespace pipeline = cgrasp::pipeline;
using cgrasp::lib::ErrorCode;
using cgrasp::lib::Status;

struct Options {
  std::string config;
  std::string scene = "default";
  std::string kind;
  std::uint64_t seed = 1;
  std::string cloud;
  std::string out;
  bool json = false;
};

std::filesystem::path default_config() {
  // The installed copy beside the tool, else the source tree's.
  const std::filesystem::path installed =
      std::filesystem::path(CGRASP_INSTALL_DATADIR) / "pipeline/config/sim_cell.yaml";
  if (std::filesystem::exists(installed)) return installed;
  return std::filesystem::path(CGRASP_SOURCE_DATADIR) / "pipeline/config/sim_cell.yaml";
}

int run(const Options& o) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // OMPL narrates parameter changes at debug level
  const std::filesystem::path config_file = o.config.empty() ? default_config() : std::filesystem::path(o.config);
  auto config = pipeline::load_sim_cell_config(config_file);
  if (!config.ok()) return cgrasp::app::report_error("pick", config.status(), o.json);

  pipeline::CellInput input;
  input.scene_name = o.scene;
  input.seed = o.seed;
  if (o.kind == "clutter") {
    input.clutter = cgrasp::hal::sim::ClutterRandomization{};
  } else if (!o.kind.empty()) {
    auto kind = cgrasp::hal::sim::parse_object_kind(o.kind);
    if (!kind.ok()) {
      return cgrasp::app::report_error(
          "pick",
          Status(kind.status().code(), std::string("--kind: ") + std::string(kind.status().message()) + " or clutter"),
          o.json);
    }
    input.kind = *kind;
  }
  if (!o.cloud.empty()) input.cloud_file = o.cloud;

  std::filesystem::path out_dir;
  if (!o.out.empty()) {
    out_dir = o.out;
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) {
      return cgrasp::app::report_error(
          "pick",
          cgrasp::lib::make_error(ErrorCode::kIoError, "cannot create %s: %s", out_dir.c_str(), ec.message().c_str()),
          o.json);
    }
  }
  const std::string what = input.cloud_file  ? input.cloud_file->string()
                           : !o.kind.empty() ? o.kind + " seed " + std::to_string(o.seed)
                                             : "scene " + o.scene;
  std::fprintf(stderr, "cgrasp pick: %s, cell %s\n", what.c_str(), config_file.c_str());
  auto cell =
      pipeline::SimCell::create(*config, input, out_dir.empty() ? std::filesystem::path() : out_dir / "can.log");
  if (!cell.ok()) return cgrasp::app::report_error("pick", cell.status(), o.json);

  cgrasp::lib::AllocationProbe allocations(cgrasp::lib::AllocationProbe::Scope::kAllThreads);
  const pipeline::PickReport report =
      (*cell)->pipeline().run([](const pipeline::StageRecord& r) { cgrasp::app::print_stage_progress(r); },
                              [&allocations] { return allocations.allocations(); });
  cgrasp::app::print_budget_table(report);

  const nlohmann::json document = cgrasp::app::pick_report_json(report, **cell, config_file);
  if (!out_dir.empty()) {
    const Status written = cgrasp::app::write_pick_outputs(out_dir, report, **cell, document);
    if (!written.ok()) return cgrasp::app::report_error("pick", written, o.json);
    std::fprintf(stderr, "cgrasp pick: wrote %s/{report.json,grasp.png,trajectory.png,map.bt,can.log}\n",
                 out_dir.c_str());
  }
  if (o.json) cgrasp::app::print_json(document);
  if (!report.outcome.ok()) {
    std::fprintf(stderr, "cgrasp pick: failed: %s\n", report.outcome.to_string().c_str());
    return cgrasp::app::exit_code_for(report.outcome.code());
  }
  std::fprintf(stderr, "cgrasp pick: object lifted, gripper reports object detected at width %.1f mm\n",
               report.gripper.width_m * 1000.0);
  if (const cgrasp::hal::sim::Scene* scene = (*cell)->scene(); scene != nullptr && scene->objects().size() > 1) {
    const int held = (*cell)->held_object();
    std::fprintf(
        stderr, "cgrasp pick: the fingers hold object %d of %zu (%s)%s\n", held, scene->objects().size(),
        held >= 0 ? std::string(cgrasp::hal::sim::to_string(scene->objects()[held].truth.kind)).c_str() : "none",
        (*cell)->objects_between_fingers() > 1 ? ", with another object between the fingers" : "");
  }
  return 0;
}

const cgrasp::app::CommandRegistration kPick{
    "pick", [](CLI::App& root) {
      auto o = std::make_shared<Options>();
      auto* cmd = root.add_subcommand("pick", "The main job: one pick on the simulated cell (no hardware)");
      cmd->add_option("--config", o->config, "Cell file (default: pipeline/config/sim_cell.yaml)");
      auto* scene =
          cmd->add_option("--scene", o->scene, "Named synthetic scene (cgrasp camera render --help lists them)");
      auto* kind =
          cmd->add_option("--kind", o->kind,
                          "Random scene of this object kind, or clutter: 3 to 6 objects of random kinds (with --seed)");
      cmd->add_option("--seed", o->seed, "Seed of the random scene")
          ->check(cgrasp::app::integer_in(0, cgrasp::app::kMaxSeed));
      auto* cloud = cmd->add_option("--cloud", o->cloud, "Replay this PCD file instead of a synthetic scene");
      scene->excludes(kind)->excludes(cloud);
      kind->excludes(cloud);
      cmd->add_option("--out", o->out, "Folder for report.json, grasp.png, trajectory.png, map.bt, can.log");
      cmd->add_flag("--json", o->json, "Print the report as JSON on stdout");
      cmd->callback([o] { cgrasp::app::set_exit_code(run(*o)); });
    }};

}  // namespace
