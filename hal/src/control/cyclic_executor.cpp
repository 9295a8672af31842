#include "cgrasp/hal/control/cyclic_executor.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cmath>
#include <cstdlib>

#include "cgrasp/lib/cleanup_status.hpp"

namespace cgrasp::hal::control {
namespace {

using lib::ErrorCode;
using lib::Status;

std::int64_t to_ns(const timespec& t) noexcept {
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

timespec from_ns(std::int64_t ns) noexcept {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  t.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return t;
}

std::int64_t now_ns() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return to_ns(t);
}

// Requests SCHED_FIFO for this thread and restores the previous policy on destruction.
class ScopedRealtime {
 public:
  explicit ScopedRealtime(int priority) noexcept {
    if (priority <= 0) return;
    if (pthread_getschedparam(pthread_self(), &old_policy_, &old_param_) != 0) return;
    sched_param p{};
    p.sched_priority = priority;
    granted_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
  }
  ~ScopedRealtime() {
    if (granted_) pthread_setschedparam(pthread_self(), old_policy_, &old_param_);
  }
  ScopedRealtime(const ScopedRealtime&) = delete;
  ScopedRealtime& operator=(const ScopedRealtime&) = delete;
  [[nodiscard]] bool granted() const noexcept { return granted_; }

 private:
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
  bool granted_ = false;
};

}  // namespace

Status validate(const ExecutorConfig& c) noexcept {
  if (!(c.rate_hz > 0.0 && c.rate_hz <= 1000.0)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "control rate %g Hz outside (0, 1000]", c.rate_hz);
  }
  if (c.settle_cycles < 0) return Status(ErrorCode::kInvalidArgument, "settle_cycles < 0");
  if (!(c.max_start_error_rad >= 0.0)) return Status(ErrorCode::kInvalidArgument, "max_start_error_rad < 0");
  if (c.stats_window == 0) return Status(ErrorCode::kInvalidArgument, "stats_window must be > 0");
  return Status::ok_status();
}

CyclicExecutor::CyclicExecutor(const ExecutorConfig& config)
    : config_(config),
      period_stats_(config.stats_window),
      jitter_stats_(config.stats_window),
      latency_stats_(config.stats_window),
      work_stats_(config.stats_window) {}

void CyclicExecutor::reset_stats() noexcept {
  period_stats_.reset();
  jitter_stats_.reset();
  latency_stats_.reset();
  work_stats_.reset();
}

Status CyclicExecutor::check_can_run(const Arm& arm, const JointTrajectoryView& trajectory) const noexcept {
  CGRASP_RETURN_IF_ERROR(validate(config_));
  CGRASP_RETURN_IF_ERROR(validate(trajectory));
  if (arm.state() != LifecycleState::kActive) {
    return Status(ErrorCode::kFailedPrecondition, "control: the arm is not active");
  }
  const double dt_s = 1.0 / config_.rate_hz;
  if (std::abs(arm.period_s() - dt_s) > 1e-9) {
    return lib::make_error(ErrorCode::kFailedPrecondition, "control: loop period %.6f s, the arm expects %.6f s", dt_s,
                           arm.period_s());
  }
  return Status::ok_status();
}

std::int64_t CyclicExecutor::wait_for_cycle(std::uint64_t k, CycleSchedule& schedule,
                                            ExecutionReport& report) noexcept {
  schedule.next_ns += schedule.period_ns;
  const timespec deadline = from_ns(schedule.next_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != 0) {
  }
  const std::int64_t wake_ns = now_ns();
  const std::int64_t latency_ns = wake_ns - schedule.next_ns;
  latency_stats_.record(lib::Nanoseconds(latency_ns));
  if (latency_ns >= schedule.period_ns) {
    // A whole period lost: restart the schedule from now instead of catching up with a burst
    // of back-to-back cycles (the robot would see only the last of them and jump ahead). The
    // trajectory advances per cycle, so it runs late rather than skipping points.
    ++report.overruns;
    schedule.next_ns = wake_ns;
  }
  if (k > 0) {
    const std::int64_t measured_ns = wake_ns - schedule.previous_wake_ns;
    period_stats_.record(lib::Nanoseconds(measured_ns));
    jitter_stats_.record(lib::Nanoseconds(std::llabs(measured_ns - schedule.period_ns)));
  }
  schedule.previous_wake_ns = wake_ns;
  report.cycles = k + 1;
  return wake_ns;
}

Status CyclicExecutor::step_cycle(Arm& arm, const JointTrajectoryView& trajectory, std::uint64_t k, double dt_s,
                                  ExecutionReport& report) noexcept {
  if (stop_requested_.load(std::memory_order_relaxed)) {
    return Status(ErrorCode::kFailedPrecondition, "control: stop requested");
  }
  CGRASP_RETURN_IF_ERROR(arm.read(report.last_state));
  if (k == 0) {
    const double start_error = (trajectory.positions_rad.front() - report.last_state.q_rad).cwiseAbs().maxCoeff();
    if (start_error > config_.max_start_error_rad) {
      return lib::make_error(ErrorCode::kFailedPrecondition,
                             "control: trajectory starts %.6f rad from the measured position (max %.6f)", start_error,
                             config_.max_start_error_rad);
    }
  }
  const double t_s = static_cast<double>(k) * dt_s;
  return arm.write(JointTarget{sample_position(trajectory, t_s)});
}

ExecutionReport CyclicExecutor::run(Arm& arm, const JointTrajectoryView& trajectory) noexcept {
  ExecutionReport report;
  stop_requested_.store(false, std::memory_order_relaxed);
  auto finish = [&](Status status) {
    report.status = status;
    if (!status.ok() && arm.state() == LifecycleState::kActive) {
      report.status = lib::with_cleanup(status, "deactivating the arm", arm.deactivate());
    }
    report.period = period_stats_.summary();
    report.period_jitter = jitter_stats_.summary();
    report.wake_latency = latency_stats_.summary();
    report.cycle_work = work_stats_.summary();
    report.arm_state = arm.state();
    return report;
  };
  reset_stats();
  if (Status s = check_can_run(arm, trajectory); !s.ok()) return finish(s);
  const double dt_s = 1.0 / config_.rate_hz;
  const auto trajectory_cycles = static_cast<std::uint64_t>(std::ceil(trajectory.duration_s() / dt_s - 1e-9)) + 1;
  const std::uint64_t last_cycle = trajectory_cycles + static_cast<std::uint64_t>(config_.settle_cycles) - 1;

  const ScopedRealtime realtime(config_.realtime_priority);
  report.realtime = realtime.granted();

  Status status;
  CycleSchedule schedule;
  schedule.period_ns = static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz));
  schedule.next_ns = now_ns();
  for (std::uint64_t k = 0;; ++k) {
    const std::int64_t wake_ns = wait_for_cycle(k, schedule, report);
    status = step_cycle(arm, trajectory, k, dt_s, report);
    if (!status.ok()) break;
    if (k < trajectory_cycles) ++report.points_streamed;
    work_stats_.record(lib::Nanoseconds(now_ns() - wake_ns));
    if (k >= last_cycle) break;
  }
  return finish(status);
}

}  // namespace cgrasp::hal::control
