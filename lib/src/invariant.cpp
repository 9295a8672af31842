#include "cgrasp/lib/invariant.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace cgrasp::lib::detail {

void invariant_failed(const char* condition, const char* message, const char* file, int line) noexcept {
  char text[512];
  const int n = std::snprintf(text, sizeof text, "%s:%d: invariant failed: %s (%s)\n", file, line, condition, message);
  if (n > 0) {
    const std::size_t length =
        static_cast<std::size_t>(n) < sizeof text ? static_cast<std::size_t>(n) : sizeof text - 1;
    // One write(2), as lib/log does: nothing buffered is lost to the abort.
    const ssize_t written = ::write(STDERR_FILENO, text, length);
    static_cast<void>(written);  // aborting either way; nothing to do about a failed write
  }
  std::abort();
}

}  // namespace cgrasp::lib::detail
