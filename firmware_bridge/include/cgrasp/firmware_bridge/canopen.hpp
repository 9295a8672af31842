// CANopen CiA 301 wire format: COB-IDs of the predefined connection set, NMT, heartbeat,
// expedited SDO and EMCY frames, encoded and decoded exactly as the standard lays them out
// (little-endian, SDO frames always 8 bytes). Used by both the controller-side driver and the
// firmware-side node; see docs/gripper-can-protocol.md.
//
// Decoders take any frame (they are fuzzed) and return kParseError for malformed ones.
// Real-time safety: pure functions on values, no allocation, no exceptions.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "cgrasp/hal/can/can_frame.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::firmware_bridge::canopen {

using hal::can::CanFrame;

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;

// Predefined connection set (CiA 301 7.3.5): function code + node id.
inline constexpr std::uint32_t kNmtCobId = 0x000;
inline constexpr std::uint32_t kSyncCobId = 0x080;
[[nodiscard]] constexpr std::uint32_t emcy_cob_id(std::uint8_t node) noexcept { return 0x080U + node; }
[[nodiscard]] constexpr std::uint32_t tpdo_cob_id(int pdo, std::uint8_t node) noexcept {  // pdo 1..4
  return 0x180U + 0x100U * static_cast<std::uint32_t>(pdo - 1) + node;
}
[[nodiscard]] constexpr std::uint32_t rpdo_cob_id(int pdo, std::uint8_t node) noexcept {
  return 0x200U + 0x100U * static_cast<std::uint32_t>(pdo - 1) + node;
}
[[nodiscard]] constexpr std::uint32_t sdo_tx_cob_id(std::uint8_t node) noexcept {
  return 0x580U + node;
}  // server -> client
[[nodiscard]] constexpr std::uint32_t sdo_rx_cob_id(std::uint8_t node) noexcept {
  return 0x600U + node;
}  // client -> server
[[nodiscard]] constexpr std::uint32_t heartbeat_cob_id(std::uint8_t node) noexcept { return 0x700U + node; }

// ---- NMT (CiA 301 7.2.8.3.1): 2 bytes [command, node id or 0 = all] on COB-ID 0.
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
// NMT states as the heartbeat reports them (CiA 301 7.2.8.3.2.1).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};
[[nodiscard]] std::string_view to_string(NmtState state) noexcept;

struct NmtMessage {
  NmtCommand command;
  std::uint8_t node_id;  // 0 addresses every node
};
[[nodiscard]] CanFrame encode_nmt(NmtCommand command, std::uint8_t node_id) noexcept;
[[nodiscard]] lib::Result<NmtMessage> decode_nmt(const CanFrame& frame) noexcept;

// ---- Heartbeat: 1 byte, the producer's NMT state (0x00 = boot-up message).
[[nodiscard]] CanFrame encode_heartbeat(std::uint8_t node_id, NmtState state) noexcept;
[[nodiscard]] lib::Result<NmtState> decode_heartbeat(const CanFrame& frame) noexcept;

// ---- Expedited SDO (CiA 301 7.2.4.3). Byte 0 is the command specifier, bytes 1-2 the index
// (LE), byte 3 the sub-index, bytes 4-7 the data (LE) or the abort code.
namespace sdo_cs {
inline constexpr std::uint8_t kDownload1 = 0x2F;  // initiate download, expedited, 1 byte
inline constexpr std::uint8_t kDownload2 = 0x2B;
inline constexpr std::uint8_t kDownload3 = 0x27;
inline constexpr std::uint8_t kDownload4 = 0x23;
inline constexpr std::uint8_t kUploadRequest = 0x40;
inline constexpr std::uint8_t kUpload1 = 0x4F;  // initiate upload response, expedited, 1 byte
inline constexpr std::uint8_t kUpload2 = 0x4B;
inline constexpr std::uint8_t kUpload3 = 0x47;
inline constexpr std::uint8_t kUpload4 = 0x43;
inline constexpr std::uint8_t kDownloadResponse = 0x60;
inline constexpr std::uint8_t kAbort = 0x80;
}  // namespace sdo_cs

// SDO abort codes (CiA 301 7.2.4.3.17) used here.
namespace sdo_abort {
inline constexpr std::uint32_t kToggleBit = 0x05030000;
inline constexpr std::uint32_t kTimeout = 0x05040000;
inline constexpr std::uint32_t kCommandSpecifier = 0x05040001;
inline constexpr std::uint32_t kUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kWriteOnly = 0x06010001;
inline constexpr std::uint32_t kReadOnly = 0x06010002;
inline constexpr std::uint32_t kNoObject = 0x06020000;
inline constexpr std::uint32_t kLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kLengthTooHigh = 0x06070012;
inline constexpr std::uint32_t kLengthTooLow = 0x06070013;
inline constexpr std::uint32_t kNoSubIndex = 0x06090011;
inline constexpr std::uint32_t kInvalidValue = 0x06090030;
inline constexpr std::uint32_t kValueTooHigh = 0x06090031;
inline constexpr std::uint32_t kValueTooLow = 0x06090032;
inline constexpr std::uint32_t kGeneral = 0x08000000;
inline constexpr std::uint32_t kDeviceState = 0x08000022;
}  // namespace sdo_abort
[[nodiscard]] std::string_view sdo_abort_text(std::uint32_t code) noexcept;

struct SdoMessage {
  enum class Kind : std::uint8_t {
    kDownloadRequest,   // client -> server, expedited write
    kUploadRequest,     // client -> server, read
    kDownloadResponse,  // server -> client, write confirmed
    kUploadResponse,    // server -> client, expedited read data
    kAbort,             // either direction
    kUnsupported,       // a valid SDO frame of a service this implementation does not do
  };
  Kind kind = Kind::kUnsupported;
  std::uint8_t command = 0;  // byte 0 as received
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  std::uint32_t value = 0;  // data (LE) of downloads/uploads, abort code of aborts
  std::uint8_t size = 0;    // 1..4 data bytes, 0 when the frame does not indicate it
};

// Direction matters: the same byte 0 means different services client->server and back.
enum class SdoDirection : std::uint8_t { kToServer, kToClient };
[[nodiscard]] lib::Result<SdoMessage> decode_sdo(const CanFrame& frame, SdoDirection direction) noexcept;

// Precondition: size in 1..4 (anything else is clamped into it).
[[nodiscard]] CanFrame encode_sdo_download(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub,
                                           std::uint32_t value, std::uint8_t size) noexcept;
[[nodiscard]] CanFrame encode_sdo_upload_request(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub) noexcept;
[[nodiscard]] CanFrame encode_sdo_download_response(std::uint8_t node_id, std::uint16_t index,
                                                    std::uint8_t sub) noexcept;
[[nodiscard]] CanFrame encode_sdo_upload_response(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub,
                                                  std::uint32_t value, std::uint8_t size) noexcept;
// cob_id picks the direction: sdo_tx_cob_id (server aborts) or sdo_rx_cob_id (client aborts).
[[nodiscard]] CanFrame encode_sdo_abort(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                                        std::uint32_t abort_code) noexcept;

// ---- EMCY (CiA 301 7.2.7.3): 8 bytes, error code (LE), error register (0x1001), 5 bytes
// manufacturer-specific. Error code 0x0000 = "error reset or no error".
struct Emcy {
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> vendor{};
};
namespace emcy_code {
inline constexpr std::uint16_t kNoError = 0x0000;
inline constexpr std::uint16_t kGeneric = 0x1000;
inline constexpr std::uint16_t kOverCurrent = 0x2310;        // continuous over current
inline constexpr std::uint16_t kMotorBlocked = 0x7121;       // CiA 402: motor blocked
inline constexpr std::uint16_t kCanOverrun = 0x8110;         // CAN overrun (objects lost)
inline constexpr std::uint16_t kCanPassive = 0x8120;         // CAN in error passive mode
inline constexpr std::uint16_t kHeartbeat = 0x8130;          // life guard or heartbeat error
inline constexpr std::uint16_t kBusOffRecovered = 0x8140;    // recovered from bus off
inline constexpr std::uint16_t kPdoLength = 0x8210;          // PDO not processed: length error
inline constexpr std::uint16_t kPdoLengthExceeded = 0x8220;  // PDO length exceeded
}  // namespace emcy_code
// Error register bits (0x1001).
namespace error_register {
inline constexpr std::uint8_t kGeneric = 0x01;
inline constexpr std::uint8_t kCurrent = 0x02;
inline constexpr std::uint8_t kVoltage = 0x04;
inline constexpr std::uint8_t kTemperature = 0x08;
inline constexpr std::uint8_t kCommunication = 0x10;
inline constexpr std::uint8_t kProfile = 0x20;
inline constexpr std::uint8_t kManufacturer = 0x80;
}  // namespace error_register

[[nodiscard]] CanFrame encode_emcy(std::uint8_t node_id, const Emcy& emcy) noexcept;
[[nodiscard]] lib::Result<Emcy> decode_emcy(const CanFrame& frame) noexcept;

// Little-endian helpers for PDO payloads.
[[nodiscard]] constexpr std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
[[nodiscard]] constexpr std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
constexpr void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace cgrasp::firmware_bridge::canopen
