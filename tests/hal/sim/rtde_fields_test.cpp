// The RTDE field set: the guide's names and types per profile, NOT_FOUND for everything else.
#include "cgrasp/hal/sim/rtde_fields.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace cgrasp::hal::sim {
namespace {

using ur::DataType;

TEST(RtdeFields, TheTwentyNamesARecordingClientMissedAreServedWithTheGuidesTypes) {
  const std::pair<const char*, DataType> names[] = {
      {"target_current", DataType::kVector6d},       {"target_moment", DataType::kVector6d},
      {"actual_current", DataType::kVector6d},       {"joint_control_output", DataType::kVector6d},
      {"actual_TCP_pose", DataType::kVector6d},      {"actual_TCP_speed", DataType::kVector6d},
      {"actual_TCP_force", DataType::kVector6d},     {"target_TCP_pose", DataType::kVector6d},
      {"target_TCP_speed", DataType::kVector6d},     {"joint_temperatures", DataType::kVector6d},
      {"actual_execution_time", DataType::kDouble},  {"joint_mode", DataType::kVector6Int32},
      {"safety_status", DataType::kInt32},           {"actual_tool_accelerometer", DataType::kVector3d},
      {"actual_momentum", DataType::kDouble},        {"actual_main_voltage", DataType::kDouble},
      {"actual_robot_voltage", DataType::kDouble},   {"actual_robot_current", DataType::kDouble},
      {"actual_joint_voltage", DataType::kVector6d}, {"joint_position_deviation_ratio", DataType::kDouble},
  };
  for (const auto& [name, type] : names) {
    EXPECT_EQ(find_rtde_output(name, RtdeProfile::kESeries).type, type) << name;
  }
}

TEST(RtdeFields, UnknownNamesAndOutOfRangeRegistersAreNotFound) {
  for (const char* name :
       {"", "actual_tcp_pose", "ACTUAL_Q", "actual_q ", "output_int_register_48", "output_int_register_-1",
        "input_int_register_01", "input_bit_register_63", "input_bit_register_128", "output_double_register_",
        "speed_slider_mask", "standard_digital_output", "tool_digital_output"}) {
    EXPECT_FALSE(find_rtde_output(name, RtdeProfile::kESeries).found()) << "'" << name << "'";
  }
  for (const char* name : {"actual_q", "output_int_register_0", "timestamp", "target_speed_fraction",
                           "input_bit_register_63", "tool_digital_output_mask"}) {
    EXPECT_FALSE(find_rtde_input(name, RtdeProfile::kESeries).found()) << "'" << name << "'";
  }
}

TEST(RtdeFields, RegistersAndInputsAsTheGuideNamesThem) {
  const RtdeFieldRef r = find_rtde_output("output_double_register_47", RtdeProfile::kESeries);
  EXPECT_EQ(r.type, DataType::kDouble);
  EXPECT_EQ(r.index, 47);
  EXPECT_EQ(find_rtde_output("input_int_register_3", RtdeProfile::kESeries).type, DataType::kInt32);  // read back
  EXPECT_EQ(find_rtde_output("output_bit_register_127", RtdeProfile::kESeries).type, DataType::kBool);
  EXPECT_EQ(find_rtde_input("input_bit_register_64", RtdeProfile::kESeries).index, 64);
  EXPECT_EQ(find_rtde_input("input_bit_registers0_to_31", RtdeProfile::kESeries).type, DataType::kUint32);
  EXPECT_EQ(find_rtde_input("speed_slider_mask", RtdeProfile::kESeries).type, DataType::kUint32);
  EXPECT_EQ(find_rtde_input("speed_slider_fraction", RtdeProfile::kESeries).type, DataType::kDouble);
  EXPECT_EQ(find_rtde_input("standard_digital_output_mask", RtdeProfile::kESeries).type, DataType::kUint8);
  EXPECT_EQ(find_rtde_input("configurable_digital_output", RtdeProfile::kESeries).type, DataType::kUint8);
  EXPECT_EQ(find_rtde_input("standard_analog_output_1", RtdeProfile::kESeries).type, DataType::kDouble);
  EXPECT_EQ(find_rtde_input("external_force_torque", RtdeProfile::kESeries).type, DataType::kVector6d);
}

TEST(RtdeFields, TheCb3ProfileLacksTheESeriesOnlyFields) {
  for (const char* name : {"ft_raw_wrench", "payload", "tool_output_mode", "joint_position_deviation_ratio"}) {
    EXPECT_TRUE(find_rtde_output(name, RtdeProfile::kESeries).found()) << name;
    EXPECT_FALSE(find_rtde_output(name, RtdeProfile::kCb3).found()) << name;
  }
  for (const char* name : {"actual_TCP_pose", "joint_mode", "elbow_position", "output_int_register_30"}) {
    EXPECT_TRUE(find_rtde_output(name, RtdeProfile::kCb3).found()) << name;
  }
  std::size_t e = 0, cb3 = 0;
  for_each_rtde_fixed_field(RtdeProfile::kESeries, true, [&](std::string_view, DataType) { ++e; });
  for_each_rtde_fixed_field(RtdeProfile::kCb3, true, [&](std::string_view, DataType) { ++cb3; });
  EXPECT_EQ(e, 68u);
  EXPECT_EQ(cb3, 58u);
}

TEST(RtdeFields, NamesAreUniqueAndEveryTypeIsAWireType) {
  std::set<std::string> seen;
  for (const RtdeFixedField& f : rtde_fixed_fields()) {
    EXPECT_TRUE(seen.insert(std::string(f.name)).second) << f.name;
    EXPECT_GT(ur::wire_size(f.type), 0u) << f.name;
    EXPECT_TRUE(f.output || f.input) << f.name;
    EXPECT_GE(f.name.size(), 7u) << f.name;  // kRtdeMaxRecipeFields assumes no shorter name
  }
}

}  // namespace
}  // namespace cgrasp::hal::sim
