// Typed errors for real-time paths: an error code plus a short message, no exceptions, no heap.
//
// Real-time safety: constructing, copying and inspecting a Status never allocates; the message
// is copied into a fixed inline buffer and truncated (ending in "...") past kMaxMessageBytes.
// The capacity holds the library's nested messages whole: a stage's message quotes the
// message of the call that failed, which may quote its own (the pick's plan stage, three
// deep), and names of files, grippers and bodies come from configuration.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace cgrasp::lib {

enum class ErrorCode : std::uint8_t {
  kOk = 0,
  kInvalidArgument,     // caller passed a bad value (NaN pose, negative size, ...)
  kOutOfRange,          // a value lies outside configured limits
  kCapacityExceeded,    // input larger than a buffer sized at init; an arena ran out
  kTimeout,             // a deadline or budget expired before any result
  kNotFound,            // a file, key, device or object that should exist does not
  kIoError,             // a read or write failed at the OS level
  kParseError,          // a file or message is malformed
  kUnavailable,         // a device or peer is not there or stopped answering
  kFailedPrecondition,  // called in the wrong state (not configured, not active, ...)
  kNoSolution,          // the search ran to completion and found nothing
  kDeviceFault,         // a device reported a fault (gripper EMCY, protective stop, ...)
  kInternal,            // a bug: an invariant that should hold did not
};

// Stable lowercase name of a code, e.g. "capacity_exceeded".
std::string_view to_string(ErrorCode code) noexcept;

class [[nodiscard]] Status {
 public:
  static constexpr std::size_t kMaxMessageBytes = 511;

  constexpr Status() noexcept = default;
  Status(ErrorCode code, std::string_view message) noexcept;

  // The ok Status, and the one way the code spells it (a Status member starts ok).
  static constexpr Status ok_status() noexcept { return Status(); }

  [[nodiscard]] constexpr bool ok() const noexcept { return code_ == ErrorCode::kOk; }
  [[nodiscard]] constexpr ErrorCode code() const noexcept { return code_; }
  [[nodiscard]] std::string_view message() const noexcept { return std::string_view(message_.data(), length_); }
  // "code: message"; allocates, so not for per-cycle paths.
  [[nodiscard]] std::string to_string() const;

 private:
  ErrorCode code_ = ErrorCode::kOk;
  std::uint16_t length_ = 0;
  static_assert(kMaxMessageBytes <= UINT16_MAX, "length_ counts the message's bytes");
  std::array<char, kMaxMessageBytes> message_{};
};

// Formats a message printf-style into the Status buffer without allocating.
[[nodiscard]] Status make_error(ErrorCode code, const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));

}  // namespace cgrasp::lib

// Returns the Status of `expr` from the enclosing function when it is an error.
#define CGRASP_RETURN_IF_ERROR(expr)                 \
  do {                                               \
    ::cgrasp::lib::Status cgrasp_status_ = (expr);   \
    if (!cgrasp_status_.ok()) return cgrasp_status_; \
  } while (false)
