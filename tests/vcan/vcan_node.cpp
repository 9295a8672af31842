// The gripper firmware node as its own process on a SocketCAN interface, for the vcan suite:
//   vcan_node --bus vcan0 [--node-id 16] [--object-width 0.05] [--drop-every N]
//             [--device-type 0x00020192] [--product-code 0x43475250]
// --drop-every N loses every Nth frame in each direction in the port layer: a lossy link
// between node and bus (the kernel's vcan itself never loses frames).
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cgrasp/firmware_bridge/firmware/gripper_node.hpp"
#include "cgrasp/firmware_bridge/firmware/node_host.hpp"
#include "cgrasp/hal/can/socketcan_bus.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

using cgrasp::hal::can::CanFrame;

class LossyBus final : public cgrasp::hal::can::CanBus {
 public:
  LossyBus(cgrasp::hal::can::CanBus& inner, unsigned every) : inner_(inner), every_(every) {}
  cgrasp::lib::Status configure(const cgrasp::hal::can::CanBusOptions& o) override { return inner_.configure(o); }
  cgrasp::lib::Status activate() override { return inner_.activate(); }
  cgrasp::lib::Status deactivate() override { return inner_.deactivate(); }
  cgrasp::hal::LifecycleState state() const noexcept override { return inner_.state(); }
  cgrasp::lib::Status send(const CanFrame& f) noexcept override {
    if (lose()) return cgrasp::lib::Status::ok_status();
    return inner_.send(f);
  }
  cgrasp::lib::Result<bool> receive(CanFrame& out) noexcept override {
    for (;;) {
      auto r = inner_.receive(out);
      if (!r.ok() || !*r || !lose()) return r;
    }
  }
  cgrasp::lib::Status flush() noexcept override { return inner_.flush(); }
  cgrasp::lib::Status wait(cgrasp::lib::Nanoseconds t) noexcept override { return inner_.wait(t); }
  cgrasp::hal::can::CanBusState bus_state() const noexcept override { return inner_.bus_state(); }
  cgrasp::hal::can::CanBusStats stats() const noexcept override { return inner_.stats(); }
  std::string_view name() const noexcept override { return inner_.name(); }
  unsigned lost() const { return lost_; }

 private:
  bool lose() {
    if (every_ == 0 || ++count_ % every_ != 0) return false;
    ++lost_;
    return true;
  }
  cgrasp::hal::can::CanBus& inner_;
  unsigned every_;
  unsigned count_ = 0;
  unsigned lost_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string bus_name = "vcan0";
  int node_id = 0x10;
  double object_width_m = 0.0;
  unsigned drop_every = 0;
  cgrasp::firmware_bridge::firmware::GripperNodeConfig config;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--bus")
      bus_name = argv[i + 1];
    else if (key == "--node-id")
      node_id = std::atoi(argv[i + 1]);
    else if (key == "--object-width")
      object_width_m = std::atof(argv[i + 1]);
    else if (key == "--drop-every")
      drop_every = static_cast<unsigned>(std::atoi(argv[i + 1]));
    // A node that reports someone else's identity (the vcan suite's foreign scenario).
    else if (key == "--device-type")
      config.identity.device_type = static_cast<std::uint32_t>(std::strtoul(argv[i + 1], nullptr, 0));
    else if (key == "--product-code")
      config.identity.product_code = static_cast<std::uint32_t>(std::strtoul(argv[i + 1], nullptr, 0));
  }
  ::signal(SIGTERM, on_signal);
  ::signal(SIGINT, on_signal);
  cgrasp::hal::can::SocketCanBus socket_bus(bus_name);
  LossyBus bus(socket_bus, drop_every);
  const auto id = static_cast<std::uint8_t>(node_id);
  cgrasp::lib::Status s = bus.configure(cgrasp::firmware_bridge::firmware::node_bus_options(id));
  if (s.ok()) s = bus.activate();
  if (!s.ok()) {
    std::fprintf(stderr, "vcan_node: %s\n", s.to_string().c_str());
    return 3;
  }
  cgrasp::firmware_bridge::firmware::CanBusPort port(bus);
  config.node_id = id;
  cgrasp::firmware_bridge::firmware::GripperNode node(config, port);
  node.model().set_object_width(object_width_m);
  cgrasp::firmware_bridge::firmware::NodeHost host(bus, node);
  node.start();
  std::fprintf(stderr, "vcan_node: node 0x%02X on %s, object %.3f m, drop every %u\n", id, bus_name.c_str(),
               object_width_m, drop_every);
  s = host.run(g_stop, 1000);
  const auto& c = node.counters();
  std::fprintf(stderr, "vcan_node: exit (%s); sdo %u aborts %u malformed %u rpdo %u len_err %u emcy %u lost %u\n",
               s.ok() ? "ok" : s.to_string().c_str(), c.sdo_requests, c.sdo_aborts_sent, c.sdo_malformed,
               c.rpdo_received, c.rpdo_length_errors, c.emcy_sent, bus.lost());
  return s.ok() ? 0 : 4;
}
