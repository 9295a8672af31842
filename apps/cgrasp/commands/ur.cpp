// `cgrasp ur sim`: run the simulated UR controller (RTDE + script port, kinematic UR5) until
// Ctrl-C or --duration; `cgrasp ur status`: connect to a controller over RTDE and print what it
// reports (version, joint state, safety).
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "cgrasp/hal/sim/ur_sim_controller.hpp"
#include "cgrasp/hal/ur/ur_rtde_arm.hpp"
#include "cli_numbers.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"

namespace {

using namespace cgrasp;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct SimOptions {
  std::string bind = "127.0.0.1";
  std::string allow_peer = "127.0.0.1";
  int port = hal::ur::kRtdeDefaultPort;
  int script_port = 30002;
  double rate_hz = 500.0;
  double duration_s = 0.0;
  int realtime_priority = 0;
  bool cb3 = false;
  bool json = false;
};

int run_sim(const SimOptions& o) {
  hal::sim::UrSimConfig c;
  c.bind_address = o.bind;
  c.allowed_peer = o.allow_peer;
  c.rtde_port = static_cast<std::uint16_t>(o.port);
  c.script_port = static_cast<std::uint16_t>(o.script_port);
  c.control_rate_hz = o.rate_hz;
  c.realtime_priority = o.realtime_priority;
  if (o.cb3) {
    // A CB3: 125 Hz, its field set, a 3.x version (the backend refuses 500 Hz from it).
    c.control_rate_hz = std::min(o.rate_hz, 125.0);
    c.profile = hal::sim::RtdeProfile::kCb3;
    c.version = {3, 15, 0, 0};
  } else if (o.rate_hz <= 125.0) {
    c.version = {3, 15, 0, 0};  // a CB3 publishes at most 125 Hz
  }
  auto sim = hal::sim::UrSimController::start(c);
  if (!sim.ok()) return app::report_error("ur sim", sim.status(), o.json);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!o.json) {
    std::printf("simulated UR controller: RTDE %s:%u, script %s:%u, %g Hz, accepting %s; Ctrl-C stops\n",
                o.bind.c_str(), sim.value()->rtde_port(), o.bind.c_str(), sim.value()->script_port(), c.control_rate_hz,
                o.allow_peer.c_str());
    std::fflush(stdout);
  }
  const auto start = std::chrono::steady_clock::now();
  while (g_stop == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (o.duration_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= o.duration_s) {
      break;
    }
  }
  const hal::sim::UrSimSnapshot s = sim.value()->snapshot();
  sim.value()->stop();
  if (o.json) {
    app::print_json({{"status", "ok"},
                     {"rtde_port", sim.value()->rtde_port()},
                     {"script_port", sim.value()->script_port()},
                     {"robot_time_s", s.robot_time_s},
                     {"data_packages_sent", s.data_packages_sent},
                     {"input_packages_applied", s.input_packages_applied},
                     {"scripts_accepted", s.scripts_accepted},
                     {"scripts_refused", s.scripts_refused},
                     {"refused_connections", s.refused_connections},
                     {"late_ticks", s.late_ticks},
                     {"realtime", s.realtime}});
  } else {
    std::printf(
        "stopped after %.1f s of robot time: %llu data packages sent, %llu scripts run, %llu refused, "
        "%llu connections refused, %llu late ticks\n",
        s.robot_time_s, static_cast<unsigned long long>(s.data_packages_sent),
        static_cast<unsigned long long>(s.scripts_accepted), static_cast<unsigned long long>(s.scripts_refused),
        static_cast<unsigned long long>(s.refused_connections), static_cast<unsigned long long>(s.late_ticks));
  }
  return 0;
}

struct StatusOptions {
  std::string host = "127.0.0.1";
  int port = hal::ur::kRtdeDefaultPort;
  double frequency_hz = 125.0;
  bool json = false;
};

int run_status(const StatusOptions& o) {
  hal::ur::UrRtdeConfig c;
  c.robot_address = o.host;
  c.rtde_port = static_cast<std::uint16_t>(o.port);
  c.frequency_hz = o.frequency_hz;
  c.connection_timeout_cycles = 50;  // a one-shot status read, not a control loop
  hal::ur::UrRtdeArm arm(c);
  if (lib::Status s = arm.configure(); !s.ok()) return app::report_error("ur status", s, o.json);
  hal::JointState st;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const lib::Status r = arm.read(st);
  const auto& v = arm.controller_version();
  const std::string version = std::to_string(v.major) + "." + std::to_string(v.minor) + "." + std::to_string(v.bugfix) +
                              "." + std::to_string(v.build);
  nlohmann::json q = nlohmann::json::array();
  nlohmann::json tcp = nlohmann::json::array();
  for (int j = 0; j < hal::kArmJoints; ++j) {
    q.push_back(st.q_rad[j]);
    tcp.push_back(arm.tcp_pose()[j]);
  }
  if (o.json) {
    nlohmann::json doc = {{"status", r.ok() ? "ok" : std::string(lib::to_string(r.code()))},
                          {"controller_version", version},
                          {"robot_time_s", st.robot_time_s},
                          {"q_rad", q},
                          {"tcp_pose", tcp},
                          {"tcp_disagreement_m", arm.tcp_disagreement_m()},
                          {"robot_mode", arm.robot_mode()},
                          {"safety_mode", arm.safety_mode()},
                          {"safety", std::string(hal::to_string(arm.safety()))},
                          {"runtime_state", arm.runtime_state()}};
    if (!r.ok()) doc["error"] = std::string(r.message());
    app::print_json(doc);
  } else {
    std::printf("controller %s at %s:%d, robot time %.3f s\n", version.c_str(), o.host.c_str(), o.port,
                st.robot_time_s);
    std::printf("  q [rad]: %.4f %.4f %.4f %.4f %.4f %.4f\n", st.q_rad[0], st.q_rad[1], st.q_rad[2], st.q_rad[3],
                st.q_rad[4], st.q_rad[5]);
    std::printf("  robot_mode %d, safety_mode %d (%s), runtime_state %u\n", arm.robot_mode(), arm.safety_mode(),
                std::string(hal::to_string(arm.safety())).c_str(), arm.runtime_state());
    std::printf("  actual_TCP_pose [m, rad]: %.4f %.4f %.4f %.4f %.4f %.4f (%.2f mm from the forward kinematics)\n",
                arm.tcp_pose()[0], arm.tcp_pose()[1], arm.tcp_pose()[2], arm.tcp_pose()[3], arm.tcp_pose()[4],
                arm.tcp_pose()[5], arm.tcp_disagreement_m() * 1e3);
    if (!r.ok()) std::fprintf(stderr, "cgrasp ur status: %s\n", r.to_string().c_str());
  }
  arm.disconnect();
  return r.ok() ? 0 : app::exit_code_for(r.code());
}

const app::CommandRegistration kUr{
    "ur", [](CLI::App& root) {
      auto* ur = root.add_subcommand("ur", "Universal Robots interfaces: the simulated controller, RTDE status");
      ur->require_subcommand(1);

      auto sim = std::make_shared<SimOptions>();
      auto* s = ur->add_subcommand("sim", "Serve RTDE and the script port on loopback, backed by a kinematic UR5");
      s->add_option("--port", sim->port, "RTDE port (UR: 30004; 0 = ephemeral)")
          ->check(cgrasp::app::integer_in(0, 65535));
      s->add_option("--script-port", sim->script_port, "Script port (UR secondary interface: 30002)")
          ->check(cgrasp::app::integer_in(0, 65535));
      s->add_option("--bind", sim->bind, "Address to listen on (loopback by default)");
      s->add_option("--allow-peer", sim->allow_peer, "The only client address accepted (0.0.0.0 = any)");
      s->add_option("--rate", sim->rate_hz, "Control and max output rate, Hz (500 e-Series, 125 CB3)")
          ->check(cgrasp::app::number_in(1.0, 500.0));
      s->add_option("--duration", sim->duration_s, "Stop after this many seconds (0 = until Ctrl-C)")
          ->check(cgrasp::app::number_in(0.0, 1e7));
      s->add_option("--realtime-priority", sim->realtime_priority,
                    "SCHED_FIFO priority of the control thread, as a real controller's (0 = normal scheduling)")
          ->check(cgrasp::app::integer_in(0, 99));
      s->add_flag("--cb3", sim->cb3, "A CB3 controller: 125 Hz, the CB3 field set, version 3.15");
      s->add_flag("--json", sim->json, "Print the final counters as JSON");
      s->callback([sim] { app::set_exit_code(run_sim(*sim)); });

      auto status = std::make_shared<StatusOptions>();
      auto* st = ur->add_subcommand("status", "Connect over RTDE and print version, joints and safety");
      st->add_option("--host", status->host, "Controller IPv4 address");
      st->add_option("--port", status->port, "RTDE port")->check(cgrasp::app::integer_in(1, 65535));
      st->add_option("--frequency", status->frequency_hz, "Output frequency to request, Hz")
          ->check(cgrasp::app::number_in(1.0, 500.0));
      st->add_flag("--json", status->json, "Print as JSON");
      st->callback([status] { app::set_exit_code(run_status(*status)); });
    }};

}  // namespace
