#include "cli_numbers.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace cgrasp::app {
namespace {

// The reason text is not a finite number in [lo, hi]; empty when it is one (value set).
std::string why_not(std::string_view text, double lo, double hi, double& value) {
  const std::string quoted = "'" + std::string(text.substr(0, 40)) + (text.size() > 40 ? "...'" : "'");
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc::result_out_of_range && ptr == end) return quoted + " is out of a double's range";
  if (ec != std::errc() || ptr != end || text.empty()) return quoted + " is not a number";
  if (!std::isfinite(value)) return quoted + " is not a finite number";
  if (!(value >= lo && value <= hi)) {
    char range[80];
    std::snprintf(range, sizeof range, " is outside [%.9g, %.9g]", lo, hi);
    return quoted + range;
  }
  return {};
}

// The reason text is not a decimal integer in [lo, hi]; empty when it is one.
std::string why_not_integer(std::string_view text, std::int64_t lo, std::int64_t hi) {
  const std::string quoted = "'" + std::string(text.substr(0, 40)) + (text.size() > 40 ? "...'" : "'");
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  const bool digits = ptr == end && !text.empty();
  if (ec == std::errc::result_out_of_range && digits) return quoted + " is out of a 64-bit integer's range";
  if (ec != std::errc() || !digits) return quoted + " is not an integer";
  if (value < lo || value > hi) return quoted + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return {};
}

}  // namespace

lib::Result<double> parse_number(std::string_view text, double lo, double hi, std::string_view option) {
  double value = 0.0;
  const std::string reason = why_not(text, lo, hi, value);
  if (!reason.empty()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "%.*s: %s", static_cast<int>(option.size()), option.data(),
                           reason.c_str());
  }
  return value;
}

CLI::Validator number_in(double lo, double hi) {
  char range[80];
  std::snprintf(range, sizeof range, "NUMBER in [%.9g, %.9g]", lo, hi);
  return CLI::Validator(
      [lo, hi](std::string& text) {
        double value = 0.0;
        return why_not(text, lo, hi, value);
      },
      range);
}

CLI::Validator integer_in(std::int64_t lo, std::int64_t hi) {
  return CLI::Validator([lo, hi](std::string& text) { return why_not_integer(text, lo, hi); },
                        "INTEGER in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace cgrasp::app
