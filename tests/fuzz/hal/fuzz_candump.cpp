// libFuzzer target for the candump -L parser: every line of the input is parsed; a frame it
// accepts is written back with format_candump_line and parsed again, and must come back the
// same (identifier and flags, length, data, timestamp). No crash, overflow or undefined
// behaviour on any line.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cgrasp/hal/can/candump_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cgrasp::hal::can;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  while (!rest.empty()) {
    const std::size_t end = rest.find('\n');
    const std::string_view line = rest.substr(0, end);
    rest.remove_prefix(end == std::string_view::npos ? rest.size() : end + 1);
    const auto frame = parse_candump_line(line);
    if (!frame.ok()) continue;
    std::array<char, kCandumpLineBytes> text{};
    const std::size_t n = format_candump_line(*frame, "vcan0", text);
    if (n == 0) __builtin_trap();
    const auto again = parse_candump_line(std::string_view(text.data(), n));
    if (!again.ok() || again->can_id != frame->can_id || again->len != frame->len ||
        again->timestamp_ns != frame->timestamp_ns) {
      __builtin_trap();
    }
    for (std::size_t i = 0; i < frame->len; ++i) {
      if (again->data[i] != frame->data[i]) __builtin_trap();
    }
  }
  return 0;
}
