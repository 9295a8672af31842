// Logging to stderr with a level and the monotonic time since start, printf-style.
//
// Formats into a stack buffer and issues one write(2): no heap allocation, safe to call from
// worker threads (lines do not interleave); still a syscall, so not inside a control cycle.
#pragma once

#include <cstdint>

namespace cgrasp::lib {

enum class LogLevel : std::uint8_t { kDebug, kInfo, kWarn, kError, kOff };

void set_log_level(LogLevel level) noexcept;
[[nodiscard]] LogLevel current_log_level() noexcept;
void log(LogLevel level, const char* module, const char* format, ...) noexcept __attribute__((format(printf, 3, 4)));

}  // namespace cgrasp::lib

#define CGRASP_LOG_DEBUG(module, ...) ::cgrasp::lib::log(::cgrasp::lib::LogLevel::kDebug, module, __VA_ARGS__)
#define CGRASP_LOG_INFO(module, ...) ::cgrasp::lib::log(::cgrasp::lib::LogLevel::kInfo, module, __VA_ARGS__)
#define CGRASP_LOG_WARN(module, ...) ::cgrasp::lib::log(::cgrasp::lib::LogLevel::kWarn, module, __VA_ARGS__)
#define CGRASP_LOG_ERROR(module, ...) ::cgrasp::lib::log(::cgrasp::lib::LogLevel::kError, module, __VA_ARGS__)
