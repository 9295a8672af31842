#include "cgrasp/firmware_bridge/fetch_gripper.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace cgrasp::firmware_bridge {

using hal::can::CanFrame;
using lib::ErrorCode;
using lib::Status;

namespace {
constexpr std::uint8_t kLegacyOpen = 0xA0;
constexpr std::uint8_t kLegacyClose = 0xC0;
constexpr std::uint8_t kLegacyStop = 0xF0;
constexpr std::uint32_t kLegacyId = 0x640;
}  // namespace

CanFrame encode_fetch_pwm(const FetchGripperConfig& config, double pwm_percent) noexcept {
  const double pwm = std::isfinite(pwm_percent) ? std::clamp(pwm_percent, -100.0, 100.0) : 0.0;
  if (config.firmware == FetchGripperConfig::Firmware::kFloatPwm) {
    CanFrame f = hal::can::make_frame(config.can_id, 4);
    const float value = static_cast<float>(pwm);
    std::uint32_t bits = 0;
    std::memcpy(&bits, &value, sizeof(bits));
    for (int i = 0; i < 4; ++i) f.data[i] = static_cast<std::uint8_t>(bits >> (8 * i));
    return f;
  }
  CanFrame f = hal::can::make_frame(kLegacyId, 3);
  const auto duty = static_cast<std::uint16_t>(std::lround(std::abs(pwm) / 100.0 * 1023.0));
  f.data[0] = pwm == 0.0 ? kLegacyStop : (pwm > 0.0 ? kLegacyClose : kLegacyOpen);
  f.data[1] = static_cast<std::uint8_t>(duty >> 8);
  f.data[2] = static_cast<std::uint8_t>(duty & 0xFF);
  return f;
}

lib::Result<double> decode_fetch_pwm(const FetchGripperConfig& config, const CanFrame& frame) noexcept {
  if (frame.is_error() || frame.is_extended() || frame.is_remote()) {
    return Status(ErrorCode::kParseError, "fetch: not a standard data frame");
  }
  if (config.firmware == FetchGripperConfig::Firmware::kFloatPwm) {
    if (frame.id() != config.can_id || frame.len != 4)
      return Status(ErrorCode::kParseError, "fetch: want 4 bytes on its id");
    std::uint32_t bits = 0;
    for (int i = 0; i < 4; ++i) bits |= static_cast<std::uint32_t>(frame.data[i]) << (8 * i);
    float value = 0;
    std::memcpy(&value, &bits, sizeof(value));
    if (!std::isfinite(value) || value < -100.0F || value > 100.0F) {
      return Status(ErrorCode::kParseError, "fetch: PWM outside -100..100 %");
    }
    return static_cast<double>(value);
  }
  if (frame.id() != kLegacyId || frame.len != 3) return Status(ErrorCode::kParseError, "fetch: want 3 bytes on 0x640");
  const unsigned duty = (static_cast<unsigned>(frame.data[1]) << 8) | frame.data[2];
  if (duty > 1023) return Status(ErrorCode::kParseError, "fetch: PWM above 10 bits");
  const double percent = duty * 100.0 / 1023.0;
  switch (frame.data[0]) {
    case kLegacyClose: return percent;
    case kLegacyOpen: return -percent;
    case kLegacyStop: return 0.0;
    default: return Status(ErrorCode::kParseError, "fetch: byte 0 not 0xA0/0xC0/0xF0");
  }
}

Status FetchGripper::configure() {
  if (lifecycle_ == hal::LifecycleState::kActive)
    return Status(ErrorCode::kFailedPrecondition, "fetch: configure() while active");
  const bool id_ok =
      config_.firmware == FetchGripperConfig::Firmware::kLegacyPic || config_.can_id == 64 || config_.can_id == 65;
  if (!id_ok || !(config_.max_force_n > 0) || !(config_.open_pwm_percent > 0 && config_.open_pwm_percent <= 100)) {
    lifecycle_ = hal::LifecycleState::kError;
    return Status(ErrorCode::kInvalidArgument,
                  "fetch: float firmware needs id 64 or 65, max force > 0, open PWM in (0, 100]");
  }
  hal::can::CanBusOptions options;
  options.receive_data_frames = false;  // the hand never answers
  options.error_mask = hal::can::error_class::kBusOff;
  if (bus_.state() == hal::LifecycleState::kActive) CGRASP_RETURN_IF_ERROR(bus_.deactivate());
  CGRASP_RETURN_IF_ERROR(bus_.configure(options));
  lifecycle_ = hal::LifecycleState::kInactive;
  return Status::ok_status();
}

Status FetchGripper::activate() {
  if (lifecycle_ != hal::LifecycleState::kInactive)
    return Status(ErrorCode::kFailedPrecondition, "fetch: configure() first");
  CGRASP_RETURN_IF_ERROR(bus_.activate());
  lifecycle_ = hal::LifecycleState::kActive;
  running_ = false;
  commands_ = 0;
  return Status::ok_status();
}

Status FetchGripper::deactivate() {
  if (lifecycle_ != hal::LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "fetch: not active");
  (void)drive(0.0);
  (void)bus_.flush();
  lifecycle_ = hal::LifecycleState::kInactive;
  return bus_.deactivate();
}

Status FetchGripper::drive(double pwm_percent) noexcept {
  const Status s = bus_.send(encode_fetch_pwm(config_, pwm_percent));
  last_sent_ok_ = s.ok();
  return s;
}

Status FetchGripper::open() noexcept {
  if (lifecycle_ != hal::LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "fetch: not active");
  const double pwm = config_.close_positive ? -config_.open_pwm_percent : config_.open_pwm_percent;
  ++commands_;
  running_ = true;
  running_us_ = 0;
  return drive(pwm);
}

Status FetchGripper::close(double force_n) noexcept {
  if (lifecycle_ != hal::LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "fetch: not active");
  if (!(force_n > 0) || force_n > config_.max_force_n) {
    return lib::make_error(ErrorCode::kOutOfRange, "fetch: force %.2f N not in (0, %.1f]", force_n,
                           config_.max_force_n);
  }
  const double magnitude = force_n / config_.max_force_n * 100.0;
  ++commands_;
  running_ = true;
  running_us_ = 0;
  return drive(config_.close_positive ? magnitude : -magnitude);
}

Status FetchGripper::move(double) noexcept {
  return Status(ErrorCode::kUnavailable, "fetch: no position feedback, move() is not possible; use open()/close()");
}

Status FetchGripper::process(std::uint32_t elapsed_us) noexcept {
  if (lifecycle_ != hal::LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "fetch: not active");
  hal::can::CanFrame frame;
  for (;;) {  // only error frames pass the filter; the bus tracks its state from them
    CGRASP_ASSIGN_OR_RETURN(const bool got, bus_.receive(frame));
    if (!got) break;
  }
  if (running_) {
    running_us_ += elapsed_us;
    if (running_us_ >= config_.run_time_us) {
      running_ = false;
      CGRASP_RETURN_IF_ERROR(drive(0.0));
    }
  }
  return bus_.flush();
}

hal::GripperStatus FetchGripper::status() const noexcept {
  hal::GripperStatus s;
  s.feedback_available = false;
  s.width_m = std::numeric_limits<double>::quiet_NaN();
  s.force_n = std::numeric_limits<double>::quiet_NaN();
  s.object_detected = false;
  s.motion_done = false;
  s.ready = lifecycle_ == hal::LifecycleState::kActive && bus_.bus_state() != hal::can::CanBusState::kBusOff;
  s.fault = bus_.bus_state() == hal::can::CanBusState::kBusOff;
  s.fault_reason = s.fault ? hal::GripperFault::kBusOff : hal::GripperFault::kNone;
  s.command_acknowledged = commands_ > 0 && last_sent_ok_;  // on the bus; the hand never confirms
  s.commands_sent = commands_;
  return s;
}

}  // namespace cgrasp::firmware_bridge
