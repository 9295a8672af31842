#include "cgrasp/hal/can/can_error.hpp"

namespace cgrasp::hal::can {

std::string_view to_string(CanBusState state) noexcept {
  switch (state) {
    case CanBusState::kErrorActive: return "error_active";
    case CanBusState::kErrorWarning: return "error_warning";
    case CanBusState::kErrorPassive: return "error_passive";
    case CanBusState::kBusOff: return "bus_off";
  }
  return "unknown";
}

CanErrorInfo decode_error_frame(const CanFrame& frame) noexcept {
  CanErrorInfo info;
  info.classes = frame.can_id & error_class::kAll;
  // Bytes past len are not trusted: a short error frame carries no detail.
  auto byte = [&frame](std::size_t i) -> std::uint8_t { return i < frame.len ? frame.data[i] : 0; };
  info.bus_off = (info.classes & error_class::kBusOff) != 0;
  info.restarted = (info.classes & error_class::kRestarted) != 0;
  info.no_ack = (info.classes & error_class::kNoAck) != 0;
  info.tx_timeout = (info.classes & error_class::kTxTimeout) != 0;
  if ((info.classes & error_class::kController) != 0) {
    const std::uint8_t c = byte(1);
    info.rx_overflow = (c & controller_state::kRxOverflow) != 0;
    info.tx_overflow = (c & controller_state::kTxOverflow) != 0;
    info.error_warning = (c & (controller_state::kRxWarning | controller_state::kTxWarning)) != 0;
    info.error_passive = (c & (controller_state::kRxPassive | controller_state::kTxPassive)) != 0;
    info.back_to_active = (c & controller_state::kActive) != 0;
  }
  if ((info.classes & error_class::kProtocol) != 0) {
    info.protocol_violation = true;
    info.protocol_type = byte(2);
    info.protocol_location = byte(3);
  }
  if ((info.classes & error_class::kCounters) != 0) {
    info.tx_error_count = byte(6);
    info.rx_error_count = byte(7);
  }
  return info;
}

CanBusState next_bus_state(CanBusState current, const CanErrorInfo& info) noexcept {
  if (info.bus_off) return CanBusState::kBusOff;
  // A restarted controller starts error-active (ISO 11898-1: counters reset after recovery).
  if (info.restarted || info.back_to_active) return CanBusState::kErrorActive;
  if (current == CanBusState::kBusOff) return current;  // only a restart leaves bus-off
  if (info.error_passive) return CanBusState::kErrorPassive;
  if (info.error_warning) return CanBusState::kErrorWarning;
  return current;
}

CanFrame make_bus_off_frame() noexcept {
  CanFrame f;
  f.can_id = kErrorFlag | error_class::kBusOff;
  f.len = 8;
  return f;
}

CanFrame make_restarted_frame() noexcept {
  CanFrame f;
  f.can_id = kErrorFlag | error_class::kRestarted;
  f.len = 8;
  return f;
}

CanFrame make_controller_frame(std::uint8_t state_bits, std::uint8_t tx_errors, std::uint8_t rx_errors) noexcept {
  CanFrame f;
  f.can_id = kErrorFlag | error_class::kController | error_class::kCounters;
  f.len = 8;
  f.data[1] = state_bits;
  f.data[6] = tx_errors;
  f.data[7] = rx_errors;
  return f;
}

}  // namespace cgrasp::hal::can
