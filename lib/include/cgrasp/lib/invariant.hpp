// CGRASP_INVARIANT(condition, message): a broken invariant (a bug, not a caller error) aborts
// with the file, the line, the condition and the message on stderr. Caller errors return a
// Status instead (status.hpp). Checked in every build type; the failure path writes once to
// stderr and calls std::abort, no heap allocation, so it may sit on real-time paths.
#pragma once

namespace cgrasp::lib::detail {

[[noreturn]] void invariant_failed(const char* condition, const char* message, const char* file, int line) noexcept;

}  // namespace cgrasp::lib::detail

#define CGRASP_INVARIANT(condition, message)                                            \
  do {                                                                                  \
    if (!(condition)) {                                                                 \
      ::cgrasp::lib::detail::invariant_failed(#condition, message, __FILE__, __LINE__); \
    }                                                                                   \
  } while (false)
