// The RTDE field set of UR's RTDE guide as the simulated controller serves it: every output and
// input name with the guide's type, per controller profile (e-Series PolyScope 5.11, CB3 3.15).
// A name that is not in the profile's set is NOT_FOUND, as on the robot. What each field's
// value is (modelled or constant) is the controller's business (ur_sim_controller.cpp) and
// docs/ur-rtde.md's table.
//
// Register families: {input,output}_{int,double}_register_0..47, {input,output}_bit_register_64..127
// (BOOL), {input,output}_bit_registers0_to_31 / 32_to_63 (UINT32 words of the lower 64 bits).
// Outputs include the input registers and inputs (read back), as in the guide.
//
// Real-time safety: lookups are allocation-free and never throw.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "cgrasp/hal/ur/rtde_protocol.hpp"

namespace cgrasp::hal::sim {

enum class RtdeProfile : std::uint8_t {
  kESeries,  // PolyScope 5.x, 500 Hz
  kCb3,      // CB3 3.x, 125 Hz: no e-Series-only fields (tool output modes, FT sensor, payload, ratios)
};

// Every field the simulated controller knows; register families carry an index beside.
enum class RtdeField : std::uint8_t {
  kTimestamp,
  kTargetQ,
  kTargetQd,
  kTargetQdd,
  kTargetCurrent,
  kTargetMoment,
  kActualQ,
  kActualQd,
  kActualCurrent,
  kJointControlOutput,
  kActualTcpPose,
  kActualTcpSpeed,
  kActualTcpForce,
  kTargetTcpPose,
  kTargetTcpSpeed,
  kActualDigitalInputBits,
  kJointTemperatures,
  kActualExecutionTime,
  kRobotMode,
  kJointMode,
  kSafetyMode,
  kSafetyStatus,
  kActualToolAccelerometer,
  kSpeedScaling,
  kTargetSpeedFraction,
  kActualMomentum,
  kActualMainVoltage,
  kActualRobotVoltage,
  kActualRobotCurrent,
  kActualJointVoltage,
  kActualDigitalOutputBits,
  kRuntimeState,
  kElbowPosition,
  kElbowVelocity,
  kRobotStatusBits,
  kSafetyStatusBits,
  kAnalogIoTypes,
  kStandardAnalogInput0,
  kStandardAnalogInput1,
  kStandardAnalogOutput0,
  kStandardAnalogOutput1,
  kIoCurrent,
  kEuromap67InputBits,
  kEuromap67OutputBits,
  kEuromap6724VVoltage,
  kEuromap6724VCurrent,
  kToolMode,
  kToolAnalogInputTypes,
  kToolAnalogInput0,
  kToolAnalogInput1,
  kToolOutputVoltage,
  kToolOutputCurrent,
  kToolTemperature,
  kTcpForceScalar,
  kToolOutputMode,
  kToolDigitalOutput0Mode,
  kToolDigitalOutput1Mode,
  kPayload,
  kPayloadCog,
  kPayloadInertia,
  kScriptControlLine,
  kFtRawWrench,
  kJointPositionDeviationRatio,
  kCollisionDetectionRatio,
  // Registers (index beside).
  kOutputBitRegisters0To31,
  kOutputBitRegisters32To63,
  kOutputBitRegister,
  kOutputIntRegister,
  kOutputDoubleRegister,
  kInputBitRegisters0To31,
  kInputBitRegisters32To63,
  kInputBitRegister,
  kInputIntRegister,
  kInputDoubleRegister,
  // Inputs (also readable as outputs where the guide lists them so).
  kSpeedSliderMask,
  kSpeedSliderFraction,
  kStandardDigitalOutputMask,
  kStandardDigitalOutput,
  kConfigurableDigitalOutputMask,
  kConfigurableDigitalOutput,
  kStandardAnalogOutputMask,
  kStandardAnalogOutputType,
  kStandardAnalogOutputRatio0,
  kStandardAnalogOutputRatio1,
  kExternalForceTorque,
};

struct RtdeFieldRef {
  RtdeField field{};
  int index = 0;  // register number for the register families, else 0
  ur::DataType type = ur::DataType::kNotFound;
  [[nodiscard]] bool found() const noexcept { return type != ur::DataType::kNotFound; }
};

inline constexpr int kRtdeRegisters = 48;         // int and double registers 0..47
inline constexpr int kRtdeFirstBitRegister = 64;  // bit registers 64..127 by name
inline constexpr int kRtdeBitRegisters = 128;

// An output name (controller -> client) of the profile, or type kNotFound.
[[nodiscard]] RtdeFieldRef find_rtde_output(std::string_view name, RtdeProfile profile) noexcept;
// An input name (client -> controller) of the profile, or type kNotFound.
[[nodiscard]] RtdeFieldRef find_rtde_input(std::string_view name, RtdeProfile profile) noexcept;

// Calls f(name, type) for every non-register output (then input) field of the profile: the
// documentation table and the tests that ask for every field walk it.
template <typename F>
void for_each_rtde_fixed_field(RtdeProfile profile, bool outputs, F&& f);

// ---- the table behind the lookups (one row per non-register name)
struct RtdeFixedField {
  std::string_view name;
  RtdeField field;
  ur::DataType type;
  bool output;         // served as an output
  bool input;          // accepted as an input
  bool e_series_only;  // not on a CB3
};
[[nodiscard]] std::span<const RtdeFixedField> rtde_fixed_fields() noexcept;

template <typename F>
void for_each_rtde_fixed_field(RtdeProfile profile, bool outputs, F&& f) {
  for (const RtdeFixedField& r : rtde_fixed_fields()) {
    if ((outputs ? r.output : r.input) && !(r.e_series_only && profile == RtdeProfile::kCb3)) f(r.name, r.type);
  }
}

}  // namespace cgrasp::hal::sim
