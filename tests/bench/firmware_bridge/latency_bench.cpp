// Command-to-confirmed-status latency of the gripper protocol: the time from move() to the
// driver seeing the node's set-point acknowledge (statusword bit 12), over >= 1000 round
// trips, with the node in its own thread (virtual bus) or its own process (SocketCAN):
//   bench_firmware_bridge_latency [--bus virtual|vcan0] [--node PATH] [--trips N]
// Baseline, measured in the same run on the same bus: a bare frame ping-pong between the
// two sides (one frame out, one back), i.e. the transport's own round trip.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cgrasp/firmware_bridge/firmware/gripper_node.hpp"
#include "cgrasp/firmware_bridge/firmware/node_host.hpp"
#include "cgrasp/firmware_bridge/gripper_driver.hpp"
#include "cgrasp/hal/can/socketcan_bus.hpp"
#include "cgrasp/hal/can/virtual_can_bus.hpp"

namespace {

using namespace cgrasp;
using Clock = lib::SteadyClock;

struct Stats {
  double p50_us, p99_us, max_us;
};
Stats stats_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]; };
  return {at(0.5), at(0.99), v.back()};
}

bool step_until(firmware_bridge::GripperDriver& d, hal::can::CanBus& bus, const auto& pred, int timeout_ms) {
  const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
  auto last = Clock::now();
  while (!pred()) {
    if (Clock::now() > end) return false;
    (void)bus.wait(std::chrono::microseconds(500));
    const auto now = Clock::now();
    (void)d.process(static_cast<std::uint32_t>(std::chrono::duration_cast<lib::Microseconds>(now - last).count()));
    last = now;
  }
  return true;
}

// Echo side of the baseline: answers every frame on 0x7E0 with one on 0x7E1.
void echo(hal::can::CanBus& bus, const std::atomic<bool>& stop) {
  hal::can::CanFrame f;
  while (!stop.load()) {
    (void)bus.wait(std::chrono::milliseconds(5));
    while (bus.receive(f).value_or(false)) {
      if (f.id() == 0x7E0) (void)bus.send(hal::can::make_frame(0x7E1, 1, {f.data[0]}));
    }
  }
}

std::vector<double> ping_pong(hal::can::CanBus& bus, int trips) {
  std::vector<double> us;
  us.reserve(trips);
  hal::can::CanFrame f;
  for (int i = 0; i < trips; ++i) {
    const auto t0 = Clock::now();
    if (!bus.send(hal::can::make_frame(0x7E0, 1, {static_cast<std::uint8_t>(i)})).ok()) break;
    bool got = false;
    while (!got && Clock::now() - t0 < std::chrono::seconds(1)) {
      (void)bus.wait(std::chrono::milliseconds(1));
      while (bus.receive(f).value_or(false))
        got = got || (f.id() == 0x7E1 && f.data[0] == static_cast<std::uint8_t>(i));
    }
    if (!got) break;
    us.push_back(lib::to_us(Clock::now() - t0));
  }
  return us;
}

int g_unconfirmed = 0;  // round trips that ended in a driver fault and were repeated

std::vector<double> command_round_trips(firmware_bridge::GripperDriver& d, hal::can::CanBus& bus, int trips) {
  std::vector<double> us;
  us.reserve(trips);
  while (static_cast<int>(us.size()) < trips && g_unconfirmed < 20) {
    const double width = (us.size() % 2 == 0) ? 0.040 : 0.041;
    const auto t0 = Clock::now();
    const bool acked = d.move(width).ok() && step_until(
                                                 d, bus, [&] { return d.status().command_acknowledged; }, 1000);
    const double ack_us = lib::to_us(Clock::now() - t0);
    // Let the handshake finish (bit 12 back to 0) before the next command.
    if (acked && step_until(
                     d, bus, [&] { return d.status().motion_done; }, 2000)) {
      us.push_back(ack_us);
      continue;
    }
    // Not confirmed (a driver fault, e.g. heartbeat jitter in an emulated guest): counted and
    // repeated once the driver is ready again.
    ++g_unconfirmed;
    (void)step_until(
        d, bus, [&] { return d.phase() == firmware_bridge::DriverPhase::kReady; }, 5000);
  }
  return us;
}

void print_row(const char* what, const std::vector<double>& v, double baseline_p50) {
  if (v.empty()) {
    std::printf("| %-44s | %6s | %9s | %9s | %9s | %8s |\n", what, "0", "-", "-", "-", "-");
    return;
  }
  const Stats s = stats_of(v);
  std::printf("| %-44s | %6zu | %9.1f | %9.1f | %9.1f | %8.2f |\n", what, v.size(), s.p50_us, s.p99_us, s.max_us,
              baseline_p50 > 0 ? s.p50_us / baseline_p50 : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  std::string bus_name = "virtual";
  std::string node_path = "/bin/vcan_node";
  int trips = 1000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--bus") == 0) bus_name = argv[i + 1];
    if (std::strcmp(argv[i], "--node") == 0) node_path = argv[i + 1];
    if (std::strcmp(argv[i], "--trips") == 0) trips = std::max(1, std::atoi(argv[i + 1]));
  }
  std::atomic<bool> stop{false};
  std::unique_ptr<hal::can::VirtualCanBus> vbus;
  std::unique_ptr<hal::can::CanBus> driver_bus, node_bus, base_a, base_b;
  std::thread node_thread, echo_thread;
  pid_t node_pid = -1;
  std::unique_ptr<firmware_bridge::firmware::CanBusPort> port;
  std::unique_ptr<firmware_bridge::firmware::GripperNode> node;
  std::unique_ptr<firmware_bridge::firmware::NodeHost> host;

  if (bus_name == "virtual") {
    vbus = std::make_unique<hal::can::VirtualCanBus>();
    driver_bus = vbus->endpoint();
    node_bus = vbus->endpoint();
    base_a = vbus->endpoint();
    base_b = vbus->endpoint();
  } else {
    driver_bus = std::make_unique<hal::can::SocketCanBus>(bus_name);
    base_a = std::make_unique<hal::can::SocketCanBus>(bus_name);
    base_b = std::make_unique<hal::can::SocketCanBus>(bus_name);
  }
  // Baseline transport round trip.
  hal::can::CanBusOptions oa, ob;
  (void)oa.add_filter(hal::can::CanFilter::standard(0x7E1));
  (void)ob.add_filter(hal::can::CanFilter::standard(0x7E0));
  lib::Status s = base_a->configure(oa);
  if (s.ok()) s = base_a->activate();
  if (s.ok()) s = base_b->configure(ob);
  if (s.ok()) s = base_b->activate();
  if (!s.ok()) {
    std::fprintf(stderr, "bench: %s\n", s.to_string().c_str());
    return 3;
  }
  echo_thread = std::thread([&] { echo(*base_b, stop); });
  const std::vector<double> baseline = ping_pong(*base_a, trips);

  if (vbus) {
    (void)node_bus->configure(firmware_bridge::firmware::node_bus_options(0x10));
    (void)node_bus->activate();
    port = std::make_unique<firmware_bridge::firmware::CanBusPort>(*node_bus);
    node =
        std::make_unique<firmware_bridge::firmware::GripperNode>(firmware_bridge::firmware::GripperNodeConfig{}, *port);
    host = std::make_unique<firmware_bridge::firmware::NodeHost>(*node_bus, *node);
    node->start();
    node_thread = std::thread([&] { (void)host->run(stop, 1000); });
  } else {
    node_pid = ::fork();
    if (node_pid == 0) {
      const char* args[] = {node_path.c_str(), "--bus", bus_name.c_str(), nullptr};
      ::execv(args[0], const_cast<char* const*>(args));
      ::_exit(127);
    }
  }
  firmware_bridge::GripperDriverConfig config;
  if (!vbus) {  // the vcan suite's timing: an emulated guest jitters by tens of ms
    config.heartbeat_ms = 100;
    config.heartbeat_timeout_us = 300'000;
  }
  firmware_bridge::GripperDriver driver(*driver_bus, config);
  std::vector<double> commands;
  s = driver.configure();
  if (s.ok()) s = driver.activate();
  if (s.ok() &&
      step_until(
          driver, *driver_bus, [&] { return driver.phase() == firmware_bridge::DriverPhase::kReady; }, 5000)) {
    commands = command_round_trips(driver, *driver_bus, trips);
  } else {
    std::fprintf(stderr, "bench: driver not ready: %s\n", s.to_string().c_str());
  }
  stop.store(true);
  if (node_thread.joinable()) node_thread.join();
  echo_thread.join();
  if (node_pid > 0) {
    ::kill(node_pid, SIGTERM);
    int st = 0;
    ::waitpid(node_pid, &st, 0);
  }

  const double base_p50 = baseline.empty() ? 0.0 : stats_of(baseline).p50_us;
  std::printf("latency over %s, %d round trips requested (times in microseconds)\n", bus_name.c_str(), trips);
  std::printf("| %-44s | %6s | %9s | %9s | %9s | %8s |\n", "measure", "n", "p50", "p99", "max", "x base");
  std::printf("|%s|%s|%s|%s|%s|%s|\n", std::string(46, '-').c_str(), std::string(8, '-').c_str(),
              std::string(11, '-').c_str(), std::string(11, '-').c_str(), std::string(11, '-').c_str(),
              std::string(10, '-').c_str());
  print_row("baseline: frame ping-pong", baseline, base_p50);
  print_row("move() -> set-point acknowledged (bit 12)", commands, base_p50);
  std::printf("round trips repeated after a driver fault: %d\n", g_unconfirmed);
  const bool ok = static_cast<int>(commands.size()) == trips && static_cast<int>(baseline.size()) == trips;
  return ok ? 0 : 1;
}
