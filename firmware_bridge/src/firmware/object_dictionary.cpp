#include "cgrasp/firmware_bridge/firmware/object_dictionary.hpp"

#include <cstring>

#include "cgrasp/firmware_bridge/canopen.hpp"

namespace cgrasp::firmware_bridge::firmware {

namespace {

namespace od = gripper::od;
namespace abort = canopen::sdo_abort;

#define CGRASP_OD_ENTRY(index, sub, field, sgn, acc, lo, hi) \
  ObjectEntry { index, sub, sizeof(ObjectValues::field), sgn, Access::acc, offsetof(ObjectValues, field), lo, hi }
#define CGRASP_OD_RO(index, sub, field) CGRASP_OD_ENTRY(index, sub, field, false, kRead, 0, 0)

constexpr std::int64_t kU16Max = 0xFFFF;

// Sorted by index, then sub-index.
const ObjectEntry kObjects[] = {
    CGRASP_OD_RO(od::kDeviceType, 0, device_type),
    CGRASP_OD_RO(od::kErrorRegister, 0, error_register),
    CGRASP_OD_ENTRY(od::kHeartbeatTime, 0, heartbeat_ms, false, kReadWrite, 0, kU16Max),
    CGRASP_OD_RO(od::kIdentity, 0, identity_count),
    CGRASP_OD_RO(od::kIdentity, 1, vendor_id),
    CGRASP_OD_RO(od::kIdentity, 2, product_code),
    CGRASP_OD_RO(od::kIdentity, 3, revision),
    CGRASP_OD_RO(od::kIdentity, 4, serial),
    CGRASP_OD_RO(od::kRpdo1Communication, 0, rpdo1_count),
    CGRASP_OD_RO(od::kRpdo1Communication, 1, rpdo1_cob_id),
    CGRASP_OD_RO(od::kRpdo1Communication, 2, rpdo1_type),
    CGRASP_OD_RO(od::kRpdo1Mapping, 0, rpdo1_map_count),
    CGRASP_OD_RO(od::kRpdo1Mapping, 1, rpdo1_map[0]),
    CGRASP_OD_RO(od::kRpdo1Mapping, 2, rpdo1_map[1]),
    CGRASP_OD_RO(od::kTpdo1Communication, 0, tpdo_count),
    CGRASP_OD_RO(od::kTpdo1Communication, 1, tpdo1_cob_id),
    CGRASP_OD_RO(od::kTpdo1Communication, 2, tpdo_type),
    CGRASP_OD_ENTRY(od::kTpdo1Communication, 5, tpdo1_event_ms, false, kReadWrite, 0, kU16Max),
    CGRASP_OD_RO(od::kTpdo2Communication, 0, tpdo_count),
    CGRASP_OD_RO(od::kTpdo2Communication, 1, tpdo2_cob_id),
    CGRASP_OD_RO(od::kTpdo2Communication, 2, tpdo_type),
    CGRASP_OD_ENTRY(od::kTpdo2Communication, 5, tpdo2_event_ms, false, kReadWrite, 0, kU16Max),
    CGRASP_OD_RO(od::kTpdo1Mapping, 0, tpdo1_map_count),
    CGRASP_OD_RO(od::kTpdo1Mapping, 1, tpdo1_map[0]),
    CGRASP_OD_RO(od::kTpdo1Mapping, 2, tpdo1_map[1]),
    CGRASP_OD_RO(od::kTpdo2Mapping, 0, tpdo2_map_count),
    CGRASP_OD_RO(od::kTpdo2Mapping, 1, tpdo2_map[0]),
    CGRASP_OD_RO(od::kTpdo2Mapping, 2, tpdo2_map[1]),
    CGRASP_OD_RO(od::kTpdo2Mapping, 3, tpdo2_map[2]),
    CGRASP_OD_RO(od::kOpeningWidth, 0, opening_width_um),
    CGRASP_OD_ENTRY(od::kForceLimit, 0, force_limit_cn, false, kReadWrite, 0, 10000),  // <= 100 N
    CGRASP_OD_ENTRY(od::kCurrentActual, 0, current_actual_ma, true, kRead, 0, 0),
    CGRASP_OD_RO(od::kForceActual, 0, force_actual_cn),
    CGRASP_OD_RO(od::kObjectDetected, 0, object_detected),
    CGRASP_OD_RO(od::kMaxWidth, 0, max_width_um),
    CGRASP_OD_ENTRY(od::kControlword, 0, controlword, false, kReadWrite, 0, kU16Max),
    CGRASP_OD_RO(od::kStatusword, 0, statusword),
    // Only profile position mode exists: any other mode is an invalid value.
    CGRASP_OD_ENTRY(od::kModesOfOperation, 0, modes_of_operation, true, kReadWrite, 1, 1),
    CGRASP_OD_ENTRY(od::kModesDisplay, 0, modes_display, true, kRead, 0, 0),
    CGRASP_OD_ENTRY(od::kPositionActual, 0, position_actual_um, true, kRead, 0, 0),
    CGRASP_OD_ENTRY(od::kTargetPosition, 0, target_position_um, true, kReadWrite, 0, 0x7FFFFFFF),
    CGRASP_OD_ENTRY(od::kProfileVelocity, 0, profile_velocity_um_s, false, kReadWrite, 1000, 500000),
};

#undef CGRASP_OD_RO
#undef CGRASP_OD_ENTRY

std::int64_t as_number(std::uint32_t raw, std::uint8_t size, bool is_signed) noexcept {
  if (!is_signed) return raw;
  if (size == 1) return static_cast<std::int8_t>(raw);
  if (size == 2) return static_cast<std::int16_t>(raw);
  return static_cast<std::int32_t>(raw);
}

}  // namespace

const ObjectEntry* find_object(std::uint16_t index, std::uint8_t sub, bool* index_exists) noexcept {
  bool exists = false;
  for (const ObjectEntry& e : kObjects) {
    if (e.index != index) continue;
    exists = true;
    if (e.sub == sub) {
      if (index_exists != nullptr) *index_exists = true;
      return &e;
    }
  }
  if (index_exists != nullptr) *index_exists = exists;
  return nullptr;
}

std::uint32_t od_read(const ObjectValues& values, std::uint16_t index, std::uint8_t sub, std::uint32_t* value,
                      std::uint8_t* size) noexcept {
  bool exists = false;
  const ObjectEntry* e = find_object(index, sub, &exists);
  if (e == nullptr) return exists ? abort::kNoSubIndex : abort::kNoObject;
  const auto* base = reinterpret_cast<const unsigned char*>(&values) + e->offset;
  std::uint32_t v = 0;
  switch (e->size) {
    case 1: {
      std::uint8_t x;
      std::memcpy(&x, base, 1);
      v = x;
      break;
    }
    case 2: {
      std::uint16_t x;
      std::memcpy(&x, base, 2);
      v = x;
      break;
    }
    default: {
      std::uint32_t x;
      std::memcpy(&x, base, 4);
      v = x;
      break;
    }
  }
  *value = v;
  *size = e->size;
  return 0;
}

std::uint32_t od_write(ObjectValues& values, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                       std::uint8_t size) noexcept {
  bool exists = false;
  const ObjectEntry* e = find_object(index, sub, &exists);
  if (e == nullptr) return exists ? abort::kNoSubIndex : abort::kNoObject;
  if (e->access == Access::kRead) return abort::kReadOnly;
  if (size != 0 && size > e->size) return abort::kLengthTooHigh;
  if (size != 0 && size < e->size) return abort::kLengthTooLow;
  const std::uint32_t raw = e->size == 4 ? value : value & ((1U << (8U * e->size)) - 1U);
  const std::int64_t n = as_number(raw, e->size, e->is_signed);
  if (n > e->max) return e->min == e->max ? abort::kInvalidValue : abort::kValueTooHigh;
  if (n < e->min) return e->min == e->max ? abort::kInvalidValue : abort::kValueTooLow;
  auto* base = reinterpret_cast<unsigned char*>(&values) + e->offset;
  switch (e->size) {
    case 1: {
      const auto x = static_cast<std::uint8_t>(raw);
      std::memcpy(base, &x, 1);
      break;
    }
    case 2: {
      const auto x = static_cast<std::uint16_t>(raw);
      std::memcpy(base, &x, 2);
      break;
    }
    default: std::memcpy(base, &raw, 4); break;
  }
  return 0;
}

}  // namespace cgrasp::firmware_bridge::firmware
