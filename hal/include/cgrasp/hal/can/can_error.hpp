// Decoding of CAN error frames (Linux's linux/can/error.h layout) into bus-state facts.
//
// SocketCAN delivers controller events as frames with kErrorFlag: the low can_id bits name the
// error classes, data[1] the controller state, data[2..3] the protocol violation, data[6..7]
// the TX/RX error counters. The virtual bus injects frames in the same layout.
// Real-time safety: pure functions, no allocation.
#pragma once

#include <cstdint>
#include <string_view>

#include "cgrasp/hal/can/can_frame.hpp"

namespace cgrasp::hal::can {

// Error classes (can_id bits of an error frame) and the CAN_RAW_ERR_FILTER mask of them.
namespace error_class {
inline constexpr std::uint32_t kTxTimeout = 0x001;
inline constexpr std::uint32_t kLostArbitration = 0x002;
inline constexpr std::uint32_t kController = 0x004;
inline constexpr std::uint32_t kProtocol = 0x008;
inline constexpr std::uint32_t kTransceiver = 0x010;
inline constexpr std::uint32_t kNoAck = 0x020;
inline constexpr std::uint32_t kBusOff = 0x040;
inline constexpr std::uint32_t kBusError = 0x080;
inline constexpr std::uint32_t kRestarted = 0x100;
inline constexpr std::uint32_t kCounters = 0x200;
inline constexpr std::uint32_t kAll = 0x1FFFFFFFU;  // CAN_ERR_MASK
}  // namespace error_class

// data[1] bits of a kController error frame.
namespace controller_state {
inline constexpr std::uint8_t kRxOverflow = 0x01;
inline constexpr std::uint8_t kTxOverflow = 0x02;
inline constexpr std::uint8_t kRxWarning = 0x04;
inline constexpr std::uint8_t kTxWarning = 0x08;
inline constexpr std::uint8_t kRxPassive = 0x10;
inline constexpr std::uint8_t kTxPassive = 0x20;
inline constexpr std::uint8_t kActive = 0x40;
}  // namespace controller_state

// The fault-confinement state of the local controller (ISO 11898-1).
enum class CanBusState : std::uint8_t { kErrorActive, kErrorWarning, kErrorPassive, kBusOff };
[[nodiscard]] std::string_view to_string(CanBusState state) noexcept;

struct CanErrorInfo {
  std::uint32_t classes = 0;  // error_class bits
  bool bus_off = false;
  bool restarted = false;       // controller left bus-off (restart-ms or manual restart)
  bool error_passive = false;   // RX or TX error counter >= 128
  bool error_warning = false;   // RX or TX error counter >= 96
  bool back_to_active = false;  // controller reports error-active again
  bool rx_overflow = false;     // controller RX buffer overflow: frames were lost
  bool tx_overflow = false;
  bool protocol_violation = false;
  bool no_ack = false;
  bool tx_timeout = false;
  std::uint8_t protocol_type = 0;      // data[2], CAN_ERR_PROT_* bits
  std::uint8_t protocol_location = 0;  // data[3]
  std::uint8_t tx_error_count = 0;     // data[6], valid when classes has kCounters
  std::uint8_t rx_error_count = 0;     // data[7]
};

// Precondition: frame.is_error(). Any content decodes (unknown bits are ignored).
[[nodiscard]] CanErrorInfo decode_error_frame(const CanFrame& frame) noexcept;

// The bus state after an error event, starting from `current`.
[[nodiscard]] CanBusState next_bus_state(CanBusState current, const CanErrorInfo& info) noexcept;

// Builders used by the virtual bus and by tests that inject faults on vcan.
[[nodiscard]] CanFrame make_bus_off_frame() noexcept;
[[nodiscard]] CanFrame make_restarted_frame() noexcept;
[[nodiscard]] CanFrame make_controller_frame(std::uint8_t state_bits, std::uint8_t tx_errors,
                                             std::uint8_t rx_errors) noexcept;

}  // namespace cgrasp::hal::can
