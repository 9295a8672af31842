// The gripper node's object dictionary, as MCU firmware keeps it: every value lives in one
// statically sized struct (ObjectValues) and a constant table maps (index, sub-index) to a
// field with its size, access and value range. SDO reads and writes go through this table
// and answer with CiA 301 abort codes; nothing allocates, nothing throws.
//
// Byte order: values are stored in host order and converted at the SDO boundary, so the
// firmware is correct on little- and big-endian MCUs alike.
#pragma once

#include <cstddef>
#include <cstdint>

#include "cgrasp/firmware_bridge/gripper_protocol.hpp"

namespace cgrasp::firmware_bridge::firmware {

struct ObjectValues {
  std::uint32_t device_type = gripper::kDeviceTypeValue;
  std::uint8_t error_register = 0;
  std::uint16_t heartbeat_ms = gripper::kDefaultHeartbeatMs;
  std::uint8_t identity_count = 4;
  std::uint32_t vendor_id = gripper::kVendorId;
  std::uint32_t product_code = gripper::kProductCode;
  std::uint32_t revision = gripper::kRevision;
  std::uint32_t serial = 1;
  // PDO communication and mapping parameters (fixed mapping: read-only).
  std::uint8_t rpdo1_count = 2;
  std::uint32_t rpdo1_cob_id = 0;
  std::uint8_t rpdo1_type = gripper::kPdoTransmissionType;
  std::uint8_t rpdo1_map_count = 2;
  std::uint32_t rpdo1_map[2] = {gripper::mapping_entry(gripper::od::kControlword, 0, 16),
                                gripper::mapping_entry(gripper::od::kTargetPosition, 0, 32)};
  std::uint8_t tpdo_count = 5;
  std::uint32_t tpdo1_cob_id = 0;
  std::uint32_t tpdo2_cob_id = 0;
  std::uint8_t tpdo_type = gripper::kPdoTransmissionType;
  std::uint16_t tpdo1_event_ms = gripper::kDefaultTpdoEventMs;
  std::uint16_t tpdo2_event_ms = gripper::kDefaultTpdoEventMs;
  std::uint8_t tpdo1_map_count = 2;
  std::uint32_t tpdo1_map[2] = {gripper::mapping_entry(gripper::od::kStatusword, 0, 16),
                                gripper::mapping_entry(gripper::od::kPositionActual, 0, 32)};
  std::uint8_t tpdo2_map_count = 3;
  std::uint32_t tpdo2_map[3] = {gripper::mapping_entry(gripper::od::kForceActual, 0, 16),
                                gripper::mapping_entry(gripper::od::kCurrentActual, 0, 16),
                                gripper::mapping_entry(gripper::od::kObjectDetected, 0, 8)};
  // CiA 402 and the gripper's own objects.
  std::uint16_t controlword = 0;
  std::uint16_t statusword = 0;
  std::int8_t modes_of_operation = 1;
  std::int8_t modes_display = 1;
  std::int32_t position_actual_um = 0;
  std::int32_t target_position_um = 0;
  std::uint32_t profile_velocity_um_s = 50000;
  std::uint32_t opening_width_um = 0;
  std::uint16_t force_limit_cn = 2000;  // 20 N
  std::int16_t current_actual_ma = 0;
  std::uint16_t force_actual_cn = 0;
  std::uint8_t object_detected = 0;
  std::uint32_t max_width_um = 0;
};

enum class Access : std::uint8_t { kRead, kReadWrite };

struct ObjectEntry {
  std::uint16_t index;
  std::uint8_t sub;
  std::uint8_t size;  // bytes: 1, 2 or 4
  bool is_signed;
  Access access;
  std::size_t offset;  // into ObjectValues
  std::int64_t min;
  std::int64_t max;
};

// The entry for (index, sub), or nullptr; *index_exists tells 0x06020000 from 0x06090011.
[[nodiscard]] const ObjectEntry* find_object(std::uint16_t index, std::uint8_t sub, bool* index_exists) noexcept;

// Reads an object: 0 or a CiA 301 abort code.
[[nodiscard]] std::uint32_t od_read(const ObjectValues& values, std::uint16_t index, std::uint8_t sub,
                                    std::uint32_t* value, std::uint8_t* size) noexcept;
// Writes an object over SDO: checks access, length (size 0 = not indicated) and range;
// 0 or a CiA 301 abort code. Does not run side effects (the node does).
[[nodiscard]] std::uint32_t od_write(ObjectValues& values, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                     std::uint8_t size) noexcept;

}  // namespace cgrasp::firmware_bridge::firmware
