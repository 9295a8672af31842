#include "cgrasp/firmware_bridge/gripper_cosim.hpp"

namespace cgrasp::firmware_bridge {

namespace {
hal::can::VirtualCanBusOptions cosim_bus_options() {
  hal::can::VirtualCanBusOptions o;
  o.name = "virtual";
  o.clock = hal::can::VirtualCanBusOptions::Clock::kManual;
  return o;
}
}  // namespace

GripperCoSim::GripperCoSim(const GripperCoSimConfig& config)
    : config_(config),
      bus_(cosim_bus_options()),
      node_ep_(bus_.endpoint()),
      driver_ep_(bus_.endpoint()),
      monitor_ep_(bus_.endpoint()) {
  port_ = std::make_unique<firmware::CanBusPort>(*node_ep_);
  node_ = std::make_unique<firmware::GripperNode>(config_.node, *port_);
  host_ = std::make_unique<firmware::NodeHost>(*node_ep_, *node_);
  driver_ = std::make_unique<GripperDriver>(*driver_ep_, config_.driver);
}

lib::Status GripperCoSim::start() {
  CGRASP_RETURN_IF_ERROR(node_ep_->configure(firmware::node_bus_options(node_->node_id())));
  CGRASP_RETURN_IF_ERROR(node_ep_->activate());
  hal::can::CanBusOptions monitor;
  monitor.error_mask = hal::can::error_class::kAll;
  CGRASP_RETURN_IF_ERROR(monitor_ep_->configure(monitor));
  CGRASP_RETURN_IF_ERROR(monitor_ep_->activate());
  if (config_.candump_path != nullptr) CGRASP_RETURN_IF_ERROR(log_.open(config_.candump_path, bus_.name()));
  node_->start();
  CGRASP_RETURN_IF_ERROR(driver_->configure());
  return driver_->activate();
}

void GripperCoSim::set_node_powered(bool powered) noexcept {
  if (powered && !node_powered_) node_->start();
  node_powered_ = powered;
}

lib::Status GripperCoSim::step(std::uint32_t dt_us) noexcept {
  now_us_ += dt_us;
  bus_.advance(lib::Microseconds(dt_us));
  if (node_powered_) {
    CGRASP_RETURN_IF_ERROR(host_->step(dt_us));
  } else {
    hal::can::CanFrame lost;
    for (;;) {  // a node without power takes nothing off the bus
      CGRASP_ASSIGN_OR_RETURN(const bool got, node_ep_->receive(lost));
      if (!got) break;
    }
  }
  CGRASP_RETURN_IF_ERROR(driver_->process(dt_us));
  if (log_.is_open()) {
    CGRASP_RETURN_IF_ERROR(log_.drain(*monitor_ep_).status());  // the log counts its lines
  } else {
    hal::can::CanFrame f;
    for (;;) {
      CGRASP_ASSIGN_OR_RETURN(const bool got, monitor_ep_->receive(f));
      if (!got) break;
    }
  }
  return lib::Status::ok_status();
}

}  // namespace cgrasp::firmware_bridge
