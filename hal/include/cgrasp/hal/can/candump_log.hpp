// Bus traffic log in the format of `candump -L` (can-utils), one frame per line:
//   (1436509052.249713) vcan0 123#DEADBEEF
// 11-bit ids print as 3 hex digits, 29-bit and error frames as 8 (with the flag bits, as
// candump does), remote frames as "123#R". canplayer and the can-utils tools read it back.
//
// Real-time safety: format_candump_line() is allocation-free; CandumpLogWriter does one
// write(2) per frame (no heap after open()), so it belongs on a logging thread or at the end
// of a cycle, not inside a tight loop.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "cgrasp/hal/can/can_bus.hpp"
#include "cgrasp/hal/can/can_frame.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::hal::can {

inline constexpr std::size_t kCandumpLineBytes = 64;

// Writes one line (with '\n') into out; returns its length, 0 if out is too small.
std::size_t format_candump_line(const CanFrame& frame, std::string_view interface_name, std::span<char> out) noexcept;

// Parses a line written by candump -L (or by format_candump_line): kParseError on anything
// else. The interface name is not returned.
[[nodiscard]] lib::Result<CanFrame> parse_candump_line(std::string_view line) noexcept;

class CandumpLogWriter {
 public:
  CandumpLogWriter() = default;
  CandumpLogWriter(const CandumpLogWriter&) = delete;
  CandumpLogWriter& operator=(const CandumpLogWriter&) = delete;
  ~CandumpLogWriter();

  // Creates (truncates) the file. kIoError when it cannot.
  lib::Status open(const char* path, std::string_view interface_name);
  void close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }

  // Appends one frame; kIoError when the write fails.
  lib::Status write(const CanFrame& frame) noexcept;
  // Drains every pending frame of `monitor` (an endpoint that receives all, e.g. with
  // receive_own_messages) into the log; returns how many were written.
  lib::Result<std::size_t> drain(CanBus& monitor) noexcept;
  [[nodiscard]] std::uint64_t lines() const noexcept { return lines_; }

 private:
  int fd_ = -1;
  char interface_[16] = {};
  std::uint64_t lines_ = 0;
};

}  // namespace cgrasp::hal::can
