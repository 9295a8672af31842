// `cgrasp gripper`: the gripper over CAN.
//   cgrasp gripper sim --bus vcan0|virtual [--node-id N] [--object-width M] [--duration-s S]
//       the firmware node as a process on a SocketCAN interface; with --bus virtual, the node
//       and the driver co-simulated in this process through one open/close cycle.
//   cgrasp gripper open|close|status --bus vcan0|virtual [--node-id N] [--force-n F]
//       one command through the CANopen driver (with --bus virtual against a simulated node);
//       --fetch float|legacy drives a Lacquey Fetch hand with raw PWM frames instead.
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "cgrasp/firmware_bridge/fetch_gripper.hpp"
#include "cgrasp/firmware_bridge/firmware/gripper_node.hpp"
#include "cgrasp/firmware_bridge/firmware/node_host.hpp"
#include "cgrasp/firmware_bridge/gripper_cosim.hpp"
#include "cgrasp/firmware_bridge/gripper_driver.hpp"
#include "cgrasp/hal/can/socketcan_bus.hpp"
#include "cgrasp/lib/time.hpp"
#include "cli_numbers.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"

namespace {

using namespace cgrasp;
using firmware_bridge::DriverPhase;

struct Options {
  std::string bus = "virtual";
  int node_id = firmware_bridge::gripper::kDefaultNodeId;
  double object_width_m = 0.05;
  double force_n = 20.0;
  double duration_s = 0.0;
  double timeout_s = 5.0;
  std::string fetch;  // "", "float", "legacy"
  int fetch_id = 64;
  std::string candump;
  bool json = false;
};

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

nlohmann::json status_json(const hal::GripperStatus& s) {
  auto number = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
  return {{"ready", s.ready},
          {"fault", s.fault},
          {"fault_reason", std::string(hal::to_string(s.fault_reason))},
          {"feedback_available", s.feedback_available},
          {"width_m", number(s.width_m)},
          {"force_n", number(s.force_n)},
          {"object_detected", s.object_detected},
          {"command_acknowledged", s.command_acknowledged},
          {"motion_done", s.motion_done},
          {"device_error_code", s.device_error_code},
          {"recoveries", s.recoveries}};
}

void print_status(const char* what, const hal::GripperStatus& s, bool json) {
  if (json) {
    nlohmann::json j = status_json(s);
    j["status"] = "ok";
    j["command"] = what;
    app::print_json(j);
    return;
  }
  std::printf("%s: ready=%d fault=%d (%s) width=%.4f m force=%.2f N object=%d feedback=%d\n", what, s.ready, s.fault,
              std::string(hal::to_string(s.fault_reason)).c_str(), s.width_m, s.force_n, s.object_detected,
              s.feedback_available);
}

// Steps a gripper on wall-clock time until pred holds (kTimeout otherwise).
template <typename Pred>
lib::Status drive_until(hal::Gripper& g, hal::can::CanBus& bus, Pred pred, double timeout_s) {
  const auto end = lib::SteadyClock::now() + std::chrono::duration<double>(timeout_s);
  auto last = lib::SteadyClock::now();
  while (!pred()) {
    if (lib::SteadyClock::now() > end) return lib::Status(lib::ErrorCode::kTimeout, "gripper: timed out");
    CGRASP_RETURN_IF_ERROR(bus.wait(std::chrono::milliseconds(1)));
    const auto now = lib::SteadyClock::now();
    CGRASP_RETURN_IF_ERROR(
        g.process(static_cast<std::uint32_t>(std::chrono::duration_cast<lib::Microseconds>(now - last).count())));
    last = now;
  }
  return lib::Status::ok_status();
}

lib::Status issue(hal::Gripper& g, const std::string& action, double force_n) {
  if (action == "open") return g.open();
  if (action == "close") return g.close(force_n);
  return lib::Status::ok_status();  // status
}

int run_sim(const Options& o) {
  const auto id = static_cast<std::uint8_t>(o.node_id);
  if (o.bus == "virtual") {
    firmware_bridge::GripperCoSimConfig c;
    c.node.node_id = id;
    c.driver.node_id = id;
    if (!o.candump.empty()) c.candump_path = o.candump.c_str();
    firmware_bridge::GripperCoSim sim(c);
    lib::Status s = sim.start();
    sim.node().model().set_object_width(o.object_width_m);
    auto& d = sim.driver();
    if (s.ok()) s = sim.run_until([&] { return d.phase() == DriverPhase::kReady; }, 2'000'000);
    for (const char* action : {"open", "close", "open"}) {
      if (!s.ok()) break;
      s = issue(d, action, o.force_n);
      if (s.ok()) s = sim.run_until([&] { return d.status().motion_done; }, 5'000'000);
      if (s.ok()) print_status(action, d.status(), o.json);
    }
    return s.ok() ? 0 : app::report_error("gripper sim", s, o.json);
  }
  hal::can::SocketCanBus bus(o.bus);
  lib::Status s = bus.configure(firmware_bridge::firmware::node_bus_options(id));
  if (s.ok()) s = bus.activate();
  if (!s.ok()) return app::report_error("gripper sim", s, o.json);
  firmware_bridge::firmware::CanBusPort port(bus);
  firmware_bridge::firmware::GripperNode node({id, {}}, port);
  node.model().set_object_width(o.object_width_m);
  firmware_bridge::firmware::NodeHost host(bus, node);
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  node.start();
  std::fprintf(stderr, "cgrasp gripper sim: node 0x%02X on %s (object %.3f m); Ctrl-C to stop\n", id, o.bus.c_str(),
               o.object_width_m);
  std::thread timer;
  if (o.duration_s > 0) {
    timer = std::thread([d = o.duration_s] {
      const auto end = lib::SteadyClock::now() + std::chrono::duration<double>(d);
      while (!g_stop.load() && lib::SteadyClock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      g_stop.store(true);
    });
  }
  s = host.run(g_stop, 1000);
  if (timer.joinable()) timer.join();
  return s.ok() ? 0 : app::report_error("gripper sim", s, o.json);
}

int run_command(const std::string& action, const Options& o) {
  const std::string name = "gripper " + action;
  const auto id = static_cast<std::uint8_t>(o.node_id);
  if (!o.fetch.empty()) {
    if (o.bus == "virtual") {
      return app::report_error(
          name, lib::Status(lib::ErrorCode::kInvalidArgument, "--fetch drives real hardware: give a SocketCAN --bus"),
          o.json);
    }
    hal::can::SocketCanBus bus(o.bus);
    firmware_bridge::FetchGripperConfig c;
    c.firmware = o.fetch == "legacy" ? firmware_bridge::FetchGripperConfig::Firmware::kLegacyPic
                                     : firmware_bridge::FetchGripperConfig::Firmware::kFloatPwm;
    c.can_id = o.fetch == "legacy" ? 0x640U : static_cast<std::uint32_t>(o.fetch_id);
    firmware_bridge::FetchGripper g(bus, c);
    lib::Status s = g.configure();
    if (s.ok()) s = g.activate();
    if (s.ok()) s = issue(g, action, o.force_n);
    if (s.ok()) s = g.process(0);
    if (!s.ok()) return app::report_error(name, s, o.json);
    print_status(action.c_str(), g.status(), o.json);
    return 0;
  }
  if (o.bus == "virtual") {
    firmware_bridge::GripperCoSimConfig c;
    c.node.node_id = id;
    c.driver.node_id = id;
    firmware_bridge::GripperCoSim sim(c);
    lib::Status s = sim.start();
    sim.node().model().set_object_width(o.object_width_m);
    auto& d = sim.driver();
    if (s.ok()) s = sim.run_until([&] { return d.phase() == DriverPhase::kReady; }, 2'000'000);
    if (s.ok()) s = issue(d, action, o.force_n);
    if (s.ok() && action != "status") s = sim.run_until([&] { return d.status().motion_done; }, 5'000'000);
    if (!s.ok()) return app::report_error(name, s, o.json);
    print_status(action.c_str(), d.status(), o.json);
    return 0;
  }
  hal::can::SocketCanBus bus(o.bus);
  firmware_bridge::GripperDriverConfig c;
  c.node_id = id;
  firmware_bridge::GripperDriver d(bus, c);
  lib::Status s = d.configure();
  if (s.ok()) s = d.activate();
  if (s.ok())
    s = drive_until(
        d, bus, [&] { return d.phase() == DriverPhase::kReady; }, o.timeout_s);
  if (s.ok()) s = issue(d, action, o.force_n);
  if (s.ok() && action != "status")
    s = drive_until(
        d, bus, [&] { return d.status().motion_done; }, o.timeout_s);
  if (!s.ok()) {
    const auto st = d.status();
    if (st.fault) {
      s = lib::make_error(lib::ErrorCode::kDeviceFault, "%s (gripper fault: %s)", std::string(s.message()).c_str(),
                          std::string(hal::to_string(st.fault_reason)).c_str());
    }
    return app::report_error(name, s, o.json);
  }
  print_status(action.c_str(), d.status(), o.json);
  if (const lib::Status s_off = d.deactivate(); !s_off.ok()) return app::report_error(name, s_off, o.json);
  return 0;
}

void add_common(CLI::App* cmd, const std::shared_ptr<Options>& o) {
  cmd->add_option("--bus", o->bus, "SocketCAN interface (vcan0, can0) or 'virtual' (in-process simulated node)");
  cmd->add_option("--node-id", o->node_id, "CANopen node id of the gripper (1..127)")->check(app::integer_in(1, 127));
  cmd->add_option("--object-width", o->object_width_m, "Simulated object width between the fingers in m (0 = none)")
      ->check(app::number_in(0.0, 1.0));
  cmd->add_flag("--json", o->json, "Print the result as JSON on stdout");
}

const app::CommandRegistration kGripper{
    "gripper", [](CLI::App& root) {
      auto* cmd = root.add_subcommand("gripper", "The gripper over CAN: firmware simulator and driver commands");
      cmd->require_subcommand(1);
      auto sim_options = std::make_shared<Options>();
      auto* sim =
          cmd->add_subcommand("sim", "Run the gripper firmware node (a process on SocketCAN, or a co-simulation)");
      add_common(sim, sim_options);
      sim->add_option("--duration-s", sim_options->duration_s, "Stop after this many seconds (0 = until Ctrl-C)")
          ->check(app::number_in(0.0, 1e7));
      sim->add_option("--candump", sim_options->candump, "With --bus virtual: write the bus traffic as candump -L");
      sim->callback([sim_options] { app::set_exit_code(run_sim(*sim_options)); });
      for (const char* action : {"open", "close", "status"}) {
        auto o = std::make_shared<Options>();
        auto* sub = cmd->add_subcommand(action, std::string("Gripper ") + action + " through the CANopen driver");
        add_common(sub, o);
        sub->add_option("--force-n", o->force_n, "Grip force limit for close, N")->check(app::number_in(0.1, 1000.0));
        sub->add_option("--timeout-s", o->timeout_s, "Give up after this long, s")->check(app::number_in(0.01, 3600.0));
        sub->add_option("--fetch", o->fetch,
                        "Drive a Lacquey Fetch with raw PWM: 'float' (id 64/65) or 'legacy' (0x640)")
            ->check(CLI::IsMember({"float", "legacy"}));
        sub->add_option("--fetch-id", o->fetch_id, "CAN id of the float firmware (64 or 65)")
            ->check(app::integer_in(64, 65));
        const std::string a = action;
        sub->callback([o, a] { app::set_exit_code(run_command(a, *o)); });
      }
    }};

}  // namespace
