#include "cgrasp/lib/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace cgrasp::lib {

Status check_input_file(const std::filesystem::path& file, std::uintmax_t max_bytes, const char* kind) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st)) {
    return make_error(ErrorCode::kNotFound, "%s: no such file (%s)", file.c_str(), kind);
  }
  if (!std::filesystem::is_regular_file(st)) {
    return make_error(ErrorCode::kIoError, "%s: not a regular file (%s)", file.c_str(), kind);
  }
  const std::uintmax_t bytes = std::filesystem::file_size(file, ec);
  if (ec) return make_error(ErrorCode::kIoError, "%s: cannot read its size: %s", file.c_str(), ec.message().c_str());
  if (bytes > max_bytes) {
    return make_error(ErrorCode::kCapacityExceeded, "%s: %ju bytes exceed the %ju-byte limit (%s)", file.c_str(), bytes,
                      max_bytes, kind);
  }
  return Status::ok_status();
}

Result<std::string> read_input_file(const std::filesystem::path& file, std::uintmax_t max_bytes, const char* kind) {
  CGRASP_RETURN_IF_ERROR(check_input_file(file, max_bytes, kind));
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(ErrorCode::kIoError, "%s: cannot open: %s", file.c_str(), std::strerror(errno));
  std::string text;
  char chunk[65536];
  while (in) {
    in.read(chunk, sizeof chunk);
    const auto n = static_cast<std::size_t>(in.gcount());
    if (text.size() + n > max_bytes) {
      return make_error(ErrorCode::kCapacityExceeded, "%s: grew past the %ju-byte limit while read (%s)", file.c_str(),
                        max_bytes, kind);
    }
    text.append(chunk, n);
  }
  if (in.bad()) return make_error(ErrorCode::kIoError, "%s: read failed", file.c_str());
  return text;
}

}  // namespace cgrasp::lib
