// Gripper: the device interface the pipeline closes the hand through, with the lifecycle of
// every hal device (configure -> activate -> deactivate, kError until reconfigured).
//
// Commands are non-blocking requests: open(), close(force_n) and move(width_m) return at once
// and the gripper works on them while the owner keeps calling process(elapsed_us) from its
// cycle. status() says what is known: a gripper without feedback (a raw PWM hand) reports
// feedback_available = false and NaN for what it cannot measure, never an invented value.
//
// Units: width_m is the opening between the fingertips in metres, force_n the grip force in
// newtons. Real-time safety: after activate(), commands, process() and status() make no heap
// allocation and never block. Not thread-safe: call from one thread.
#pragma once

#include <cstdint>
#include <string_view>

#include "cgrasp/hal/lifecycle.hpp"
#include "cgrasp/lib/status.hpp"

namespace cgrasp::hal {

// Why a gripper is in fault, when it is.
enum class GripperFault : std::uint8_t {
  kNone,
  kNotResponding,    // no boot-up or heartbeat from the node within the configured time
  kHeartbeatLost,    // heartbeats stopped after the node was running
  kNodeRestarted,    // the node sent a boot-up message while it was in use
  kDeviceFault,      // the node reported a fault (EMCY, CiA 402 fault state)
  kBusOff,           // the CAN controller went bus-off
  kProtocolError,    // SDO abort or timeout while configuring the node
  kCommandRejected,  // the node refused or never acknowledged a command
  kWrongDevice,      // the node's device type or identity is not the configured one (CiA 302-2)
};
[[nodiscard]] std::string_view to_string(GripperFault fault) noexcept;

struct GripperStatus {
  bool feedback_available = false;  // false: width_m, force_n and object_detected are unknown
  bool ready = false;               // accepts commands now
  bool fault = false;
  GripperFault fault_reason = GripperFault::kNone;
  std::uint16_t device_error_code = 0;  // last device error (CANopen EMCY code), 0 if none
  double width_m = 0.0;                 // measured opening (NaN without feedback)
  double force_n = 0.0;                 // measured grip force (NaN without feedback)
  bool object_detected = false;         // the fingers stalled on an object at the force limit
  bool command_acknowledged = false;    // the last command was accepted by the device
  bool motion_done = false;             // target reached, or stopped on an object
  std::uint32_t commands_sent = 0;      // commands issued since activate()
  std::uint32_t recoveries = 0;         // times the gripper came back from a fault by itself
};

class Gripper {
 public:
  Gripper() = default;
  Gripper(const Gripper&) = delete;
  Gripper& operator=(const Gripper&) = delete;
  virtual ~Gripper() = default;

  virtual lib::Status configure() = 0;
  virtual lib::Status activate() = 0;
  virtual lib::Status deactivate() = 0;
  [[nodiscard]] virtual LifecycleState state() const noexcept = 0;

  // Requests; kFailedPrecondition when not ready, kOutOfRange for values beyond the
  // gripper's limits, kUnavailable for what the hardware cannot do (move() without feedback).
  virtual lib::Status open() noexcept = 0;
  virtual lib::Status close(double force_n) noexcept = 0;
  virtual lib::Status move(double width_m) noexcept = 0;

  // One cycle: reads the bus, steps the protocol, sends what is due. elapsed_us is the time
  // since the previous call. Errors are bus-level failures; device faults show in status().
  virtual lib::Status process(std::uint32_t elapsed_us) noexcept = 0;
  [[nodiscard]] virtual GripperStatus status() const noexcept = 0;
};

}  // namespace cgrasp::hal
