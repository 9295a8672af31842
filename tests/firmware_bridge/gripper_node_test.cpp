// The firmware node on the virtual bus, talked to with raw CANopen frames as an independent
// master would.
#include "cgrasp/firmware_bridge/firmware/gripper_node.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "cgrasp/firmware_bridge/firmware/node_host.hpp"
#include "cgrasp/hal/can/virtual_can_bus.hpp"
#include "cgrasp/lib/alloc_probe.hpp"

namespace cgrasp::firmware_bridge::firmware {
namespace {

using canopen::CanFrame;
using cia402::DriveState;
constexpr std::uint8_t kId = 0x10;

class NodeTest : public ::testing::Test {
 protected:
  NodeTest()
      : bus_(options()),
        node_ep_(bus_.endpoint()),
        master_(bus_.endpoint()),
        port_(*node_ep_),
        node_(GripperNodeConfig{kId, {}}, port_),
        host_(*node_ep_, node_) {
    EXPECT_TRUE(node_ep_->configure(node_bus_options(kId)).ok());
    EXPECT_TRUE(node_ep_->activate().ok());
    EXPECT_TRUE(master_->configure({}).ok());
    EXPECT_TRUE(master_->activate().ok());
    node_.start();
  }
  static hal::can::VirtualCanBusOptions options() {
    hal::can::VirtualCanBusOptions o;
    o.clock = hal::can::VirtualCanBusOptions::Clock::kManual;
    return o;
  }
  // Sends from the master, steps the node dt_us at a time, returns what came back.
  std::vector<CanFrame> exchange(const CanFrame* request, std::uint32_t total_us = 1000, std::uint32_t dt_us = 1000) {
    if (request != nullptr) {
      EXPECT_TRUE(master_->send(*request).ok());
    }
    std::vector<CanFrame> out;
    for (std::uint32_t t = 0; t < total_us; t += dt_us) {
      bus_.advance(lib::Microseconds(dt_us));
      EXPECT_TRUE(host_.step(dt_us).ok());
      CanFrame f;
      while (master_->receive(f).value()) out.push_back(f);
    }
    return out;
  }
  std::vector<CanFrame> send(const CanFrame& f, std::uint32_t total_us = 1000) { return exchange(&f, total_us); }
  static const CanFrame* find(const std::vector<CanFrame>& frames, std::uint32_t id) {
    for (const CanFrame& f : frames) {
      if (f.id() == id) return &f;
    }
    return nullptr;
  }
  void enable() {
    (void)send(canopen::encode_nmt(canopen::NmtCommand::kStart, kId));
    for (std::uint16_t cw : {cia402::controlword::kShutdown, cia402::controlword::kEnableOperation}) {
      (void)send(gripper::encode_rpdo1(kId, {cw, node_.objects().position_actual_um}));
    }
    ASSERT_EQ(node_.drive_state(), DriveState::kOperationEnabled);
  }

  hal::can::VirtualCanBus bus_;
  std::unique_ptr<hal::can::VirtualCanEndpoint> node_ep_, master_;
  CanBusPort port_;
  GripperNode node_;
  NodeHost host_;
};

TEST_F(NodeTest, BootsIntoPreOperationalWithABootUpMessage) {
  CanFrame f;
  ASSERT_TRUE(master_->receive(f).value());
  EXPECT_EQ(f.id(), 0x710U);
  EXPECT_EQ(f.len, 1);
  EXPECT_EQ(f.data[0], 0x00);
  EXPECT_EQ(node_.nmt_state(), canopen::NmtState::kPreOperational);
  // Heartbeats every 50 ms with state 0x7F; no PDOs before operational.
  const auto frames = exchange(nullptr, 120'000);
  int heartbeats = 0;
  for (const CanFrame& x : frames) {
    EXPECT_NE(x.id() & 0x780U, 0x180U) << "no TPDO in pre-operational";
    if (x.id() == 0x710U) {
      ++heartbeats;
      EXPECT_EQ(x.data[0], 0x7F);
    }
  }
  EXPECT_EQ(heartbeats, 2);
}

TEST_F(NodeTest, NmtStatesAndResets) {
  auto frames = send(canopen::encode_nmt(canopen::NmtCommand::kStart, kId));
  EXPECT_EQ(node_.nmt_state(), canopen::NmtState::kOperational);
  EXPECT_NE(find(frames, 0x190), nullptr) << "TPDO1 on entering operational";
  (void)send(canopen::encode_nmt(canopen::NmtCommand::kStop, 0));  // broadcast
  EXPECT_EQ(node_.nmt_state(), canopen::NmtState::kStopped);
  frames = send(canopen::encode_sdo_upload_request(kId, 0x1000, 0));
  EXPECT_EQ(find(frames, 0x590), nullptr) << "no SDO in stopped";
  (void)send(canopen::encode_nmt(canopen::NmtCommand::kStart, kId + 1));  // another node
  EXPECT_EQ(node_.nmt_state(), canopen::NmtState::kStopped);
  frames = send(canopen::encode_nmt(canopen::NmtCommand::kResetCommunication, kId));
  ASSERT_NE(find(frames, 0x710), nullptr);
  EXPECT_EQ(find(frames, 0x710)->data[0], 0x00);
  EXPECT_EQ(node_.nmt_state(), canopen::NmtState::kPreOperational);
  (void)send(canopen::encode_nmt(canopen::NmtCommand::kEnterPreOperational, kId));
  frames = send(canopen::encode_nmt(canopen::NmtCommand::kResetNode, kId));
  EXPECT_NE(find(frames, 0x710), nullptr);
  EXPECT_EQ(node_.counters().boot_ups, 3U);
}

TEST_F(NodeTest, SdoServerAnswersAndAborts) {
  auto frames = send(canopen::encode_sdo_upload_request(kId, 0x1000, 0));
  const CanFrame* r = find(frames, 0x590);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->data[0], 0x43);
  EXPECT_EQ(canopen::get_u32(&r->data[4]), 0x00020192U);
  frames = send(canopen::encode_sdo_download(kId, 0x1017, 0, 100, 2));
  ASSERT_NE(find(frames, 0x590), nullptr);
  EXPECT_EQ(find(frames, 0x590)->data[0], 0x60);
  EXPECT_EQ(node_.objects().heartbeat_ms, 100);
  frames = send(canopen::encode_sdo_upload_request(kId, 0x2FFF, 0));  // unknown object
  r = find(frames, 0x590);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->data[0], 0x80);
  EXPECT_EQ(canopen::get_u16(&r->data[1]), 0x2FFF);
  EXPECT_EQ(canopen::get_u32(&r->data[4]), canopen::sdo_abort::kNoObject);
  frames = send(canopen::encode_sdo_download(kId, 0x6041, 0, 0, 2));
  EXPECT_EQ(canopen::get_u32(&find(frames, 0x590)->data[4]), canopen::sdo_abort::kReadOnly);
  CanFrame segmented = canopen::encode_sdo_download(kId, 0x2001, 0, 4, 4);
  segmented.data[0] = 0x21;
  frames = send(segmented);
  EXPECT_EQ(canopen::get_u32(&find(frames, 0x590)->data[4]), canopen::sdo_abort::kCommandSpecifier);
  CanFrame short_sdo = canopen::encode_sdo_upload_request(kId, 0x1000, 0);
  short_sdo.len = 3;
  frames = send(short_sdo);
  EXPECT_EQ(find(frames, 0x590), nullptr) << "DLC != 8 is ignored, as CANopenNode does";
  EXPECT_EQ(node_.counters().sdo_malformed, 1U);
}

TEST_F(NodeTest, RpdoLengthErrorsRaiseEmcy) {
  (void)send(canopen::encode_nmt(canopen::NmtCommand::kStart, kId));
  CanFrame short_pdo = gripper::encode_rpdo1(kId, {0x06, 0});
  short_pdo.len = 2;
  auto frames = send(short_pdo);
  const CanFrame* e = find(frames, 0x090);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(canopen::get_u16(&e->data[0]), canopen::emcy_code::kPdoLength);
  EXPECT_EQ(node_.drive_state(), DriveState::kSwitchOnDisabled) << "not processed";
  CanFrame long_pdo = gripper::encode_rpdo1(kId, {0x06, 0});
  long_pdo.len = 8;
  frames = send(long_pdo);
  ASSERT_NE(find(frames, 0x090), nullptr);
  EXPECT_EQ(canopen::get_u16(&find(frames, 0x090)->data[0]), canopen::emcy_code::kPdoLengthExceeded);
  EXPECT_EQ(node_.drive_state(), DriveState::kReadyToSwitchOn) << "first 6 bytes used";
}

TEST_F(NodeTest, Cia402SequenceAndSetPointHandshake) {
  (void)send(canopen::encode_nmt(canopen::NmtCommand::kStart, kId));
  EXPECT_EQ(node_.drive_state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(node_.objects().statusword & 0x4F, 0x40);
  (void)send(gripper::encode_rpdo1(kId, {0x06, 85000}));
  EXPECT_EQ(node_.drive_state(), DriveState::kReadyToSwitchOn);
  (void)send(gripper::encode_rpdo1(kId, {0x07, 85000}));
  EXPECT_EQ(node_.drive_state(), DriveState::kSwitchedOn);
  (void)send(gripper::encode_rpdo1(kId, {0x0F, 85000}));
  EXPECT_EQ(node_.drive_state(), DriveState::kOperationEnabled);
  EXPECT_EQ(node_.objects().statusword & 0x6F, 0x27);
  // New set-point: acknowledged in the statusword, then released.
  auto frames = send(gripper::encode_rpdo1(kId, {0x3F, 30000}));
  ASSERT_NE(find(frames, 0x190), nullptr);
  EXPECT_NE(node_.objects().statusword & cia402::statusword::kSetPointAcknowledge, 0);
  EXPECT_EQ(node_.objects().statusword & cia402::statusword::kTargetReached, 0);
  (void)send(gripper::encode_rpdo1(kId, {0x0F, 30000}), 2'000'000);
  EXPECT_EQ(node_.objects().statusword & cia402::statusword::kSetPointAcknowledge, 0);
  EXPECT_NE(node_.objects().statusword & cia402::statusword::kTargetReached, 0);
  EXPECT_NEAR(node_.objects().position_actual_um, 30000, 1);
  // Quick stop (11, then 12 when stopped), disable voltage.
  (void)send(gripper::encode_rpdo1(kId, {0x02, 30000}));
  EXPECT_EQ(node_.drive_state(), DriveState::kSwitchOnDisabled);
}

TEST_F(NodeTest, FaultEmcyAndFaultReset) {
  enable();
  node_.inject_fault(canopen::emcy_code::kOverCurrent);
  auto frames = exchange(nullptr, 2000);
  const CanFrame* e = find(frames, 0x090);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(canopen::get_u16(&e->data[0]), 0x2310);
  EXPECT_EQ(e->data[2] & 0x03, 0x03);
  EXPECT_EQ(node_.drive_state(), DriveState::kFault);
  (void)send(gripper::encode_rpdo1(kId, {0x80, 0}));
  EXPECT_EQ(node_.drive_state(), DriveState::kFault) << "cause still present";
  node_.clear_fault();
  (void)send(gripper::encode_rpdo1(kId, {0x00, 0}));
  frames = send(gripper::encode_rpdo1(kId, {0x80, 0}));
  EXPECT_EQ(node_.drive_state(), DriveState::kSwitchOnDisabled);
  ASSERT_NE(find(frames, 0x090), nullptr);
  EXPECT_EQ(canopen::get_u16(&find(frames, 0x090)->data[0]), 0x0000) << "error reset EMCY";
}

TEST_F(NodeTest, ProcessDoesNotAllocate) {
  enable();
  lib::AllocationProbe probe;
  ASSERT_TRUE(master_->send(gripper::encode_rpdo1(kId, {0x1F, 0})).ok());
  ASSERT_TRUE(master_->send(canopen::encode_sdo_upload_request(kId, 0x6064, 0)).ok());
  CanFrame f;
  int received = 0;
  for (int i = 0; i < 300; ++i) {
    bus_.advance(lib::Microseconds(1000));
    ASSERT_TRUE(host_.step(1000).ok());
    while (master_->receive(f).value()) ++received;
  }
  EXPECT_EQ(probe.allocations(), 0U);
  EXPECT_GT(received, 30);  // TPDOs, heartbeats and the SDO answer went out meanwhile
}

}  // namespace
}  // namespace cgrasp::firmware_bridge::firmware
