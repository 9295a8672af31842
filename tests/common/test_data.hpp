// Where tests find the shared public data: $CGRASP_DATA_DIR, else ../shared/data beside the
// checkout. Tests that need it skip with the path they looked at when it is absent.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace cgrasp::test {

inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("CGRASP_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return CGRASP_DEFAULT_DATA_DIR;
}

// The file under the data folder, or nullopt when it is not there.
inline std::optional<std::filesystem::path> data_file(const std::string& relative) {
  const std::filesystem::path p = data_dir() / relative;
  if (std::filesystem::exists(p)) return p;
  return std::nullopt;
}

}  // namespace cgrasp::test

// Skips the current test, saying which file was missing and where it was looked for.
#define CGRASP_REQUIRE_DATA(var, relative)                                                                 \
  const auto var##_opt = ::cgrasp::test::data_file(relative);                                              \
  if (!var##_opt) {                                                                                        \
    GTEST_SKIP() << "public data file " << (relative) << " not found under " << ::cgrasp::test::data_dir() \
                 << " (set CGRASP_DATA_DIR)";                                                              \
  }                                                                                                        \
  const std::filesystem::path var = *var##_opt
