// CiA 402 (IEC 61800-7-201) drive state machine: statusword 0x6041 bit patterns per state,
// controlword 0x6040 commands, and the transition function the firmware node steps.
//
// Statusword state bits (6 switch-on-disabled, 5 quick-stop, 3 fault, 2 operation-enabled,
// 1 switched-on, 0 ready-to-switch-on), matched under the standard masks:
//   not ready to switch on  xxxx xxxx x0xx 0000 (mask 0x4F, value 0x00)
//   switch on disabled      xxxx xxxx x1xx 0000 (0x4F, 0x40)
//   ready to switch on      xxxx xxxx x01x 0001 (0x6F, 0x21)
//   switched on             xxxx xxxx x01x 0011 (0x6F, 0x23)
//   operation enabled       xxxx xxxx x01x 0111 (0x6F, 0x27)
//   quick stop active       xxxx xxxx x00x 0111 (0x6F, 0x07)
//   fault reaction active   xxxx xxxx x0xx 1111 (0x4F, 0x0F)
//   fault                   xxxx xxxx x0xx 1000 (0x4F, 0x08)
// Real-time safety: pure functions, no allocation.
#pragma once

#include <cstdint>
#include <string_view>

namespace cgrasp::firmware_bridge::cia402 {

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,  // a statusword matching no pattern
};
[[nodiscard]] std::string_view to_string(DriveState state) noexcept;

namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 1U << 0;
inline constexpr std::uint16_t kSwitchedOn = 1U << 1;
inline constexpr std::uint16_t kOperationEnabled = 1U << 2;
inline constexpr std::uint16_t kFault = 1U << 3;
inline constexpr std::uint16_t kVoltageEnabled = 1U << 4;
inline constexpr std::uint16_t kQuickStop = 1U << 5;  // 1 = quick stop NOT active
inline constexpr std::uint16_t kSwitchOnDisabled = 1U << 6;
inline constexpr std::uint16_t kWarning = 1U << 7;
inline constexpr std::uint16_t kRemote = 1U << 9;
inline constexpr std::uint16_t kTargetReached = 1U << 10;
inline constexpr std::uint16_t kInternalLimit = 1U << 11;
inline constexpr std::uint16_t kSetPointAcknowledge = 1U << 12;  // profile position mode
inline constexpr std::uint16_t kFollowingError = 1U << 13;
inline constexpr std::uint16_t kStateMask = 0x006F;
}  // namespace statusword

namespace controlword {
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;
inline constexpr std::uint16_t kEnableOperation = 0x000F;  // also "switch on + enable operation"
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kDisableOperation = 0x0007;
inline constexpr std::uint16_t kFaultReset = 0x0080;  // acts on the 0 -> 1 edge of bit 7
// Profile position mode bits.
inline constexpr std::uint16_t kNewSetPoint = 1U << 4;
inline constexpr std::uint16_t kChangeSetImmediately = 1U << 5;
inline constexpr std::uint16_t kRelative = 1U << 6;
inline constexpr std::uint16_t kHalt = 1U << 8;
}  // namespace controlword

// Modes of operation (0x6060 / 0x6061).
inline constexpr std::int8_t kProfilePositionMode = 1;

// The state a statusword reports.
[[nodiscard]] DriveState decode_statusword(std::uint16_t sw) noexcept;
// The state bits (0-6) of a state; kUnknown gives 0.
[[nodiscard]] std::uint16_t statusword_state_bits(DriveState state) noexcept;

// Device control commands, decoded from controlword bits 7, 3, 2, 1, 0.
enum class Command : std::uint8_t {
  kNone,  // bit pattern matches no command (e.g. bit 7 set without an edge)
  kShutdown,
  kSwitchOn,
  kEnableOperation,  // "switch on + enable operation" / "enable operation"
  kDisableVoltage,
  kQuickStop,
  kFaultReset,  // bit 7 rose since the previous controlword
};
[[nodiscard]] Command decode_controlword(std::uint16_t cw, std::uint16_t previous_cw) noexcept;

// One evaluation of the state machine (transitions 1-16): the state after applying command
// in `state`. fault_active raises transition 13 from any state; kFaultReactionActive goes to
// kFault (14) once the reaction is done (reaction_done); fault reset (15) needs the fault
// condition gone. kQuickStopActive ends in kSwitchOnDisabled (12, quick stop option code 2)
// when stopped. kEnableOperation from kReadyToSwitchOn passes through kSwitchedOn (3 then 4
// on the next evaluation).
[[nodiscard]] DriveState next_state(DriveState state, Command command, bool fault_active, bool reaction_done) noexcept;

}  // namespace cgrasp::firmware_bridge::cia402
