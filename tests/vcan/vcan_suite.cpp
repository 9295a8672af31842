// The vcan suite: the controller driver in this process, the firmware node (vcan_node) as a
// second process, both on a real SocketCAN vcan interface. One scenario per run:
//   vcan_suite <cycle|drops|flood|restart|bad_frames|bus_off|foreign> [--bus vcan0] [--node PATH]
// Each scenario ends in a state it checks; prints "CHECK ok|FAIL ..." lines and exits 1 on
// any failure. Every wait has a timeout; the CI script adds an overall one.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "cgrasp/firmware_bridge/gripper_driver.hpp"
#include "cgrasp/hal/can/can_error.hpp"
#include "cgrasp/hal/can/socketcan_bus.hpp"
#include "vcan_harness.hpp"

namespace {

using cgrasp::firmware_bridge::DriverPhase;
using cgrasp::firmware_bridge::GripperDriver;
using cgrasp::hal::GripperFault;
using cgrasp::vcan::check;
using cgrasp::vcan::drive_until;

constexpr std::uint8_t kNode = 0x10;
std::string g_bus = "vcan0";
std::string g_node = "/bin/vcan_node";

pid_t start_node(const char* object_width, const char* drop_every = "0") {
  const char* argv[] = {g_node.c_str(), "--bus",        g_bus.c_str(), "--object-width",
                        object_width,   "--drop-every", drop_every,    nullptr};
  return cgrasp::vcan::spawn(argv);
}

// A raw CAN_RAW socket for injecting frames the driver and node do not send themselves.
int raw_socket() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, g_bus.c_str(), IFNAMSIZ - 1);
  ::ioctl(fd, SIOCGIFINDEX, &ifr);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  return fd;
}

void raw_send(int fd, std::uint32_t can_id, std::uint8_t len, std::initializer_list<std::uint8_t> bytes) {
  can_frame f{};
  f.can_id = can_id;
  f.len = len;
  std::size_t i = 0;
  for (std::uint8_t b : bytes)
    if (i < 8) f.data[i++] = b;
  if (::write(fd, &f, sizeof(f)) != sizeof(f)) std::perror("raw write");
}

// The TCG guest shows tens of milliseconds of scheduling jitter (the frame ping-pong's p99 is
// about 50 ms there), so the suite runs the heartbeat at 100 ms with the consumer at the
// 3-period maximum; the unit tests check the 50 ms / 2.5-period default exactly.
constexpr std::uint16_t kHeartbeatMs = 100;
cgrasp::firmware_bridge::GripperDriverConfig suite_config() {
  cgrasp::firmware_bridge::GripperDriverConfig c;
  c.node_id = kNode;
  c.heartbeat_ms = kHeartbeatMs;
  c.heartbeat_timeout_us = 3U * kHeartbeatMs * 1000U;
  return c;
}

struct Rig {
  cgrasp::hal::can::SocketCanBus bus{g_bus};
  cgrasp::firmware_bridge::GripperDriverConfig config = suite_config();
  GripperDriver driver{bus, config};
  bool ready(int timeout_ms = 5000) {
    return drive_until(
        driver, bus, [&] { return driver.phase() == DriverPhase::kReady; }, timeout_ms);
  }
  bool done(int timeout_ms = 5000) {
    return drive_until(
        driver, bus, [&] { return driver.status().motion_done; }, timeout_ms);
  }
  void idle(int ms) {
    (void)drive_until(
        driver, bus, [] { return false; }, ms);
  }
};

bool bring_up(Rig& rig) {
  cgrasp::lib::Status s = rig.driver.configure();
  if (s.ok()) s = rig.driver.activate();
  check(s.ok(), "driver activates on %s (%s)", g_bus.c_str(), s.ok() ? "ok" : s.to_string().c_str());
  if (!s.ok()) return false;
  const bool ready = rig.ready();
  check(ready, "driver reaches ready (phase %s)", std::string(to_string(rig.driver.phase())).c_str());
  return ready;
}

// Full open, close on the object, status, open.
void cycle(Rig& rig, double object_m, const char* label) {
  check(rig.driver.open().ok() && rig.done(), "%s: open", label);
  check(std::abs(rig.driver.status().width_m - 0.085) < 1e-4, "%s: width after open %.4f m", label,
        rig.driver.status().width_m);
  check(rig.driver.close(15.0).ok() && rig.done(), "%s: close(15 N)", label);
  rig.idle(50);  // force comes on TPDO2 (10 ms event timer): let a fresh one arrive
  const auto s = rig.driver.status();
  std::printf("STATUS %s width_m=%.4f force_n=%.2f object=%d fault=%d ready=%d\n", label, s.width_m, s.force_n,
              s.object_detected, s.fault, s.ready);
  check(s.object_detected && std::abs(s.width_m - object_m) < 1e-4 && s.force_n > 13.5,
        "%s: stalled on the %.3f m object with force >= 90%% of 15 N", label, object_m);
  check(rig.driver.open().ok() && rig.done(), "%s: open again", label);
  check(!rig.driver.status().object_detected && std::abs(rig.driver.status().width_m - 0.085) < 1e-4, "%s: released",
        label);
}

int scenario_cycle() {
  const pid_t node = start_node("0.05");
  Rig rig;
  if (bring_up(rig)) cycle(rig, 0.05, "cycle");
  cgrasp::vcan::stop(node, SIGTERM);
  return cgrasp::vcan::exit_code();
}

int scenario_drops() {
  const pid_t node = start_node("0.05", "9");  // every 9th frame lost each way
  Rig rig;
  if (bring_up(rig)) {
    cycle(rig, 0.05, "drops");
    const auto& c = rig.driver.counters();
    std::printf("COUNTERS drops sdo_timeouts=%u set_point_retries=%u heartbeat_losses=%u recoveries=%u\n",
                c.sdo_timeouts, c.set_point_retries, c.heartbeat_losses, rig.driver.status().recoveries);
    check(rig.driver.phase() == DriverPhase::kReady, "drops: ready at the end");
  }
  cgrasp::vcan::stop(node, SIGTERM);
  return cgrasp::vcan::exit_code();
}

int scenario_flood() {
  const pid_t node = start_node("0.04");
  Rig rig;
  if (bring_up(rig)) {
    // cangen with no gap (as fast as the guest can send; the rate is printed) on an id
    // neither side listens to, for the whole cycle; a raw socket counts the flood.
    const int counter = raw_socket();
    can_filter only_flood{0x7FF, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
    ::setsockopt(counter, SOL_CAN_RAW, CAN_RAW_FILTER, &only_flood, sizeof(only_flood));
    int rcvbuf = 4 << 20;
    ::setsockopt(counter, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
    const char* argv[] = {"/bin/cangen", g_bus.c_str(), "-g", "0", "-I", "7FF", "-L", "8", "-D", "i", nullptr};
    const pid_t flood = cgrasp::vcan::spawn(argv);
    const auto t0 = cgrasp::lib::SteadyClock::now();
    std::uint64_t flood_frames = 0;
    can_frame fr{};
    auto count = [&] {
      while (::recv(counter, &fr, sizeof(fr), MSG_DONTWAIT) == sizeof(fr)) ++flood_frames;
    };
    rig.idle(300);
    count();
    cycle(rig, 0.04, "flood");
    count();
    const double seconds = cgrasp::lib::to_ms(cgrasp::lib::SteadyClock::now() - t0) / 1000.0;
    std::printf("COUNTERS flood cangen_frames=%llu over %.2f s = %.0f frames/s\n",
                static_cast<unsigned long long>(flood_frames), seconds, flood_frames / seconds);
    check(flood_frames > 1000, "flood: the bus carried the flood (%llu frames)",
          static_cast<unsigned long long>(flood_frames));
    ::close(counter);
    check(rig.driver.counters().heartbeat_losses == 0, "flood: no heartbeat lost (%u)",
          rig.driver.counters().heartbeat_losses);
    cgrasp::vcan::stop(flood, SIGTERM);
    const auto st = rig.bus.stats();
    std::printf("COUNTERS flood rx_frames=%llu rx_dropped=%llu tx_deferred=%llu\n",
                static_cast<unsigned long long>(st.rx_frames), static_cast<unsigned long long>(st.rx_dropped),
                static_cast<unsigned long long>(st.tx_deferred));
  }
  cgrasp::vcan::stop(node, SIGTERM);
  return cgrasp::vcan::exit_code();
}

int scenario_restart() {
  pid_t node = start_node("0.03");
  Rig rig;
  if (bring_up(rig)) {
    check(rig.driver.close(20.0).ok(), "restart: close issued");
    const bool moving = drive_until(
        rig.driver, rig.bus,
        [&] { return rig.driver.status().command_acknowledged && rig.driver.status().width_m < 0.07; }, 3000);
    check(moving, "restart: closing (width %.4f m)", rig.driver.status().width_m);
    cgrasp::vcan::stop(node, SIGKILL);  // mid-close
    const auto killed = cgrasp::lib::SteadyClock::now();
    const bool fault = drive_until(
        rig.driver, rig.bus, [&] { return rig.driver.status().fault; }, 2000);
    const double fault_ms = cgrasp::lib::to_ms(cgrasp::lib::SteadyClock::now() - killed);
    check(fault && rig.driver.status().fault_reason == GripperFault::kHeartbeatLost,
          "restart: heartbeat_lost reported %.1f ms after the kill", fault_ms);
    check(fault_ms <= 3 * kHeartbeatMs + 50.0,
          "restart: within three heartbeat periods (+50 ms guest scheduling slack)");
    check(!rig.driver.status().ready && rig.driver.close(20.0).code() == cgrasp::lib::ErrorCode::kFailedPrecondition,
          "restart: commands refused while faulted");
    node = start_node("0.03");
    check(rig.ready(), "restart: ready again after the node's boot-up");
    check(!rig.driver.status().fault && rig.driver.status().recoveries == 1, "restart: fault cleared, 1 recovery");
    check(rig.driver.close(20.0).ok() && rig.done() && rig.driver.status().object_detected,
          "restart: close completes on the object after recovery");
  }
  cgrasp::vcan::stop(node, SIGTERM);
  return cgrasp::vcan::exit_code();
}

int scenario_bad_frames() {
  const pid_t node = start_node("0.05");
  Rig rig;
  if (bring_up(rig)) {
    const int fd = raw_socket();
    can_filter f{0x590, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
    can_filter filters[] = {f, {0x090, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG}};
    ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, sizeof(filters));
    auto read_reply = [&](std::uint32_t id, can_frame* out, int ms) {
      const auto end = cgrasp::lib::SteadyClock::now() + std::chrono::milliseconds(ms);
      while (cgrasp::lib::SteadyClock::now() < end) {
        rig.idle(2);
        can_frame fr{};
        while (::recv(fd, &fr, sizeof(fr), MSG_DONTWAIT) == sizeof(fr)) {
          if (fr.can_id == id) {
            *out = fr;
            return true;
          }
        }
      }
      return false;
    };
    can_frame reply{};
    // Unknown object: SDO abort 0x06020000 from the node (the user SDO channel of the driver).
    check(rig.driver.start_user_upload(0x2FFF, 0).ok(), "bad_frames: SDO upload of 0x2FFF sent");
    drive_until(
        rig.driver, rig.bus,
        [&] { return rig.driver.user_sdo_state() != cgrasp::firmware_bridge::SdoClient::State::kBusy; }, 1000);
    check(rig.driver.user_sdo_state() == cgrasp::firmware_bridge::SdoClient::State::kAborted &&
              rig.driver.user_sdo_abort() == 0x06020000,
          "bad_frames: abort 0x%08X (want 0x06020000)", rig.driver.user_sdo_abort());
    // An SDO request with DLC 4: ignored (no answer), the node lives on.
    while (::recv(fd, &reply, sizeof(reply), MSG_DONTWAIT) == sizeof(reply)) {
    }  // the abort above
    raw_send(fd, 0x610, 4, {0x40, 0x00, 0x10, 0x00});
    check(!read_reply(0x590, &reply, 300), "bad_frames: SDO with DLC 4 gets no answer");
    // An RPDO with DLC 2: EMCY 0x8210, not processed.
    raw_send(fd, 0x210, 2, {0x00, 0x00});
    const bool emcy = read_reply(0x090, &reply, 500);
    check(emcy && reply.data[0] == 0x10 && reply.data[1] == 0x82, "bad_frames: EMCY 0x8210 for the short RPDO");
    // Frames with wrong DLC on the driver's own identifiers: counted, no crash.
    raw_send(fd, 0x710, 3, {0x05, 0x00, 0x00});
    raw_send(fd, 0x190, 2, {0x37, 0x02});
    raw_send(fd, 0x590, 5, {0x43, 0x00, 0x10, 0x00, 0x00});
    rig.idle(200);
    check(rig.driver.counters().malformed_frames >= 2, "bad_frames: driver counted %u malformed frames",
          rig.driver.counters().malformed_frames);
    check(rig.driver.phase() == DriverPhase::kReady && !rig.driver.status().fault, "bad_frames: driver still ready");
    check(rig.driver.status().device_error_code == 0x8210, "bad_frames: EMCY code 0x%04X decoded",
          rig.driver.status().device_error_code);
    cycle(rig, 0.05, "bad_frames");
    ::close(fd);
  }
  cgrasp::vcan::stop(node, SIGTERM);
  return cgrasp::vcan::exit_code();
}

int scenario_bus_off() {
  const pid_t node = start_node("0.05");
  Rig rig;
  if (bring_up(rig)) {
    // Simulated: vcan has no controller, so a raw socket writes the error frames a CAN
    // controller driver would deliver (CAN_ERR_BUSOFF, later CAN_ERR_RESTARTED).
    const int fd = raw_socket();
    raw_send(fd, CAN_ERR_FLAG | CAN_ERR_BUSOFF, 8, {});
    const bool off = drive_until(
        rig.driver, rig.bus, [&] { return rig.driver.phase() == DriverPhase::kBusOff; }, 1000);
    check(off && rig.driver.status().fault_reason == GripperFault::kBusOff,
          "bus_off: driver in bus_off, fault bus_off");
    const auto tx = rig.bus.stats().tx_frames;
    rig.idle(300);
    check(rig.bus.stats().tx_frames == tx, "bus_off: nothing transmitted while bus-off");
    raw_send(fd, CAN_ERR_FLAG | CAN_ERR_RESTARTED, 8, {});
    check(rig.ready(), "bus_off: resynchronised to ready after the restart");
    check(!rig.driver.status().fault && rig.driver.status().recoveries == 1, "bus_off: fault cleared, 1 recovery");
    raw_send(fd, CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT, 8, {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 130, 0});
    rig.idle(100);
    check(rig.bus.bus_state() == cgrasp::hal::can::CanBusState::kErrorPassive &&
              rig.driver.phase() == DriverPhase::kReady,
          "bus_off: error passive decoded, driver keeps working");
    ::close(fd);
  }
  cgrasp::vcan::stop(node, SIGTERM);
  return cgrasp::vcan::exit_code();
}

}  // namespace

// A CiA 301 node on the gripper's id that is not the gripper (a CiA 401 device type, then
// someone else's product code): the boot-up check refuses it, names what differed, and the
// refusal holds without resetting the node again.
int scenario_foreign() {
  struct Case {
    const char* option;
    const char* value;
    const char* reason;
  };
  const Case cases[] = {
      {"--device-type", "0x000F0191",
       "gripper node 16: 0x1000 device type 0x000F0191 is not CiA 402 (low word 0x0192)"},
      {"--product-code", "0x12345678", "gripper node 16: 0x1018:2 product code 0x12345678, expected 0x43475250"},
  };
  for (const Case& c : cases) {
    const char* argv[] = {g_node.c_str(), "--bus", g_bus.c_str(), c.option, c.value, nullptr};
    const pid_t node = cgrasp::vcan::spawn(argv);
    Rig rig;
    cgrasp::lib::Status s = rig.driver.configure();
    if (s.ok()) s = rig.driver.activate();
    check(s.ok(), "foreign %s: driver activates", c.option);
    const bool refused = drive_until(
        rig.driver, rig.bus, [&] { return rig.driver.phase() == DriverPhase::kRefused; }, 5000);
    const std::string reason(rig.driver.boot_error().message());
    std::printf("REFUSED %s: %s\n", c.option, reason.c_str());
    check(refused && rig.driver.status().fault_reason == cgrasp::hal::GripperFault::kWrongDevice,
          "foreign %s: refused as wrong_device (phase %s)", c.option,
          std::string(to_string(rig.driver.phase())).c_str());
    check(reason == c.reason, "foreign %s: the reason names the object, the value read and expected", c.option);
    rig.idle(1000);
    check(rig.driver.phase() == DriverPhase::kRefused && rig.driver.counters().identity_mismatches == 3,
          "foreign %s: latched after 3 reads (%u), no reset loop", c.option, rig.driver.counters().identity_mismatches);
    cgrasp::vcan::stop(node, SIGTERM);
  }
  return cgrasp::vcan::exit_code();
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: vcan_suite <cycle|drops|flood|restart|bad_frames|bus_off|foreign> [--bus B] [--node PATH]\n");
    return 2;
  }
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--bus") == 0) g_bus = argv[i + 1];
    if (std::strcmp(argv[i], "--node") == 0) g_node = argv[i + 1];
  }
  ::signal(SIGPIPE, SIG_IGN);
  const std::string s = argv[1];
  int rc = 2;
  if (s == "cycle")
    rc = scenario_cycle();
  else if (s == "drops")
    rc = scenario_drops();
  else if (s == "flood")
    rc = scenario_flood();
  else if (s == "restart")
    rc = scenario_restart();
  else if (s == "bad_frames")
    rc = scenario_bad_frames();
  else if (s == "bus_off")
    rc = scenario_bus_off();
  else if (s == "foreign")
    rc = scenario_foreign();
  std::printf("SCENARIO %s %s\n", s.c_str(), rc == 0 ? "PASS" : "FAIL");
  return rc;
}
