// The gripper node's application layer on top of CiA 301 / CiA 402: its object dictionary
// indices and units, and its fixed PDO mappings. One source of truth for driver and firmware;
// docs/gripper-can-protocol.md is the same table in prose.
//
// Units on the wire: positions (0x6064, 0x607A, 0x2000, 0x2005) in micrometres of finger
// opening, velocity (0x6081) in micrometres per second, force (0x2001, 0x2003) in units of
// 0.01 N, current (0x2002) in milliamperes, times in milliseconds.
// Real-time safety: pure functions, no allocation.
#pragma once

#include <cstdint>

#include "cgrasp/firmware_bridge/canopen.hpp"

namespace cgrasp::firmware_bridge::gripper {

namespace od {
inline constexpr std::uint16_t kDeviceType = 0x1000;          // u32 RO
inline constexpr std::uint16_t kErrorRegister = 0x1001;       // u8 RO
inline constexpr std::uint16_t kHeartbeatTime = 0x1017;       // u16 RW, ms, 0 = off
inline constexpr std::uint16_t kIdentity = 0x1018;            // record, sub 1..4 u32 RO
inline constexpr std::uint16_t kRpdo1Communication = 0x1400;  // sub 1 COB-ID, 2 type (RO)
inline constexpr std::uint16_t kRpdo1Mapping = 0x1600;        // fixed mapping (RO)
inline constexpr std::uint16_t kTpdo1Communication = 0x1800;  // sub 1, 2 RO; sub 5 event timer RW
inline constexpr std::uint16_t kTpdo2Communication = 0x1801;
inline constexpr std::uint16_t kTpdo1Mapping = 0x1A00;
inline constexpr std::uint16_t kTpdo2Mapping = 0x1A01;
inline constexpr std::uint16_t kControlword = 0x6040;       // u16 RW
inline constexpr std::uint16_t kStatusword = 0x6041;        // u16 RO
inline constexpr std::uint16_t kModesOfOperation = 0x6060;  // i8 RW, 1 = profile position only
inline constexpr std::uint16_t kModesDisplay = 0x6061;      // i8 RO
inline constexpr std::uint16_t kPositionActual = 0x6064;    // i32 RO, um
inline constexpr std::uint16_t kTargetPosition = 0x607A;    // i32 RW, um
inline constexpr std::uint16_t kProfileVelocity = 0x6081;   // u32 RW, um/s
inline constexpr std::uint16_t kOpeningWidth = 0x2000;      // u32 RO, um (same as 0x6064)
inline constexpr std::uint16_t kForceLimit = 0x2001;        // u16 RW, 0.01 N
inline constexpr std::uint16_t kCurrentActual = 0x2002;     // i16 RO, mA
inline constexpr std::uint16_t kForceActual = 0x2003;       // u16 RO, 0.01 N
inline constexpr std::uint16_t kObjectDetected = 0x2004;    // u8 RO, 0/1
inline constexpr std::uint16_t kMaxWidth = 0x2005;          // u32 RO, um
}  // namespace od

// 0x1000: CiA 402 device profile (0x0192) in the low word.
inline constexpr std::uint32_t kDeviceTypeValue = 0x00020192;
inline constexpr std::uint16_t kCia402Profile = 0x0192;
// CiA assigns vendor ids; 0 is none. The firmware node reports whatever its integrator
// configures (GripperNodeConfig::identity), and 0 until then.
inline constexpr std::uint32_t kVendorId = 0x00000000;
inline constexpr std::uint32_t kProductCode = 0x43475250;  // "CGRP"
inline constexpr std::uint32_t kRevision = 0x00010000;     // major 1, minor 0

// What a node reports in 0x1000 and 0x1018:1..4, and what a master expects of it (CiA 302-2's
// 0x1F84..0x1F88 for one node: an expected 0 is not checked).
struct Identity {
  std::uint32_t device_type = 0;
  std::uint32_t vendor_id = 0;
  std::uint32_t product_code = 0;
  std::uint32_t revision = 0;
  std::uint32_t serial = 0;
};
// The firmware node of this repository (serial 1 unless configured).
inline constexpr Identity kFirmwareIdentity{kDeviceTypeValue, kVendorId, kProductCode, kRevision, 1};
inline constexpr std::uint8_t kDefaultNodeId = 0x10;
inline constexpr std::uint16_t kDefaultHeartbeatMs = 50;
inline constexpr std::uint16_t kDefaultTpdoEventMs = 10;
// Transmission type 0xFE: event-driven (manufacturer specific), sent on change and by timer.
inline constexpr std::uint8_t kPdoTransmissionType = 0xFE;

// Statusword bit 14 (manufacturer-specific in CiA 402): object detected, the same fact as
// 0x2004, so that TPDO1 carries it in one snapshot with target reached (bit 10).
inline constexpr std::uint16_t kStatuswordObjectDetected = 1U << 14;

// RPDO1 (0x200+id), 6 bytes: controlword u16, target position i32.
struct Rpdo1 {
  std::uint16_t controlword = 0;
  std::int32_t target_position_um = 0;
};
inline constexpr std::uint8_t kRpdo1Bytes = 6;
// TPDO1 (0x180+id), 6 bytes: statusword u16, position actual i32.
struct Tpdo1 {
  std::uint16_t statusword = 0;
  std::int32_t position_actual_um = 0;
};
inline constexpr std::uint8_t kTpdo1Bytes = 6;
// TPDO2 (0x280+id), 5 bytes: force actual u16, current actual i16, object detected u8.
struct Tpdo2 {
  std::uint16_t force_centinewton = 0;
  std::int16_t current_ma = 0;
  std::uint8_t object_detected = 0;
};
inline constexpr std::uint8_t kTpdo2Bytes = 5;

// Mapping entries as CiA 301 writes them in 0x1600/0x1A00: index << 16 | sub << 8 | bits.
[[nodiscard]] constexpr std::uint32_t mapping_entry(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) noexcept {
  return (static_cast<std::uint32_t>(index) << 16) | (static_cast<std::uint32_t>(sub) << 8) | bits;
}

[[nodiscard]] canopen::CanFrame encode_rpdo1(std::uint8_t node_id, const Rpdo1& pdo) noexcept;
[[nodiscard]] canopen::CanFrame encode_tpdo1(std::uint8_t node_id, const Tpdo1& pdo) noexcept;
[[nodiscard]] canopen::CanFrame encode_tpdo2(std::uint8_t node_id, const Tpdo2& pdo) noexcept;
// Decoders check the COB-ID function code and the length: kParseError when shorter than the
// mapping; longer frames decode from their first bytes (the node reports 0x8220 for them).
[[nodiscard]] lib::Result<Rpdo1> decode_rpdo1(const canopen::CanFrame& frame) noexcept;
[[nodiscard]] lib::Result<Tpdo1> decode_tpdo1(const canopen::CanFrame& frame) noexcept;
[[nodiscard]] lib::Result<Tpdo2> decode_tpdo2(const canopen::CanFrame& frame) noexcept;

}  // namespace cgrasp::firmware_bridge::gripper
