// A classic CAN 2.0 frame and a CAN_RAW-style receive filter, laid out like Linux's
// struct can_frame / struct can_filter so SocketCAN passes them through unchanged and the
// virtual bus applies the very same matching rules.
//
// The identifier word carries the Linux flag bits: kExtendedFlag (29-bit id), kRemoteFlag
// (RTR) and kErrorFlag (an error frame whose low bits are the error class, see can_error.hpp).
// Real-time safety: plain values, no allocation.
#pragma once

#include <array>
#include <cstdint>

namespace cgrasp::hal::can {

inline constexpr std::uint32_t kExtendedFlag = 0x80000000U;  // CAN_EFF_FLAG
inline constexpr std::uint32_t kRemoteFlag = 0x40000000U;    // CAN_RTR_FLAG
inline constexpr std::uint32_t kErrorFlag = 0x20000000U;     // CAN_ERR_FLAG
inline constexpr std::uint32_t kInvertFilter = 0x20000000U;  // CAN_INV_FILTER (filter id only)
inline constexpr std::uint32_t kStandardIdMask = 0x000007FFU;
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFFU;
inline constexpr std::uint8_t kMaxDataBytes = 8;

struct CanFrame {
  std::uint32_t can_id = 0;  // identifier plus flag bits, as Linux's can_id
  std::uint8_t len = 0;      // data length code 0..8
  std::array<std::uint8_t, kMaxDataBytes> data{};
  // Receive time in ns: CLOCK_REALTIME kernel timestamp (SO_TIMESTAMPNS) on SocketCAN, the
  // bus clock on the virtual bus; 0 on frames built for sending.
  std::int64_t timestamp_ns = 0;

  [[nodiscard]] constexpr bool is_extended() const noexcept { return (can_id & kExtendedFlag) != 0; }
  [[nodiscard]] constexpr bool is_remote() const noexcept { return (can_id & kRemoteFlag) != 0; }
  [[nodiscard]] constexpr bool is_error() const noexcept { return (can_id & kErrorFlag) != 0; }
  // The bare 11- or 29-bit identifier (the error class for error frames).
  [[nodiscard]] constexpr std::uint32_t id() const noexcept {
    return can_id & (is_extended() || is_error() ? kExtendedIdMask : kStandardIdMask);
  }
};

// A standard (11-bit) data frame; bytes beyond len are zero. Precondition: len <= 8.
[[nodiscard]] constexpr CanFrame make_frame(std::uint32_t id11, std::uint8_t len,
                                            std::array<std::uint8_t, kMaxDataBytes> data = {}) noexcept {
  CanFrame f;
  f.can_id = id11 & kStandardIdMask;
  f.len = len > kMaxDataBytes ? kMaxDataBytes : len;
  f.data = data;
  return f;
}

// A received frame passes a filter when (can_id & mask) == (filter.can_id & mask), or the
// opposite when filter.can_id has kInvertFilter, exactly as CAN_RAW_FILTER.
struct CanFilter {
  std::uint32_t can_id = 0;
  std::uint32_t can_mask = 0;

  // Standard data frames whose 11-bit id matches id11 under mask11 (no RTR, no 29-bit).
  [[nodiscard]] static constexpr CanFilter standard(std::uint32_t id11,
                                                    std::uint32_t mask11 = kStandardIdMask) noexcept {
    return {id11 & kStandardIdMask, (mask11 & kStandardIdMask) | kExtendedFlag | kRemoteFlag};
  }
  [[nodiscard]] static constexpr CanFilter all() noexcept { return {0, 0}; }
};

[[nodiscard]] constexpr bool filter_matches(const CanFilter& filter, std::uint32_t can_id) noexcept {
  const bool match = (can_id & filter.can_mask) == (filter.can_id & filter.can_mask & ~kInvertFilter);
  return (filter.can_id & kInvertFilter) != 0 ? !match : match;
}

}  // namespace cgrasp::hal::can
