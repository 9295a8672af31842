// The controller driver against the firmware node, co-simulated on the virtual bus: every
// driver phase transition and every fault path ends in a state the test checks.
#include "cgrasp/firmware_bridge/gripper_driver.hpp"

#include <gtest/gtest.h>

#include "cgrasp/firmware_bridge/gripper_cosim.hpp"
#include "cgrasp/hal/can/can_error.hpp"
#include "cgrasp/lib/alloc_probe.hpp"

namespace cgrasp::firmware_bridge {
namespace {

using hal::GripperFault;

class DriverTest : public ::testing::Test {
 protected:
  DriverTest() : sim_(config()) {}
  static GripperCoSimConfig config() {
    GripperCoSimConfig c;
    c.node.node_id = 0x10;
    c.driver.node_id = 0x10;
    return c;
  }
  void SetUp() override {
    ASSERT_TRUE(sim_.start().ok());
    ASSERT_TRUE(run_until([&] { return driver().phase() == DriverPhase::kReady; }, 2'000'000).ok());
  }
  template <typename P>
  lib::Status run_until(P p, std::uint64_t timeout_us) {
    return sim_.run_until(p, timeout_us);
  }
  GripperDriver& driver() { return sim_.driver(); }

  GripperCoSim sim_;
};

TEST_F(DriverTest, BootsConfiguresStartsAndEnables) {
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(sim_.step(1000).ok());  // a heartbeat period or two
  EXPECT_EQ(driver().node_nmt_state(), canopen::NmtState::kOperational);
  EXPECT_EQ(driver().drive_state(), cia402::DriveState::kOperationEnabled);
  EXPECT_NEAR(driver().max_width_m(), 0.085, 1e-6);
  const hal::GripperStatus s = driver().status();
  EXPECT_TRUE(s.ready);
  EXPECT_TRUE(s.feedback_available);
  EXPECT_FALSE(s.fault);
  EXPECT_NEAR(s.width_m, 0.085, 1e-6);
  EXPECT_EQ(sim_.node().objects().heartbeat_ms, 50);
  EXPECT_EQ(sim_.node().objects().force_limit_cn, 2000);
}

TEST_F(DriverTest, CloseOnObjectThenOpen) {
  sim_.node().model().set_object_width(0.05);
  ASSERT_TRUE(driver().close(15.0).ok());
  ASSERT_TRUE(run_until([&] { return driver().status().command_acknowledged; }, 100'000).ok());
  EXPECT_EQ(sim_.node().objects().force_limit_cn, 1500) << "force limit written by SDO first";
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 2'000'000).ok());
  hal::GripperStatus s = driver().status();
  EXPECT_TRUE(s.object_detected);
  EXPECT_NEAR(s.width_m, 0.05, 1e-5);
  EXPECT_GE(s.force_n, 0.9 * 15.0 - 0.01) << "done once the force reached 90 % of the limit";
  ASSERT_TRUE(driver().open().ok());
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 2'000'000).ok());
  s = driver().status();
  EXPECT_NEAR(s.width_m, 0.085, 1e-5);
  EXPECT_FALSE(s.object_detected);
  EXPECT_EQ(s.commands_sent, 2U);
}

TEST_F(DriverTest, ObjectDetectedArrivesWithTargetReached) {
  sim_.node().model().set_object_width(0.05);
  sim_.bus().drop_every(1, canopen::tpdo_cob_id(2, 0x10));  // lose every TPDO2
  ASSERT_TRUE(driver().close(15.0).ok());
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 2'000'000).ok());
  EXPECT_TRUE(driver().status().object_detected) << "statusword bit 14 travels with bit 10";
}

TEST_F(DriverTest, MoveAndRangeChecks) {
  ASSERT_TRUE(driver().move(0.03).ok());
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 2'000'000).ok());
  EXPECT_NEAR(driver().status().width_m, 0.03, 1e-5);
  EXPECT_FALSE(driver().status().object_detected);
  EXPECT_EQ(driver().move(0.2).code(), lib::ErrorCode::kOutOfRange);
  EXPECT_EQ(driver().move(-0.01).code(), lib::ErrorCode::kOutOfRange);
  EXPECT_EQ(driver().close(0.0).code(), lib::ErrorCode::kOutOfRange);
  EXPECT_EQ(driver().close(150.0).code(), lib::ErrorCode::kOutOfRange);
}

TEST_F(DriverTest, CommandWhileBusyIsQueuedLatestWins) {
  ASSERT_TRUE(driver().move(0.02).ok());
  ASSERT_TRUE(driver().move(0.06).ok());  // during the set-point handshake
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 2'000'000).ok());
  EXPECT_NEAR(driver().status().width_m, 0.06, 1e-5);
}

TEST_F(DriverTest, HeartbeatLossIsAFaultWithinThreePeriods) {
  sim_.set_node_powered(false);
  const std::uint64_t cut = sim_.now_us();
  ASSERT_TRUE(run_until([&] { return driver().status().fault; }, 1'000'000).ok());
  EXPECT_EQ(driver().status().fault_reason, GripperFault::kHeartbeatLost);
  EXPECT_LE(sim_.now_us() - cut, 3 * 50'000U);
  EXPECT_FALSE(driver().status().ready);
  EXPECT_EQ(driver().move(0.02).code(), lib::ErrorCode::kFailedPrecondition);
  // Power back: boot-up, reconfigure, ready again, counted as a recovery.
  sim_.set_node_powered(true);
  ASSERT_TRUE(run_until([&] { return driver().phase() == DriverPhase::kReady; }, 2'000'000).ok());
  EXPECT_FALSE(driver().status().fault);
  EXPECT_EQ(driver().status().recoveries, 1U);
  EXPECT_EQ(driver().counters().heartbeat_losses, 1U);
}

TEST_F(DriverTest, NodeRestartMidCloseIsReportedAndRecovered) {
  sim_.node().model().set_object_width(0.04);
  ASSERT_TRUE(driver().close(20.0).ok());
  ASSERT_TRUE(run_until([&] { return driver().status().command_acknowledged; }, 100'000).ok());
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(sim_.step(1000).ok());
  sim_.node().start();  // watchdog reset of the MCU: boot-up without a heartbeat gap
  ASSERT_TRUE(run_until([&] { return driver().status().fault; }, 100'000).ok());
  EXPECT_EQ(driver().status().fault_reason, GripperFault::kNodeRestarted);
  ASSERT_TRUE(run_until([&] { return driver().phase() == DriverPhase::kReady; }, 2'000'000).ok());
  EXPECT_EQ(driver().status().recoveries, 1U);
  ASSERT_TRUE(driver().close(20.0).ok());
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 3'000'000).ok());
  EXPECT_TRUE(driver().status().object_detected);
}

TEST_F(DriverTest, NotRespondingWhenNoNodeAnswers) {
  GripperCoSimConfig c = config();
  c.driver.node_id = 0x20;  // nobody there
  GripperCoSim lonely(c);
  ASSERT_TRUE(lonely.start().ok());
  ASSERT_TRUE(lonely.run_until([&] { return lonely.driver().status().fault; }, 1'000'000).ok());
  EXPECT_EQ(lonely.driver().status().fault_reason, GripperFault::kNotResponding);
  EXPECT_EQ(lonely.driver().phase(), DriverPhase::kResetting);
}

TEST_F(DriverTest, DroppedSetPointIsResent) {
  sim_.bus().drop_next(1, canopen::rpdo_cob_id(1, 0x10));
  ASSERT_TRUE(driver().move(0.04).ok());
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 2'000'000).ok());
  EXPECT_EQ(driver().counters().set_point_retries, 1U);
  EXPECT_NEAR(driver().status().width_m, 0.04, 1e-5);
}

TEST_F(DriverTest, LostHandshakeEndIsResent) {
  ASSERT_TRUE(driver().move(0.04).ok());                   // the set-point RPDO is on the wire now
  sim_.bus().drop_next(1, canopen::rpdo_cob_id(1, 0x10));  // lose the "bit 4 back to 0" RPDO
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 2'000'000).ok());
  EXPECT_EQ(driver().counters().set_point_retries, 1U);
  EXPECT_EQ(sim_.bus().stats().dropped_frames, 1U);
}

TEST_F(DriverTest, LostSdoAnswerIsRetried) {
  sim_.bus().drop_next(1, canopen::sdo_tx_cob_id(0x10));
  ASSERT_TRUE(driver().close(10.0).ok());
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 3'000'000).ok());
  EXPECT_EQ(sim_.node().objects().force_limit_cn, 1000);
  EXPECT_FALSE(driver().status().fault);
}

TEST_F(DriverTest, SetPointNeverAcknowledgedIsRejected) {
  sim_.bus().drop_next(100, canopen::rpdo_cob_id(1, 0x10));
  ASSERT_TRUE(driver().move(0.04).ok());
  ASSERT_TRUE(run_until([&] { return driver().status().fault; }, 2'000'000).ok());
  EXPECT_EQ(driver().status().fault_reason, GripperFault::kCommandRejected);
  EXPECT_TRUE(driver().status().ready) << "the link is fine; the next command may work";
}

TEST_F(DriverTest, DeviceFaultIsReportedAndReset) {
  sim_.node().inject_fault(canopen::emcy_code::kOverCurrent);
  ASSERT_TRUE(run_until([&] { return driver().status().fault; }, 200'000).ok());
  EXPECT_EQ(driver().status().fault_reason, GripperFault::kDeviceFault);
  EXPECT_EQ(driver().status().device_error_code, canopen::emcy_code::kOverCurrent);
  for (int i = 0; i < 600; ++i) ASSERT_TRUE(sim_.step(1000).ok());
  EXPECT_TRUE(driver().status().fault) << "fault reset refused while the cause persists";
  sim_.node().clear_fault();
  ASSERT_TRUE(run_until([&] { return driver().phase() == DriverPhase::kReady; }, 2'000'000).ok());
  EXPECT_FALSE(driver().status().fault);
  EXPECT_EQ(driver().status().device_error_code, 0) << "EMCY 0x0000 after the reset";
  EXPECT_GE(driver().counters().fault_resets, 1U);
}

TEST_F(DriverTest, BusOffSilencesThenResynchronises) {
  sim_.bus().inject(hal::can::make_bus_off_frame());
  ASSERT_TRUE(sim_.step(1000).ok());
  EXPECT_EQ(driver().phase(), DriverPhase::kBusOff);
  EXPECT_EQ(driver().status().fault_reason, GripperFault::kBusOff);
  const auto tx_before = sim_.driver_endpoint().stats().tx_frames;
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(sim_.step(1000).ok());
  EXPECT_EQ(sim_.driver_endpoint().stats().tx_frames, tx_before) << "nothing sent while bus-off";
  sim_.bus().inject(hal::can::make_restarted_frame());
  ASSERT_TRUE(run_until([&] { return driver().phase() == DriverPhase::kReady; }, 2'000'000).ok());
  EXPECT_FALSE(driver().status().fault);
  EXPECT_EQ(driver().status().recoveries, 1U);
}

TEST_F(DriverTest, UserSdoAbortForUnknownObject) {
  ASSERT_TRUE(driver().start_user_upload(0x2FFF, 0).ok());
  ASSERT_TRUE(run_until([&] { return driver().user_sdo_state() != SdoClient::State::kBusy; }, 500'000).ok());
  EXPECT_EQ(driver().user_sdo_state(), SdoClient::State::kAborted);
  EXPECT_EQ(driver().user_sdo_abort(), canopen::sdo_abort::kNoObject);
  EXPECT_TRUE(driver().status().ready) << "an abort is an answer, not a fault";
  ASSERT_TRUE(driver().start_user_upload(0x2005, 0).ok());
  ASSERT_TRUE(run_until([&] { return driver().user_sdo_state() != SdoClient::State::kBusy; }, 500'000).ok());
  EXPECT_EQ(driver().user_sdo_state(), SdoClient::State::kDone);
  EXPECT_EQ(driver().user_sdo_value(), 85000U);
}

TEST_F(DriverTest, DeactivateLeavesTheNodePreOperational) {
  ASSERT_TRUE(driver().deactivate().ok());
  EXPECT_EQ(driver().state(), hal::LifecycleState::kInactive);
  // The co-simulation steps the node first, then the driver, which now refuses to run.
  EXPECT_EQ(sim_.step(1000).code(), lib::ErrorCode::kFailedPrecondition);
  EXPECT_EQ(sim_.node().nmt_state(), canopen::NmtState::kPreOperational);
}

TEST_F(DriverTest, CycleDoesNotAllocate) {
  sim_.node().model().set_object_width(0.05);
  lib::AllocationProbe probe;
  ASSERT_TRUE(driver().close(20.0).ok());
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 2'000'000).ok());
  ASSERT_TRUE(driver().open().ok());
  ASSERT_TRUE(run_until([&] { return driver().status().motion_done; }, 2'000'000).ok());
  EXPECT_EQ(probe.allocations(), 0U);
}

TEST(DriverConfig, RejectsBadSettings) {
  hal::can::VirtualCanBus bus;
  auto ep = bus.endpoint();
  GripperDriverConfig c;
  c.node_id = 0;
  GripperDriver d(*ep, c);
  EXPECT_EQ(d.configure().code(), lib::ErrorCode::kInvalidArgument);
  GripperDriverConfig slow;
  slow.heartbeat_timeout_us = 4 * 50'000;
  GripperDriver d2(*ep, slow);
  EXPECT_EQ(d2.configure().code(), lib::ErrorCode::kInvalidArgument) << "must detect within 3 periods";
  GripperDriver d3(*ep, GripperDriverConfig{});
  EXPECT_EQ(d3.open().code(), lib::ErrorCode::kFailedPrecondition);
}

// CiA 302-2 boot-up: a CiA 301 node on the gripper's id that is not the configured gripper.
GripperCoSimConfig node_reporting(const gripper::Identity& identity) {
  GripperCoSimConfig c;
  c.node.node_id = 0x10;
  c.node.identity = identity;
  c.driver.node_id = 0x10;
  c.driver.fault_retry_us = 100'000;
  return c;
}

// Runs until the driver refuses the node, then 2 s more: the refusal is latched, the node is
// never reset again nor started.
void expect_refused(GripperCoSim& sim, const char* message) {
  ASSERT_TRUE(sim.start().ok());
  ASSERT_TRUE(sim.run_until([&] { return sim.driver().phase() == DriverPhase::kRefused; }, 3'000'000).ok())
      << to_string(sim.driver().phase());
  EXPECT_EQ(sim.driver().status().fault_reason, GripperFault::kWrongDevice);
  EXPECT_FALSE(sim.driver().status().ready);
  EXPECT_EQ(sim.driver().boot_error().code(), lib::ErrorCode::kNotFound);
  EXPECT_EQ(sim.driver().boot_error().message(), message);
  EXPECT_EQ(sim.driver().counters().identity_mismatches, 3U) << "the first read and identity_retries = 2 more";
  const std::uint32_t boot_ups = sim.node().counters().boot_ups;
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(sim.step(1000).ok());
  EXPECT_EQ(sim.node().counters().boot_ups, boot_ups) << "no reset after the refusal";
  EXPECT_EQ(boot_ups, 2U) << "power-on and the driver's one NMT reset";
  EXPECT_EQ(sim.driver().phase(), DriverPhase::kRefused);
  EXPECT_EQ(sim.node().nmt_state(), canopen::NmtState::kPreOperational) << "never started";
  EXPECT_EQ(sim.driver().status().commands_sent, 0U);
}

TEST(DriverBootUp, NodeThatIsNotCia402IsRefusedWithTheDeviceTypeRead) {
  gripper::Identity io_module = gripper::kFirmwareIdentity;
  io_module.device_type = 0x000F0191;  // CiA 401, a generic I/O module
  GripperCoSim sim(node_reporting(io_module));
  expect_refused(sim, "gripper node 16: 0x1000 device type 0x000F0191 is not CiA 402 (low word 0x0192)");
}

TEST(DriverBootUp, SomeoneElsesIdentityIsRefusedNamingTheObject) {
  gripper::Identity other = gripper::kFirmwareIdentity;
  other.product_code = 0x12345678;
  GripperCoSim sim(node_reporting(other));
  expect_refused(sim, "gripper node 16: 0x1018:2 product code 0x12345678, expected 0x43475250");
}

TEST(DriverBootUp, VendorRevisionAndSerialAreComparedWhenConfigured) {
  gripper::Identity ours = gripper::kFirmwareIdentity;
  ours.vendor_id = 0x0000ABCD;
  ours.serial = 7;
  {
    GripperCoSimConfig c = node_reporting(ours);
    c.driver.expected_identity = ours;
    c.driver.expected_identity.vendor_id = 0x0000ABCE;
    GripperCoSim sim(c);
    expect_refused(sim, "gripper node 16: 0x1018:1 vendor id 0x0000ABCD, expected 0x0000ABCE");
  }
  {
    GripperCoSimConfig c = node_reporting(ours);
    c.driver.expected_identity = ours;
    c.driver.expected_identity.revision = 0x00020000;
    GripperCoSim sim(c);
    expect_refused(sim, "gripper node 16: 0x1018:3 revision 0x00010000, expected 0x00020000");
  }
  {
    GripperCoSimConfig c = node_reporting(ours);
    c.driver.expected_identity = ours;
    c.driver.expected_identity.serial = 8;
    GripperCoSim sim(c);
    expect_refused(sim, "gripper node 16: 0x1018:4 serial number 0x00000007, expected 0x00000008");
  }
}

TEST(DriverBootUp, TheConfiguredGripperBoots) {
  gripper::Identity ours = gripper::kFirmwareIdentity;
  ours.vendor_id = 0x0000ABCD;
  ours.serial = 7;
  GripperCoSimConfig c = node_reporting(ours);
  c.driver.expected_identity = ours;
  GripperCoSim sim(c);
  ASSERT_TRUE(sim.start().ok());
  ASSERT_TRUE(sim.run_until([&] { return sim.driver().phase() == DriverPhase::kReady; }, 2'000'000).ok());
  EXPECT_TRUE(sim.driver().boot_error().ok());
  EXPECT_EQ(sim.driver().counters().identity_mismatches, 0U);
  EXPECT_FALSE(sim.driver().status().fault);
}

TEST(DriverBootUp, OneCorruptedReadIsReadAgainNotRefused) {
  GripperCoSimConfig c = node_reporting(gripper::kFirmwareIdentity);
  c.driver.identity_retries = 2;
  GripperCoSim sim(c);
  ASSERT_TRUE(sim.start().ok());
  // The first 0x1018:2 answer never arrives: an SDO timeout, retried as any configuration step.
  sim.bus().drop_next(1, canopen::sdo_tx_cob_id(0x10));
  ASSERT_TRUE(sim.run_until([&] { return sim.driver().phase() == DriverPhase::kReady; }, 3'000'000).ok());
  EXPECT_TRUE(sim.driver().boot_error().ok());
}

}  // namespace
}  // namespace cgrasp::firmware_bridge
