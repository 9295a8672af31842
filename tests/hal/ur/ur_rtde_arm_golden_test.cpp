// UrRtdeArm against a scripted controller that speaks only hand-written bytes from the RTDE
// guide: the backend must send exactly these requests and decode these replies. This checks
// the backend against the published layout, not against our own server.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>

#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "cgrasp/hal/ur/tcp_socket.hpp"
#include "cgrasp/hal/ur/ur_rtde_arm.hpp"

namespace cgrasp::hal::ur {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes header(std::size_t payload_bytes, char type) {
  const std::size_t size = payload_bytes + 3;
  return {static_cast<std::uint8_t>(size >> 8), static_cast<std::uint8_t>(size & 0xFF),
          static_cast<std::uint8_t>(type)};
}

void append(Bytes& b, std::string_view s) { b.insert(b.end(), s.begin(), s.end()); }

void append_be(Bytes& b, std::uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void append_double(Bytes& b, double d) {
  std::uint64_t v = 0;
  std::memcpy(&v, &d, sizeof v);
  append_be(b, v, 8);
}

// Reads exactly n bytes (or fewer on timeout / EOF).
Bytes read_exactly(int fd, std::size_t n) {
  Bytes out;
  while (out.size() < n) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 2000) <= 0) break;
    std::uint8_t buf[512];
    const ssize_t got = ::recv(fd, buf, std::min(sizeof buf, n - out.size()), 0);
    if (got <= 0) break;
    out.insert(out.end(), buf, buf + got);
  }
  return out;
}

void send_bytes(int fd, const Bytes& b) {
  ASSERT_EQ(::send(fd, b.data(), b.size(), MSG_NOSIGNAL), static_cast<ssize_t>(b.size()));
}

const std::string kOutputs =
    "timestamp,actual_q,actual_qd,target_q,robot_mode,safety_mode,runtime_state,output_int_register_0,actual_TCP_pose";
const std::string kInputs =
    "input_double_register_0,input_double_register_1,input_double_register_2,input_double_register_3,"
    "input_double_register_4,input_double_register_5,input_int_register_0,input_int_register_1";

TEST(UrRtdeArmGolden, ConfigureSendsTheSpecBytesAndDecodesTheFirstSample) {
  auto listener = tcp_listen("127.0.0.1", 0);
  ASSERT_TRUE(listener.ok()) << listener.status().to_string();
  const std::uint16_t port = local_port(listener->get());

  std::vector<Bytes> received;
  std::thread controller([&] {
    pollfd p{listener->get(), POLLIN, 0};
    ASSERT_GT(::poll(&p, 1, 3000), 0);
    const int fd = ::accept(listener->get(), nullptr, nullptr);
    ASSERT_GE(fd, 0);
    // 'V' version 2 -> accepted.
    received.push_back(read_exactly(fd, 5));
    send_bytes(fd, {0x00, 0x04, 'V', 0x01});
    // 'v' -> 5.11.3.77.
    received.push_back(read_exactly(fd, 3));
    Bytes v = header(16, 'v');
    append_be(v, 5, 4);
    append_be(v, 11, 4);
    append_be(v, 3, 4);
    append_be(v, 77, 4);
    send_bytes(fd, v);
    // 'O' 125 Hz + names -> recipe 1.
    received.push_back(read_exactly(fd, 3 + 8 + kOutputs.size()));
    const std::string out_types = "DOUBLE,VECTOR6D,VECTOR6D,VECTOR6D,INT32,INT32,UINT32,INT32,VECTOR6D";
    Bytes o = header(1 + out_types.size(), 'O');
    o.push_back(1);
    append(o, out_types);
    send_bytes(fd, o);
    // 'I' names -> recipe 2.
    received.push_back(read_exactly(fd, 3 + kInputs.size()));
    const std::string in_types = "DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,INT32,INT32";
    Bytes i = header(1 + in_types.size(), 'I');
    i.push_back(2);
    append(i, in_types);
    send_bytes(fd, i);
    // 'S' -> accepted, then one text message and one data package.
    received.push_back(read_exactly(fd, 3));
    send_bytes(fd, {0x00, 0x04, 'S', 0x01});
    Bytes m = header(1 + 5 + 1 + 3 + 1, 'M');
    m.push_back(5);
    append(m, "hello");
    m.push_back(3);
    append(m, "urc");
    m.push_back(3);
    send_bytes(fd, m);
    Bytes u = header(1 + 8 + 3 * 48 + 4 + 4 + 4 + 4 + 48, 'U');
    u.push_back(1);
    append_double(u, 12.5);                                   // timestamp
    for (int j = 0; j < 6; ++j) append_double(u, 0.1 * j);    // actual_q
    for (int j = 0; j < 6; ++j) append_double(u, -0.01 * j);  // actual_qd
    for (int j = 0; j < 6; ++j) append_double(u, 0.1 * j);    // target_q
    append_be(u, 7, 4);                                       // robot_mode RUNNING
    append_be(u, 3, 4);                                       // safety_mode PROTECTIVE_STOP
    append_be(u, 1, 4);                                       // runtime_state STOPPED
    append_be(u, 0xFFFFFFFF, 4);                              // output_int_register_0 = -1
    for (int j = 0; j < 6; ++j) append_double(u, 0.25 + j);   // actual_TCP_pose
    send_bytes(fd, u);
    // The backend pauses on disconnect: 'P'.
    received.push_back(read_exactly(fd, 3));
    ::close(fd);
  });

  UrRtdeConfig config;
  config.rtde_port = port;
  config.frequency_hz = 125.0;
  // This test is about the bytes; the two-cycle loss detection has its own tests. A slow
  // host (an emulator) may take longer than two cycles to send the first sample.
  config.connection_timeout_cycles = 100;
  UrRtdeArm arm(config);
  const lib::Status configured = arm.configure();
  ASSERT_TRUE(configured.ok()) << configured.to_string();
  EXPECT_EQ(arm.controller_version().major, 5u);
  EXPECT_EQ(arm.controller_version().build, 77u);

  JointState s;
  const lib::Status read = arm.read(s);
  // The sample says protective stop: read() must surface it, never hide it.
  EXPECT_EQ(read.code(), lib::ErrorCode::kDeviceFault) << read.to_string();
  EXPECT_EQ(arm.safety(), ArmSafety::kProtectiveStop);
  EXPECT_EQ(arm.state(), LifecycleState::kError);
  EXPECT_DOUBLE_EQ(s.robot_time_s, 12.5);
  EXPECT_DOUBLE_EQ(s.q_rad[5], 0.5);
  EXPECT_DOUBLE_EQ(s.qd_rad_s[2], -0.02);
  EXPECT_EQ(arm.robot_mode(), 7);
  EXPECT_EQ(arm.runtime_state(), 1u);
  EXPECT_EQ(arm.last_text_message(), "hello");
  EXPECT_DOUBLE_EQ(arm.tcp_pose()[0], 0.25);
  EXPECT_DOUBLE_EQ(arm.tcp_pose()[5], 5.25);
  arm.disconnect();
  controller.join();

  ASSERT_EQ(received.size(), 6u);
  EXPECT_EQ(received[0], (Bytes{0x00, 0x05, 'V', 0x00, 0x02}));
  EXPECT_EQ(received[1], (Bytes{0x00, 0x03, 'v'}));
  Bytes o = header(8 + kOutputs.size(), 'O');
  o.insert(o.end(), {0x40, 0x5F, 0x40, 0, 0, 0, 0, 0});  // 125.0
  append(o, kOutputs);
  EXPECT_EQ(received[2], o);
  Bytes i = header(kInputs.size(), 'I');
  append(i, kInputs);
  EXPECT_EQ(received[3], i);
  EXPECT_EQ(received[4], (Bytes{0x00, 0x03, 'S'}));
  EXPECT_EQ(received[5], (Bytes{0x00, 0x03, 'P'}));
}

TEST(UrRtdeArmGolden, InUseInputRegisterIsReportedByName) {
  auto listener = tcp_listen("127.0.0.1", 0);
  ASSERT_TRUE(listener.ok());
  const std::uint16_t port = local_port(listener->get());
  std::thread controller([&] {
    pollfd p{listener->get(), POLLIN, 0};
    ASSERT_GT(::poll(&p, 1, 3000), 0);
    const int fd = ::accept(listener->get(), nullptr, nullptr);
    ASSERT_GE(fd, 0);
    read_exactly(fd, 5);
    send_bytes(fd, {0x00, 0x04, 'V', 0x01});
    read_exactly(fd, 3);
    Bytes v = header(16, 'v');
    append_be(v, 5, 4);
    append_be(v, 9, 4);
    append_be(v, 0, 4);
    append_be(v, 0, 4);
    send_bytes(fd, v);
    read_exactly(fd, 3 + 8 + kOutputs.size());
    const std::string out_types = "DOUBLE,VECTOR6D,VECTOR6D,VECTOR6D,INT32,INT32,UINT32,INT32,VECTOR6D";
    Bytes o = header(1 + out_types.size(), 'O');
    o.push_back(1);
    append(o, out_types);
    send_bytes(fd, o);
    read_exactly(fd, 3 + kInputs.size());
    const std::string in_types = "DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,DOUBLE,IN_USE,INT32";
    Bytes i = header(1 + in_types.size(), 'I');
    i.push_back(0);
    append(i, in_types);
    send_bytes(fd, i);
    read_exactly(fd, 3);  // the pause the backend may send on disconnect (or EOF)
    ::close(fd);
  });
  UrRtdeConfig config;
  config.rtde_port = port;
  UrRtdeArm arm(config);
  const lib::Status s = arm.configure();
  EXPECT_EQ(s.code(), lib::ErrorCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("input_int_register_0"), std::string_view::npos) << s.to_string();
  EXPECT_NE(s.message().find("IN_USE"), std::string_view::npos) << s.to_string();
  EXPECT_EQ(arm.state(), LifecycleState::kError);
  arm.disconnect();
  controller.join();
}

}  // namespace
}  // namespace cgrasp::hal::ur
