#include "cgrasp/hal/sim/rtde_fields.hpp"

#include <array>
#include <charconv>

namespace cgrasp::hal::sim {
namespace {

using ur::DataType;
using F = RtdeField;

constexpr DataType kD = DataType::kDouble;
constexpr DataType kV6 = DataType::kVector6d;
constexpr DataType kV3 = DataType::kVector3d;
constexpr DataType kI32 = DataType::kInt32;
constexpr DataType kU32 = DataType::kUint32;
constexpr DataType kU64 = DataType::kUint64;
constexpr DataType kU8 = DataType::kUint8;

// The guide's field tables (outputs, then inputs), names and types as listed there.
// Columns: name, field, type, output, input, e-Series only.
constexpr std::array<RtdeFixedField, 79> kFixed{{
    {"timestamp", F::kTimestamp, kD, true, false, false},
    {"target_q", F::kTargetQ, kV6, true, false, false},
    {"target_qd", F::kTargetQd, kV6, true, false, false},
    {"target_qdd", F::kTargetQdd, kV6, true, false, false},
    {"target_current", F::kTargetCurrent, kV6, true, false, false},
    {"target_moment", F::kTargetMoment, kV6, true, false, false},
    {"actual_q", F::kActualQ, kV6, true, false, false},
    {"actual_qd", F::kActualQd, kV6, true, false, false},
    {"actual_current", F::kActualCurrent, kV6, true, false, false},
    {"joint_control_output", F::kJointControlOutput, kV6, true, false, false},
    {"actual_TCP_pose", F::kActualTcpPose, kV6, true, false, false},
    {"actual_TCP_speed", F::kActualTcpSpeed, kV6, true, false, false},
    {"actual_TCP_force", F::kActualTcpForce, kV6, true, false, false},
    {"target_TCP_pose", F::kTargetTcpPose, kV6, true, false, false},
    {"target_TCP_speed", F::kTargetTcpSpeed, kV6, true, false, false},
    {"actual_digital_input_bits", F::kActualDigitalInputBits, kU64, true, false, false},
    {"joint_temperatures", F::kJointTemperatures, kV6, true, false, false},
    {"actual_execution_time", F::kActualExecutionTime, kD, true, false, false},
    {"robot_mode", F::kRobotMode, kI32, true, false, false},
    {"joint_mode", F::kJointMode, DataType::kVector6Int32, true, false, false},
    {"safety_mode", F::kSafetyMode, kI32, true, false, false},
    {"safety_status", F::kSafetyStatus, kI32, true, false, false},
    {"actual_tool_accelerometer", F::kActualToolAccelerometer, kV3, true, false, false},
    {"speed_scaling", F::kSpeedScaling, kD, true, false, false},
    {"target_speed_fraction", F::kTargetSpeedFraction, kD, true, false, false},
    {"actual_momentum", F::kActualMomentum, kD, true, false, false},
    {"actual_main_voltage", F::kActualMainVoltage, kD, true, false, false},
    {"actual_robot_voltage", F::kActualRobotVoltage, kD, true, false, false},
    {"actual_robot_current", F::kActualRobotCurrent, kD, true, false, false},
    {"actual_joint_voltage", F::kActualJointVoltage, kV6, true, false, false},
    {"actual_digital_output_bits", F::kActualDigitalOutputBits, kU64, true, false, false},
    {"runtime_state", F::kRuntimeState, kU32, true, false, false},
    {"elbow_position", F::kElbowPosition, kV3, true, false, false},
    {"elbow_velocity", F::kElbowVelocity, kV3, true, false, false},
    {"robot_status_bits", F::kRobotStatusBits, kU32, true, false, false},
    {"safety_status_bits", F::kSafetyStatusBits, kU32, true, false, false},
    {"analog_io_types", F::kAnalogIoTypes, kU32, true, false, false},
    {"standard_analog_input0", F::kStandardAnalogInput0, kD, true, false, false},
    {"standard_analog_input1", F::kStandardAnalogInput1, kD, true, false, false},
    {"standard_analog_output0", F::kStandardAnalogOutput0, kD, true, false, false},
    {"standard_analog_output1", F::kStandardAnalogOutput1, kD, true, false, false},
    {"io_current", F::kIoCurrent, kD, true, false, false},
    {"euromap67_input_bits", F::kEuromap67InputBits, kU32, true, false, false},
    {"euromap67_output_bits", F::kEuromap67OutputBits, kU32, true, false, false},
    {"euromap67_24V_voltage", F::kEuromap6724VVoltage, kD, true, false, false},
    {"euromap67_24V_current", F::kEuromap6724VCurrent, kD, true, false, false},
    {"tool_mode", F::kToolMode, kU32, true, false, false},
    {"tool_analog_input_types", F::kToolAnalogInputTypes, kU32, true, false, false},
    {"tool_analog_input0", F::kToolAnalogInput0, kD, true, false, false},
    {"tool_analog_input1", F::kToolAnalogInput1, kD, true, false, false},
    {"tool_output_voltage", F::kToolOutputVoltage, kI32, true, false, false},
    {"tool_output_current", F::kToolOutputCurrent, kD, true, false, false},
    {"tool_temperature", F::kToolTemperature, kD, true, false, false},
    {"tcp_force_scalar", F::kTcpForceScalar, kD, true, false, false},
    {"output_bit_registers0_to_31", F::kOutputBitRegisters0To31, kU32, true, false, false},
    {"output_bit_registers32_to_63", F::kOutputBitRegisters32To63, kU32, true, false, false},
    {"input_bit_registers0_to_31", F::kInputBitRegisters0To31, kU32, true, true, false},
    {"input_bit_registers32_to_63", F::kInputBitRegisters32To63, kU32, true, true, false},
    {"tool_output_mode", F::kToolOutputMode, kU8, true, false, true},
    {"tool_digital_output0_mode", F::kToolDigitalOutput0Mode, kU8, true, false, true},
    {"tool_digital_output1_mode", F::kToolDigitalOutput1Mode, kU8, true, false, true},
    {"payload", F::kPayload, kD, true, false, true},
    {"payload_cog", F::kPayloadCog, kV3, true, false, true},
    {"payload_inertia", F::kPayloadInertia, kV6, true, false, true},
    {"script_control_line", F::kScriptControlLine, kU32, true, false, true},
    {"ft_raw_wrench", F::kFtRawWrench, kV6, true, false, true},
    {"joint_position_deviation_ratio", F::kJointPositionDeviationRatio, kD, true, false, true},
    {"collision_detection_ratio", F::kCollisionDetectionRatio, kD, true, false, true},
    // Inputs.
    {"speed_slider_mask", F::kSpeedSliderMask, kU32, false, true, false},
    {"speed_slider_fraction", F::kSpeedSliderFraction, kD, false, true, false},
    {"standard_digital_output_mask", F::kStandardDigitalOutputMask, kU8, false, true, false},
    {"standard_digital_output", F::kStandardDigitalOutput, kU8, false, true, false},
    {"configurable_digital_output_mask", F::kConfigurableDigitalOutputMask, kU8, false, true, false},
    {"configurable_digital_output", F::kConfigurableDigitalOutput, kU8, false, true, false},
    {"standard_analog_output_mask", F::kStandardAnalogOutputMask, kU8, false, true, false},
    {"standard_analog_output_type", F::kStandardAnalogOutputType, kU8, false, true, false},
    {"standard_analog_output_0", F::kStandardAnalogOutputRatio0, kD, false, true, false},
    {"standard_analog_output_1", F::kStandardAnalogOutputRatio1, kD, false, true, false},
    {"external_force_torque", F::kExternalForceTorque, kV6, false, true, false},
}};

// "prefix<N>" with first <= N <= last: N, else -1.
int register_index(std::string_view name, std::string_view prefix, int first, int last) noexcept {
  if (!name.starts_with(prefix)) return -1;
  const std::string_view digits = name.substr(prefix.size());
  if (digits.empty() || (digits.size() > 1 && digits[0] == '0')) return -1;
  int n = -1;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (ec != std::errc() || end != digits.data() + digits.size()) return -1;
  return (n >= first && n <= last) ? n : -1;
}

RtdeFieldRef find_register(std::string_view name, std::string_view direction) noexcept {
  const bool in = direction == "input";
  if (!name.starts_with(direction)) return {};
  const std::string_view rest = name.substr(direction.size());
  if (int i = register_index(rest, "_int_register_", 0, kRtdeRegisters - 1); i >= 0) {
    return {in ? F::kInputIntRegister : F::kOutputIntRegister, i, kI32};
  }
  if (int i = register_index(rest, "_double_register_", 0, kRtdeRegisters - 1); i >= 0) {
    return {in ? F::kInputDoubleRegister : F::kOutputDoubleRegister, i, kD};
  }
  if (int i = register_index(rest, "_bit_register_", kRtdeFirstBitRegister, kRtdeBitRegisters - 1); i >= 0) {
    return {in ? F::kInputBitRegister : F::kOutputBitRegister, i, DataType::kBool};
  }
  return {};
}

RtdeFieldRef find_fixed(std::string_view name, RtdeProfile profile, bool output) noexcept {
  for (const RtdeFixedField& r : kFixed) {
    if (r.name != name) continue;
    if (!(output ? r.output : r.input) || (r.e_series_only && profile == RtdeProfile::kCb3)) return {};
    return {r.field, 0, r.type};
  }
  return {};
}

}  // namespace

std::span<const RtdeFixedField> rtde_fixed_fields() noexcept { return kFixed; }

RtdeFieldRef find_rtde_output(std::string_view name, RtdeProfile profile) noexcept {
  if (RtdeFieldRef r = find_fixed(name, profile, true); r.found()) return r;
  if (RtdeFieldRef r = find_register(name, "output"); r.found()) return r;
  return find_register(name, "input");  // input registers read back
}

RtdeFieldRef find_rtde_input(std::string_view name, RtdeProfile profile) noexcept {
  if (RtdeFieldRef r = find_fixed(name, profile, false); r.found()) return r;
  return find_register(name, "input");
}

}  // namespace cgrasp::hal::sim
