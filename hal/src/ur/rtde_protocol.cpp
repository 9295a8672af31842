#include "cgrasp/hal/ur/rtde_protocol.hpp"

#include <bit>
#include <cstring>

namespace cgrasp::hal::ur {
namespace {

using lib::ErrorCode;
using lib::Result;
using lib::Status;

struct TypeName {
  DataType type;
  std::string_view name;
  std::size_t bytes;
};

constexpr std::array<TypeName, 12> kTypes{{
    {DataType::kBool, "BOOL", 1},
    {DataType::kUint8, "UINT8", 1},
    {DataType::kUint32, "UINT32", 4},
    {DataType::kUint64, "UINT64", 8},
    {DataType::kInt32, "INT32", 4},
    {DataType::kDouble, "DOUBLE", 8},
    {DataType::kVector3d, "VECTOR3D", 24},
    {DataType::kVector6d, "VECTOR6D", 48},
    {DataType::kVector6Int32, "VECTOR6INT32", 24},
    {DataType::kVector6Uint32, "VECTOR6UINT32", 24},
    {DataType::kNotFound, "NOT_FOUND", 0},
    {DataType::kInUse, "IN_USE", 0},
}};

void store_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
void store_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}
void store_u64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (56 - 8 * i));
}
void store_f64(std::uint8_t* p, double v) noexcept { store_u64(p, std::bit_cast<std::uint64_t>(v)); }

std::uint16_t load_u16(const std::uint8_t* p) noexcept { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }
std::uint32_t load_u32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t load_u64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return v;
}
double load_f64(const std::uint8_t* p) noexcept { return std::bit_cast<double>(load_u64(p)); }

// Writes the header for a payload of payload_bytes; the payload follows at out[3].
Result<std::size_t> begin_package(std::span<std::uint8_t> out, PackageType type, std::size_t payload_bytes) noexcept {
  const std::size_t total = kRtdeHeaderBytes + payload_bytes;
  if (total > kRtdeMaxPackageBytes) {
    return lib::make_error(ErrorCode::kCapacityExceeded, "rtde: package of %zu bytes exceeds 65535", total);
  }
  if (total > out.size()) {
    return lib::make_error(ErrorCode::kCapacityExceeded, "rtde: package of %zu bytes, buffer holds %zu", total,
                           out.size());
  }
  store_u16(out.data(), static_cast<std::uint16_t>(total));
  out[2] = static_cast<std::uint8_t>(type);
  return total;
}

Result<std::size_t> encode_empty(std::span<std::uint8_t> out, PackageType type) noexcept {
  return begin_package(out, type, 0);
}

Result<std::size_t> encode_text(std::span<std::uint8_t> out, PackageType type, std::string_view text) noexcept {
  CGRASP_ASSIGN_OR_RETURN(const std::size_t total, begin_package(out, type, text.size()));
  if (!text.empty()) std::memcpy(out.data() + kRtdeHeaderBytes, text.data(), text.size());
  return total;
}

std::string_view as_chars(std::span<const std::uint8_t> p) noexcept {
  return {reinterpret_cast<const char*>(p.data()), p.size()};
}

}  // namespace

std::string_view to_string(DataType t) noexcept {
  for (const auto& e : kTypes) {
    if (e.type == t) return e.name;
  }
  return "NOT_FOUND";
}

DataType data_type_from_string(std::string_view name) noexcept {
  for (const auto& e : kTypes) {
    if (e.name == name) return e.type;
  }
  return DataType::kNotFound;
}

std::size_t wire_size(DataType t) noexcept {
  for (const auto& e : kTypes) {
    if (e.type == t) return e.bytes;
  }
  return 0;
}

std::size_t RecipeSetup::first_invalid() const noexcept {
  for (std::size_t i = 0; i < field_count; ++i) {
    if (wire_size(types[i]) == 0) return i;
  }
  return field_count;
}

std::size_t RecipeSetup::payload_bytes() const noexcept {
  std::size_t n = 0;
  for (std::size_t i = 0; i < field_count; ++i) n += wire_size(types[i]);
  return n;
}

Result<Package> frame_package(std::span<const std::uint8_t> stream) noexcept {
  if (stream.size() < kRtdeHeaderBytes) return Status(ErrorCode::kUnavailable, "rtde: partial header");
  const std::uint16_t size = load_u16(stream.data());
  if (size < kRtdeHeaderBytes) {
    return lib::make_error(ErrorCode::kParseError, "rtde: package size %u below the 3 header bytes", size);
  }
  if (stream.size() < size) return Status(ErrorCode::kUnavailable, "rtde: partial package");
  Package p;
  p.type = static_cast<PackageType>(stream[2]);
  p.payload = stream.subspan(kRtdeHeaderBytes, size - kRtdeHeaderBytes);
  p.total_bytes = size;
  return p;
}

Result<std::size_t> encode_request_protocol_version(std::span<std::uint8_t> out, std::uint16_t version) noexcept {
  CGRASP_ASSIGN_OR_RETURN(const std::size_t total, begin_package(out, PackageType::kRequestProtocolVersion, 2));
  store_u16(out.data() + 3, version);
  return total;
}

Result<std::size_t> encode_get_urcontrol_version(std::span<std::uint8_t> out) noexcept {
  return encode_empty(out, PackageType::kGetUrControlVersion);
}

Result<std::size_t> encode_setup_outputs(std::span<std::uint8_t> out, double frequency_hz,
                                         std::string_view names_csv) noexcept {
  CGRASP_ASSIGN_OR_RETURN(const std::size_t total,
                          begin_package(out, PackageType::kSetupOutputs, 8 + names_csv.size()));
  store_f64(out.data() + 3, frequency_hz);
  if (!names_csv.empty()) std::memcpy(out.data() + 11, names_csv.data(), names_csv.size());
  return total;
}

Result<std::size_t> encode_setup_inputs(std::span<std::uint8_t> out, std::string_view names_csv) noexcept {
  return encode_text(out, PackageType::kSetupInputs, names_csv);
}

Result<std::size_t> encode_start(std::span<std::uint8_t> out) noexcept {
  return encode_empty(out, PackageType::kStart);
}

Result<std::size_t> encode_pause(std::span<std::uint8_t> out) noexcept {
  return encode_empty(out, PackageType::kPause);
}

Result<std::size_t> encode_text_message(std::span<std::uint8_t> out, std::string_view message, std::string_view source,
                                        MessageLevel level) noexcept {
  if (message.size() > 255 || source.size() > 255) {
    return Status(ErrorCode::kInvalidArgument, "rtde: text message and source must be <= 255 bytes");
  }
  CGRASP_ASSIGN_OR_RETURN(const std::size_t total,
                          begin_package(out, PackageType::kTextMessage, 3 + message.size() + source.size()));
  std::uint8_t* p = out.data() + 3;
  *p++ = static_cast<std::uint8_t>(message.size());
  if (!message.empty()) std::memcpy(p, message.data(), message.size());
  p += message.size();
  *p++ = static_cast<std::uint8_t>(source.size());
  if (!source.empty()) std::memcpy(p, source.data(), source.size());
  p += source.size();
  *p = static_cast<std::uint8_t>(level);
  return total;
}

Result<std::size_t> encode_text_message_v1(std::span<std::uint8_t> out, std::string_view message,
                                           MessageLevel level) noexcept {
  CGRASP_ASSIGN_OR_RETURN(const std::size_t total, begin_package(out, PackageType::kTextMessage, 1 + message.size()));
  out[3] = static_cast<std::uint8_t>(level);
  if (!message.empty()) std::memcpy(out.data() + 4, message.data(), message.size());
  return total;
}

Result<std::size_t> encode_setup_outputs_reply_v1(std::span<std::uint8_t> out, std::string_view types_csv) noexcept {
  return encode_text(out, PackageType::kSetupOutputs, types_csv);
}

Result<std::size_t> encode_protocol_version_reply(std::span<std::uint8_t> out, bool accepted) noexcept {
  return encode_accepted_reply(out, PackageType::kRequestProtocolVersion, accepted);
}

Result<std::size_t> encode_urcontrol_version_reply(std::span<std::uint8_t> out, const ControllerVersion& v) noexcept {
  CGRASP_ASSIGN_OR_RETURN(const std::size_t total, begin_package(out, PackageType::kGetUrControlVersion, 16));
  store_u32(out.data() + 3, v.major);
  store_u32(out.data() + 7, v.minor);
  store_u32(out.data() + 11, v.bugfix);
  store_u32(out.data() + 15, v.build);
  return total;
}

Result<std::size_t> encode_setup_reply(std::span<std::uint8_t> out, PackageType type, std::uint8_t recipe_id,
                                       std::string_view types_csv) noexcept {
  if (type != PackageType::kSetupOutputs && type != PackageType::kSetupInputs) {
    return Status(ErrorCode::kInvalidArgument, "rtde: setup reply type must be 'O' or 'I'");
  }
  CGRASP_ASSIGN_OR_RETURN(const std::size_t total, begin_package(out, type, 1 + types_csv.size()));
  out[3] = recipe_id;
  if (!types_csv.empty()) std::memcpy(out.data() + 4, types_csv.data(), types_csv.size());
  return total;
}

Result<std::size_t> encode_accepted_reply(std::span<std::uint8_t> out, PackageType type, bool accepted) noexcept {
  CGRASP_ASSIGN_OR_RETURN(const std::size_t total, begin_package(out, type, 1));
  out[3] = accepted ? 1 : 0;
  return total;
}

Result<std::uint16_t> parse_request_protocol_version(std::span<const std::uint8_t> p) noexcept {
  if (p.size() != 2) return lib::make_error(ErrorCode::kParseError, "rtde: 'V' request of %zu bytes, want 2", p.size());
  return load_u16(p.data());
}

Result<bool> parse_accepted(std::span<const std::uint8_t> p) noexcept {
  if (p.size() != 1) return lib::make_error(ErrorCode::kParseError, "rtde: reply of %zu bytes, want 1", p.size());
  return p[0] != 0;
}

Result<ControllerVersion> parse_urcontrol_version(std::span<const std::uint8_t> p) noexcept {
  if (p.size() != 16) return lib::make_error(ErrorCode::kParseError, "rtde: 'v' reply of %zu bytes, want 16", p.size());
  return ControllerVersion{load_u32(p.data()), load_u32(p.data() + 4), load_u32(p.data() + 8), load_u32(p.data() + 12)};
}

Result<TextMessage> parse_text_message(std::span<const std::uint8_t> p) noexcept {
  const Status short_message(ErrorCode::kParseError, "rtde: 'M' package shorter than its lengths say");
  std::size_t at = 0;
  if (at >= p.size()) return short_message;
  const std::size_t message_bytes = p[at++];
  if (at + message_bytes >= p.size()) return short_message;
  TextMessage m;
  m.message = as_chars(p.subspan(at, message_bytes));
  at += message_bytes;
  const std::size_t source_bytes = p[at++];
  if (at + source_bytes >= p.size()) return short_message;
  m.source = as_chars(p.subspan(at, source_bytes));
  at += source_bytes;
  const std::uint8_t level = p[at++];
  if (at != p.size()) return Status(ErrorCode::kParseError, "rtde: 'M' package has trailing bytes");
  if (level > static_cast<std::uint8_t>(MessageLevel::kInfo)) {
    return lib::make_error(ErrorCode::kParseError, "rtde: 'M' level %u unknown", level);
  }
  m.level = static_cast<MessageLevel>(level);
  return m;
}

Result<TextMessage> parse_text_message_v1(std::span<const std::uint8_t> p) noexcept {
  if (p.empty()) return Status(ErrorCode::kParseError, "rtde: empty v1 'M' package");
  if (p[0] > static_cast<std::uint8_t>(MessageLevel::kInfo)) {
    return lib::make_error(ErrorCode::kParseError, "rtde: v1 'M' level %u unknown", p[0]);
  }
  TextMessage m;
  m.level = static_cast<MessageLevel>(p[0]);
  m.message = as_chars(p.subspan(1));
  return m;
}

Result<RecipeSetup> parse_setup_reply(std::span<const std::uint8_t> p) noexcept {
  if (p.empty()) return Status(ErrorCode::kParseError, "rtde: empty setup reply");
  RecipeSetup r;
  r.recipe_id = p[0];
  const std::string_view csv = as_chars(p.subspan(1));
  Status status;
  for_each_csv_item(csv, [&](std::string_view item) {
    if (!status.ok()) return;
    if (r.field_count == kRtdeMaxRecipeFields) {
      status =
          lib::make_error(ErrorCode::kCapacityExceeded, "rtde: recipe has more than %zu fields", kRtdeMaxRecipeFields);
      return;
    }
    const DataType t = data_type_from_string(item);
    if (t == DataType::kNotFound && item != "NOT_FOUND") {
      status = lib::make_error(ErrorCode::kParseError, "rtde: unknown type name '%.*s' in setup reply",
                               static_cast<int>(item.size() > 40 ? 40 : item.size()), item.data());
      return;
    }
    r.types[r.field_count++] = t;
  });
  if (!status.ok()) return status;
  return r;
}

Result<SetupOutputsRequest> parse_setup_outputs_request(std::span<const std::uint8_t> p) noexcept {
  if (p.size() < 8) return Status(ErrorCode::kParseError, "rtde: 'O' request shorter than its frequency");
  return SetupOutputsRequest{load_f64(p.data()), as_chars(p.subspan(8))};
}

Result<std::uint8_t> data_package_recipe_id(std::span<const std::uint8_t> p) noexcept {
  if (p.empty()) return Status(ErrorCode::kParseError, "rtde: empty data package");
  return p[0];
}

// ---- DataPackageWriter

DataPackageWriter::DataPackageWriter(std::span<std::uint8_t> out, const RecipeSetup& recipe) noexcept
    : out_(out), recipe_(&recipe), offset_(kRtdeHeaderBytes + 1) {
  const std::size_t total = kRtdeHeaderBytes + 1 + recipe.payload_bytes();
  if (recipe.first_invalid() != recipe.field_count) {
    status_ = Status(ErrorCode::kInvalidArgument, "rtde: recipe holds NOT_FOUND or IN_USE fields");
  } else if (total > out.size() || total > kRtdeMaxPackageBytes) {
    status_ =
        lib::make_error(ErrorCode::kCapacityExceeded, "rtde: data package of %zu bytes, buffer %zu", total, out.size());
  } else {
    out_[3] = recipe.recipe_id;
  }
}

bool DataPackageWriter::begin_field(DataType t) noexcept {
  if (!status_.ok()) return false;
  if (field_ >= recipe_->field_count) {
    status_ = Status(ErrorCode::kInvalidArgument, "rtde: more fields written than the recipe has");
    return false;
  }
  if (recipe_->types[field_] != t) {
    status_ = lib::make_error(ErrorCode::kInvalidArgument, "rtde: field %zu is %.*s, written as %.*s", field_,
                              static_cast<int>(to_string(recipe_->types[field_]).size()),
                              to_string(recipe_->types[field_]).data(), static_cast<int>(to_string(t).size()),
                              to_string(t).data());
    return false;
  }
  ++field_;
  return true;
}

void DataPackageWriter::put_bool(bool v) noexcept {
  if (begin_field(DataType::kBool)) out_[offset_++] = v ? 1 : 0;
}
void DataPackageWriter::put_uint8(std::uint8_t v) noexcept {
  if (begin_field(DataType::kUint8)) out_[offset_++] = v;
}
void DataPackageWriter::put_uint32(std::uint32_t v) noexcept {
  if (!begin_field(DataType::kUint32)) return;
  store_u32(out_.data() + offset_, v);
  offset_ += 4;
}
void DataPackageWriter::put_uint64(std::uint64_t v) noexcept {
  if (!begin_field(DataType::kUint64)) return;
  store_u64(out_.data() + offset_, v);
  offset_ += 8;
}
void DataPackageWriter::put_int32(std::int32_t v) noexcept {
  if (!begin_field(DataType::kInt32)) return;
  store_u32(out_.data() + offset_, static_cast<std::uint32_t>(v));
  offset_ += 4;
}
void DataPackageWriter::put_double(double v) noexcept {
  if (!begin_field(DataType::kDouble)) return;
  store_f64(out_.data() + offset_, v);
  offset_ += 8;
}
void DataPackageWriter::put_vector3d(const lib::Vector3& v) noexcept {
  if (!begin_field(DataType::kVector3d)) return;
  for (int i = 0; i < 3; ++i, offset_ += 8) store_f64(out_.data() + offset_, v[i]);
}
void DataPackageWriter::put_vector6d(const lib::Vector6& v) noexcept {
  if (!begin_field(DataType::kVector6d)) return;
  for (int i = 0; i < 6; ++i, offset_ += 8) store_f64(out_.data() + offset_, v[i]);
}
void DataPackageWriter::put_vector6_int32(const std::array<std::int32_t, 6>& v) noexcept {
  if (!begin_field(DataType::kVector6Int32)) return;
  for (int i = 0; i < 6; ++i, offset_ += 4) store_u32(out_.data() + offset_, static_cast<std::uint32_t>(v[i]));
}
void DataPackageWriter::put_vector6_uint32(const std::array<std::uint32_t, 6>& v) noexcept {
  if (!begin_field(DataType::kVector6Uint32)) return;
  for (int i = 0; i < 6; ++i, offset_ += 4) store_u32(out_.data() + offset_, v[i]);
}

Result<std::size_t> DataPackageWriter::finish() noexcept {
  if (!status_.ok()) return status_;
  if (field_ != recipe_->field_count) {
    return lib::make_error(ErrorCode::kInvalidArgument, "rtde: %zu of %zu recipe fields written", field_,
                           recipe_->field_count);
  }
  store_u16(out_.data(), static_cast<std::uint16_t>(offset_));
  out_[2] = static_cast<std::uint8_t>(PackageType::kDataPackage);
  return offset_;
}

// ---- DataPackageReader

DataPackageReader::DataPackageReader(std::span<const std::uint8_t> payload, const RecipeSetup& recipe) noexcept
    : payload_(payload), recipe_(&recipe) {
  if (payload.empty()) {
    status_ = Status(ErrorCode::kParseError, "rtde: empty data package");
    return;
  }
  if (payload[0] != recipe.recipe_id) {
    status_ = lib::make_error(ErrorCode::kParseError, "rtde: data package for recipe %u, expected %u", payload[0],
                              recipe.recipe_id);
    return;
  }
  std::size_t at = 1;
  for (std::size_t i = 0; i < recipe.field_count; ++i) {
    offsets_[i] = static_cast<std::uint16_t>(at);
    at += wire_size(recipe.types[i]);
  }
  if (at != payload.size()) {
    status_ = lib::make_error(ErrorCode::kParseError, "rtde: data package of %zu bytes, recipe %u needs %zu",
                              payload.size(), recipe.recipe_id, at);
  }
}

const std::uint8_t* DataPackageReader::field(std::size_t i, DataType t) noexcept {
  if (!status_.ok()) return nullptr;
  if (i >= recipe_->field_count || recipe_->types[i] != t) {
    status_ = lib::make_error(ErrorCode::kInvalidArgument, "rtde: field %zu read with the wrong type", i);
    return nullptr;
  }
  return payload_.data() + offsets_[i];
}

bool DataPackageReader::get_bool(std::size_t i) noexcept {
  const std::uint8_t* p = field(i, DataType::kBool);
  return p != nullptr && *p != 0;
}
std::uint8_t DataPackageReader::get_uint8(std::size_t i) noexcept {
  const std::uint8_t* p = field(i, DataType::kUint8);
  return p != nullptr ? *p : 0;
}
std::uint32_t DataPackageReader::get_uint32(std::size_t i) noexcept {
  const std::uint8_t* p = field(i, DataType::kUint32);
  return p != nullptr ? load_u32(p) : 0;
}
std::uint64_t DataPackageReader::get_uint64(std::size_t i) noexcept {
  const std::uint8_t* p = field(i, DataType::kUint64);
  return p != nullptr ? load_u64(p) : 0;
}
std::int32_t DataPackageReader::get_int32(std::size_t i) noexcept {
  const std::uint8_t* p = field(i, DataType::kInt32);
  return p != nullptr ? static_cast<std::int32_t>(load_u32(p)) : 0;
}
double DataPackageReader::get_double(std::size_t i) noexcept {
  const std::uint8_t* p = field(i, DataType::kDouble);
  return p != nullptr ? load_f64(p) : 0.0;
}
lib::Vector3 DataPackageReader::get_vector3d(std::size_t i) noexcept {
  lib::Vector3 v = lib::Vector3::Zero();
  if (const std::uint8_t* p = field(i, DataType::kVector3d)) {
    for (int k = 0; k < 3; ++k) v[k] = load_f64(p + sizeof(double) * k);
  }
  return v;
}
lib::Vector6 DataPackageReader::get_vector6d(std::size_t i) noexcept {
  lib::Vector6 v = lib::Vector6::Zero();
  if (const std::uint8_t* p = field(i, DataType::kVector6d)) {
    for (int k = 0; k < 6; ++k) v[k] = load_f64(p + sizeof(double) * k);
  }
  return v;
}

double DataPackageReader::get_as_double(std::size_t i, std::size_t element) noexcept {
  if (!status_.ok() || i >= recipe_->field_count) return 0.0;
  const DataType t = recipe_->types[i];
  const std::uint8_t* p = payload_.data() + offsets_[i];
  switch (t) {
    case DataType::kBool:
    case DataType::kUint8: return *p;
    case DataType::kUint32: return load_u32(p);
    case DataType::kUint64: return static_cast<double>(load_u64(p));
    case DataType::kInt32: return static_cast<std::int32_t>(load_u32(p));
    case DataType::kDouble: return load_f64(p);
    case DataType::kVector3d: return element < 3 ? load_f64(p + 8 * element) : 0.0;
    case DataType::kVector6d: return element < 6 ? load_f64(p + 8 * element) : 0.0;
    case DataType::kVector6Int32: return element < 6 ? static_cast<std::int32_t>(load_u32(p + 4 * element)) : 0.0;
    case DataType::kVector6Uint32: return element < 6 ? load_u32(p + 4 * element) : 0.0;
    case DataType::kNotFound:
    case DataType::kInUse: return 0.0;
  }
  return 0.0;
}

}  // namespace cgrasp::hal::ur
