// The URScript program cgrasp runs on the robot to stream joint targets, and the RTDE
// register layout it shares with the backend (docs/ur-rtde.md).
//
// The backend sends the program as plain text to the controller's secondary interface
// (TCP 30002) at activate(). On the robot it loops once per control period: reads the
// command, the keepalive sequence and the six target angles from RTDE input registers, echoes
// the sequence in an output register, and calls servoj toward the target (only after the
// sequence changed since the program started, so stale registers never move the arm). It stops the arm
// (stopj) and ends when told to (kCommandStop) or when the sequence has not changed for
// keepalive_cycles periods: a dead controller PC stops the robot even if TCP stays up.
// The first line is a marker the simulated controller recognises (it runs no other script).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "cgrasp/lib/result.hpp"

namespace cgrasp::hal::ur {

// Register layout (RTDE names): input_double_register_0..5 = target q [rad],
// input_int_register_0 = command, input_int_register_1 = keepalive sequence,
// output_int_register_0 = the sequence the program last saw (-1 once it ended).
inline constexpr int kTargetDoubleRegister0 = 0;
inline constexpr int kCommandIntRegister = 0;
inline constexpr int kSequenceIntRegister = 1;
inline constexpr int kEchoIntRegister = 0;
inline constexpr std::int32_t kCommandServo = 1;
inline constexpr std::int32_t kCommandStop = 2;
inline constexpr std::int32_t kEchoProgramEnded = -1;

inline constexpr std::string_view kServoProgramMarker = "# cgrasp-servo-program v1";

struct ServoProgramParams {
  double period_s = 0.002;                // servoj t: the control period (0.008 on CB3)
  double lookahead_s = 0.1;               // servoj lookahead_time, [0.03, 0.2]
  double gain = 300.0;                    // servoj gain, [100, 2000]
  int keepalive_cycles = 50;              // periods without a new sequence before the robot stops
  double stop_deceleration_rad_s2 = 4.0;  // stopj deceleration
};

// kInvalidArgument outside the ranges URScript's servoj accepts or for a non-positive period.
[[nodiscard]] lib::Status validate(const ServoProgramParams& p) noexcept;

// Writes the program text into out: its length, or kCapacityExceeded (4 KiB is plenty).
[[nodiscard]] lib::Result<std::size_t> write_servo_program(const ServoProgramParams& p, std::span<char> out) noexcept;

// The parameters from a program's marker line, or kNotFound when the text does not start with
// the marker, kParseError when a parameter is missing or malformed.
[[nodiscard]] lib::Result<ServoProgramParams> parse_servo_program(std::string_view script) noexcept;

}  // namespace cgrasp::hal::ur
