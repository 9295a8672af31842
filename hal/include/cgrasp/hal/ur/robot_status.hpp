// The UR controller's status codes as RTDE publishes them (robot_mode INT32, safety_mode
// INT32, runtime_state UINT32), values as in UR's client interface documentation, and their
// mapping to the arm-independent ArmSafety. Real-time safe (constexpr, no allocation).
#pragma once

#include <cstdint>

#include "cgrasp/hal/arm.hpp"

namespace cgrasp::hal::ur {

enum class RobotMode : std::int32_t {
  kNoController = -1,
  kDisconnected = 0,
  kConfirmSafety = 1,
  kBooting = 2,
  kPowerOff = 3,
  kPowerOn = 4,
  kIdle = 5,
  kBackdrive = 6,
  kRunning = 7,
  kUpdatingFirmware = 8,
};

enum class SafetyMode : std::int32_t {
  kNormal = 1,
  kReduced = 2,
  kProtectiveStop = 3,
  kRecovery = 4,
  kSafeguardStop = 5,
  kSystemEmergencyStop = 6,
  kRobotEmergencyStop = 7,
  kViolation = 8,
  kFault = 9,
  kValidateJointId = 10,
  kUndefined = 11,
  kAutomaticModeSafeguardStop = 12,
  kSystemThreePositionEnablingStop = 13,
};

// The program state (not documented as an enumeration by UR; these are the values observed
// on controllers and used by UR's own tools).
enum class RuntimeState : std::uint32_t {
  kStopping = 0,
  kStopped = 1,
  kPlaying = 2,
  kPausing = 3,
  kPaused = 4,
  kResuming = 5
};

[[nodiscard]] constexpr ArmSafety arm_safety_from(std::int32_t safety_mode) noexcept {
  switch (static_cast<SafetyMode>(safety_mode)) {
    case SafetyMode::kNormal: return ArmSafety::kNormal;
    case SafetyMode::kReduced: return ArmSafety::kReduced;
    case SafetyMode::kProtectiveStop: return ArmSafety::kProtectiveStop;
    case SafetyMode::kSafeguardStop:
    case SafetyMode::kAutomaticModeSafeguardStop:
    case SafetyMode::kSystemThreePositionEnablingStop: return ArmSafety::kSafeguardStop;
    case SafetyMode::kSystemEmergencyStop:
    case SafetyMode::kRobotEmergencyStop: return ArmSafety::kEmergencyStop;
    case SafetyMode::kRecovery:
    case SafetyMode::kViolation:
    case SafetyMode::kFault: return ArmSafety::kFault;
    case SafetyMode::kValidateJointId:
    case SafetyMode::kUndefined: return ArmSafety::kUnknown;
  }
  return ArmSafety::kUnknown;
}

}  // namespace cgrasp::hal::ur
