// Control loop jitter: the CyclicExecutor at 500 Hz for >= 10k cycles, three times in one run:
//   baseline  an in-memory arm (the loop and the sleep alone),
//   rtde      the UR backend over loopback RTDE to the simulated controller (in-process,
//             its own 500 Hz server thread), the configuration `cgrasp pick` uses,
//   hostile   the same while four hostile clients share the controller: one silent, one
//             streaming version requests without reading, one sending 65 kB setups over and
//             over, one connecting and sending random bytes (none of them may delay the arm).
// Prints period p50 / p99 / max, |period - 2000 us| jitter p50 / p99 / max, wake-up latency,
// cycle work, overruns, allocations per cycle (AllocationProbe on the control thread) and the
// rtde / baseline ratios. SCHED_FIFO is requested; the table says whether it was granted.
//
// Usage: bench_control_loop_jitter [cycles=10000] [rate_hz=500] [connection_timeout_cycles=2]
// (a larger timeout, also used as the robot-side keepalive, keeps a stalled machine from ending
// the rtde row early; the table says which was used)
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cgrasp/hal/control/cyclic_executor.hpp"
#include "cgrasp/hal/sim/ur_sim_controller.hpp"
#include "cgrasp/hal/ur/ur_rtde_arm.hpp"
#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/lib/log.hpp"

namespace {

using namespace cgrasp;

struct Trajectory {
  std::vector<lib::Vector6> positions;
  std::vector<lib::Vector6> velocities;
  double period_s = 0.002;
};

// A slow sinusoid on every joint (0.2 rad amplitude, 4 s period): inside the UR5 limits.
Trajectory sinusoid(const lib::Vector6& q0, std::size_t points, double period_s) {
  Trajectory t;
  t.period_s = period_s;
  t.positions.reserve(points);
  for (std::size_t k = 0; k < points; ++k) {
    const double s = 0.2 * (1.0 - std::cos(2.0 * M_PI * static_cast<double>(k) * period_s / 4.0));
    t.positions.push_back(q0 + lib::Vector6::Constant(s));
  }
  return t;
}

class MemoryArm final : public hal::Arm {
 public:
  explicit MemoryArm(double period_s) : period_s_(period_s) {}
  lib::Status configure() override { return lib::Status::ok_status(); }
  lib::Status activate() override {
    state_ = hal::LifecycleState::kActive;
    return lib::Status::ok_status();
  }
  lib::Status deactivate() override {
    state_ = hal::LifecycleState::kInactive;
    return lib::Status::ok_status();
  }
  lib::Status read(hal::JointState& s) noexcept override {
    s.q_rad = q_;
    return lib::Status::ok_status();
  }
  lib::Status write(const hal::JointTarget& t) noexcept override {
    q_ = t.q_rad;
    return lib::Status::ok_status();
  }
  hal::LifecycleState state() const noexcept override { return state_; }
  hal::ArmSafety safety() const noexcept override { return hal::ArmSafety::kNormal; }
  lib::Status last_error() const noexcept override { return lib::Status::ok_status(); }
  const hal::JointLimits& limits() const noexcept override { return limits_; }
  double period_s() const noexcept override { return period_s_; }
  std::string_view name() const noexcept override { return "memory"; }

 private:
  double period_s_;
  hal::JointLimits limits_;
  hal::LifecycleState state_ = hal::LifecycleState::kInactive;
  lib::Vector6 q_ = lib::Vector6::Zero();
};

struct Row {
  const char* name;
  hal::control::ExecutionReport report;
  std::uint64_t allocations = 0;
};

Row run(const char* name, hal::Arm& arm, const lib::Vector6& q0, std::size_t cycles, double rate_hz) {
  hal::control::ExecutorConfig c;
  c.rate_hz = rate_hz;
  c.settle_cycles = 0;
  c.stats_window = cycles + 16;
  hal::control::CyclicExecutor ex(c);
  const Trajectory t = sinusoid(q0, cycles, 1.0 / rate_hz);
  lib::AllocationProbe probe;
  Row row{name, ex.run(arm, hal::control::view_of(t)), 0};
  row.allocations = probe.allocations();
  return row;
}

void print(const Row& r) {
  const auto& p = r.report.period;
  const auto& j = r.report.period_jitter;
  const double per_cycle =
      r.report.cycles ? static_cast<double>(r.allocations) / static_cast<double>(r.report.cycles) : 0.0;
  std::printf(
      "%-9s %7llu %8.1f %8.1f %8.1f | %7.1f %7.1f %8.1f | %7.1f %8.1f | %6.1f %7.1f | %5llu | %6.3f | %-3s | %s\n",
      r.name, static_cast<unsigned long long>(r.report.cycles), p.median_us, p.p99_us, p.max_us, j.median_us, j.p99_us,
      j.max_us, r.report.wake_latency.median_us, r.report.wake_latency.p99_us, r.report.cycle_work.median_us,
      r.report.cycle_work.p99_us, static_cast<unsigned long long>(r.report.overruns), per_cycle,
      r.report.realtime ? "yes" : "no", r.report.status.ok() ? "ok" : std::string(r.report.status.message()).c_str());
}

int connect_to(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Four clients that misbehave on the RTDE port until stop is set; buffers made up front.
class HostileClients {
 public:
  explicit HostileClients(std::uint16_t port) : port_(port), idle_(connect_to(port)) {
    for (int i = 0; i < 4096; ++i) flood_.insert(flood_.end(), {0x00, 0x03, 'v'});
    const std::string names = [] {
      std::string n;
      while (n.size() + 9 < 65000) n += n.empty() ? "actual_q" : ",actual_q";
      return n;
    }();
    const std::size_t size = 3 + 8 + names.size();
    oversized_ = {0x00,
                  0x05,
                  'V',
                  0x00,
                  0x02,
                  static_cast<std::uint8_t>(size >> 8),
                  static_cast<std::uint8_t>(size),
                  'O',
                  0x40,
                  0x7F,
                  0x40,
                  0,
                  0,
                  0,
                  0,
                  0};
    oversized_.insert(oversized_.end(), names.begin(), names.end());
    std::mt19937 rng(15);
    garbage_.resize(4096);
    for (auto& b : garbage_) b = static_cast<std::uint8_t>(rng());
    threads_.emplace_back([this] { send_loop(flood_, false, 0); });
    threads_.emplace_back([this] { send_loop(oversized_, false, 10); });
    threads_.emplace_back([this] { send_loop(garbage_, true, 20); });
  }
  ~HostileClients() {
    stop_ = true;
    for (auto& t : threads_) t.join();
    if (idle_ >= 0) ::close(idle_);
  }
  [[nodiscard]] std::uint64_t bytes() const { return bytes_.load(); }

 private:
  void send_loop(const std::vector<std::uint8_t>& data, bool reconnect, int pause_ms) {
    int fd = -1;
    while (!stop_) {
      if (fd < 0) fd = connect_to(port_);
      if (fd < 0) break;
      const ssize_t n = ::send(fd, data.data(), data.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) bytes_ += static_cast<std::uint64_t>(n);
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) reconnect = true;
      if (reconnect) {
        ::close(fd);
        fd = -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(n < 0 && !reconnect ? 1 : pause_ms));
    }
    if (fd >= 0) ::close(fd);
  }
  std::uint16_t port_;
  int idle_;
  std::vector<std::uint8_t> flood_, oversized_, garbage_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> bytes_{0};
  std::vector<std::thread> threads_;
};

}  // namespace

int main(int argc, char** argv) {
  const std::size_t cycles = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10000;
  const double rate_hz = argc > 2 ? std::strtod(argv[2], nullptr) : 500.0;
  const int timeout_cycles = argc > 3 ? std::atoi(argv[3]) : 2;
  const double nominal_us = 1e6 / rate_hz;
  lib::set_log_level(lib::LogLevel::kWarn);

  MemoryArm memory(1.0 / rate_hz);
  (void)memory.activate();
  const Row baseline = run("baseline", memory, lib::Vector6::Zero(), cycles, rate_hz);

  hal::sim::UrSimConfig sc;
  sc.control_rate_hz = rate_hz;
  sc.realtime_priority = 70;  // the robot side is hard real-time on a real controller
  auto sim = hal::sim::UrSimController::start(sc);
  if (!sim.ok()) {
    std::fprintf(stderr, "simulated controller: %s\n", sim.status().to_string().c_str());
    return 1;
  }
  hal::ur::UrRtdeConfig arm_config = sim.value()->backend_config();
  arm_config.connection_timeout_cycles = timeout_cycles;
  arm_config.servo.keepalive_cycles = std::max(arm_config.servo.keepalive_cycles, timeout_cycles);
  hal::ur::UrRtdeArm arm(arm_config);
  if (lib::Status s = arm.configure(); !s.ok()) {
    std::fprintf(stderr, "configure: %s\n", s.to_string().c_str());
    return 1;
  }
  if (lib::Status s = arm.activate(); !s.ok()) {
    std::fprintf(stderr, "activate: %s\n", s.to_string().c_str());
    return 1;
  }
  hal::JointState st;
  (void)arm.read(st);
  const Row rtde = run("rtde", arm, st.q_rad, cycles, rate_hz);
  const auto sim_stats = sim.value()->snapshot();

  // The same again beside the hostile clients (the arm re-activated: the run ended its program).
  Row hostile{"hostile", {}, 0};
  std::uint64_t hostile_bytes = 0;
  hal::sim::UrSimSnapshot hostile_stats;
  {
    HostileClients clients(sim.value()->rtde_port());
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    (void)arm.deactivate();
    if (lib::Status s = arm.activate(); !s.ok()) {
      std::fprintf(stderr, "activate beside the hostile clients: %s\n", s.to_string().c_str());
      return 1;
    }
    (void)arm.read(st);
    hostile = run("hostile", arm, st.q_rad, cycles, rate_hz);
    hostile_stats = sim.value()->snapshot();
    hostile_bytes = clients.bytes();
  }

  std::printf(
      "control loop at %.0f Hz (nominal period %.1f us), %zu cycles per row, rtde connection timeout %d cycles, us\n",
      rate_hz, nominal_us, cycles, timeout_cycles);
  std::printf("%-9s %7s %8s %8s %8s | %7s %7s %8s | %7s %8s | %6s %7s | %5s | %6s | %-3s | %s\n", "arm", "cycles",
              "per_p50", "per_p99", "per_max", "jit_p50", "jit_p99", "jit_max", "wake50", "wake99", "work50", "work99",
              "overr", "alloc/c", "rt", "status");
  print(baseline);
  print(rtde);
  print(hostile);
  auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
  std::printf("ratio rtde/baseline: jitter p50 %.2f, p99 %.2f, max %.2f; cycle work p50 %.2f\n",
              ratio(rtde.report.period_jitter.median_us, baseline.report.period_jitter.median_us),
              ratio(rtde.report.period_jitter.p99_us, baseline.report.period_jitter.p99_us),
              ratio(rtde.report.period_jitter.max_us, baseline.report.period_jitter.max_us),
              ratio(rtde.report.cycle_work.median_us, baseline.report.cycle_work.median_us));
  std::printf(
      "ratio hostile/rtde: jitter p50 %.2f, p99 %.2f, max %.2f; %.1f MB from the hostile clients, "
      "controller late ticks %llu -> %llu, connections refused or idle-closed %llu\n",
      ratio(hostile.report.period_jitter.median_us, rtde.report.period_jitter.median_us),
      ratio(hostile.report.period_jitter.p99_us, rtde.report.period_jitter.p99_us),
      ratio(hostile.report.period_jitter.max_us, rtde.report.period_jitter.max_us),
      static_cast<double>(hostile_bytes) / 1e6, static_cast<unsigned long long>(sim_stats.late_ticks),
      static_cast<unsigned long long>(hostile_stats.late_ticks),
      static_cast<unsigned long long>(hostile_stats.refused_connections + hostile_stats.idle_closed));
  std::printf(
      "rtde backend: %llu samples, %llu missed reads, %llu watchdog holds; simulated controller: %llu late ticks, "
      "SCHED_FIFO %s\n",
      static_cast<unsigned long long>(arm.counters().samples),
      static_cast<unsigned long long>(arm.counters().missed_samples),
      static_cast<unsigned long long>(arm.counters().watchdog_holds),
      static_cast<unsigned long long>(sim_stats.late_ticks), sim_stats.realtime ? "yes" : "no");
  if (!baseline.report.realtime) {
    std::printf("SCHED_FIFO was not granted (no CAP_SYS_NICE / RLIMIT_RTPRIO here): times are under SCHED_OTHER\n");
  }
  const bool ok = baseline.report.status.ok() && rtde.report.status.ok() && hostile.report.status.ok() &&
                  baseline.allocations == 0 && rtde.allocations == 0 && hostile.allocations == 0;
  return ok ? 0 : 2;
}
