// Simulated UR controller: serves RTDE (protocol versions 1 and 2) and a script port on loopback,
// backed by a kinematic UR5, so that the UR backend (ur/ur_rtde_arm.hpp) and any standard
// RTDE client run against it unchanged. `cgrasp ur sim` runs one; tests and the pipeline start
// one in-process on ephemeral ports:
//
//   auto sim = sim::UrSimController::start({});          // 127.0.0.1, ephemeral ports
//   ur::UrRtdeArm arm(sim.value()->backend_config());    // aimed at it
//   arm.configure(); arm.activate(); ...
//
// RTDE as UR's guide has it: protocol versions 1 and 2 ('V'), 'v' (reports config.version),
// output recipes at any frequency in (0, control_rate_hz] (version 1: one recipe at 125 Hz),
// input recipes (IN_USE when another client holds an input), 'S' / 'P', text messages both
// ways, and an error text message for every refusal. The field set is the guide's for the
// profile (sim/rtde_fields.hpp): values from the kinematic model (joints, TCP pose and speed,
// elbow, modes, status bits), simple models (currents and moments from a point-mass statics,
// momentum) and documented constants (temperatures, voltages); inputs act on the controller
// (registers, speed slider, standard and configurable digital outputs with their masks,
// analog outputs, external wrench) and show in the outputs that report them.
// Script port: it does not interpret URScript. A program that starts with the cgrasp servo
// marker (ur/servo_program.hpp) runs with that program's semantics (servoj toward the target
// registers, keepalive, stop command); any other script is refused and counted.
// Limits (every client is untrusted; none can stall the control tick or exhaust memory):
// at most max_rtde_clients RTDE and max_script_clients script connections (a connection past
// the cap gets an RTDE error text message, or nothing on the script port, and is closed); an
// RTDE client that is not synchronising and has sent nothing for rtde_idle_timeout_s, or whose
// output queue has not drained for that long, is closed with a text message; a script
// connection is closed after script_idle_timeout_s without bytes; a script is at most
// max_script_bytes; per tick at most rtde_read_budget_bytes are read and
// rtde_packages_per_tick packages handled per RTDE client, the rest waits for the next tick
// (TCP flow control pushes back on the sender). Setup names are at most 2048 bytes, as the RTDE
// guide says; setup replies of any size that allows are sent whole.
// Protective stop: a servo target that is not finite or lies outside the joint position range
// stops the arm (safety_mode PROTECTIVE_STOP, program paused) instead of being clamped.
// Security: both listeners bind to config.bind_address only, and accept connections only from
// config.allowed_peer (others are closed at once and counted in refused_connections).
// Threading: one server thread runs the robot at control_rate_hz and all socket I/O; the
// public methods are thread-safe. Every session buffer and recipe list is allocated at
// start(); a tick allocates only to log a refused connection or script.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "cgrasp/hal/arm.hpp"
#include "cgrasp/hal/sim/rtde_fields.hpp"
#include "cgrasp/hal/ur/rtde_protocol.hpp"
#include "cgrasp/hal/ur/ur_rtde_arm.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::hal::sim {

struct UrSimConfig {
  std::string bind_address = "127.0.0.1";
  std::uint16_t rtde_port = 0;             // 0: an ephemeral port (tests, the pipeline); UR uses 30004
  std::uint16_t script_port = 0;           // 0: ephemeral; UR's secondary interface is 30002
  std::string allowed_peer = "127.0.0.1";  // the controller PC's address; "0.0.0.0" = anyone
  double control_rate_hz = 500.0;          // 500 e-Series, 125 CB3
  ur::ControllerVersion version{5, 11, 0, 0};
  RtdeProfile profile = RtdeProfile::kESeries;  // the field set served
  JointLimits limits = JointLimits::ur5();
  lib::Vector6 q0_rad = (lib::Vector6() << 0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0).finished();
  int max_rtde_clients = 8;
  int max_script_clients = 4;
  double rtde_idle_timeout_s = 10.0;   // robot time; a synchronising client is never idle
  double script_idle_timeout_s = 5.0;  // robot time without a byte on a script connection
  std::size_t max_script_bytes = std::size_t{64} * 1024;
  std::size_t rtde_read_budget_bytes = std::size_t{16} * 1024;  // per client per tick
  int rtde_packages_per_tick = 32;                              // per client per tick
  // SCHED_FIFO priority for the server thread (a real controller is hard real-time); 0 = do not
  // ask. Benchmarks set it so a loaded machine does not starve the "robot".
  int realtime_priority = 0;
};

struct UrSimSnapshot {
  lib::Vector6 q_rad = lib::Vector6::Zero();
  lib::Vector6 qd_rad_s = lib::Vector6::Zero();
  double robot_time_s = 0.0;
  std::int32_t robot_mode = 0;
  std::int32_t safety_mode = 0;
  std::uint32_t runtime_state = 0;
  bool program_running = false;
  int rtde_clients = 0;
  std::uint64_t refused_connections = 0;  // other peers and connections past a cap
  std::uint64_t idle_closed = 0;          // RTDE and script connections closed for silence
  int script_clients = 0;
  std::size_t script_buffer_bytes = 0;  // memory held for scripts: max_script_clients x max_script_bytes
  std::uint64_t protective_stops = 0;   // raised by the controller (non-finite or out-of-range targets)
  std::uint64_t data_packages_sent = 0;
  std::uint64_t input_packages_applied = 0;
  std::uint64_t inputs_ignored = 0;           // a non-finite or out-of-range slider fraction, ratio or wrench
  std::uint64_t output_packages_dropped = 0;  // a client not reading: its queue was full
  std::uint64_t scripts_accepted = 0;
  std::uint64_t scripts_refused = 0;
  std::uint64_t late_ticks = 0;  // server ticks that woke more than a period late
  bool realtime = false;         // the server thread got SCHED_FIFO
};

class UrSimController {
 public:
  // Binds both ports and starts the server thread. kIoError when a port is taken.
  [[nodiscard]] static lib::Result<std::unique_ptr<UrSimController>> start(const UrSimConfig& config);
  UrSimController(const UrSimController&) = delete;
  UrSimController& operator=(const UrSimController&) = delete;
  ~UrSimController();

  // Stops the thread and closes every socket (idempotent).
  void stop();

  [[nodiscard]] std::uint16_t rtde_port() const noexcept { return rtde_port_; }
  [[nodiscard]] std::uint16_t script_port() const noexcept { return script_port_; }
  [[nodiscard]] const UrSimConfig& config() const noexcept { return config_; }
  // A backend configuration aimed at this controller, at its control rate.
  [[nodiscard]] ur::UrRtdeConfig backend_config() const;
  [[nodiscard]] UrSimSnapshot snapshot() const;

  // Faults, as an integrator meets them on a real cell.
  void inject_protective_stop();
  void inject_emergency_stop();
  void clear_safety_stop();              // back to normal, program stopped
  void set_output_silence(bool silent);  // stop publishing, keep sockets (a cable pulled)
  void drop_rtde_connections();          // close every RTDE client socket now

  struct Impl;  // the server state, defined in the .cpp

 private:
  explicit UrSimController(const UrSimConfig& config);
  void run() noexcept;

  UrSimConfig config_;
  std::uint16_t rtde_port_ = 0;
  std::uint16_t script_port_ = 0;
  std::unique_ptr<Impl> impl_;
  mutable std::mutex mutex_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace cgrasp::hal::sim
