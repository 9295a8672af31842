// UrRtdeArm against the simulated controller over loopback TCP: lifecycle, streaming, limits
// refused before sending, the watchdog, safety stops surfaced, connection loss (closed and
// silent) detected within two cycles and recovered by configure(), and zero allocations in
// read()/write().
#include "cgrasp/hal/ur/ur_rtde_arm.hpp"

#include <gtest/gtest.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "cgrasp/hal/sim/ur_sim_controller.hpp"
#include "cgrasp/lib/alloc_probe.hpp"

namespace cgrasp::hal::ur {
namespace {

// Sleeps to absolute deadlines one period apart, as the control loop does.
class Ticker {
 public:
  explicit Ticker(double period_s) : period_ns_(static_cast<long>(period_s * 1e9)) {
    clock_gettime(CLOCK_MONOTONIC, &next_);
  }
  // Like the executor: a wake-up a period late restarts the schedule (no catch-up burst).
  void wait() {
    next_.tv_nsec += period_ns_;
    while (next_.tv_nsec >= 1'000'000'000) {
      next_.tv_nsec -= 1'000'000'000;
      ++next_.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr);
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long late_ns = (now.tv_sec - next_.tv_sec) * 1'000'000'000L + (now.tv_nsec - next_.tv_nsec);
    if (late_ns >= period_ns_) next_ = now;
  }

 private:
  long period_ns_;
  timespec next_{};
};

class UrRtdeArmTest : public ::testing::Test {
 protected:
  // 125 Hz (CB3 rate): the machine running the tests is shared (2 cores, often heavily
  // loaded), and 8 ms periods leave room. Tests that do not measure loss detection allow long
  // stalls (kTolerant: 1.6 s without data, robot keepalive alike), so a descheduled thread does
  // not fail them; the detection tests run the simulated robot under SCHED_FIFO when allowed.
  static constexpr int kTolerant = 200;
  void start(double rate_hz = 125.0, int timeout_cycles = kTolerant) {
    sim::UrSimConfig sc;
    sc.control_rate_hz = rate_hz;
    if (timeout_cycles < kTolerant) sc.realtime_priority = 60;
    auto s = sim::UrSimController::start(sc);
    ASSERT_TRUE(s.ok()) << s.status().to_string();
    sim_ = std::move(s).value();
    UrRtdeConfig c = sim_->backend_config();
    c.connection_timeout_cycles = timeout_cycles;
    c.servo.keepalive_cycles = std::max(c.servo.keepalive_cycles, timeout_cycles);
    arm_ = std::make_unique<UrRtdeArm>(c);
  }
  void activate() {
    const lib::Status c = arm_->configure();
    ASSERT_TRUE(c.ok()) << c.to_string();
    const lib::Status a = arm_->activate();
    ASSERT_TRUE(a.ok()) << a.to_string();
    ASSERT_EQ(arm_->state(), LifecycleState::kActive);
  }
  std::unique_ptr<sim::UrSimController> sim_;
  std::unique_ptr<UrRtdeArm> arm_;
};

TEST_F(UrRtdeArmTest, StreamsATrajectoryThatTheRobotTracks) {
  start();
  activate();
  Ticker tick(arm_->period_s());
  JointState s;
  ASSERT_TRUE(arm_->read(s).ok());
  const lib::Vector6 q0 = s.q_rad;
  // 0.5 s of a smooth move of joint 0 by 0.2 rad (cosine ramp, well inside the limits).
  const int n = static_cast<int>(0.5 / arm_->period_s());
  lib::Vector6 q = q0;
  for (int k = 1; k <= n; ++k) {
    q[0] = q0[0] + 0.1 * (1.0 - std::cos(M_PI * k / n));
    const lib::Status w = arm_->write(JointTarget{q});
    ASSERT_TRUE(w.ok()) << "cycle " << k << ": " << w.to_string();
    tick.wait();
    const lib::Status r = arm_->read(s);
    ASSERT_TRUE(r.ok()) << "cycle " << k << ": " << r.to_string();
  }
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(arm_->write(JointTarget{q}).ok());
    tick.wait();
    ASSERT_TRUE(arm_->read(s).ok());
  }
  EXPECT_NEAR(s.q_rad[0], q0[0] + 0.2, 1e-6);
  EXPECT_NEAR(sim_->snapshot().q_rad[0], q0[0] + 0.2, 1e-6);
  EXPECT_TRUE(s.program_running);
  EXPECT_GE(arm_->counters().targets_sent, static_cast<std::uint64_t>(n));
  // Both sides agree: the controller's actual_TCP_pose and the backend's forward kinematics.
  EXPECT_GT(arm_->tcp_pose().head<3>().norm(), 0.1);
  EXPECT_LE(arm_->counters().max_tcp_disagreement_m, 1e-3);
  const lib::Status d = arm_->deactivate();
  ASSERT_TRUE(d.ok()) << d.to_string();
  EXPECT_EQ(arm_->state(), LifecycleState::kInactive);
  EXPECT_FALSE(sim_->snapshot().program_running);
}

// A backend configured with a TCP the robot does not have refuses to drive it, naming the
// field and the distance.
TEST_F(UrRtdeArmTest, ATcpPoseThatDisagreesWithTheKinematicsIsAFault) {
  start();
  UrRtdeConfig c = arm_->config();
  c.tcp_in_flange << 0.0, 0.0, 0.1, 0.0, 0.0, 0.0;  // 10 cm ahead of the flange; the robot's TCP is the flange
  arm_ = std::make_unique<UrRtdeArm>(c);
  ASSERT_TRUE(arm_->configure().ok());
  JointState s;
  const lib::Status r = arm_->read(s);
  EXPECT_EQ(r.code(), lib::ErrorCode::kDeviceFault) << r.to_string();
  EXPECT_NE(r.message().find("actual_TCP_pose"), std::string_view::npos) << r.to_string();
  EXPECT_NEAR(arm_->tcp_disagreement_m(), 0.1, 1e-6);
  EXPECT_EQ(arm_->state(), LifecycleState::kError);
}

TEST_F(UrRtdeArmTest, TargetsBeyondLimitsAreRefusedBeforeSending) {
  start();
  activate();
  JointState s;
  ASSERT_TRUE(arm_->read(s).ok());
  const lib::Vector6 q0 = s.q_rad;
  const std::uint64_t sent_before = arm_->counters().targets_sent;

  lib::Vector6 too_far = q0;
  too_far[1] = 7.0;  // beyond +2 pi
  EXPECT_EQ(arm_->write(JointTarget{too_far}).code(), lib::ErrorCode::kOutOfRange);
  lib::Vector6 too_fast = q0;
  too_fast[2] += 0.05;  // 0.05 rad in 8 ms = 6.25 rad/s > pi
  const lib::Status fast = arm_->write(JointTarget{too_fast});
  EXPECT_EQ(fast.code(), lib::ErrorCode::kOutOfRange);
  EXPECT_NE(fast.message().find("velocity"), std::string_view::npos) << fast.to_string();
  lib::Vector6 too_sudden = q0;
  too_sudden[3] += 0.01;  // 1.25 rad/s from rest in one period = 156 rad/s^2 > 15
  const lib::Status sudden = arm_->write(JointTarget{too_sudden});
  EXPECT_EQ(sudden.code(), lib::ErrorCode::kOutOfRange);
  EXPECT_NE(sudden.message().find("acceleration"), std::string_view::npos) << sudden.to_string();
  lib::Vector6 nan = q0;
  nan[4] = std::nan("");
  EXPECT_EQ(arm_->write(JointTarget{nan}).code(), lib::ErrorCode::kInvalidArgument);

  EXPECT_EQ(arm_->counters().limit_refusals, 4u);
  EXPECT_EQ(arm_->counters().targets_sent, sent_before);  // nothing left the process
  // The robot never saw them: it holds the measured position.
  Ticker tick(arm_->period_s());
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(arm_->write(JointTarget{q0}).ok());
    tick.wait();
    ASSERT_TRUE(arm_->read(s).ok());
  }
  EXPECT_LT((s.q_target_rad - q0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((sim_->snapshot().q_rad - q0).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(UrRtdeArmTest, ConnectionDropIsDetectedWithinTwoCyclesAndRecovered) {
  start();
  activate();
  Ticker tick(arm_->period_s());
  JointState s;
  ASSERT_TRUE(arm_->read(s).ok());
  lib::Vector6 q = s.q_rad;
  for (int k = 0; k < 20; ++k) {
    q[0] += 0.0002 * k / 20.0;  // a gentle acceleration
    ASSERT_TRUE(arm_->write(JointTarget{q}).ok());
    tick.wait();
    ASSERT_TRUE(arm_->read(s).ok());
  }
  sim_->drop_rtde_connections();
  int cycles = 0;
  lib::Status r;
  while (cycles < 10) {
    ++cycles;
    tick.wait();
    r = arm_->read(s);
    if (!r.ok()) break;
    (void)arm_->write(JointTarget{q});
  }
  EXPECT_LE(cycles, 2) << "connection loss noticed after " << cycles << " cycles";
  EXPECT_EQ(r.code(), lib::ErrorCode::kUnavailable) << r.to_string();
  EXPECT_EQ(arm_->state(), LifecycleState::kError);
  EXPECT_EQ(arm_->counters().connection_losses, 1u);
  EXPECT_EQ(arm_->write(JointTarget{q}).code(), lib::ErrorCode::kUnavailable);

  // The robot side stops on its own: the keepalive sequence stopped changing.
  for (int k = 0; k < 2 * kTolerant + 100 && sim_->snapshot().program_running; ++k) tick.wait();
  EXPECT_FALSE(sim_->snapshot().program_running);

  // Recovery: configure() reconnects, activate() restarts the program.
  activate();
  ASSERT_TRUE(arm_->read(s).ok());
  ASSERT_TRUE(arm_->write(JointTarget{s.q_rad}).ok());
}

TEST_F(UrRtdeArmTest, SilentLinkIsDetectedWithinTwoCycles) {
  start(125.0, 2);
  activate();
  Ticker tick(arm_->period_s());
  JointState s;
  ASSERT_TRUE(arm_->read(s).ok());
  const lib::Vector6 q = s.q_rad;
  for (int k = 0; k < 5; ++k) {  // steady state first
    ASSERT_TRUE(arm_->write(JointTarget{q}).ok());
    tick.wait();
    ASSERT_TRUE(arm_->read(s).ok());
  }
  sim_->set_output_silence(true);
  std::uint64_t last_sample = s.sample;
  int cycles_since_last_sample = 0;
  lib::Status r;
  for (int k = 0; k < 20; ++k) {
    (void)arm_->write(JointTarget{q});
    tick.wait();
    r = arm_->read(s);
    if (s.sample != last_sample) {
      last_sample = s.sample;
      cycles_since_last_sample = 0;
    } else {
      ++cycles_since_last_sample;
    }
    if (!r.ok()) break;
  }
  EXPECT_EQ(r.code(), lib::ErrorCode::kUnavailable) << r.to_string();
  // Two read()s in a row without a data package is the rule; a read that already missed one
  // before the silence began counts toward it.
  EXPECT_GE(cycles_since_last_sample, 1);
  EXPECT_LE(cycles_since_last_sample, 2);
  EXPECT_EQ(arm_->state(), LifecycleState::kError);
}

TEST_F(UrRtdeArmTest, WatchdogHoldsThenStops) {
  start();
  activate();
  Ticker tick(arm_->period_s());
  JointState s;
  const int stop_after = arm_->config().watchdog.stop_after_cycles;
  lib::Status r;
  int cycles = 0;
  while (cycles < stop_after + 5) {
    ++cycles;
    tick.wait();
    r = arm_->read(s);  // no write(): the target goes stale
    if (!r.ok()) break;
  }
  EXPECT_EQ(r.code(), lib::ErrorCode::kTimeout) << r.to_string();
  EXPECT_EQ(cycles, stop_after);
  EXPECT_EQ(arm_->counters().watchdog_holds,
            static_cast<std::uint64_t>(stop_after - arm_->config().watchdog.hold_after_cycles));
  EXPECT_EQ(arm_->counters().watchdog_stops, 1u);
  EXPECT_EQ(arm_->state(), LifecycleState::kError);
  for (int k = 0; k < 100 && sim_->snapshot().program_running; ++k) tick.wait();
  EXPECT_FALSE(sim_->snapshot().program_running);  // the stop command ended the program
}

TEST_F(UrRtdeArmTest, ProtectiveAndEmergencyStopsAreSurfaced) {
  start();
  activate();
  Ticker tick(arm_->period_s());
  JointState s;
  ASSERT_TRUE(arm_->read(s).ok());
  sim_->inject_protective_stop();
  lib::Status r;
  for (int k = 0; k < 10 && r.ok(); ++k) {
    (void)arm_->write(JointTarget{s.q_rad});
    tick.wait();
    r = arm_->read(s);
  }
  EXPECT_EQ(r.code(), lib::ErrorCode::kDeviceFault) << r.to_string();
  EXPECT_EQ(arm_->safety(), ArmSafety::kProtectiveStop);
  EXPECT_EQ(arm_->state(), LifecycleState::kError);

  // Reconnected but still stopped: activate() is refused.
  ASSERT_TRUE(arm_->configure().ok());
  EXPECT_EQ(arm_->activate().code(), lib::ErrorCode::kDeviceFault);

  sim_->clear_safety_stop();
  sim_->inject_emergency_stop();
  ASSERT_TRUE(arm_->configure().ok());
  r = lib::Status::ok_status();
  for (int k = 0; k < 10 && r.ok(); ++k) {
    tick.wait();
    r = arm_->read(s);
  }
  EXPECT_EQ(r.code(), lib::ErrorCode::kDeviceFault);
  EXPECT_EQ(arm_->safety(), ArmSafety::kEmergencyStop);

  sim_->clear_safety_stop();
  activate();
  EXPECT_EQ(arm_->safety(), ArmSafety::kNormal);
}

TEST_F(UrRtdeArmTest, ReadAndWriteMakeNoHeapAllocation) {
  start(500.0);
  activate();
  Ticker tick(arm_->period_s());
  JointState s;
  ASSERT_TRUE(arm_->read(s).ok());
  lib::Vector6 q = s.q_rad;
  lib::AllocationProbe probe;
  lib::Status first_error;
  for (int k = 0; k < 250 && first_error.ok(); ++k) {
    q[5] += 1e-6;
    first_error = arm_->write(JointTarget{q});
    tick.wait();
    if (first_error.ok()) first_error = arm_->read(s);
  }
  const std::uint64_t allocations = probe.allocations();
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(first_error.ok()) << first_error.to_string() << " (missed samples " << arm_->counters().missed_samples
                                << ")";
}

TEST(UrRtdeArmConfig, ValidateNamesTheBadSetting) {
  UrRtdeConfig c;
  EXPECT_TRUE(validate(c).ok());
  c.robot_address = "robot.local";
  EXPECT_EQ(validate(c).code(), lib::ErrorCode::kInvalidArgument);
  c = UrRtdeConfig{};
  c.frequency_hz = 1000.0;
  EXPECT_EQ(validate(c).code(), lib::ErrorCode::kInvalidArgument);
  c = UrRtdeConfig{};
  c.watchdog.stop_after_cycles = c.watchdog.hold_after_cycles;
  EXPECT_EQ(validate(c).code(), lib::ErrorCode::kInvalidArgument);
}

// A controller with every RTDE slot taken says so in a text message and closes: the error of
// configure() carries what it said, not only the reset connection.
TEST(UrRtdeArmConfig, AControllerWithNoFreeSlotIsNamedByWhatItSaid) {
  sim::UrSimConfig sc;
  sc.max_rtde_clients = 1;
  auto sim = sim::UrSimController::start(sc);
  ASSERT_TRUE(sim.ok()) << sim.status().to_string();
  UrRtdeArm first((*sim)->backend_config());
  ASSERT_TRUE(first.configure().ok());
  UrRtdeArm second((*sim)->backend_config());
  const lib::Status s = second.configure();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("after the controller said: connection refused: 1 RTDE clients are connected"),
            std::string_view::npos)
      << s.to_string();
  EXPECT_EQ(second.state(), LifecycleState::kError);
}

TEST(UrRtdeArmConfig, NothingListeningIsUnavailable) {
  UrRtdeConfig c;
  c.rtde_port = 1;  // nothing listens on port 1 on loopback
  UrRtdeArm arm(c);
  const lib::Status s = arm.configure();
  EXPECT_EQ(s.code(), lib::ErrorCode::kUnavailable) << s.to_string();
  EXPECT_EQ(arm.state(), LifecycleState::kError);
}

}  // namespace
}  // namespace cgrasp::hal::ur
