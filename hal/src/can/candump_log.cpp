#include "cgrasp/hal/can/candump_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>

namespace cgrasp::hal::can {

using lib::ErrorCode;
using lib::Status;

namespace {
constexpr std::size_t kHexDigitsPerByte = 2;  // a payload byte is two hex digits in candump's log
}  // namespace

std::size_t format_candump_line(const CanFrame& frame, std::string_view interface_name, std::span<char> out) noexcept {
  const std::int64_t ts = frame.timestamp_ns;
  const long long sec = ts / 1'000'000'000;
  const long long usec = (ts % 1'000'000'000) / 1000;
  char id[12];
  if (frame.is_extended() || frame.is_error()) {
    // candump prints 29-bit and error ids with their flag bits except the EFF flag itself.
    std::snprintf(id, sizeof(id), "%08X", static_cast<unsigned>(frame.can_id & ~kExtendedFlag & ~kRemoteFlag));
  } else {
    std::snprintf(id, sizeof(id), "%03X", static_cast<unsigned>(frame.can_id & kStandardIdMask));
  }
  char payload[kHexDigitsPerByte * kMaxDataBytes + 2] = "R";
  if (!frame.is_remote()) {
    const std::uint8_t len = std::min(frame.len, kMaxDataBytes);
    for (std::uint8_t i = 0; i < len; ++i)
      std::snprintf(payload + kHexDigitsPerByte * i, kHexDigitsPerByte + 1, "%02X", frame.data[i]);
    payload[kHexDigitsPerByte * len] = '\0';
  }
  const int n = std::snprintf(out.data(), out.size(), "(%lld.%06lld) %.*s %s#%s\n", sec, usec,
                              static_cast<int>(std::min<std::size_t>(interface_name.size(), 15)), interface_name.data(),
                              id, payload);
  if (n < 0 || static_cast<std::size_t>(n) >= out.size()) return 0;
  return static_cast<std::size_t>(n);
}

namespace {

// The whole of text as a number in base; false for an empty, partial or out-of-range field.
template <typename T>
bool parse_field(std::string_view text, T& out, int base) noexcept {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out, base);
  return !text.empty() && ec == std::errc{} && ptr == end;
}

// A timestamp's seconds such that the frame's timestamp_ns fits an int64 (year 2262).
constexpr unsigned long long kMaxCandumpSeconds = 9'223'372'035;

}  // namespace

lib::Result<CanFrame> parse_candump_line(std::string_view line) noexcept {
  auto bad = [](const char* why) { return lib::make_error(ErrorCode::kParseError, "candump line: %s", why); };
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  if (line.size() < 4 || line.front() != '(') return bad("no '(' timestamp");
  const std::size_t close = line.find(')');
  const std::size_t dot = line.find('.');
  if (close == std::string_view::npos || dot == std::string_view::npos || dot > close) return bad("bad timestamp");
  // candump -L writes "(SECONDS.MICROSECONDS)" with six digits of microseconds.
  const std::string_view sec_text = line.substr(1, dot - 1);
  const std::string_view usec_text = line.substr(dot + 1, close - dot - 1);
  unsigned long long sec = 0, usec = 0;  // unsigned: no sign is accepted
  if (usec_text.size() != 6 || !parse_field(sec_text, sec, 10) || !parse_field(usec_text, usec, 10)) {
    return bad("timestamp is not SECONDS.MICROSECONDS (six digits)");
  }
  if (sec > kMaxCandumpSeconds) return bad("timestamp beyond the year 2262");
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return bad("no interface");
  rest.remove_prefix(1);
  const std::size_t space = rest.find(' ');
  if (space == std::string_view::npos || space == 0) return bad("no interface");
  rest.remove_prefix(space + 1);
  const std::size_t hash = rest.find('#');
  if (hash == std::string_view::npos || (hash != 3 && hash != 8)) return bad("id must have 3 or 8 hex digits");
  std::uint32_t id = 0;
  if (!parse_field(rest.substr(0, hash), id, 16)) return bad("bad id");
  CanFrame f;
  f.timestamp_ns = static_cast<std::int64_t>(sec * 1'000'000'000 + usec * 1000);
  if (hash == 8) {
    // 29 id bits, and the error flag for an error frame; the remote flag is the 'R' payload.
    if ((id & ~(kExtendedIdMask | kErrorFlag)) != 0) return bad("29-bit id out of range");
    f.can_id = (id & kErrorFlag) != 0 ? id : (id | kExtendedFlag);
  } else {
    if (id > kStandardIdMask) return bad("11-bit id out of range");
    f.can_id = id;
  }
  std::string_view payload = rest.substr(hash + 1);
  if (payload == "R") {
    f.can_id |= kRemoteFlag;
    return f;
  }
  if (payload.size() % kHexDigitsPerByte != 0 || payload.size() > kHexDigitsPerByte * kMaxDataBytes) {
    return bad("bad payload length");
  }
  f.len = static_cast<std::uint8_t>(payload.size() / kHexDigitsPerByte);
  for (std::uint8_t i = 0; i < f.len; ++i) {
    if (!parse_field(payload.substr(kHexDigitsPerByte * i, kHexDigitsPerByte), f.data[i], 16))
      return bad("bad payload digit");
  }
  return f;
}

CandumpLogWriter::~CandumpLogWriter() { close(); }

Status CandumpLogWriter::open(const char* path, std::string_view interface_name) {
  close();
  fd_ = ::open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) return lib::make_error(ErrorCode::kIoError, "candump log %s: %s", path, std::strerror(errno));
  const std::size_t n = std::min<std::size_t>(interface_name.size(), sizeof(interface_) - 1);
  std::memcpy(interface_, interface_name.data(), n);
  interface_[n] = '\0';
  lines_ = 0;
  return Status::ok_status();
}

void CandumpLogWriter::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Status CandumpLogWriter::write(const CanFrame& frame) noexcept {
  if (fd_ < 0) return Status(ErrorCode::kFailedPrecondition, "candump log: not open");
  char line[kCandumpLineBytes];
  const std::size_t n = format_candump_line(frame, interface_, line);
  if (n == 0 || ::write(fd_, line, n) != static_cast<ssize_t>(n)) {
    return lib::make_error(ErrorCode::kIoError, "candump log: write: %s", std::strerror(errno));
  }
  ++lines_;
  return Status::ok_status();
}

lib::Result<std::size_t> CandumpLogWriter::drain(CanBus& monitor) noexcept {
  std::size_t written = 0;
  CanFrame frame;
  for (;;) {
    CGRASP_ASSIGN_OR_RETURN(const bool got, monitor.receive(frame));
    if (!got) break;
    CGRASP_RETURN_IF_ERROR(write(frame));
    ++written;
  }
  return written;
}

}  // namespace cgrasp::hal::can
