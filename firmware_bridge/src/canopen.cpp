#include "cgrasp/firmware_bridge/canopen.hpp"

namespace cgrasp::firmware_bridge::canopen {

using lib::ErrorCode;
using lib::Status;

std::string_view to_string(NmtState state) noexcept {
  switch (state) {
    case NmtState::kBootUp: return "boot_up";
    case NmtState::kStopped: return "stopped";
    case NmtState::kOperational: return "operational";
    case NmtState::kPreOperational: return "pre_operational";
  }
  return "unknown";
}

CanFrame encode_nmt(NmtCommand command, std::uint8_t node_id) noexcept {
  return hal::can::make_frame(kNmtCobId, 2, {static_cast<std::uint8_t>(command), node_id});
}

lib::Result<NmtMessage> decode_nmt(const CanFrame& frame) noexcept {
  if (frame.can_id != kNmtCobId) return Status(ErrorCode::kParseError, "nmt: not COB-ID 0");
  if (frame.len != 2) return lib::make_error(ErrorCode::kParseError, "nmt: %u bytes, want 2", frame.len);
  const std::uint8_t cs = frame.data[0];
  switch (cs) {
    case 0x01:
    case 0x02:
    case 0x80:
    case 0x81:
    case 0x82: return NmtMessage{static_cast<NmtCommand>(cs), frame.data[1]};
    default: return lib::make_error(ErrorCode::kParseError, "nmt: unknown command 0x%02X", cs);
  }
}

CanFrame encode_heartbeat(std::uint8_t node_id, NmtState state) noexcept {
  return hal::can::make_frame(heartbeat_cob_id(node_id), 1, {static_cast<std::uint8_t>(state)});
}

lib::Result<NmtState> decode_heartbeat(const CanFrame& frame) noexcept {
  if (frame.is_extended() || frame.is_remote() || frame.is_error() || frame.id() < 0x701 || frame.id() > 0x77F) {
    return Status(ErrorCode::kParseError, "heartbeat: not COB-ID 0x701..0x77F");
  }
  if (frame.len != 1) return lib::make_error(ErrorCode::kParseError, "heartbeat: %u bytes, want 1", frame.len);
  switch (frame.data[0]) {
    case 0x00:
    case 0x04:
    case 0x05:
    case 0x7F: return static_cast<NmtState>(frame.data[0]);
    default: return lib::make_error(ErrorCode::kParseError, "heartbeat: unknown state 0x%02X", frame.data[0]);
  }
}

namespace {

// Expedited size from the n and s bits: 4 - n when s is set, 0 (not indicated) otherwise.
std::uint8_t expedited_size(std::uint8_t cs) noexcept {
  if ((cs & 0x01) == 0) return 0;
  return static_cast<std::uint8_t>(4 - ((cs >> 2) & 0x03));
}

std::uint32_t mask_to_size(std::uint32_t value, std::uint8_t size) noexcept {
  return size == 0 || size >= 4 ? value : value & ((1U << (8U * size)) - 1U);
}

std::uint8_t clamp_size(std::uint8_t size) noexcept { return size < 1 ? 1 : (size > 4 ? 4 : size); }

CanFrame sdo_frame(std::uint32_t cob_id, std::uint8_t cs, std::uint16_t index, std::uint8_t sub,
                   std::uint32_t value) noexcept {
  CanFrame f = hal::can::make_frame(cob_id, 8);
  f.data[0] = cs;
  put_u16(&f.data[1], index);
  f.data[3] = sub;
  put_u32(&f.data[4], value);
  return f;
}

}  // namespace

lib::Result<SdoMessage> decode_sdo(const CanFrame& frame, SdoDirection direction) noexcept {
  if (frame.is_error() || frame.is_remote()) return Status(ErrorCode::kParseError, "sdo: not a data frame");
  if (frame.len != 8) return lib::make_error(ErrorCode::kParseError, "sdo: %u bytes, want 8", frame.len);
  SdoMessage m;
  m.command = frame.data[0];
  m.index = get_u16(&frame.data[1]);
  m.sub_index = frame.data[3];
  m.value = get_u32(&frame.data[4]);
  const std::uint8_t specifier = static_cast<std::uint8_t>(m.command >> 5);
  const bool expedited = (m.command & 0x02) != 0;
  if (specifier == 4) {
    m.kind = SdoMessage::Kind::kAbort;
    return m;
  }
  if (direction == SdoDirection::kToServer) {
    if (specifier == 1 && expedited) {
      m.kind = SdoMessage::Kind::kDownloadRequest;
      m.size = expedited_size(m.command);
      m.value = mask_to_size(m.value, m.size);
    } else if (specifier == 2) {
      m.kind = SdoMessage::Kind::kUploadRequest;
      m.value = 0;
    }
    return m;  // segmented and block transfers stay kUnsupported
  }
  if (specifier == 3) {
    m.kind = SdoMessage::Kind::kDownloadResponse;
    m.value = 0;
  } else if (specifier == 2 && expedited) {
    m.kind = SdoMessage::Kind::kUploadResponse;
    m.size = expedited_size(m.command);
    m.value = mask_to_size(m.value, m.size);
  }
  return m;
}

CanFrame encode_sdo_download(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                             std::uint8_t size) noexcept {
  const std::uint8_t n = clamp_size(size);
  const std::uint8_t cs = static_cast<std::uint8_t>(0x23 | ((4 - n) << 2));
  return sdo_frame(sdo_rx_cob_id(node_id), cs, index, sub, mask_to_size(value, n));
}

CanFrame encode_sdo_upload_request(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub) noexcept {
  return sdo_frame(sdo_rx_cob_id(node_id), sdo_cs::kUploadRequest, index, sub, 0);
}

CanFrame encode_sdo_download_response(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub) noexcept {
  return sdo_frame(sdo_tx_cob_id(node_id), sdo_cs::kDownloadResponse, index, sub, 0);
}

CanFrame encode_sdo_upload_response(std::uint8_t node_id, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                    std::uint8_t size) noexcept {
  const std::uint8_t n = clamp_size(size);
  const std::uint8_t cs = static_cast<std::uint8_t>(0x43 | ((4 - n) << 2));
  return sdo_frame(sdo_tx_cob_id(node_id), cs, index, sub, mask_to_size(value, n));
}

CanFrame encode_sdo_abort(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                          std::uint32_t abort_code) noexcept {
  return sdo_frame(cob_id, sdo_cs::kAbort, index, sub, abort_code);
}

std::string_view sdo_abort_text(std::uint32_t code) noexcept {
  switch (code) {
    case sdo_abort::kToggleBit: return "toggle bit not alternated";
    case sdo_abort::kTimeout: return "SDO protocol timed out";
    case sdo_abort::kCommandSpecifier: return "command specifier not valid or unknown";
    case sdo_abort::kUnsupportedAccess: return "unsupported access to an object";
    case sdo_abort::kWriteOnly: return "attempt to read a write only object";
    case sdo_abort::kReadOnly: return "attempt to write a read only object";
    case sdo_abort::kNoObject: return "object does not exist in the object dictionary";
    case sdo_abort::kLengthMismatch: return "data type does not match, length does not match";
    case sdo_abort::kLengthTooHigh: return "data type does not match, length too high";
    case sdo_abort::kLengthTooLow: return "data type does not match, length too low";
    case sdo_abort::kNoSubIndex: return "sub-index does not exist";
    case sdo_abort::kInvalidValue: return "invalid value for parameter";
    case sdo_abort::kValueTooHigh: return "value of parameter written too high";
    case sdo_abort::kValueTooLow: return "value of parameter written too low";
    case sdo_abort::kGeneral: return "general error";
    case sdo_abort::kDeviceState: return "data cannot be transferred because of the present device state";
    default: return "unknown abort code";
  }
}

CanFrame encode_emcy(std::uint8_t node_id, const Emcy& emcy) noexcept {
  CanFrame f = hal::can::make_frame(emcy_cob_id(node_id), 8);
  put_u16(&f.data[0], emcy.error_code);
  f.data[2] = emcy.error_register;
  for (std::size_t i = 0; i < emcy.vendor.size(); ++i) f.data[3 + i] = emcy.vendor[i];
  return f;
}

lib::Result<Emcy> decode_emcy(const CanFrame& frame) noexcept {
  if (frame.is_extended() || frame.is_remote() || frame.is_error() || frame.id() < 0x081 || frame.id() > 0x0FF) {
    return Status(ErrorCode::kParseError, "emcy: not COB-ID 0x081..0x0FF");
  }
  if (frame.len != 8) return lib::make_error(ErrorCode::kParseError, "emcy: %u bytes, want 8", frame.len);
  Emcy e;
  e.error_code = get_u16(&frame.data[0]);
  e.error_register = frame.data[2];
  for (std::size_t i = 0; i < e.vendor.size(); ++i) e.vendor[i] = frame.data[3 + i];
  return e;
}

}  // namespace cgrasp::firmware_bridge::canopen
