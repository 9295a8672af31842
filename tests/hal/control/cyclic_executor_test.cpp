// CyclicExecutor: targets streamed in order and interpolated, zero allocations per cycle (with
// an in-memory arm and with the RTDE backend against the simulated controller), an RTDE drop
// mid-trajectory ends the run within two cycles with the error, a target beyond the limits
// ends it before anything is sent.
#include "cgrasp/hal/control/cyclic_executor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include "cgrasp/hal/sim/ur_sim_controller.hpp"
#include "cgrasp/hal/ur/ur_rtde_arm.hpp"
#include "cgrasp/lib/alloc_probe.hpp"

namespace cgrasp::hal::control {
namespace {

// The struct motion/ hands over (positions / velocities / period_s).
struct Trajectory {
  std::vector<lib::Vector6> positions;
  std::vector<lib::Vector6> velocities;
  double period_s = 0.002;
};

// Joint 0 from q0 by `travel` rad along a cosine ramp of `duration` s.
Trajectory ramp(const lib::Vector6& q0, double travel, double duration, double period_s) {
  Trajectory t;
  t.period_s = period_s;
  const int n = static_cast<int>(std::lround(duration / period_s));
  for (int k = 0; k <= n; ++k) {
    lib::Vector6 q = q0;
    q[0] += 0.5 * travel * (1.0 - std::cos(M_PI * k / n));
    lib::Vector6 v = lib::Vector6::Zero();
    v[0] = 0.5 * travel * M_PI / duration * std::sin(M_PI * k / n);
    t.positions.push_back(q);
    t.velocities.push_back(v);
  }
  return t;
}

// An arm in memory: the measured position is the last target (a perfect servo).
class MemoryArm final : public Arm {
 public:
  explicit MemoryArm(double period_s, std::size_t capacity) : period_s_(period_s) { targets.reserve(capacity); }
  lib::Status configure() override { return lib::Status::ok_status(); }
  lib::Status activate() override {
    state_ = LifecycleState::kActive;
    return lib::Status::ok_status();
  }
  lib::Status deactivate() override {
    state_ = LifecycleState::kInactive;
    ++deactivations;
    return lib::Status::ok_status();
  }
  lib::Status read(JointState& s) noexcept override {
    s.q_rad = q_;
    ++s.sample;
    return lib::Status::ok_status();
  }
  lib::Status write(const JointTarget& t) noexcept override {
    if (targets.size() < targets.capacity()) targets.push_back(t.q_rad);
    q_ = t.q_rad;
    return lib::Status::ok_status();
  }
  LifecycleState state() const noexcept override { return state_; }
  ArmSafety safety() const noexcept override { return ArmSafety::kNormal; }
  lib::Status last_error() const noexcept override { return lib::Status::ok_status(); }
  const JointLimits& limits() const noexcept override { return limits_; }
  double period_s() const noexcept override { return period_s_; }
  std::string_view name() const noexcept override { return "memory"; }

  std::vector<lib::Vector6> targets;
  int deactivations = 0;

 private:
  double period_s_;
  JointLimits limits_;
  LifecycleState state_ = LifecycleState::kInactive;
  lib::Vector6 q_ = lib::Vector6::Zero();
};

ExecutorConfig config_at(double rate_hz) {
  ExecutorConfig c;
  c.rate_hz = rate_hz;
  c.settle_cycles = 5;
  c.realtime_priority = 0;  // unit tests do not ask for SCHED_FIFO (the bench does)
  c.stats_window = 4096;
  return c;
}

TEST(CyclicExecutor, StreamsEveryPointInOrderThenSettles) {
  MemoryArm arm(0.002, 1000);
  ASSERT_TRUE(arm.activate().ok());
  const Trajectory t = ramp(lib::Vector6::Zero(), 0.3, 0.2, 0.002);
  CyclicExecutor ex(config_at(500.0));
  const ExecutionReport r = ex.run(arm, view_of(t));
  ASSERT_TRUE(r.status.ok()) << r.status.to_string();
  EXPECT_EQ(r.points_streamed, t.positions.size());
  EXPECT_EQ(r.cycles, t.positions.size() + 5);
  ASSERT_EQ(arm.targets.size(), t.positions.size() + 5);
  for (std::size_t i = 0; i < t.positions.size(); ++i) EXPECT_EQ(arm.targets[i], t.positions[i]) << i;
  for (std::size_t i = t.positions.size(); i < arm.targets.size(); ++i) EXPECT_EQ(arm.targets[i], t.positions.back());
  // Timing itself is measured by tests/bench/control; here only that it is recorded (a loop
  // that restarts its schedule after overruns never runs faster than about its period).
  EXPECT_EQ(r.period.count, r.cycles - 1);
  EXPECT_GT(r.period.median_us, 1000.0);
  EXPECT_EQ(arm.deactivations, 0);
}

TEST(CyclicExecutor, InterpolatesACoarserTrajectory) {
  MemoryArm arm(0.002, 1000);
  ASSERT_TRUE(arm.activate().ok());
  const Trajectory t = ramp(lib::Vector6::Zero(), 0.1, 0.08, 0.008);  // 125 Hz points, 500 Hz loop
  CyclicExecutor ex(config_at(500.0));
  const ExecutionReport r = ex.run(arm, view_of(t));
  ASSERT_TRUE(r.status.ok()) << r.status.to_string();
  ASSERT_GE(arm.targets.size(), 41u);
  EXPECT_EQ(arm.targets[4], t.positions[1]);  // every 4th cycle is a trajectory point
  EXPECT_NEAR(arm.targets[2][0], 0.5 * (t.positions[0][0] + t.positions[1][0]), 1e-12);
  EXPECT_EQ(arm.targets[40], t.positions.back());
}

TEST(CyclicExecutor, RefusesBadInput) {
  MemoryArm arm(0.002, 10);
  CyclicExecutor ex(config_at(500.0));
  const Trajectory t = ramp(lib::Vector6::Zero(), 0.1, 0.02, 0.002);
  EXPECT_EQ(ex.run(arm, view_of(t)).status.code(), lib::ErrorCode::kFailedPrecondition);  // not active
  ASSERT_TRUE(arm.activate().ok());
  EXPECT_EQ(ex.run(arm, JointTrajectoryView{}).status.code(), lib::ErrorCode::kInvalidArgument);
  MemoryArm slow(0.008, 10);
  ASSERT_TRUE(slow.activate().ok());
  EXPECT_EQ(ex.run(slow, view_of(t)).status.code(), lib::ErrorCode::kFailedPrecondition);  // 125 Hz arm
  const Trajectory far = ramp(lib::Vector6::Constant(0.5), 0.1, 0.02, 0.002);
  const ExecutionReport r = ex.run(arm, view_of(far));
  EXPECT_EQ(r.status.code(), lib::ErrorCode::kFailedPrecondition);
  EXPECT_EQ(arm.deactivations, 1);  // an aborted run leaves the arm stopped
}

TEST(CyclicExecutor, ControlCycleMakesNoHeapAllocation) {
  MemoryArm arm(0.002, 2000);
  ASSERT_TRUE(arm.activate().ok());
  const Trajectory t = ramp(lib::Vector6::Zero(), 0.3, 1.0, 0.002);
  CyclicExecutor ex(config_at(500.0));
  lib::AllocationProbe probe;
  const ExecutionReport r = ex.run(arm, view_of(t));
  const std::uint64_t allocations = probe.allocations();
  ASSERT_TRUE(r.status.ok()) << r.status.to_string();
  EXPECT_GT(r.cycles, 500u);
  EXPECT_EQ(allocations, 0u);
}

class ExecutorOnRtde : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::UrSimConfig sc;
    sc.control_rate_hz = 125.0;  // shared test machine: 8 ms periods
    auto s = sim::UrSimController::start(sc);
    ASSERT_TRUE(s.ok()) << s.status().to_string();
    sim_ = std::move(s).value();
    // Loss detection by timeout is tested in tests/hal/ur; here a stalled shared machine must
    // not end a run early (1.6 s without data allowed). A closed socket is still seen at once.
    ur::UrRtdeConfig c = sim_->backend_config();
    c.connection_timeout_cycles = 200;
    c.servo.keepalive_cycles = 200;
    arm_ = std::make_unique<ur::UrRtdeArm>(c);
    ASSERT_TRUE(arm_->configure().ok());
    ASSERT_TRUE(arm_->activate().ok());
    JointState st;
    ASSERT_TRUE(arm_->read(st).ok());
    q0_ = st.q_rad;
  }
  std::unique_ptr<sim::UrSimController> sim_;
  std::unique_ptr<ur::UrRtdeArm> arm_;
  lib::Vector6 q0_;
};

TEST_F(ExecutorOnRtde, StreamsToTheSimulatedRobotWithoutAllocating) {
  const Trajectory t = ramp(q0_, 0.25, 1.0, 0.008);
  CyclicExecutor ex(config_at(125.0));
  lib::AllocationProbe probe;
  const ExecutionReport r = ex.run(*arm_, view_of(t));
  const std::uint64_t allocations = probe.allocations();
  ASSERT_TRUE(r.status.ok()) << r.status.to_string();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(r.points_streamed, t.positions.size());
  EXPECT_NEAR(sim_->snapshot().q_rad[0], q0_[0] + 0.25, 1e-6);
  EXPECT_EQ(arm_->state(), LifecycleState::kActive);
}

// Drops the RTDE link from inside the loop at a known cycle, to count the cycles to detection.
class DroppingArm final : public Arm {
 public:
  DroppingArm(Arm& inner, sim::UrSimController& sim, int drop_at_read)
      : inner_(inner), sim_(sim), drop_at_(drop_at_read) {}
  lib::Status configure() override { return inner_.configure(); }
  lib::Status activate() override { return inner_.activate(); }
  lib::Status deactivate() override { return inner_.deactivate(); }
  lib::Status read(JointState& s) noexcept override {
    if (++reads == drop_at_) sim_.drop_rtde_connections();
    const lib::Status st = inner_.read(s);
    if (!st.ok() && failed_at == 0) failed_at = reads;
    return st;
  }
  lib::Status write(const JointTarget& t) noexcept override { return inner_.write(t); }
  LifecycleState state() const noexcept override { return inner_.state(); }
  ArmSafety safety() const noexcept override { return inner_.safety(); }
  lib::Status last_error() const noexcept override { return inner_.last_error(); }
  const JointLimits& limits() const noexcept override { return inner_.limits(); }
  double period_s() const noexcept override { return inner_.period_s(); }
  std::string_view name() const noexcept override { return "dropping"; }
  int reads = 0;
  int failed_at = 0;

 private:
  Arm& inner_;
  sim::UrSimController& sim_;
  int drop_at_;
};

TEST_F(ExecutorOnRtde, RtdeDroppedMidTrajectoryStopsWithinTwoCycles) {
  const Trajectory t = ramp(q0_, 0.5, 1.0, 0.008);
  DroppingArm arm(*arm_, *sim_, 60);  // about halfway
  CyclicExecutor ex(config_at(125.0));
  const ExecutionReport r = ex.run(arm, view_of(t));
  EXPECT_EQ(r.status.code(), lib::ErrorCode::kUnavailable) << r.status.to_string();
  ASSERT_GT(arm.failed_at, 0);
  EXPECT_LE(arm.failed_at - 60, 1) << "the drop at read 60 was reported at read " << arm.failed_at;
  EXPECT_EQ(r.arm_state, LifecycleState::kError);
  EXPECT_LT(r.points_streamed, t.positions.size());
  // The robot stops by its own keepalive (200 cycles here, 1.6 s).
  for (int i = 0; i < 400 && sim_->snapshot().program_running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const sim::UrSimSnapshot s = sim_->snapshot();
  EXPECT_FALSE(s.program_running);
  EXPECT_LT(s.qd_rad_s.cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(ExecutorOnRtde, TargetBeyondLimitsEndsTheRunBeforeItIsSent) {
  Trajectory t = ramp(q0_, 0.1, 0.4, 0.008);
  for (std::size_t i = 30; i < t.positions.size(); ++i) t.positions[i][2] += 0.3;  // a 0.3 rad step
  CyclicExecutor ex(config_at(125.0));
  const ExecutionReport r = ex.run(*arm_, view_of(t));
  EXPECT_EQ(r.status.code(), lib::ErrorCode::kOutOfRange) << r.status.to_string();
  EXPECT_EQ(r.points_streamed, 30u);
  EXPECT_EQ(arm_->counters().limit_refusals, 1u);
  EXPECT_EQ(r.arm_state, LifecycleState::kInactive);              // deactivated: a controlled stop
  EXPECT_LT(std::abs(sim_->snapshot().q_rad[2] - q0_[2]), 1e-9);  // joint 2 never moved
}

}  // namespace
}  // namespace cgrasp::hal::control
