// CyclicExecutor: the fixed-rate control loop that streams a joint trajectory to an Arm.
//
// Each cycle: sleep to the next absolute deadline (clock_nanosleep TIMER_ABSTIME on
// CLOCK_MONOTONIC, so small lateness never accumulates), arm.read(), the target for this cycle's
// time (the trajectory sampled at k * period, interpolated when the trajectory's period differs
// from the loop's), arm.write(). Velocities, when given, are validated but not sent: the
// robot's servoj takes positions. After the last point it holds the final target for
// settle_cycles, then returns. A wake-up a whole period late or more counts as an overrun
// and restarts the schedule from that moment (no catch-up burst): the trajectory advances one
// point per cycle, so a stall delays it and never skips points. Any arm error, a refused target, a stop request or a
// start position farther than max_start_error_rad from the measured one ends the run with that status; an arm still
// active is then deactivated (a controlled stop). Timing: period, wake-up latency and per-cycle work are recorded per
// cycle into stats sized at construction; SCHED_FIFO is requested for the run when config.realtime_priority > 0 and the
// process may have it (report says whether it was granted).
// Real-time safety: run()'s cycle makes no heap allocation and no syscall besides the sleep,
// clock reads and the arm's own I/O (tests/hal/control proves zero allocations with the
// allocation probe); construction allocates the stats windows.
#pragma once

#include <atomic>
#include <cstdint>

#include "cgrasp/hal/arm.hpp"
#include "cgrasp/hal/control/joint_trajectory.hpp"
#include "cgrasp/lib/stage_stats.hpp"
#include "cgrasp/lib/status.hpp"

namespace cgrasp::hal::control {

struct ExecutorConfig {
  double rate_hz = 500.0;  // 500 (e-Series) or 125 (CB3): must match the arm's period
  int settle_cycles = 10;  // cycles holding the final point before returning
  // First point vs measured position, per joint. The arm's limit guard refuses a first step
  // above a_max * period^2 anyway (at 500 Hz: 6e-5 rad with JointLimits::ur5()'s 15 rad/s^2,
  // 1.3e-5 rad with the UR5 description's 3.14 that the pick sets): plan from the measured q.
  double max_start_error_rad = 5e-5;
  int realtime_priority = 80;          // SCHED_FIFO priority to ask for; 0 = do not ask
  std::size_t stats_window = 1 << 16;  // samples kept for the percentiles
};

[[nodiscard]] lib::Status validate(const ExecutorConfig& c) noexcept;

struct ExecutionReport {
  lib::Status status;                 // ok when the whole trajectory ran and settled
  std::uint64_t cycles = 0;           // cycles run (read + write pairs attempted)
  std::uint64_t points_streamed = 0;  // trajectory cycles whose target was accepted
  std::uint64_t overruns = 0;         // cycles that woke a whole period or more late
  bool realtime = false;              // SCHED_FIFO was granted for the run
  lib::StageSummary period;           // measured wake-to-wake period, us
  lib::StageSummary period_jitter;    // |period - nominal period|, us
  lib::StageSummary wake_latency;     // how late each wake-up was, us
  lib::StageSummary cycle_work;       // read + sample + write, us
  JointState last_state;
  LifecycleState arm_state = LifecycleState::kUnconfigured;
};

class CyclicExecutor {
 public:
  explicit CyclicExecutor(const ExecutorConfig& config);
  CyclicExecutor(const CyclicExecutor&) = delete;
  CyclicExecutor& operator=(const CyclicExecutor&) = delete;

  // Streams the trajectory on the calling thread; blocks for its duration. Precondition: the
  // arm is kActive and its period equals 1 / rate_hz (kFailedPrecondition otherwise).
  [[nodiscard]] ExecutionReport run(Arm& arm, const JointTrajectoryView& trajectory) noexcept;
  // Asks a running run() to stop at its next cycle (thread-safe): run() deactivates the arm
  // and returns kFailedPrecondition "stop requested".
  void request_stop() noexcept { stop_requested_.store(true, std::memory_order_relaxed); }

  [[nodiscard]] const ExecutorConfig& config() const noexcept { return config_; }

 private:
  // The loop's absolute schedule on CLOCK_MONOTONIC.
  struct CycleSchedule {
    std::int64_t period_ns = 0;
    std::int64_t next_ns = 0;
    std::int64_t previous_wake_ns = 0;
  };

  [[nodiscard]] lib::Status check_can_run(const Arm& arm, const JointTrajectoryView& trajectory) const noexcept;
  void reset_stats() noexcept;
  // Sleeps until cycle k is due and records its timing; returns the wake-up time in ns.
  std::int64_t wait_for_cycle(std::uint64_t k, CycleSchedule& schedule, ExecutionReport& report) noexcept;
  // One control cycle: read the arm, check the start on cycle 0, write the trajectory's sample.
  [[nodiscard]] lib::Status step_cycle(Arm& arm, const JointTrajectoryView& trajectory, std::uint64_t k, double dt_s,
                                       ExecutionReport& report) noexcept;

  ExecutorConfig config_;
  lib::StageStats period_stats_;
  lib::StageStats jitter_stats_;
  lib::StageStats latency_stats_;
  lib::StageStats work_stats_;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace cgrasp::hal::control
