#include "cgrasp/firmware_bridge/fetch_gripper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cgrasp/hal/can/virtual_can_bus.hpp"

namespace cgrasp::firmware_bridge {
namespace {

class FetchTest : public ::testing::Test {
 protected:
  FetchTest() : bus_(opts()), hand_ep_(bus_.endpoint()), listener_(bus_.endpoint()) {
    EXPECT_TRUE(listener_->configure({}).ok());
    EXPECT_TRUE(listener_->activate().ok());
  }
  static hal::can::VirtualCanBusOptions opts() {
    hal::can::VirtualCanBusOptions o;
    o.clock = hal::can::VirtualCanBusOptions::Clock::kManual;
    return o;
  }
  hal::can::VirtualCanBus bus_;
  std::unique_ptr<hal::can::VirtualCanEndpoint> hand_ep_, listener_;
};

TEST_F(FetchTest, FloatFirmwareFrames) {
  FetchGripperConfig c;
  c.can_id = 65;
  FetchGripper g(*hand_ep_, c);
  ASSERT_TRUE(g.configure().ok());
  ASSERT_TRUE(g.activate().ok());
  ASSERT_TRUE(g.close(20.0).ok());
  hal::can::CanFrame f;
  ASSERT_TRUE(listener_->receive(f).value());
  EXPECT_EQ(f.id(), 65U);
  EXPECT_EQ(f.len, 4);
  float pwm = 0;
  std::memcpy(&pwm, f.data.data(), 4);  // little-endian host
  EXPECT_FLOAT_EQ(pwm, 50.0F);          // 20 N of 40 N
  ASSERT_TRUE(g.open().ok());
  ASSERT_TRUE(listener_->receive(f).value());
  std::memcpy(&pwm, f.data.data(), 4);
  EXPECT_FLOAT_EQ(pwm, -60.0F);
  EXPECT_DOUBLE_EQ(*decode_fetch_pwm(c, f), -60.0);
  // Stop after the run time.
  ASSERT_TRUE(g.process(2'000'000).ok());
  ASSERT_TRUE(listener_->receive(f).value());
  std::memcpy(&pwm, f.data.data(), 4);
  EXPECT_FLOAT_EQ(pwm, 0.0F);
}

TEST_F(FetchTest, LegacyPicFrames) {
  FetchGripperConfig c;
  c.firmware = FetchGripperConfig::Firmware::kLegacyPic;
  EXPECT_EQ(encode_fetch_pwm(c, 100.0).data[0], 0xC0);
  const hal::can::CanFrame open = encode_fetch_pwm(c, -50.0);
  EXPECT_EQ(open.id(), 0x640U);
  EXPECT_EQ(open.data[0], 0xA0);
  EXPECT_EQ((open.data[1] << 8) | open.data[2], 512);
  EXPECT_EQ(encode_fetch_pwm(c, 0.0).data[0], 0xF0);
  EXPECT_NEAR(*decode_fetch_pwm(c, encode_fetch_pwm(c, 100.0)), 100.0, 1e-9);
  hal::can::CanFrame bad = open;
  bad.data[0] = 0x11;
  EXPECT_FALSE(decode_fetch_pwm(c, bad).ok());
}

TEST_F(FetchTest, StatusSaysThereIsNoFeedback) {
  FetchGripper g(*hand_ep_, FetchGripperConfig{});
  ASSERT_TRUE(g.configure().ok());
  ASSERT_TRUE(g.activate().ok());
  const hal::GripperStatus s = g.status();
  EXPECT_FALSE(s.feedback_available);
  EXPECT_TRUE(std::isnan(s.width_m));
  EXPECT_TRUE(std::isnan(s.force_n));
  EXPECT_EQ(g.move(0.03).code(), lib::ErrorCode::kUnavailable);
  EXPECT_EQ(g.close(100.0).code(), lib::ErrorCode::kOutOfRange);
  FetchGripperConfig wrong_id;
  wrong_id.can_id = 66;
  FetchGripper g2(*listener_, wrong_id);
  EXPECT_EQ(g2.configure().code(), lib::ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace cgrasp::firmware_bridge
