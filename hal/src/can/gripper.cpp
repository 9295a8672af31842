#include "cgrasp/hal/gripper.hpp"

namespace cgrasp::hal {

std::string_view to_string(GripperFault fault) noexcept {
  switch (fault) {
    case GripperFault::kNone: return "none";
    case GripperFault::kNotResponding: return "not_responding";
    case GripperFault::kHeartbeatLost: return "heartbeat_lost";
    case GripperFault::kNodeRestarted: return "node_restarted";
    case GripperFault::kDeviceFault: return "device_fault";
    case GripperFault::kBusOff: return "bus_off";
    case GripperFault::kProtocolError: return "protocol_error";
    case GripperFault::kCommandRejected: return "command_rejected";
    case GripperFault::kWrongDevice: return "wrong_device";
  }
  return "unknown";
}

}  // namespace cgrasp::hal
