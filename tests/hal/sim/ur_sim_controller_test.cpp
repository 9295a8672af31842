// The simulated UR controller as a standard RTDE client sees it: a raw socket speaking bytes
// written by hand from the RTDE guide (no cgrasp encoder or parser on the client side), plus the
// security rules: loopback-only binding, other peers (127.0.0.2) refused, foreign scripts refused.
#include "cgrasp/hal/sim/ur_sim_controller.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cgrasp/hal/sim/ur5_arm_model.hpp"
#include "cgrasp/hal/ur/servo_program.hpp"

namespace cgrasp::hal::sim {
namespace {

using Bytes = std::vector<std::uint8_t>;

// A minimal RTDE client written from the guide: blocking socket, hand-packed big-endian bytes.
class RawClient {
 public:
  explicit RawClient(std::uint16_t port, const char* source = nullptr) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (source != nullptr) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      inet_pton(AF_INET, source, &local.sin_addr);
      bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) == 0;
    }
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawClient() { ::close(fd_); }
  [[nodiscard]] bool connected() const { return connected_; }
  [[nodiscard]] bool bound() const { return bound_; }
  void send(const Bytes& b) {
    ASSERT_EQ(::send(fd_, b.data(), b.size(), MSG_NOSIGNAL), static_cast<ssize_t>(b.size()));
  }
  // One whole package (header included), or empty on timeout / EOF.
  Bytes receive(int timeout_ms = 2000) {
    Bytes head = read_n(3, timeout_ms);
    if (head.size() < 3) return {};
    const std::size_t size = (head[0] << 8) | head[1];
    Bytes rest = read_n(size - 3, timeout_ms);
    head.insert(head.end(), rest.begin(), rest.end());
    return head;
  }
  // The next package of a given type, skipping others (text messages may come first).
  Bytes receive_type(char type, int timeout_ms = 2000) {
    for (int i = 0; i < 50; ++i) {
      Bytes p = receive(timeout_ms);
      if (p.empty() || p[2] == static_cast<std::uint8_t>(type)) return p;
    }
    return {};
  }
  // True when the peer closed the connection within timeout_ms, whatever it sent first.
  bool drained_until_closed(int timeout_ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      std::uint8_t b[4096];
      if (::recv(fd_, b, sizeof b, 0) <= 0) return true;
    }
    return false;
  }
  void shutdown_write() { ::shutdown(fd_, SHUT_WR); }
  // Sends without checking (a flooder ignores a peer that went away).
  ssize_t send_raw(const Bytes& b) { return ::send(fd_, b.data(), b.size(), MSG_NOSIGNAL); }
  // True when the peer closed the connection within timeout_ms.
  bool closed_by_peer(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    std::uint8_t b;
    return ::recv(fd_, &b, 1, 0) <= 0;
  }

 private:
  Bytes read_n(std::size_t n, int timeout_ms) {
    Bytes out;
    while (out.size() < n) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, timeout_ms) <= 0) break;
      std::uint8_t buf[4096];
      const ssize_t got = ::recv(fd_, buf, std::min(sizeof buf, n - out.size()), 0);
      if (got <= 0) break;
      out.insert(out.end(), buf, buf + got);
    }
    return out;
  }
  int fd_ = -1;
  bool connected_ = false;
  bool bound_ = false;
};

Bytes package(char type, const Bytes& payload) {
  const std::size_t size = payload.size() + 3;
  Bytes b(size);
  b[0] = static_cast<std::uint8_t>(size >> 8);
  b[1] = static_cast<std::uint8_t>(size);
  b[2] = static_cast<std::uint8_t>(type);
  std::copy(payload.begin(), payload.end(), b.begin() + 3);
  return b;
}

Bytes with_text(Bytes b, std::string_view s) {
  b.insert(b.end(), s.begin(), s.end());
  return b;
}

std::uint32_t be32(const std::uint8_t* p) { return (p[0] << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; }
double be_double(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  double d;
  std::memcpy(&d, &v, sizeof d);
  return d;
}

const Bytes k125Hz{0x40, 0x5F, 0x40, 0, 0, 0, 0, 0};

std::unique_ptr<UrSimController> start_sim(UrSimConfig config = {}) {
  auto s = UrSimController::start(config);
  EXPECT_TRUE(s.ok()) << s.status().to_string();
  return s.ok() ? std::move(s).value() : nullptr;
}

TEST(UrSimRtde, StandardClientNegotiatesSetsUpOutputsAndReceivesData) {
  UrSimConfig config;
  config.version = {5, 12, 1, 9};
  auto sim = start_sim(config);
  ASSERT_NE(sim, nullptr);
  RawClient c(sim->rtde_port());
  ASSERT_TRUE(c.connected());

  c.send({0x00, 0x05, 'V', 0x00, 0x02});
  EXPECT_EQ(c.receive(), (Bytes{0x00, 0x04, 'V', 0x01}));

  c.send({0x00, 0x03, 'v'});
  EXPECT_EQ(c.receive(), (Bytes{0x00, 0x13, 'v', 0, 0, 0, 5, 0, 0, 0, 12, 0, 0, 0, 1, 0, 0, 0, 9}));

  c.send(package('O', with_text(k125Hz, "timestamp,actual_q,safety_mode,runtime_state")));
  const Bytes setup = c.receive_type('O');
  ASSERT_GE(setup.size(), 4u);
  const std::uint8_t recipe = setup[3];
  EXPECT_NE(recipe, 0);
  EXPECT_EQ(std::string(setup.begin() + 4, setup.end()), "DOUBLE,VECTOR6D,INT32,UINT32");

  c.send({0x00, 0x03, 'S'});
  EXPECT_EQ(c.receive_type('S'), (Bytes{0x00, 0x04, 'S', 0x01}));

  // Data packages: size 3 + 1 + 8 + 48 + 4 + 4 = 68, at 125 Hz of robot time.
  std::vector<double> stamps;
  for (int i = 0; i < 20; ++i) {
    const Bytes u = c.receive_type('U');
    ASSERT_EQ(u.size(), 68u);
    ASSERT_EQ((u[0] << 8) | u[1], 68);
    EXPECT_EQ(u[3], recipe);
    stamps.push_back(be_double(&u[4]));
    EXPECT_NEAR(be_double(&u[12 + 8]), config.q0_rad[1], 1e-12);  // actual_q[1]
    EXPECT_EQ(be32(&u[60]), 1u);                                  // safety_mode NORMAL
    EXPECT_EQ(be32(&u[64]), 1u);                                  // runtime_state STOPPED
  }
  for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_NEAR(stamps[i] - stamps[i - 1], 0.008, 1e-9);

  c.send({0x00, 0x03, 'P'});
  EXPECT_EQ(c.receive_type('P'), (Bytes{0x00, 0x04, 'P', 0x01}));
}

TEST(UrSimRtde, ProtocolVersions1And2AreAcceptedOthersNot) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  for (std::uint8_t version : {1, 2}) {
    RawClient c(sim->rtde_port());
    c.send({0x00, 0x05, 'V', 0x00, version});
    EXPECT_EQ(c.receive(), (Bytes{0x00, 0x04, 'V', 0x01}));
  }
  RawClient c(sim->rtde_port());
  c.send({0x00, 0x05, 'V', 0x00, 0x03});
  EXPECT_EQ(c.receive_type('V'), (Bytes{0x00, 0x04, 'V', 0x00}));
}

TEST(UrSimRtde, UnknownNamesAreNotFoundAndTakenRegistersInUse) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  RawClient a(sim->rtde_port());
  RawClient b(sim->rtde_port());
  for (RawClient* c : {&a, &b}) {
    c->send({0x00, 0x05, 'V', 0x00, 0x02});
    ASSERT_EQ(c->receive(), (Bytes{0x00, 0x04, 'V', 0x01}));
  }
  a.send(package('O', with_text(k125Hz, "timestamp,no_such_variable")));
  const Bytes o = a.receive_type('O');
  ASSERT_GE(o.size(), 4u);
  EXPECT_EQ(o[3], 0);  // refused recipe
  EXPECT_EQ(std::string(o.begin() + 4, o.end()), "DOUBLE,NOT_FOUND");

  a.send(package('I', with_text({}, "input_int_register_0,input_double_register_3")));
  const Bytes ia = a.receive_type('I');
  ASSERT_GE(ia.size(), 4u);
  EXPECT_NE(ia[3], 0);
  EXPECT_EQ(std::string(ia.begin() + 4, ia.end()), "INT32,DOUBLE");

  b.send(package('I', with_text({}, "input_double_register_3,input_int_register_1")));
  const Bytes ib = b.receive_type('I');
  ASSERT_GE(ib.size(), 4u);
  EXPECT_EQ(ib[3], 0);
  EXPECT_EQ(std::string(ib.begin() + 4, ib.end()), "IN_USE,INT32");
}

TEST(UrSimRtde, InputsWrittenByOneClientAreReadByAnother) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  RawClient writer(sim->rtde_port());
  RawClient reader(sim->rtde_port());
  for (RawClient* c : {&writer, &reader}) {
    c->send({0x00, 0x05, 'V', 0x00, 0x02});
    ASSERT_EQ(c->receive(), (Bytes{0x00, 0x04, 'V', 0x01}));
  }
  writer.send(package('I', with_text({}, "input_int_register_5")));
  const Bytes in = writer.receive_type('I');
  ASSERT_GE(in.size(), 4u);
  const std::uint8_t in_recipe = in[3];
  writer.send({0x00, 0x03, 'S'});
  ASSERT_EQ(writer.receive_type('S'), (Bytes{0x00, 0x04, 'S', 0x01}));
  writer.send({0x00, 0x08, 'U', in_recipe, 0x00, 0x00, 0x30, 0x39});  // 12345

  reader.send(package('O', with_text(k125Hz, "input_int_register_5")));
  ASSERT_FALSE(reader.receive_type('O').empty());
  reader.send({0x00, 0x03, 'S'});
  ASSERT_FALSE(reader.receive_type('S').empty());
  std::uint32_t value = 0;
  for (int i = 0; i < 50 && value != 12345; ++i) {
    const Bytes u = reader.receive_type('U');
    ASSERT_EQ(u.size(), 8u);
    value = be32(&u[4]);
  }
  EXPECT_EQ(value, 12345u);
}

TEST(UrSimRtde, FrequencyAboveTheControlRateIsRefusedWithAMessage) {
  UrSimConfig config;
  config.control_rate_hz = 125.0;
  auto sim = start_sim(config);
  ASSERT_NE(sim, nullptr);
  RawClient c(sim->rtde_port());
  c.send({0x00, 0x05, 'V', 0x00, 0x02});
  ASSERT_EQ(c.receive(), (Bytes{0x00, 0x04, 'V', 0x01}));
  c.send(package('O', with_text({0x40, 0x7F, 0x40, 0, 0, 0, 0, 0}, "timestamp")));  // 500 Hz
  const Bytes m = c.receive();
  ASSERT_GE(m.size(), 4u);
  EXPECT_EQ(m[2], 'M');
  const Bytes o = c.receive_type('O');
  ASSERT_GE(o.size(), 4u);
  EXPECT_EQ(o[3], 0);
}

TEST(UrSimSecurity, ListenersBindToTheConfiguredAddressOnly) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  // The controller listens on 127.0.0.1: connecting to 127.0.0.2 on the same port is refused.
  for (std::uint16_t port : {sim->rtde_port(), sim->script_port()}) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    inet_pton(AF_INET, "127.0.0.2", &a.sin_addr);
    const int rc = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    const int error = errno;
    ::close(fd);
    EXPECT_EQ(rc, -1);
    EXPECT_EQ(error, ECONNREFUSED);
  }
}

TEST(UrSimSecurity, ConnectionsFromAnotherAddressAreRefused) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  for (std::uint16_t port : {sim->rtde_port(), sim->script_port()}) {
    RawClient intruder(port, "127.0.0.2");
    ASSERT_TRUE(intruder.bound()) << "cannot bind 127.0.0.2 here";
    ASSERT_TRUE(intruder.connected());           // TCP completes in the kernel's backlog ...
    EXPECT_TRUE(intruder.closed_by_peer(2000));  // ... and the controller closes it at once.
  }
  // The refused intruder on the RTDE port gets no answer to a request either.
  RawClient intruder(sim->rtde_port(), "127.0.0.2");
  intruder.send({0x00, 0x05, 'V', 0x00, 0x02});
  EXPECT_TRUE(intruder.receive(500).empty());
  EXPECT_GE(sim->snapshot().refused_connections, 3u);

  // The configured peer still gets through.
  RawClient friendly(sim->rtde_port());
  friendly.send({0x00, 0x05, 'V', 0x00, 0x02});
  EXPECT_EQ(friendly.receive(), (Bytes{0x00, 0x04, 'V', 0x01}));
}

TEST(UrSimScript, ForeignScriptsAreRefusedAndTheServoProgramRuns) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  {
    RawClient c(sim->script_port());
    const std::string script = "def prog():\n  movej([0,0,0,0,0,0])\nend\n";
    c.send(Bytes(script.begin(), script.end()));
  }
  std::array<char, 4096> text{};
  auto n = ur::write_servo_program(ur::ServoProgramParams{}, text);
  ASSERT_TRUE(n.ok());
  {
    RawClient c(sim->script_port());
    c.send(Bytes(text.data(), text.data() + n.value()));
  }
  UrSimSnapshot s;
  for (int i = 0; i < 200; ++i) {
    s = sim->snapshot();
    if (s.scripts_accepted + s.scripts_refused >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(s.scripts_refused, 1u);
  EXPECT_EQ(s.scripts_accepted, 1u);
  // Nobody feeds the keepalive: the program stops on its own after keepalive_cycles.
  for (int i = 0; i < 200 && sim->snapshot().program_running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_FALSE(sim->snapshot().program_running);
}

// ---- The measured stalls: none of these may lock clients out or stop the control tick.

std::string csv_of(const std::string& name, int count) {
  std::string s;
  for (int i = 0; i < count; ++i) s += (i == 0 ? "" : ",") + name;
  return s;
}

void negotiate(RawClient& c) {
  c.send({0x00, 0x05, 'V', 0x00, 0x02});
  ASSERT_EQ(c.receive_type('V'), (Bytes{0x00, 0x04, 'V', 0x01}));
}

TEST(UrSimLimits, FourIdleClientsDoNotLockOutAFifth) {
  {
    auto sim = start_sim();  // the default cap leaves room beside four silent clients
    ASSERT_NE(sim, nullptr);
    std::vector<std::unique_ptr<RawClient>> idle;
    for (int i = 0; i < 4; ++i) idle.push_back(std::make_unique<RawClient>(sim->rtde_port()));
    RawClient fifth(sim->rtde_port());
    negotiate(fifth);
  }
  UrSimConfig config;  // at the cap: refused with a message, served once the idle ones time out
  config.max_rtde_clients = 4;
  config.rtde_idle_timeout_s = 0.3;
  auto sim = start_sim(config);
  ASSERT_NE(sim, nullptr);
  std::vector<std::unique_ptr<RawClient>> idle;
  for (int i = 0; i < 4; ++i) idle.push_back(std::make_unique<RawClient>(sim->rtde_port()));
  for (int i = 0; i < 200 && sim->snapshot().rtde_clients < 4; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(sim->snapshot().rtde_clients, 4);
  {
    RawClient refused(sim->rtde_port());
    const Bytes m = refused.receive(2000);
    ASSERT_GE(m.size(), 4u);
    EXPECT_EQ(m[2], 'M');
    const std::string text(m.begin() + 4, m.begin() + 4 + m[3]);
    EXPECT_NE(text.find("maximum"), std::string::npos) << text;
    EXPECT_TRUE(refused.drained_until_closed(2000));
  }
  for (auto& c : idle) EXPECT_TRUE(c->drained_until_closed(3000));
  EXPECT_GE(sim->snapshot().idle_closed, 4u);
  RawClient fifth(sim->rtde_port());
  negotiate(fifth);
}

TEST(UrSimLimits, AClientStreamingWithoutPauseDoesNotStopRobotTimeOrOtherClientsData) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  RawClient good(sim->rtde_port());
  negotiate(good);
  good.send(package('O', with_text(k125Hz, "timestamp")));
  ASSERT_NE(good.receive_type('O')[3], 0);
  good.send({0x00, 0x03, 'S'});
  ASSERT_EQ(good.receive_type('S'), (Bytes{0x00, 0x04, 'S', 0x01}));

  // The flooder sends version requests back to back and never reads a reply.
  std::atomic<bool> flooding{true};
  std::atomic<std::uint64_t> flood_bytes{0};
  RawClient flooder(sim->rtde_port());
  std::thread flood([&] {
    Bytes burst;
    for (int i = 0; i < 4096; ++i) burst.insert(burst.end(), {0x00, 0x03, 'v'});
    while (flooding) {
      const ssize_t n = flooder.send_raw(burst);
      if (n <= 0) break;
      flood_bytes += static_cast<std::uint64_t>(n);
    }
  });
  const double t0 = sim->snapshot().robot_time_s;
  std::vector<double> stamps;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < end) {
    const Bytes u = good.receive_type('U', 500);
    if (u.size() != 12) break;
    stamps.push_back(be_double(&u[4]));
  }
  const double t1 = sim->snapshot().robot_time_s;
  flooding = false;
  flooder.shutdown_write();
  flood.join();
  std::printf("flooder sent %.1f MB; robot time advanced %.3f s; the other client got %zu packages\n",
              static_cast<double>(flood_bytes.load()) / 1e6, t1 - t0, stamps.size());
  EXPECT_GT(flood_bytes.load(), 1'000'000u);  // it really flooded
  // Liveness, not timing: a stalled tick gives ~0 s and no packages; the bounds leave room
  // for a loaded machine.
  EXPECT_GT(t1 - t0, 0.25);
  EXPECT_GT(stamps.size(), 25u);
  for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_GT(stamps[i], stamps[i - 1]);
}

TEST(UrSimLimits, ASixHundredNameSetupGetsItsFullReply) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  RawClient c(sim->rtde_port());
  negotiate(c);
  // 600 unknown names in 1199 bytes: 600 NOT_FOUND, a 6003-byte reply (more than 4096).
  c.send(package('O', with_text(k125Hz, csv_of("q", 600))));
  const Bytes o = c.receive_type('O');
  ASSERT_EQ(o.size(), 3u + 1u + 600u * 10u - 1u);
  EXPECT_EQ(o[3], 0);
  EXPECT_EQ(std::string(o.begin() + 4, o.end()), csv_of("NOT_FOUND", 600));
  c.send(package('I', with_text({}, csv_of("q", 600))));
  const Bytes i = c.receive_type('I');
  ASSERT_EQ(i.size(), 3u + 1u + 600u * 10u - 1u);
  EXPECT_EQ(i[3], 0);

  // 200 real fields (1799 bytes of names): accepted, and its 9604-byte data packages arrive.
  c.send(package('O', with_text(k125Hz, csv_of("actual_q", 200))));
  const Bytes ok = c.receive_type('O');
  ASSERT_EQ(ok.size(), 3u + 1u + 200u * 9u - 1u);
  EXPECT_NE(ok[3], 0);
  EXPECT_EQ(std::string(ok.begin() + 4, ok.end()), csv_of("VECTOR6D", 200));
  c.send({0x00, 0x03, 'S'});
  ASSERT_EQ(c.receive_type('S'), (Bytes{0x00, 0x04, 'S', 0x01}));
  const Bytes u = c.receive_type('U');
  ASSERT_EQ(u.size(), 3u + 1u + 200u * 48u);
  EXPECT_NEAR(be_double(&u[4 + 48 * 199 + 8]), UrSimConfig{}.q0_rad[1], 1e-12);
  c.send({0x00, 0x03, 'P'});
  ASSERT_EQ(c.receive_type('P'), (Bytes{0x00, 0x04, 'P', 0x01}));

  // Names past the guide's 2048 bytes: a text message saying so, and recipe id 0.
  c.send(package('O', with_text(k125Hz, csv_of("actual_q", 600))));
  const Bytes m = c.receive(2000);
  ASSERT_GE(m.size(), 4u);
  ASSERT_EQ(m[2], 'M');
  const std::string text(m.begin() + 4, m.begin() + 4 + m[3]);
  EXPECT_NE(text.find("2048"), std::string::npos) << text;
  const Bytes refused = c.receive_type('O');
  ASSERT_EQ(refused.size(), 4u);
  EXPECT_EQ(refused[3], 0);
}

// Resident set of this process, bytes (sim and clients share it).
std::size_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0;
  unsigned long pages = 0, resident = 0;
  const int n = std::fscanf(f, "%lu %lu", &pages, &resident);
  std::fclose(f);
  return n == 2 ? resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) : 0;
}

TEST(UrSimLimits, TwoHundredScriptSessionsStayUnderTheMemoryBound) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  const UrSimConfig& config = sim->config();
  // The documented bound: max_script_clients slots of max_script_bytes, allocated at start.
  EXPECT_EQ(sim->snapshot().script_buffer_bytes,
            static_cast<std::size_t>(config.max_script_clients) * config.max_script_bytes);
  std::vector<std::unique_ptr<RawClient>> clients;
  const std::size_t before = resident_bytes();
  const std::string chunk = "def p():\n" + std::string(60 * 1024, '#');  // never ends
  const Bytes script(chunk.begin(), chunk.end());                        // one buffer: the test itself must not grow
  clients.reserve(200);
  for (int i = 0; i < 200; ++i) {
    clients.push_back(std::make_unique<RawClient>(sim->script_port()));
    ASSERT_TRUE(clients.back()->connected());
    (void)clients.back()->send_raw(script);
  }
  for (int i = 0; i < 400 && sim->snapshot().refused_connections < 196; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const UrSimSnapshot s = sim->snapshot();
  const std::size_t after = resident_bytes();
  std::printf("200 script sessions: %d open, %llu refused, resident +%.1f MB\n", s.script_clients,
              static_cast<unsigned long long>(s.refused_connections), static_cast<double>(after - before) / 1e6);
  EXPECT_LE(s.script_clients, config.max_script_clients);
  EXPECT_GE(s.refused_connections, 196u);
  // Before the caps this took 217 MB; the slots are allocated at start, so growth is the test's
  // own 200 client objects and scratch, far below 16 MB.
  EXPECT_LT(after - before, std::size_t{16} << 20);
}

TEST(UrSimLimits, OversizedAndSilentScriptsAreRefusedAndClosed) {
  UrSimConfig config;
  config.max_script_bytes = 8192;
  config.script_idle_timeout_s = 0.2;
  auto sim = start_sim(config);
  ASSERT_NE(sim, nullptr);
  {
    RawClient big(sim->script_port());
    const std::string script = "def p():\n" + std::string(20000, '#') + "\nend\n";
    (void)big.send_raw(Bytes(script.begin(), script.end()));
    EXPECT_TRUE(big.drained_until_closed(3000));
  }
  RawClient silent(sim->script_port());
  EXPECT_TRUE(silent.drained_until_closed(3000));
  const UrSimSnapshot s = sim->snapshot();
  EXPECT_EQ(s.scripts_refused, 1u);
  EXPECT_EQ(s.scripts_accepted, 0u);
  EXPECT_GE(s.idle_closed, 1u);
}

// A client playing the servo program's side over raw bytes: the program on the script port,
// the targets in input registers 0..5, command and sequence in int registers 0 and 1.
class ServoDriver {
 public:
  explicit ServoDriver(UrSimController& sim) : sim_(sim), c_(sim.rtde_port()) {
    negotiate(c_);
    c_.send(package('I', with_text({},
                                   "input_double_register_0,input_double_register_1,input_double_register_2,"
                                   "input_double_register_3,input_double_register_4,input_double_register_5,"
                                   "input_int_register_0,input_int_register_1")));
    const Bytes i = c_.receive_type('I');
    recipe_ = i.size() >= 4 ? i[3] : 0;
    c_.send(package('O', with_text(k125Hz, "actual_q,safety_mode,safety_status_bits,runtime_state")));
    (void)c_.receive_type('O');
    c_.send({0x00, 0x03, 'S'});
    (void)c_.receive_type('S');
    std::array<char, 4096> text{};
    if (auto n = ur::write_servo_program(ur::ServoProgramParams{}, text); n.ok()) {
      RawClient script(sim.script_port());
      script.send(Bytes(text.data(), text.data() + n.value()));
    }
    for (int k = 0; k < 200 && !sim.snapshot().program_running; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  [[nodiscard]] std::uint8_t recipe() const { return recipe_; }
  void servo(const lib::Vector6& q) {
    Bytes payload{recipe_};
    for (int j = 0; j < 6; ++j) {
      std::uint64_t v;
      std::memcpy(&v, &q[j], sizeof v);
      for (int b = 7; b >= 0; --b) payload.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
    }
    for (std::int32_t x : {ur::kCommandServo, ++seq_}) {
      for (int b = 3; b >= 0; --b)
        payload.push_back(static_cast<std::uint8_t>(static_cast<std::uint32_t>(x) >> (8 * b)));
    }
    c_.send(package('U', payload));
  }
  RawClient& client() { return c_; }

 private:
  UrSimController& sim_;
  RawClient c_;
  std::uint8_t recipe_ = 0;
  std::int32_t seq_ = 0;
};

TEST(UrSimSafety, NanServoTargetsRaiseAProtectiveStopAndTheJointsStayFinite) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  const lib::Vector6 q0 = sim->config().q0_rad;
  {  // the first driver closes here and gives back its input registers
    ServoDriver d(*sim);
    ASSERT_NE(d.recipe(), 0);
    ASSERT_TRUE(sim->snapshot().program_running);
    for (int k = 0; k < 5; ++k) {
      d.servo(q0);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    lib::Vector6 bad = q0;
    bad[0] = std::numeric_limits<double>::quiet_NaN();
    d.servo(bad);
    UrSimSnapshot s;
    for (int k = 0; k < 200; ++k) {
      s = sim->snapshot();
      if (s.protective_stops > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_EQ(s.protective_stops, 1u);
    EXPECT_EQ(s.safety_mode, 3);  // PROTECTIVE_STOP
    EXPECT_FALSE(s.program_running);
    EXPECT_TRUE(s.q_rad.allFinite());
    EXPECT_NEAR((s.q_rad - q0).norm(), 0.0, 1e-9);
    // Clients see it too: safety_mode 3 and the protective-stopped bit (2) of safety_status_bits.
    bool seen = false;
    for (int k = 0; k < 50 && !seen; ++k) {
      const Bytes u = d.client().receive_type('U');
      ASSERT_EQ(u.size(), 3u + 1u + 48u + 4u + 4u + 4u);
      double q_first = be_double(&u[4]);
      EXPECT_TRUE(std::isfinite(q_first));
      seen = be32(&u[52]) == 3u && (be32(&u[56]) & (1u << 2)) != 0;
    }
    EXPECT_TRUE(seen);
  }
  for (int k = 0; k < 200 && sim->snapshot().rtde_clients > 0; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  // Out of the position range is a protective stop as well, not a silent clamp.
  sim->clear_safety_stop();
  ServoDriver again(*sim);
  ASSERT_TRUE(sim->snapshot().program_running);
  for (int k = 0; k < 5; ++k) {
    again.servo(q0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  lib::Vector6 far = q0;
  far[2] = 7.0;  // beyond +2 pi
  again.servo(far);
  for (int k = 0; k < 200 && sim->snapshot().protective_stops < 2; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(sim->snapshot().protective_stops, 2u);
  EXPECT_LT(std::abs(sim->snapshot().q_rad[2]), 2 * M_PI);
}

// ---- Protocol details as UR's guide has them.

// Reads a data package's fields in order (big-endian), after the header and any recipe id.
class FieldReader {
 public:
  FieldReader(const Bytes& u, std::size_t at) : u_(u), at_(at) {}
  double d() {
    at_ += 8;
    return be_double(&u_[at_ - 8]);
  }
  std::uint32_t u32() {
    at_ += 4;
    return be32(&u_[at_ - 4]);
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::uint64_t u64() {
    const std::uint64_t hi = u32();
    return (hi << 32) | u32();
  }
  std::uint8_t u8() { return u_[at_++]; }
  lib::Vector6 v6() {
    lib::Vector6 v;
    for (int i = 0; i < 6; ++i) v[i] = d();
    return v;
  }
  lib::Vector3 v3() {
    lib::Vector3 v;
    for (int i = 0; i < 3; ++i) v[i] = d();
    return v;
  }
  [[nodiscard]] std::size_t at() const { return at_; }

 private:
  const Bytes& u_;
  std::size_t at_;
};

std::string text_of(const Bytes& m) { return m.size() >= 4 ? std::string(m.begin() + 4, m.begin() + 4 + m[3]) : ""; }

TEST(UrSimProtocol, Version1HasNoFrequencyNoOutputRecipeIdAndItsOwnTextMessages) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  RawClient c(sim->rtde_port());
  c.send({0x00, 0x05, 'V', 0x00, 0x01});
  ASSERT_EQ(c.receive(), (Bytes{0x00, 0x04, 'V', 0x01}));
  // v1 'O': names only; the reply is the types only.
  c.send(package('O', with_text({}, "timestamp,actual_q")));
  EXPECT_EQ(c.receive_type('O'), package('O', with_text({}, "DOUBLE,VECTOR6D")));
  c.send({0x00, 0x03, 'S'});
  ASSERT_EQ(c.receive_type('S'), (Bytes{0x00, 0x04, 'S', 0x01}));
  std::vector<double> stamps;
  for (int i = 0; i < 10; ++i) {
    const Bytes u = c.receive_type('U');
    ASSERT_EQ(u.size(), 3u + 8u + 48u);  // no recipe id
    stamps.push_back(be_double(&u[3]));
    EXPECT_NEAR(be_double(&u[3 + 8 + 8]), UrSimConfig{}.q0_rad[1], 1e-12);
  }
  for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_NEAR(stamps[i] - stamps[i - 1], 0.008, 1e-9);  // 125 Hz
  c.send({0x00, 0x03, 'P'});
  ASSERT_EQ(c.receive_type('P'), (Bytes{0x00, 0x04, 'P', 0x01}));
  // A refusal in the v1 layout: uint8 level (1 = error), then the text.
  c.send(package('O', with_text({}, "timestamp,no_such_field")));
  const Bytes m = c.receive();
  ASSERT_GE(m.size(), 5u);
  ASSERT_EQ(m[2], 'M');
  EXPECT_EQ(m[3], 1);
  const std::string text(m.begin() + 4, m.end());
  EXPECT_NE(text.find("no_such_field"), std::string::npos) << text;
  EXPECT_EQ(c.receive_type('O'), package('O', with_text({}, "DOUBLE,NOT_FOUND")));
}

TEST(UrSimProtocol, EveryRefusalComesWithATextMessage) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  RawClient c(sim->rtde_port());
  auto refused_with = [&](const Bytes& request, char reply, const char* words) {
    c.send(request);
    const Bytes m = c.receive();
    ASSERT_GE(m.size(), 4u) << words;
    ASSERT_EQ(m[2], 'M') << words;
    EXPECT_NE(text_of(m).find(words), std::string::npos) << text_of(m);
    const Bytes r = c.receive_type(reply);
    ASSERT_GE(r.size(), 4u);
    EXPECT_EQ(r[3], 0) << words;
  };
  refused_with(package('O', with_text(k125Hz, "timestamp")), 'O', "before the protocol version");
  refused_with(package('I', with_text({}, "input_int_register_0")), 'I', "before the protocol version");
  refused_with({0x00, 0x03, 'S'}, 'S', "before the protocol version");
  refused_with({0x00, 0x05, 'V', 0x00, 0x03}, 'V', "version 3 not supported");
  negotiate(c);
  refused_with({0x00, 0x03, 'S'}, 'S', "no output or input recipe");
  refused_with(package('O', with_text(k125Hz, "timestamp,actual_tcp_pose")), 'O', "'actual_tcp_pose'");
  refused_with(package('O', with_text(k125Hz, csv_of("timestamp", 210))), 'O', "2048");
}

TEST(UrSimProtocol, InputsAnotherClientHoldsAreInUseWithAMessage) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  RawClient a(sim->rtde_port());
  RawClient b(sim->rtde_port());
  negotiate(a);
  negotiate(b);
  a.send(package('I', with_text({},
                                "standard_digital_output_mask,standard_digital_output,speed_slider_mask,"
                                "speed_slider_fraction,input_bit_register_70")));
  const Bytes ia = a.receive_type('I');
  ASSERT_GE(ia.size(), 4u);
  EXPECT_NE(ia[3], 0);
  b.send(package('I', with_text({}, "standard_digital_output,input_bit_register_71,speed_slider_fraction")));
  const Bytes m = b.receive();
  EXPECT_NE(text_of(m).find("held by another client"), std::string::npos) << text_of(m);
  const Bytes ib = b.receive_type('I');
  ASSERT_GE(ib.size(), 4u);
  EXPECT_EQ(ib[3], 0);
  EXPECT_EQ(std::string(ib.begin() + 4, ib.end()), "IN_USE,BOOL,IN_USE");
}

// ---- The guide's field set: a typical recording recipe, and inputs that act.

const char* const kRecordingRecipe =
    "timestamp,target_q,target_qd,target_qdd,target_current,target_moment,actual_q,actual_qd,actual_current,"
    "joint_control_output,actual_TCP_pose,actual_TCP_speed,actual_TCP_force,target_TCP_pose,target_TCP_speed,"
    "joint_temperatures,actual_execution_time,robot_mode,joint_mode,safety_mode,safety_status,"
    "actual_tool_accelerometer,speed_scaling,actual_momentum,actual_main_voltage,actual_robot_voltage,"
    "actual_robot_current,actual_joint_voltage,runtime_state,joint_position_deviation_ratio,"
    "output_int_register_0,actual_digital_output_bits";

TEST(UrSimFields, TheThirtyTwoOutputsOfARecordingRecipeHaveTheGuidesTypesAndPlausibleValues) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  RawClient c(sim->rtde_port());
  negotiate(c);
  c.send(package('O', with_text(k125Hz, kRecordingRecipe)));
  const Bytes o = c.receive_type('O');
  ASSERT_GE(o.size(), 4u);
  ASSERT_NE(o[3], 0) << std::string(o.begin() + 4, o.end());
  EXPECT_EQ(std::string(o.begin() + 4, o.end()),
            "DOUBLE,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,"
            "VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,DOUBLE,INT32,VECTOR6INT32,INT32,INT32,VECTOR3D,DOUBLE,"
            "DOUBLE,DOUBLE,DOUBLE,DOUBLE,VECTOR6D,UINT32,DOUBLE,INT32,UINT64");
  c.send({0x00, 0x03, 'S'});
  ASSERT_EQ(c.receive_type('S'), (Bytes{0x00, 0x04, 'S', 0x01}));
  const Bytes u = c.receive_type('U');
  ASSERT_EQ(u.size(), 4u + 8 + 15 * 48 + 8 + 4 + 24 + 4 + 4 + 24 + 5 * 8 + 48 + 4 + 8 + 4 + 8);
  FieldReader f(u, 4);
  const lib::Vector6 q0 = sim->config().q0_rad;
  EXPECT_GT(f.d(), 0.0);                   // timestamp
  EXPECT_LT((f.v6() - q0).norm(), 1e-12);  // target_q
  EXPECT_EQ(f.v6().norm(), 0.0);           // target_qd: standing
  EXPECT_EQ(f.v6().norm(), 0.0);           // target_qdd
  const lib::Vector6 current = f.v6();     // target_current: holding against gravity
  EXPECT_TRUE(current.allFinite());
  EXPECT_LT(current.cwiseAbs().maxCoeff(), 15.0);
  EXPECT_GT(current.cwiseAbs().maxCoeff(), 0.01);
  const lib::Vector6 moment = f.v6();  // target_moment [N m]
  EXPECT_LT(moment.cwiseAbs().maxCoeff(), 150.0);
  EXPECT_LT((f.v6() - q0).norm(), 1e-12);  // actual_q
  EXPECT_EQ(f.v6().norm(), 0.0);           // actual_qd
  EXPECT_EQ(f.v6(), current);              // actual_current
  EXPECT_EQ(f.v6(), current);              // joint_control_output
  const lib::Vector6 pose = f.v6();        // actual_TCP_pose: the UR5's FK at q0
  EXPECT_LT((pose - ur5_tcp_pose(q0)).norm(), 1e-12);
  EXPECT_LT(pose.head<3>().norm(), 0.95);  // within reach
  EXPECT_LE(pose.tail<3>().norm(), M_PI + 1e-12);
  EXPECT_LT(f.v6().norm(), 1e-12);           // actual_TCP_speed
  EXPECT_EQ(f.v6().norm(), 0.0);             // actual_TCP_force
  EXPECT_LT((f.v6() - pose).norm(), 1e-12);  // target_TCP_pose
  EXPECT_LT(f.v6().norm(), 1e-12);           // target_TCP_speed
  const lib::Vector6 temperatures = f.v6();
  EXPECT_GT(temperatures.minCoeff(), 20.0);
  EXPECT_LT(temperatures.maxCoeff(), 60.0);
  const double execution_ms = f.d();
  EXPECT_TRUE(std::isfinite(execution_ms));
  EXPECT_GE(execution_ms, 0.0);
  EXPECT_EQ(f.i32(), 7);                                // robot_mode RUNNING
  for (int j = 0; j < 6; ++j) EXPECT_EQ(f.i32(), 253);  // joint_mode RUNNING
  EXPECT_EQ(f.i32(), 1);                                // safety_mode NORMAL
  EXPECT_EQ(f.i32(), 1);                                // safety_status NORMAL
  EXPECT_NEAR(f.v3().norm(), 9.81, 1e-9);               // actual_tool_accelerometer: gravity
  EXPECT_EQ(f.d(), 1.0);                                // speed_scaling
  EXPECT_EQ(f.d(), 0.0);                                // actual_momentum
  EXPECT_NEAR(f.d(), 48.0, 1.0);                        // actual_main_voltage
  EXPECT_NEAR(f.d(), 48.0, 1.0);                        // actual_robot_voltage
  const double robot_current = f.d();
  EXPECT_GT(robot_current, 0.0);
  EXPECT_LT(robot_current, 10.0);
  EXPECT_NEAR(f.v6().minCoeff(), 48.0, 1.0);  // actual_joint_voltage
  EXPECT_EQ(f.u32(), 1u);                     // runtime_state STOPPED
  EXPECT_EQ(f.d(), 0.0);                      // joint_position_deviation_ratio
  EXPECT_EQ(f.i32(), 0);                      // output_int_register_0
  EXPECT_EQ(f.u64(), 0u);                     // actual_digital_output_bits
  EXPECT_EQ(f.at(), u.size());
}

TEST(UrSimFields, InputsActOnTheControllerAndShowInTheOutputs) {
  auto sim = start_sim();
  ASSERT_NE(sim, nullptr);
  RawClient writer(sim->rtde_port());
  RawClient reader(sim->rtde_port());
  negotiate(writer);
  negotiate(reader);
  writer.send(package('I', with_text({},
                                     "standard_digital_output_mask,standard_digital_output,"
                                     "configurable_digital_output_mask,configurable_digital_output,"
                                     "speed_slider_mask,speed_slider_fraction,input_bit_registers0_to_31,"
                                     "input_bit_register_64,standard_analog_output_mask,"
                                     "standard_analog_output_type,standard_analog_output_0")));
  const Bytes in = writer.receive_type('I');
  ASSERT_GE(in.size(), 4u);
  ASSERT_NE(in[3], 0) << std::string(in.begin() + 4, in.end());
  writer.send({0x00, 0x03, 'S'});
  ASSERT_EQ(writer.receive_type('S'), (Bytes{0x00, 0x04, 'S', 0x01}));
  reader.send(package('O', with_text(k125Hz,
                                     "actual_digital_output_bits,target_speed_fraction,speed_scaling,"
                                     "input_bit_registers0_to_31,input_bit_register_64,"
                                     "standard_analog_output0,analog_io_types")));
  ASSERT_NE(reader.receive_type('O')[3], 0);
  reader.send({0x00, 0x03, 'S'});
  ASSERT_EQ(reader.receive_type('S'), (Bytes{0x00, 0x04, 'S', 0x01}));
  auto write = [&](std::uint8_t std_mask, std::uint8_t std_value, std::uint8_t conf_mask, std::uint8_t conf_value,
                   std::uint32_t slider_mask, double slider, std::uint32_t bits, bool bit64, double ratio) {
    Bytes p{in[3], std_mask, std_value, conf_mask, conf_value};
    for (int b = 3; b >= 0; --b) p.push_back(static_cast<std::uint8_t>(slider_mask >> (8 * b)));
    std::uint64_t v;
    std::memcpy(&v, &slider, 8);
    for (int b = 7; b >= 0; --b) p.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
    for (int b = 3; b >= 0; --b) p.push_back(static_cast<std::uint8_t>(bits >> (8 * b)));
    p.push_back(bit64 ? 1 : 0);
    p.push_back(0x01);  // analog mask: output 0
    p.push_back(0x01);  // analog type: output 0 is a voltage output
    std::memcpy(&v, &ratio, 8);
    for (int b = 7; b >= 0; --b) p.push_back(static_cast<std::uint8_t>(v >> (8 * b)));
    writer.send(package('U', p));
  };
  struct Seen {
    std::uint64_t digital;
    double fraction, scaling;
    std::uint32_t bits;
    bool bit64;
    double analog;
    std::uint32_t types;
  };
  auto settle = [&](auto done) {
    Seen s{};
    for (int i = 0; i < 100; ++i) {
      const Bytes u = reader.receive_type('U');
      if (u.size() != 4u + 8 + 8 + 8 + 4 + 1 + 8 + 4) return s;
      FieldReader f(u, 4);
      s = {f.u64(), f.d(), f.d(), f.u32(), f.u8() != 0, f.d(), f.u32()};
      if (done(s)) break;
    }
    return s;
  };
  write(0x05, 0xFF, 0x01, 0x01, 1, 0.5, 0x80000001u, true, 0.25);
  Seen s = settle([](const Seen& x) { return x.digital != 0; });
  EXPECT_EQ(s.digital, 0x0105u);  // standard bits 0 and 2 (the mask), configurable bit 0 -> bit 8
  EXPECT_EQ(s.fraction, 0.5);
  EXPECT_EQ(s.scaling, 0.5);
  EXPECT_EQ(s.bits, 0x80000001u);
  EXPECT_TRUE(s.bit64);
  EXPECT_NEAR(s.analog, 2.5, 1e-12);  // 0.25 of 10 V
  EXPECT_EQ(s.types, 1u << 2);        // analog output 0 is a voltage output
  // A zero mask changes nothing, whatever the value; a slider mask of 0 leaves the slider.
  write(0x02, 0x00, 0x00, 0x00, 0, 0.2, 0x80000001u, true, 0.25);
  write(0x01, 0x00, 0x00, 0x00, 0, 0.2, 0x80000001u, true, 0.25);
  s = settle([](const Seen& x) { return x.digital == 0x0104u; });
  EXPECT_EQ(s.digital, 0x0104u);  // only bit 0 cleared, by the second package's mask
  EXPECT_EQ(s.fraction, 0.5);
  // A non-finite fraction is ignored and counted, never stored.
  const std::uint64_t ignored = sim->snapshot().inputs_ignored;
  write(0x00, 0x00, 0x00, 0x00, 1, std::numeric_limits<double>::quiet_NaN(), 0, false, 0.25);
  s = settle([](const Seen& x) { return x.bits == 0; });
  EXPECT_EQ(s.fraction, 0.5);
  EXPECT_EQ(sim->snapshot().inputs_ignored, ignored + 1);
}

TEST(UrSimFields, TheCb3ProfileServesTheCb3FieldSetAt125Hz) {
  UrSimConfig config;
  config.profile = RtdeProfile::kCb3;
  config.control_rate_hz = 125.0;
  config.version = {3, 15, 0, 0};
  auto sim = start_sim(config);
  ASSERT_NE(sim, nullptr);
  RawClient c(sim->rtde_port());
  negotiate(c);
  c.send(package('O', with_text(k125Hz, "actual_TCP_pose,ft_raw_wrench,payload")));
  const Bytes o = c.receive_type('O');
  ASSERT_GE(o.size(), 4u);
  EXPECT_EQ(std::string(o.begin() + 4, o.end()), "VECTOR6D,NOT_FOUND,NOT_FOUND");
  c.send(package('O', with_text({0x40, 0x7F, 0x40, 0, 0, 0, 0, 0}, "actual_TCP_pose")));  // 500 Hz
  const Bytes m = c.receive();
  EXPECT_NE(text_of(m).find("outside (0, 125]"), std::string::npos) << text_of(m);
}

TEST(UrSim, PortsInUseAreReported) {
  auto first = start_sim();
  ASSERT_NE(first, nullptr);
  UrSimConfig config;
  config.rtde_port = first->rtde_port();
  auto second = UrSimController::start(config);
  EXPECT_EQ(second.status().code(), lib::ErrorCode::kIoError);
}

TEST(UrSimConfigCheck, RealtimePriorityOutsideSchedFifosRangeIsRefused) {
  for (int priority : {-1, 100}) {
    UrSimConfig config;  // ephemeral ports
    config.realtime_priority = priority;
    auto sim = UrSimController::start(config);
    ASSERT_FALSE(sim.ok()) << priority;
    EXPECT_EQ(sim.status().code(), lib::ErrorCode::kInvalidArgument);
    EXPECT_NE(sim.status().message().find("realtime_priority " + std::to_string(priority) + " outside [0, 99]"),
              std::string_view::npos)
        << sim.status().to_string();
  }
}

}  // namespace
}  // namespace cgrasp::hal::sim
