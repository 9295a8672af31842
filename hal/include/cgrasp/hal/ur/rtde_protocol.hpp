// RTDE wire format, protocol versions 2 and 1, after Universal Robots' published RTDE guide.
// Version 1 differs in three packages: 'O' carries only the names (no frequency) and its reply
// only the types (no recipe id); output data packages carry no recipe id; text messages are
// uint8 level then the message (no lengths, no source).
//
// Every package is: uint16 size (big-endian, counting the 3 header bytes), uint8 type, payload.
// All multi-byte fields are big-endian. This file holds the pure encoders and parsers both
// ends use (the backend in ur/, the simulated controller in sim/); sockets live elsewhere.
//
// Real-time safety: every function here writes into or reads from caller-owned spans, makes
// no heap allocation and never throws. Parsers return string_views into the input buffer.
// Malformed input (short payload, bad size, unknown type name) is a kParseError, never a crash
// (fuzzed by tests/fuzz/ur/fuzz_rtde_parser).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::hal::ur {

inline constexpr std::uint16_t kRtdeProtocolVersion = 2;
inline constexpr std::uint16_t kRtdeProtocolVersion1 = 1;
inline constexpr std::uint16_t kRtdeDefaultPort = 30004;
inline constexpr std::size_t kRtdeHeaderBytes = 3;
inline constexpr std::size_t kRtdeMaxPackageBytes = 65535;  // the size field is a uint16
// The guide limits a setup's comma-separated names to 2048 bytes. The shortest field name
// ("payload") has 7 characters, so no recipe of real names holds more than 2049 / 8 = 256 fields.
inline constexpr std::size_t kRtdeMaxSetupNameBytes = 2048;
inline constexpr std::size_t kRtdeMaxRecipeFields = 256;

enum class PackageType : std::uint8_t {
  kRequestProtocolVersion = 'V',  // 86
  kGetUrControlVersion = 'v',     // 118
  kTextMessage = 'M',             // 77
  kDataPackage = 'U',             // 85
  kSetupOutputs = 'O',            // 79
  kSetupInputs = 'I',             // 73
  kStart = 'S',                   // 83
  kPause = 'P',                   // 80
};

// Field types as named on the wire. kNotFound / kInUse are the controller's answers for an
// unknown variable name and an input register another client already owns.
enum class DataType : std::uint8_t {
  kBool,
  kUint8,
  kUint32,
  kUint64,
  kInt32,
  kDouble,
  kVector3d,
  kVector6d,
  kVector6Int32,
  kVector6Uint32,
  kNotFound,
  kInUse,
};

[[nodiscard]] std::string_view to_string(DataType t) noexcept;
// kNotFound for a name that is none of the wire type names.
[[nodiscard]] DataType data_type_from_string(std::string_view name) noexcept;
// Bytes of one field of that type on the wire; 0 for kNotFound / kInUse.
[[nodiscard]] std::size_t wire_size(DataType t) noexcept;

// Text message levels (v2 'M').
enum class MessageLevel : std::uint8_t { kException = 0, kError = 1, kWarning = 2, kInfo = 3 };

struct ControllerVersion {
  std::uint32_t major = 0;
  std::uint32_t minor = 0;
  std::uint32_t bugfix = 0;
  std::uint32_t build = 0;
};

struct TextMessage {
  std::string_view message;
  std::string_view source;
  MessageLevel level = MessageLevel::kInfo;
};

// The answer to a setup-outputs or setup-inputs request: recipe id and the field types.
struct RecipeSetup {
  std::uint8_t recipe_id = 0;
  std::array<DataType, kRtdeMaxRecipeFields> types{};
  std::size_t field_count = 0;
  // Index of the first kNotFound / kInUse field, or field_count when all are real types.
  [[nodiscard]] std::size_t first_invalid() const noexcept;
  // Bytes of one data package payload after the recipe id byte.
  [[nodiscard]] std::size_t payload_bytes() const noexcept;
};

// One framed package found in a byte stream.
struct Package {
  PackageType type{};
  std::span<const std::uint8_t> payload;  // after the 3-byte header
  std::size_t total_bytes = 0;            // header + payload: how far to advance the stream
};

// Finds the package at the start of `stream`: the Package, or kUnavailable ("need more bytes")
// when the stream holds less than a whole package, or kParseError when the size field is below
// 3 (the stream is out of sync and the connection must be dropped). The type byte is not
// checked: callers skip types they do not handle, as the protocol allows.
[[nodiscard]] lib::Result<Package> frame_package(std::span<const std::uint8_t> stream) noexcept;

// ---- Encoders. Each writes one whole package into out and returns its size in bytes, or
// kCapacityExceeded when out is too small or the package would pass 65535 bytes.

// Client -> controller.
[[nodiscard]] lib::Result<std::size_t> encode_request_protocol_version(std::span<std::uint8_t> out,
                                                                       std::uint16_t version) noexcept;
[[nodiscard]] lib::Result<std::size_t> encode_get_urcontrol_version(std::span<std::uint8_t> out) noexcept;
// names_csv: comma-separated variable names, e.g. "timestamp,actual_q".
[[nodiscard]] lib::Result<std::size_t> encode_setup_outputs(std::span<std::uint8_t> out, double frequency_hz,
                                                            std::string_view names_csv) noexcept;
[[nodiscard]] lib::Result<std::size_t> encode_setup_inputs(std::span<std::uint8_t> out,
                                                           std::string_view names_csv) noexcept;
[[nodiscard]] lib::Result<std::size_t> encode_start(std::span<std::uint8_t> out) noexcept;
[[nodiscard]] lib::Result<std::size_t> encode_pause(std::span<std::uint8_t> out) noexcept;
// Both directions. Message and source must each be at most 255 bytes (uint8 lengths).
[[nodiscard]] lib::Result<std::size_t> encode_text_message(std::span<std::uint8_t> out, std::string_view message,
                                                           std::string_view source, MessageLevel level) noexcept;

// Version 1 text message: uint8 level, then the message (at most 65531 bytes).
[[nodiscard]] lib::Result<std::size_t> encode_text_message_v1(std::span<std::uint8_t> out, std::string_view message,
                                                              MessageLevel level) noexcept;

// Controller -> client replies.
[[nodiscard]] lib::Result<std::size_t> encode_protocol_version_reply(std::span<std::uint8_t> out,
                                                                     bool accepted) noexcept;
[[nodiscard]] lib::Result<std::size_t> encode_urcontrol_version_reply(std::span<std::uint8_t> out,
                                                                      const ControllerVersion& v) noexcept;
// type is kSetupOutputs or kSetupInputs; types_csv e.g. "DOUBLE,VECTOR6D,NOT_FOUND".
[[nodiscard]] lib::Result<std::size_t> encode_setup_reply(std::span<std::uint8_t> out, PackageType type,
                                                          std::uint8_t recipe_id, std::string_view types_csv) noexcept;
// Version 1 reply to 'O': the types only.
[[nodiscard]] lib::Result<std::size_t> encode_setup_outputs_reply_v1(std::span<std::uint8_t> out,
                                                                     std::string_view types_csv) noexcept;
// type is kStart or kPause.
[[nodiscard]] lib::Result<std::size_t> encode_accepted_reply(std::span<std::uint8_t> out, PackageType type,
                                                             bool accepted) noexcept;

// ---- Parsers of payloads (the Package::payload of the matching type).

[[nodiscard]] lib::Result<std::uint16_t> parse_request_protocol_version(std::span<const std::uint8_t> p) noexcept;
// The uint8 "accepted" of a 'V', 'S' or 'P' reply.
[[nodiscard]] lib::Result<bool> parse_accepted(std::span<const std::uint8_t> p) noexcept;
[[nodiscard]] lib::Result<ControllerVersion> parse_urcontrol_version(std::span<const std::uint8_t> p) noexcept;
// v2 layout: uint8 length, message, uint8 length, source, uint8 level.
[[nodiscard]] lib::Result<TextMessage> parse_text_message(std::span<const std::uint8_t> p) noexcept;
// Version 1 layout: uint8 level, message (source empty).
[[nodiscard]] lib::Result<TextMessage> parse_text_message_v1(std::span<const std::uint8_t> p) noexcept;
// Reply to 'O' or 'I': recipe id then comma-separated type names.
[[nodiscard]] lib::Result<RecipeSetup> parse_setup_reply(std::span<const std::uint8_t> p) noexcept;

struct SetupOutputsRequest {
  double frequency_hz = 0.0;
  std::string_view names_csv;
};
[[nodiscard]] lib::Result<SetupOutputsRequest> parse_setup_outputs_request(std::span<const std::uint8_t> p) noexcept;

// ---- Data packages ('U'): uint8 recipe id, then the recipe's fields back to back.

// Writes fields of a recipe into a payload buffer, then frames it. Typical use, per cycle:
//   DataPackageWriter w(buffer, setup); w.put_vector6d(q); w.put_int32(seq); w.finish();
// Every put checks the next field's type against the recipe; a mismatch or overflow makes
// finish() return the error (kInvalidArgument / kCapacityExceeded), so nothing half-written
// is sent.
class DataPackageWriter {
 public:
  DataPackageWriter(std::span<std::uint8_t> out, const RecipeSetup& recipe) noexcept;
  void put_bool(bool v) noexcept;
  void put_uint8(std::uint8_t v) noexcept;
  void put_uint32(std::uint32_t v) noexcept;
  void put_uint64(std::uint64_t v) noexcept;
  void put_int32(std::int32_t v) noexcept;
  void put_double(double v) noexcept;
  void put_vector3d(const lib::Vector3& v) noexcept;
  void put_vector6d(const lib::Vector6& v) noexcept;
  void put_vector6_int32(const std::array<std::int32_t, 6>& v) noexcept;
  void put_vector6_uint32(const std::array<std::uint32_t, 6>& v) noexcept;
  // The package size, or the first error; kInvalidArgument if fields are missing.
  [[nodiscard]] lib::Result<std::size_t> finish() noexcept;

 private:
  bool begin_field(DataType t) noexcept;
  std::span<std::uint8_t> out_;
  const RecipeSetup* recipe_;
  std::size_t offset_ = 0;
  std::size_t field_ = 0;
  lib::Status status_;
};

// Reads the fields of a data package payload against a recipe. Construction checks the
// recipe id and that the payload length is exactly the recipe's; status() tells.
class DataPackageReader {
 public:
  DataPackageReader(std::span<const std::uint8_t> payload, const RecipeSetup& recipe) noexcept;
  [[nodiscard]] const lib::Status& status() const noexcept { return status_; }
  // Field i of the recipe; precondition: status().ok(), i < field_count and the type matches
  // (a mismatch returns 0 / zero vector and sets status to kInvalidArgument).
  [[nodiscard]] bool get_bool(std::size_t i) noexcept;
  [[nodiscard]] std::uint8_t get_uint8(std::size_t i) noexcept;
  [[nodiscard]] std::uint32_t get_uint32(std::size_t i) noexcept;
  [[nodiscard]] std::uint64_t get_uint64(std::size_t i) noexcept;
  [[nodiscard]] std::int32_t get_int32(std::size_t i) noexcept;
  [[nodiscard]] double get_double(std::size_t i) noexcept;
  [[nodiscard]] lib::Vector3 get_vector3d(std::size_t i) noexcept;
  [[nodiscard]] lib::Vector6 get_vector6d(std::size_t i) noexcept;
  // Any numeric field as double (vector fields: element 0); for generic printing.
  [[nodiscard]] double get_as_double(std::size_t i, std::size_t element = 0) noexcept;

 private:
  const std::uint8_t* field(std::size_t i, DataType t) noexcept;
  std::span<const std::uint8_t> payload_;
  const RecipeSetup* recipe_;
  std::array<std::uint16_t, kRtdeMaxRecipeFields> offsets_{};
  lib::Status status_;
};

// The recipe id of a data package payload, or kParseError when empty.
[[nodiscard]] lib::Result<std::uint8_t> data_package_recipe_id(std::span<const std::uint8_t> p) noexcept;

// Splits a comma-separated list: calls f(item) for each item (empty items included).
template <typename F>
void for_each_csv_item(std::string_view csv, F&& f) {
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = csv.find(',', start);
    if (comma == std::string_view::npos) {
      f(csv.substr(start));
      return;
    }
    f(csv.substr(start, comma - start));
    start = comma + 1;
  }
}

}  // namespace cgrasp::hal::ur
