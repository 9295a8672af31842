// Command-line numbers at the boundary: each is parsed once, must be finite and lie in the
// option's documented range, and a bad one names the option, the text and the range:
//   --resolution: '-1' is outside [0.001, 1]
//   --budget-ms: '1e13' is outside [0.001, 3.6e+06]
//   --from: '1e999' is out of a double's range
//   --timeout-s: 'nan' is not a finite number
//   --seed: '-1' is outside [0, 9223372036854775807]
// The text is the number alone: no spaces, no hex, no empty text (CLI11's own conversion
// reads '' as 0 and '0x10' as 16).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "cgrasp/lib/result.hpp"

namespace cgrasp::app {

// text as a finite number in [lo, hi]; kInvalidArgument "OPTION: reason" otherwise.
[[nodiscard]] lib::Result<double> parse_number(std::string_view text, double lo, double hi, std::string_view option);

// A CLI11 check for an option's text: a finite number in [lo, hi] (a usage error, exit 2,
// otherwise). It runs before CLI11 converts the text, so its message is the one printed.
[[nodiscard]] CLI::Validator number_in(double lo, double hi);

// Seeds of random scenes: any non-negative 64-bit integer.
inline constexpr std::int64_t kMaxSeed = INT64_MAX;

// The same for an integer option: decimal digits with an optional '-', in [lo, hi].
[[nodiscard]] CLI::Validator integer_in(std::int64_t lo, std::int64_t hi);

}  // namespace cgrasp::app
