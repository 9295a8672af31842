#include "cgrasp/hal/ur/servo_program.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace cgrasp::hal::ur {

using lib::ErrorCode;
using lib::Status;

Status validate(const ServoProgramParams& p) noexcept {
  if (!(p.period_s > 0.0 && p.period_s <= 0.1)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "servo period %g s outside (0, 0.1]", p.period_s);
  }
  if (!(p.lookahead_s >= 0.03 && p.lookahead_s <= 0.2)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "servoj lookahead %g s outside [0.03, 0.2]", p.lookahead_s);
  }
  if (!(p.gain >= 100.0 && p.gain <= 2000.0)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "servoj gain %g outside [100, 2000]", p.gain);
  }
  if (p.keepalive_cycles < 2) return Status(ErrorCode::kInvalidArgument, "keepalive_cycles must be >= 2");
  if (!(p.stop_deceleration_rad_s2 > 0.0 && std::isfinite(p.stop_deceleration_rad_s2))) {
    return Status(ErrorCode::kInvalidArgument, "stop deceleration must be > 0");
  }
  return Status::ok_status();
}

lib::Result<std::size_t> write_servo_program(const ServoProgramParams& p, std::span<char> out) noexcept {
  CGRASP_RETURN_IF_ERROR(validate(p));
  // URScript: the program reads the registers every period; servoj (or sync) blocks for one
  // period, so the loop runs at the controller's rate. It servos only once the sequence has
  // changed since it started: registers left over from an earlier session never move the arm.
  const int n = std::snprintf(
      out.data(), out.size(),
      "%.*s period_s=%.6f lookahead_s=%.4f gain=%.1f keepalive_cycles=%d stop_deceleration_rad_s2=%.3f\n"
      "def cgrasp_servo():\n"
      "  textmsg(\"cgrasp: servo program started\")\n"
      "  last_seq = read_input_integer_register(%d)\n"
      "  stale = 0\n"
      "  fresh = False\n"
      "  while True:\n"
      "    cmd = read_input_integer_register(%d)\n"
      "    seq = read_input_integer_register(%d)\n"
      "    if cmd == %d:\n"
      "      break\n"
      "    end\n"
      "    if seq == last_seq:\n"
      "      stale = stale + 1\n"
      "      if stale >= %d:\n"
      "        textmsg(\"cgrasp: keepalive lost, stopping\")\n"
      "        break\n"
      "      end\n"
      "    else:\n"
      "      stale = 0\n"
      "      last_seq = seq\n"
      "      fresh = True\n"
      "    end\n"
      "    write_output_integer_register(%d, seq)\n"
      "    if fresh and cmd == %d:\n"
      "      q = [read_input_float_register(%d), read_input_float_register(%d), read_input_float_register(%d),"
      " read_input_float_register(%d), read_input_float_register(%d), read_input_float_register(%d)]\n"
      "      servoj(q, t=%.6f, lookahead_time=%.4f, gain=%.1f)\n"
      "    else:\n"
      "      sync()\n"
      "    end\n"
      "  end\n"
      "  stopj(%.3f)\n"
      "  write_output_integer_register(%d, %d)\n"
      "end\n",
      static_cast<int>(kServoProgramMarker.size()), kServoProgramMarker.data(), p.period_s, p.lookahead_s, p.gain,
      p.keepalive_cycles, p.stop_deceleration_rad_s2, kSequenceIntRegister, kCommandIntRegister, kSequenceIntRegister,
      kCommandStop, p.keepalive_cycles, kEchoIntRegister, kCommandServo, kTargetDoubleRegister0,
      kTargetDoubleRegister0 + 1, kTargetDoubleRegister0 + 2, kTargetDoubleRegister0 + 3, kTargetDoubleRegister0 + 4,
      kTargetDoubleRegister0 + 5, p.period_s, p.lookahead_s, p.gain, p.stop_deceleration_rad_s2, kEchoIntRegister,
      kEchoProgramEnded);
  if (n < 0 || static_cast<std::size_t>(n) >= out.size()) {
    return Status(ErrorCode::kCapacityExceeded, "servo program does not fit the buffer");
  }
  return static_cast<std::size_t>(n);
}

lib::Result<ServoProgramParams> parse_servo_program(std::string_view script) noexcept {
  if (script.substr(0, kServoProgramMarker.size()) != kServoProgramMarker) {
    return Status(ErrorCode::kNotFound, "script is not a cgrasp servo program (marker missing)");
  }
  const std::size_t eol = script.find('\n');
  const std::string_view line =
      script.substr(kServoProgramMarker.size(),
                    eol == std::string_view::npos ? std::string_view::npos : eol - kServoProgramMarker.size());
  std::array<char, 256> text{};
  if (line.size() >= text.size()) return Status(ErrorCode::kParseError, "servo program marker line too long");
  std::memcpy(text.data(), line.data(), line.size());
  ServoProgramParams p;
  const int fields =
      std::sscanf(text.data(),
                  " period_s=%lf lookahead_s=%lf gain=%lf keepalive_cycles=%d"
                  " stop_deceleration_rad_s2=%lf",
                  &p.period_s, &p.lookahead_s, &p.gain, &p.keepalive_cycles, &p.stop_deceleration_rad_s2);
  if (fields != 5) return Status(ErrorCode::kParseError, "servo program marker line lacks its parameters");
  CGRASP_RETURN_IF_ERROR(validate(p));
  return p;
}

}  // namespace cgrasp::hal::ur
