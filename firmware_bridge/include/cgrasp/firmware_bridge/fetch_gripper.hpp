// FetchGripper: the Lacquey Fetch hand (the paper's gripper) behind hal::Gripper, over raw
// CAN frames. The hand's published firmware interface is one-way PWM:
//  - newer firmware: one 4-byte IEEE-754 float, -100..100 % PWM, on CAN id 64 or 65;
//  - legacy PIC firmware: id 0x640, byte 0 = 0xA0 open / 0xC0 close / 0xF0 stop, then a
//    10-bit PWM value (0..1023).
// Assumptions this adapter makes where the published facts stop, all in FetchGripperConfig:
// the float is little-endian, positive PWM closes (close_positive), the legacy 10-bit value
// is sent big-endian in bytes 1-2. The hand reports nothing back, so status() says
// feedback_available = false with NaN width and force, motion_done stays false, and move()
// is kUnavailable. close(force_n) scales PWM open-loop: pwm = force_n / max_force_n * 100 %.
// After run_time_us the adapter sends stop (0 % / 0xF0) so a stalled motor is not driven
// forever.
// Real-time safety: allocation-free, non-blocking.
#pragma once

#include <cstdint>

#include "cgrasp/hal/can/can_bus.hpp"
#include "cgrasp/hal/gripper.hpp"

namespace cgrasp::firmware_bridge {

struct FetchGripperConfig {
  enum class Firmware : std::uint8_t { kFloatPwm, kLegacyPic };
  Firmware firmware = Firmware::kFloatPwm;
  std::uint32_t can_id = 64;  // 64 or 65 for kFloatPwm; 0x640 for kLegacyPic
  bool close_positive = true;
  double open_pwm_percent = 60.0;
  double max_force_n = 40.0;  // the force that maps to 100 % PWM
  std::uint32_t run_time_us = 2'000'000;
};

// The frame for a PWM command in percent (-100..100, clamped; sign = direction as sent).
[[nodiscard]] hal::can::CanFrame encode_fetch_pwm(const FetchGripperConfig& config, double pwm_percent) noexcept;
// Decodes a Fetch command frame back into signed PWM percent (for the fuzzer and tests).
[[nodiscard]] lib::Result<double> decode_fetch_pwm(const FetchGripperConfig& config,
                                                   const hal::can::CanFrame& frame) noexcept;

class FetchGripper final : public hal::Gripper {
 public:
  FetchGripper(hal::can::CanBus& bus, const FetchGripperConfig& config) noexcept : bus_(bus), config_(config) {}

  lib::Status configure() override;
  lib::Status activate() override;
  lib::Status deactivate() override;
  [[nodiscard]] hal::LifecycleState state() const noexcept override { return lifecycle_; }

  lib::Status open() noexcept override;
  lib::Status close(double force_n) noexcept override;
  lib::Status move(double width_m) noexcept override;
  lib::Status process(std::uint32_t elapsed_us) noexcept override;
  [[nodiscard]] hal::GripperStatus status() const noexcept override;

 private:
  lib::Status drive(double pwm_percent) noexcept;

  hal::can::CanBus& bus_;
  FetchGripperConfig config_;
  hal::LifecycleState lifecycle_ = hal::LifecycleState::kUnconfigured;
  bool running_ = false;
  std::uint32_t running_us_ = 0;
  std::uint32_t commands_ = 0;
  bool last_sent_ok_ = false;
};

}  // namespace cgrasp::firmware_bridge
