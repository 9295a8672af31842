#include "cgrasp/firmware_bridge/cia402.hpp"

namespace cgrasp::firmware_bridge::cia402 {

std::string_view to_string(DriveState state) noexcept {
  switch (state) {
    case DriveState::kNotReadyToSwitchOn: return "not_ready_to_switch_on";
    case DriveState::kSwitchOnDisabled: return "switch_on_disabled";
    case DriveState::kReadyToSwitchOn: return "ready_to_switch_on";
    case DriveState::kSwitchedOn: return "switched_on";
    case DriveState::kOperationEnabled: return "operation_enabled";
    case DriveState::kQuickStopActive: return "quick_stop_active";
    case DriveState::kFaultReactionActive: return "fault_reaction_active";
    case DriveState::kFault: return "fault";
    case DriveState::kUnknown: return "unknown";
  }
  return "unknown";
}

DriveState decode_statusword(std::uint16_t sw) noexcept {
  switch (sw & 0x4F) {
    case 0x00: return DriveState::kNotReadyToSwitchOn;
    case 0x40: return DriveState::kSwitchOnDisabled;
    case 0x0F: return DriveState::kFaultReactionActive;
    case 0x08: return DriveState::kFault;
    default: break;
  }
  switch (sw & 0x6F) {
    case 0x21: return DriveState::kReadyToSwitchOn;
    case 0x23: return DriveState::kSwitchedOn;
    case 0x27: return DriveState::kOperationEnabled;
    case 0x07: return DriveState::kQuickStopActive;
    default: return DriveState::kUnknown;
  }
}

std::uint16_t statusword_state_bits(DriveState state) noexcept {
  switch (state) {
    case DriveState::kNotReadyToSwitchOn: return 0x00;
    case DriveState::kSwitchOnDisabled: return 0x40;
    case DriveState::kReadyToSwitchOn: return 0x21;
    case DriveState::kSwitchedOn: return 0x23;
    case DriveState::kOperationEnabled: return 0x27;
    case DriveState::kQuickStopActive: return 0x07;
    case DriveState::kFaultReactionActive: return 0x0F;
    case DriveState::kFault: return 0x08;
    case DriveState::kUnknown: return 0x00;
  }
  return 0x00;
}

Command decode_controlword(std::uint16_t cw, std::uint16_t previous_cw) noexcept {
  if ((cw & 0x80) != 0) return (previous_cw & 0x80) == 0 ? Command::kFaultReset : Command::kNone;
  if ((cw & 0x02) == 0) return Command::kDisableVoltage;      // xxxx xx0x
  if ((cw & 0x06) == 0x02) return Command::kQuickStop;        // xxxx x01x
  if ((cw & 0x07) == 0x06) return Command::kShutdown;         // xxxx x110
  if ((cw & 0x0F) == 0x07) return Command::kSwitchOn;         // xxxx 0111 (also disable operation)
  if ((cw & 0x0F) == 0x0F) return Command::kEnableOperation;  // xxxx 1111
  return Command::kNone;
}

DriveState next_state(DriveState state, Command command, bool fault_active, bool reaction_done) noexcept {
  if (fault_active && state != DriveState::kFault && state != DriveState::kFaultReactionActive) {
    return DriveState::kFaultReactionActive;  // 13
  }
  switch (state) {
    case DriveState::kNotReadyToSwitchOn: return DriveState::kSwitchOnDisabled;  // 1, after the self-test
    case DriveState::kSwitchOnDisabled:
      return command == Command::kShutdown ? DriveState::kReadyToSwitchOn : state;  // 2
    case DriveState::kReadyToSwitchOn:
      if (command == Command::kSwitchOn || command == Command::kEnableOperation) return DriveState::kSwitchedOn;  // 3
      if (command == Command::kDisableVoltage || command == Command::kQuickStop)
        return DriveState::kSwitchOnDisabled;  // 7
      return state;
    case DriveState::kSwitchedOn:
      if (command == Command::kEnableOperation) return DriveState::kOperationEnabled;  // 4
      if (command == Command::kShutdown) return DriveState::kReadyToSwitchOn;          // 6
      if (command == Command::kDisableVoltage || command == Command::kQuickStop)
        return DriveState::kSwitchOnDisabled;  // 10
      return state;
    case DriveState::kOperationEnabled:
      if (command == Command::kSwitchOn) return DriveState::kSwitchedOn;              // 5
      if (command == Command::kShutdown) return DriveState::kReadyToSwitchOn;         // 8
      if (command == Command::kDisableVoltage) return DriveState::kSwitchOnDisabled;  // 9
      if (command == Command::kQuickStop) return DriveState::kQuickStopActive;        // 11
      return state;
    case DriveState::kQuickStopActive:
      if (command == Command::kDisableVoltage || reaction_done) return DriveState::kSwitchOnDisabled;  // 12
      return state;
    case DriveState::kFaultReactionActive: return reaction_done ? DriveState::kFault : state;  // 14
    case DriveState::kFault:
      return command == Command::kFaultReset && !fault_active ? DriveState::kSwitchOnDisabled : state;  // 15
    case DriveState::kUnknown: return DriveState::kNotReadyToSwitchOn;
  }
  return state;
}

}  // namespace cgrasp::firmware_bridge::cia402
