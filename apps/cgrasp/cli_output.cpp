#include "cli_output.hpp"

#include <cstdio>
#include <iostream>
#include <string>

namespace cgrasp::app {

int exit_code_for(lib::ErrorCode code) noexcept {
  switch (code) {
    case lib::ErrorCode::kOk: return 0;
    case lib::ErrorCode::kInvalidArgument: return 3;
    case lib::ErrorCode::kOutOfRange: return 4;
    case lib::ErrorCode::kCapacityExceeded: return 5;
    case lib::ErrorCode::kTimeout: return 6;
    case lib::ErrorCode::kNotFound: return 7;
    case lib::ErrorCode::kIoError: return 8;
    case lib::ErrorCode::kParseError: return 9;
    case lib::ErrorCode::kUnavailable: return 10;
    case lib::ErrorCode::kFailedPrecondition: return 11;
    case lib::ErrorCode::kNoSolution: return 12;
    case lib::ErrorCode::kDeviceFault: return 13;
    case lib::ErrorCode::kInternal: return 14;
  }
  return 14;
}

int report_error(std::string_view command, const lib::Status& status, bool json) {
  const std::string code(lib::to_string(status.code()));
  const std::string message(status.message());
  std::fprintf(stderr, "cgrasp %.*s: error: %s: %s\n", static_cast<int>(command.size()), command.data(), code.c_str(),
               message.c_str());
  if (json) print_json({{"status", code}, {"error", message}});
  return exit_code_for(status.code());
}

int report_error(std::string_view command, const lib::Status& status, bool json, const nlohmann::json& details) {
  if (!json) return report_error(command, status, false);
  nlohmann::json doc = details;
  doc["status"] = std::string(lib::to_string(status.code()));
  doc["error"] = std::string(status.message());
  std::fprintf(stderr, "cgrasp %.*s: error: %s: %s\n", static_cast<int>(command.size()), command.data(),
               std::string(lib::to_string(status.code())).c_str(), std::string(status.message()).c_str());
  print_json(doc);
  return exit_code_for(status.code());
}

void print_json(const nlohmann::json& document) { std::cout << document.dump(2) << std::endl; }

}  // namespace cgrasp::app
