// pick_controller: builds its own pick cell from cgrasp's parts (pick_cell.hpp) and runs one
// pick end to end, printing every stage with its time against its budget.
//   pick_controller [--config FILE] [--data-dir DIR] [--rtde-port N] [--script-port N]
// The ports override the cell file's (a simulated controller on free ports). Exit status: 0
// when the object was lifted with the gripper holding it, 1 when the pick failed, 2 when the
// cell could not be built or the command line is wrong.
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include <ompl/util/Console.h>

#include "pick_cell.hpp"

namespace {

struct Options {
  std::filesystem::path config = PICK_CONTROLLER_CONFIG;
  std::filesystem::path data_dir = PICK_CONTROLLER_DATA_DIR;
  int rtde_port = 0;    // 0: the cell file's
  int script_port = 0;  // 0: the cell file's
};

// A TCP port: the whole text an integer in [1, 65535].
bool parse_port(std::string_view option, const char* text, int& port) {
  const std::string_view s(text);
  int value = 0;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (error != std::errc() || end != s.data() + s.size() || value < 1 || value > 65535) {
    std::fprintf(stderr, "pick_controller: %.*s '%s' is not a port in [1, 65535]\n", static_cast<int>(option.size()),
                 option.data(), text);
    return false;
  }
  port = value;
  return true;
}

bool parse_options(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view option(argv[i]);
    if (option == "--help" || option == "-h") {
      std::printf("usage: pick_controller [--config FILE] [--data-dir DIR] [--rtde-port N] [--script-port N]\n");
      std::exit(0);
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "pick_controller: %s needs a value (--help lists the options)\n", argv[i]);
      return false;
    }
    const char* value = argv[++i];
    if (option == "--config") {
      o.config = value;
    } else if (option == "--data-dir") {
      o.data_dir = value;
    } else if (option == "--rtde-port") {
      if (!parse_port(option, value, o.rtde_port)) return false;
    } else if (option == "--script-port") {
      if (!parse_port(option, value, o.script_port)) return false;
    } else {
      std::fprintf(stderr, "pick_controller: unknown option %s (--help lists the options)\n", argv[i - 1]);
      return false;
    }
  }
  return true;
}

void print_stage(const cgrasp::pipeline::StageRecord& r) {
  const std::string_view outcome = cgrasp::pipeline::to_string(r.outcome);
  std::printf("  %-13s %-11.*s %9.1f ms of %7.0f ms  (cpu %7.1f ms)", r.name.c_str(), static_cast<int>(outcome.size()),
              outcome.data(), r.elapsed_ms, r.budget_ms, r.process_cpu_ms);
  if (!r.status.ok()) std::printf("  %s", r.status.to_string().c_str());
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_options(argc, argv, o)) return 2;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // OMPL narrates parameter changes at debug level
  auto config = pick_controller::load_pick_cell_config(o.config, o.data_dir);
  if (!config.ok()) {
    std::fprintf(stderr, "pick_controller: %s\n", config.status().to_string().c_str());
    return 2;
  }
  if (o.rtde_port != 0) config->rtde_port = static_cast<std::uint16_t>(o.rtde_port);
  if (o.script_port != 0) config->script_port = static_cast<std::uint16_t>(o.script_port);
  std::printf("pick_controller: cell %s, arm at %s:%u (RTDE) and :%u (script), %g Hz\n", o.config.c_str(),
              config->arm_address.c_str(), config->rtde_port, config->script_port, config->control_rate_hz);
  auto cell = pick_controller::PickCell::create(*config);
  if (!cell.ok()) {
    std::fprintf(stderr, "pick_controller: building the cell: %s\n", cell.status().to_string().c_str());
    return 2;
  }
  std::printf("pick_controller: stages (outcome, time against budget, process CPU):\n");
  const cgrasp::pipeline::PickReport report = (*cell)->pipeline().run(print_stage);
  const cgrasp::hal::ur::UrRtdeCounters& arm = (*cell)->arm().counters();
  std::printf(
      "pick_controller: perceive to trajectory %.1f ms, total %.1f ms; arm: %llu targets sent, %llu samples "
      "read over RTDE\n",
      report.perceive_to_trajectory_ms, report.total_ms, static_cast<unsigned long long>(arm.targets_sent),
      static_cast<unsigned long long>(arm.samples));
  if (!report.outcome.ok()) {
    std::fprintf(stderr, "pick_controller: pick failed: %s\n", report.outcome.to_string().c_str());
    return 1;
  }
  std::printf("pick_controller: picked: object lifted %.2f m, gripper holds it at %.1f mm (grasp rank %d)\n",
              config->pick.lift_height_m, 1e3 * report.gripper.width_m, report.grasp_rank);
  return 0;
}
