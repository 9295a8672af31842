// The SDO client's timeout path against a server that never answers: the retries, the abort
// CiA 301 asks for on the last timeout, and what the caller learns when the bus refuses them.
#include "cgrasp/firmware_bridge/sdo_client.hpp"

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "cgrasp/hal/can/virtual_can_bus.hpp"

namespace cgrasp::firmware_bridge {
namespace {

constexpr std::uint8_t kNode = 0x10;
constexpr std::uint32_t kTimeoutUs = 1000;

std::unique_ptr<hal::can::VirtualCanEndpoint> active_endpoint(hal::can::VirtualCanBus& bus,
                                                              std::size_t tx_queue_capacity) {
  auto ep = bus.endpoint();
  hal::can::CanBusOptions options;
  options.tx_queue_capacity = tx_queue_capacity;
  EXPECT_TRUE(ep->configure(options).ok());
  EXPECT_TRUE(ep->activate().ok());
  return ep;
}

std::vector<canopen::SdoMessage> client_requests(hal::can::CanBus& listener) {
  std::vector<canopen::SdoMessage> out;
  hal::can::CanFrame f;
  while (listener.receive(f).value()) {
    if (f.id() != canopen::sdo_rx_cob_id(kNode)) continue;
    auto msg = canopen::decode_sdo(f, canopen::SdoDirection::kToServer);
    EXPECT_TRUE(msg.ok()) << msg.status().message();
    if (msg.ok()) out.push_back(*msg);
  }
  return out;
}

TEST(SdoClient, UnansweredUploadIsRetriedThenAbortedWithTheTimeoutCode) {
  hal::can::VirtualCanBus bus;
  auto client_ep = active_endpoint(bus, 64);
  auto listener = active_endpoint(bus, 64);
  SdoClient sdo(*client_ep, kNode, SdoClientConfig{kTimeoutUs, 2});
  ASSERT_TRUE(sdo.start_upload(0x2005, 0).ok());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(sdo.state(), SdoClient::State::kBusy);
    ASSERT_TRUE(sdo.process(kTimeoutUs).ok());
  }
  EXPECT_EQ(sdo.state(), SdoClient::State::kTimedOut);
  EXPECT_EQ(sdo.abort_code(), canopen::sdo_abort::kTimeout);
  EXPECT_EQ(sdo.timeouts(), 3U);
  EXPECT_EQ(sdo.retries_sent(), 2U);
  const std::vector<canopen::SdoMessage> sent = client_requests(*listener);
  ASSERT_EQ(sent.size(), 4U) << "the request, two retries, the abort";
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(sent[k].kind, canopen::SdoMessage::Kind::kUploadRequest);
    EXPECT_EQ(sent[k].index, 0x2005);
  }
  EXPECT_EQ(sent[3].kind, canopen::SdoMessage::Kind::kAbort);
  EXPECT_EQ(sent[3].index, 0x2005);
  EXPECT_EQ(sent[3].value, canopen::sdo_abort::kTimeout);
}

TEST(SdoClient, RetriesAndTheAbortTheBusRefusesAreReportedAndTheTransferStillEnds) {
  hal::can::VirtualCanBus bus;
  auto client_ep = active_endpoint(bus, 1);  // one frame held while the bus refuses
  SdoClient sdo(*client_ep, kNode, SdoClientConfig{kTimeoutUs, 2});
  bus.refuse_next_transmits(1000);
  ASSERT_TRUE(sdo.start_download(0x6072, 0, 500, 2).ok()) << "the request waits in the TX queue";
  for (int i = 0; i < 3; ++i) {
    const lib::Status s = sdo.process(kTimeoutUs);
    EXPECT_EQ(s.code(), lib::ErrorCode::kCapacityExceeded) << "try " << i << ": " << s.message();
  }
  EXPECT_EQ(sdo.state(), SdoClient::State::kTimedOut);
  EXPECT_EQ(sdo.retries_sent(), 2U);
  EXPECT_TRUE(sdo.process(kTimeoutUs).ok()) << "nothing more to send once timed out";
}

}  // namespace
}  // namespace cgrasp::firmware_bridge
