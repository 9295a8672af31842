#include "cgrasp/lib/status.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>

namespace cgrasp::lib {

std::string_view to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::kOk: return "ok";
    case ErrorCode::kInvalidArgument: return "invalid_argument";
    case ErrorCode::kOutOfRange: return "out_of_range";
    case ErrorCode::kCapacityExceeded: return "capacity_exceeded";
    case ErrorCode::kTimeout: return "timeout";
    case ErrorCode::kNotFound: return "not_found";
    case ErrorCode::kIoError: return "io_error";
    case ErrorCode::kParseError: return "parse_error";
    case ErrorCode::kUnavailable: return "unavailable";
    case ErrorCode::kFailedPrecondition: return "failed_precondition";
    case ErrorCode::kNoSolution: return "no_solution";
    case ErrorCode::kDeviceFault: return "device_fault";
    case ErrorCode::kInternal: return "internal";
  }
  return "unknown";
}

Status::Status(ErrorCode code, std::string_view message) noexcept : code_(code) {
  static constexpr std::string_view kEllipsis = "...";
  if (message.size() <= kMaxMessageBytes) {
    length_ = static_cast<std::uint16_t>(message.size());
    std::copy(message.begin(), message.end(), message_.begin());
    return;
  }
  const std::size_t keep = kMaxMessageBytes - kEllipsis.size();
  std::copy_n(message.begin(), keep, message_.begin());
  std::copy(kEllipsis.begin(), kEllipsis.end(), message_.begin() + keep);
  length_ = static_cast<std::uint16_t>(kMaxMessageBytes);
}

std::string Status::to_string() const {
  std::string s(lib::to_string(code_));
  if (length_ > 0) {
    s += ": ";
    s.append(message());
  }
  return s;
}

Status make_error(ErrorCode code, const char* format, ...) noexcept {
  // One byte more than a Status holds, so that truncation is detected and marked.
  char buffer[Status::kMaxMessageBytes + 2];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  const std::size_t length = n < 0 ? 0 : std::min<std::size_t>(static_cast<std::size_t>(n), sizeof buffer - 1);
  return Status(code, std::string_view(buffer, length));
}

}  // namespace cgrasp::lib
