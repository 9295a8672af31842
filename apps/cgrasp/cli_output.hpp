// Output conventions of the cgrasp tool: results on stdout (JSON with --json), logs on
// stderr, and one exit code per error kind so scripts can tell failures apart.
#pragma once

#include <nlohmann/json.hpp>
#include <string_view>

#include "cgrasp/lib/status.hpp"

namespace cgrasp::app {

// 0 for ok; 2 is reserved for usage errors (CLI11's parse failures); others from 3 up.
[[nodiscard]] int exit_code_for(lib::ErrorCode code) noexcept;

// Prints an error to stderr ("cgrasp <command>: error: <code>: <message>") and, with json,
// {"status": "<code>", "error": "<message>"} on stdout. Returns exit_code_for(status.code()).
int report_error(std::string_view command, const lib::Status& status, bool json);
// The same, with more fields (what was found before the error) in the JSON document.
int report_error(std::string_view command, const lib::Status& status, bool json, const nlohmann::json& details);

// Writes one JSON document and a newline to stdout.
void print_json(const nlohmann::json& document);

}  // namespace cgrasp::app
