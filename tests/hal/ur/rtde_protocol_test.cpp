// Golden bytes: every RTDE package cgrasp writes or reads, checked against bytes written by hand
// from the published layout (uint16 big-endian size including the 3 header bytes, uint8 type,
// big-endian payload).
#include "cgrasp/hal/ur/rtde_protocol.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

namespace cgrasp::hal::ur {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes encoded(const lib::Result<std::size_t>& n, const std::array<std::uint8_t, 512>& buffer) {
  EXPECT_TRUE(n.ok()) << n.status().to_string();
  if (!n.ok()) return {};
  return Bytes(buffer.begin(), buffer.begin() + static_cast<long>(n.value()));
}

Bytes text_bytes(std::string_view s) { return Bytes(s.begin(), s.end()); }

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

TEST(RtdeGolden, RequestProtocolVersion2) {
  std::array<std::uint8_t, 512> b{};
  // size 5, 'V' = 0x56, uint16 version 2.
  EXPECT_EQ(encoded(encode_request_protocol_version(b, 2), b), (Bytes{0x00, 0x05, 0x56, 0x00, 0x02}));
}

TEST(RtdeGolden, EmptyRequests) {
  std::array<std::uint8_t, 512> b{};
  EXPECT_EQ(encoded(encode_get_urcontrol_version(b), b), (Bytes{0x00, 0x03, 0x76}));
  EXPECT_EQ(encoded(encode_start(b), b), (Bytes{0x00, 0x03, 0x53}));
  EXPECT_EQ(encoded(encode_pause(b), b), (Bytes{0x00, 0x03, 0x50}));
}

TEST(RtdeGolden, SetupOutputsCarriesFrequencyThenNames) {
  std::array<std::uint8_t, 512> b{};
  // 3 + 8 + 9 = 20 bytes; 125.0 is 0x405F400000000000 in IEEE 754 binary64.
  const Bytes want =
      concat({{0x00, 0x14, 0x4F, 0x40, 0x5F, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00}, text_bytes("timestamp")});
  EXPECT_EQ(encoded(encode_setup_outputs(b, 125.0, "timestamp"), b), want);
  // 500.0 = 0x407F400000000000.
  const Bytes want500 =
      concat({{0x00, 0x1D, 0x4F, 0x40, 0x7F, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00}, text_bytes("timestamp,actual_q")});
  EXPECT_EQ(encoded(encode_setup_outputs(b, 500.0, "timestamp,actual_q"), b), want500);
}

TEST(RtdeGolden, SetupInputsIsNamesOnly) {
  std::array<std::uint8_t, 512> b{};
  const Bytes want = concat({{0x00, 0x17, 0x49}, text_bytes("input_int_register_0")});
  EXPECT_EQ(encoded(encode_setup_inputs(b, "input_int_register_0"), b), want);
}

TEST(RtdeGolden, TextMessageVersion2Layout) {
  std::array<std::uint8_t, 512> b{};
  // uint8 length, message, uint8 length, source, uint8 level (3 = info).
  EXPECT_EQ(encoded(encode_text_message(b, "hi", "ab", MessageLevel::kInfo), b),
            (Bytes{0x00, 0x0A, 0x4D, 0x02, 'h', 'i', 0x02, 'a', 'b', 0x03}));
  const Bytes in{0x02, 'h', 'i', 0x02, 'a', 'b', 0x01};
  auto m = parse_text_message(in);
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  EXPECT_EQ(m->message, "hi");
  EXPECT_EQ(m->source, "ab");
  EXPECT_EQ(m->level, MessageLevel::kError);
  EXPECT_FALSE(parse_text_message(Bytes{0x05, 'h', 'i'}).ok());          // length beyond the payload
  EXPECT_FALSE(parse_text_message(Bytes{0x00, 0x00, 0x03, 0x00}).ok());  // trailing byte
}

TEST(RtdeGolden, Version1TextMessageAndSetupOutputsReply) {
  std::array<std::uint8_t, 512> b{};
  // v1 'M': uint8 level (1 = error), then the message.
  EXPECT_EQ(encoded(encode_text_message_v1(b, "hi", MessageLevel::kError), b),
            (Bytes{0x00, 0x06, 0x4D, 0x01, 'h', 'i'}));
  const Bytes in{0x02, 'o', 'k'};
  auto m = parse_text_message_v1(in);
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  EXPECT_EQ(m->message, "ok");
  EXPECT_EQ(m->level, MessageLevel::kWarning);
  EXPECT_FALSE(parse_text_message_v1(Bytes{}).ok());
  EXPECT_FALSE(parse_text_message_v1(Bytes{0x04, 'x'}).ok());  // no such level
  // v1 'O' reply: the types, no recipe id.
  EXPECT_EQ(encoded(encode_setup_outputs_reply_v1(b, "DOUBLE"), b), concat({{0x00, 0x09, 0x4F}, text_bytes("DOUBLE")}));
}

TEST(RtdeGolden, ControllerReplies) {
  std::array<std::uint8_t, 512> b{};
  EXPECT_EQ(encoded(encode_protocol_version_reply(b, true), b), (Bytes{0x00, 0x04, 0x56, 0x01}));
  EXPECT_EQ(encoded(encode_accepted_reply(b, PackageType::kStart, false), b), (Bytes{0x00, 0x04, 0x53, 0x00}));
  EXPECT_EQ(encoded(encode_urcontrol_version_reply(b, {5, 11, 2, 1234}), b),
            (Bytes{0x00, 0x13, 0x76, 0, 0, 0, 5, 0, 0, 0, 11, 0, 0, 0, 2, 0, 0, 0x04, 0xD2}));
  EXPECT_EQ(encoded(encode_setup_reply(b, PackageType::kSetupOutputs, 7, "DOUBLE,INT32"), b),
            concat({{0x00, 0x10, 0x4F, 0x07}, text_bytes("DOUBLE,INT32")}));
}

TEST(RtdeGolden, ParseVersionAndAccepted) {
  auto v = parse_urcontrol_version(Bytes{0, 0, 0, 3, 0, 0, 0, 14, 0, 0, 0, 1, 0, 1, 0, 0});
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->major, 3u);
  EXPECT_EQ(v->minor, 14u);
  EXPECT_EQ(v->bugfix, 1u);
  EXPECT_EQ(v->build, 65536u);
  EXPECT_FALSE(parse_urcontrol_version(Bytes{0, 0, 0, 3}).ok());
  EXPECT_TRUE(parse_accepted(Bytes{0x01}).value());
  EXPECT_FALSE(parse_accepted(Bytes{0x00}).value());
  EXPECT_FALSE(parse_accepted(Bytes{}).ok());
  EXPECT_EQ(parse_request_protocol_version(Bytes{0x00, 0x02}).value(), 2);
}

TEST(RtdeGolden, ParseSetupReplyWithNotFoundAndInUse) {
  const Bytes p = concat({{0x03}, text_bytes("VECTOR6D,NOT_FOUND,IN_USE,UINT32")});
  auto r = parse_setup_reply(p);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->recipe_id, 3);
  ASSERT_EQ(r->field_count, 4u);
  EXPECT_EQ(r->types[0], DataType::kVector6d);
  EXPECT_EQ(r->types[1], DataType::kNotFound);
  EXPECT_EQ(r->types[2], DataType::kInUse);
  EXPECT_EQ(r->types[3], DataType::kUint32);
  EXPECT_EQ(r->first_invalid(), 1u);
  EXPECT_EQ(parse_setup_reply(concat({{0x01}, text_bytes("DOUBLE,FLOAT")})).status().code(),
            lib::ErrorCode::kParseError);
}

TEST(RtdeGolden, ParseSetupOutputsRequest) {
  const Bytes p = concat({{0x40, 0x5F, 0x40, 0, 0, 0, 0, 0}, text_bytes("actual_q")});
  auto r = parse_setup_outputs_request(p);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->frequency_hz, 125.0);
  EXPECT_EQ(r->names_csv, "actual_q");
}

TEST(RtdeGolden, DataPackageEveryType) {
  RecipeSetup recipe;
  recipe.recipe_id = 1;
  const std::array<DataType, 8> types{DataType::kDouble,   DataType::kInt32,       DataType::kUint32,
                                      DataType::kBool,     DataType::kUint8,       DataType::kUint64,
                                      DataType::kVector3d, DataType::kVector6Int32};
  for (DataType t : types) recipe.types[recipe.field_count++] = t;
  std::array<std::uint8_t, 512> b{};
  DataPackageWriter w(b, recipe);
  w.put_double(1.0);
  w.put_int32(-2);
  w.put_uint32(0x01020304);
  w.put_bool(true);
  w.put_uint8(0xAB);
  w.put_uint64(0x0102030405060708ULL);
  w.put_vector3d(lib::Vector3(0.5, -0.5, 2.0));
  w.put_vector6_int32({1, -1, 0, 0, 0, 7});
  const Bytes want = concat({
      {0x00, 0x4E, 0x55, 0x01},                          // size 78, 'U', recipe 1
      {0x3F, 0xF0, 0, 0, 0, 0, 0, 0},                    // 1.0
      {0xFF, 0xFF, 0xFF, 0xFE},                          // -2
      {0x01, 0x02, 0x03, 0x04},                          // uint32
      {0x01},                                            // true
      {0xAB},                                            // uint8
      {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08},  // uint64
      {0x3F, 0xE0, 0, 0, 0, 0, 0, 0},                    // 0.5
      {0xBF, 0xE0, 0, 0, 0, 0, 0, 0},                    // -0.5
      {0x40, 0x00, 0, 0, 0, 0, 0, 0},                    // 2.0
      {0, 0, 0, 1, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 7},
  });
  EXPECT_EQ(encoded(w.finish(), b), want);

  // And back: the reader takes the payload after the 3 header bytes.
  DataPackageReader r(std::span<const std::uint8_t>(want).subspan(3), recipe);
  ASSERT_TRUE(r.status().ok()) << r.status().to_string();
  EXPECT_EQ(r.get_double(0), 1.0);
  EXPECT_EQ(r.get_int32(1), -2);
  EXPECT_EQ(r.get_uint32(2), 0x01020304u);
  EXPECT_TRUE(r.get_bool(3));
  EXPECT_EQ(r.get_uint8(4), 0xAB);
  EXPECT_EQ(r.get_uint64(5), 0x0102030405060708ULL);
  EXPECT_EQ(r.get_vector3d(6), lib::Vector3(0.5, -0.5, 2.0));
  EXPECT_EQ(r.get_as_double(7, 1), -1.0);
  EXPECT_EQ(r.get_as_double(7, 5), 7.0);
}

TEST(RtdeGolden, BackendInputPackage) {
  // The package UrRtdeArm sends per cycle: 6 DOUBLE targets, INT32 command, INT32 sequence.
  RecipeSetup recipe;
  recipe.recipe_id = 2;
  for (int i = 0; i < 6; ++i) recipe.types[recipe.field_count++] = DataType::kDouble;
  recipe.types[recipe.field_count++] = DataType::kInt32;
  recipe.types[recipe.field_count++] = DataType::kInt32;
  std::array<std::uint8_t, 512> b{};
  DataPackageWriter w(b, recipe);
  const lib::Vector6 q = (lib::Vector6() << 0.5, 0.0, -2.0, 1.0, 0.0, 0.0).finished();
  for (int i = 0; i < 6; ++i) w.put_double(q[i]);
  w.put_int32(1);
  w.put_int32(7);
  const Bytes want = concat({{0x00, 0x3C, 0x55, 0x02},
                             {0x3F, 0xE0, 0, 0, 0, 0, 0, 0},
                             {0, 0, 0, 0, 0, 0, 0, 0},
                             {0xC0, 0x00, 0, 0, 0, 0, 0, 0},
                             {0x3F, 0xF0, 0, 0, 0, 0, 0, 0},
                             {0, 0, 0, 0, 0, 0, 0, 0},
                             {0, 0, 0, 0, 0, 0, 0, 0},
                             {0, 0, 0, 1},
                             {0, 0, 0, 7}});
  EXPECT_EQ(encoded(w.finish(), b), want);
}

TEST(RtdeGolden, WriterRefusesWrongTypesAndMissingFields) {
  RecipeSetup recipe;
  recipe.recipe_id = 1;
  recipe.types[recipe.field_count++] = DataType::kDouble;
  recipe.types[recipe.field_count++] = DataType::kInt32;
  std::array<std::uint8_t, 512> b{};
  {
    DataPackageWriter w(b, recipe);
    w.put_int32(1);  // wrong type for field 0
    EXPECT_EQ(w.finish().status().code(), lib::ErrorCode::kInvalidArgument);
  }
  {
    DataPackageWriter w(b, recipe);
    w.put_double(1.0);  // field 1 missing
    EXPECT_EQ(w.finish().status().code(), lib::ErrorCode::kInvalidArgument);
  }
  {
    std::array<std::uint8_t, 8> small{};
    DataPackageWriter w(small, recipe);
    w.put_double(1.0);
    w.put_int32(1);
    EXPECT_EQ(w.finish().status().code(), lib::ErrorCode::kCapacityExceeded);
  }
}

TEST(RtdeGolden, ReaderRefusesWrongRecipeAndLength) {
  RecipeSetup recipe;
  recipe.recipe_id = 1;
  recipe.types[recipe.field_count++] = DataType::kInt32;
  EXPECT_FALSE(DataPackageReader(Bytes{0x02, 0, 0, 0, 1}, recipe).status().ok());  // recipe 2
  EXPECT_FALSE(DataPackageReader(Bytes{0x01, 0, 0, 1}, recipe).status().ok());     // 3 bytes for INT32
  EXPECT_FALSE(DataPackageReader(Bytes{}, recipe).status().ok());
  const Bytes nine{0x01, 0, 0, 0, 9};
  DataPackageReader ok(nine, recipe);
  EXPECT_EQ(ok.get_int32(0), 9);
}

TEST(RtdeFraming, WholePartialAndBrokenPackages) {
  const Bytes stream{0x00, 0x04, 0x53, 0x01, 0x00, 0x05, 0x56};  // 'S' reply then half a 'V'
  auto first = frame_package(stream);
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(first->type, PackageType::kStart);
  EXPECT_EQ(first->total_bytes, 4u);
  ASSERT_EQ(first->payload.size(), 1u);
  EXPECT_EQ(first->payload[0], 0x01);
  auto second = frame_package(std::span<const std::uint8_t>(stream).subspan(4));
  EXPECT_EQ(second.status().code(), lib::ErrorCode::kUnavailable);  // need more bytes
  EXPECT_EQ(frame_package(Bytes{0x00}).status().code(), lib::ErrorCode::kUnavailable);
  EXPECT_EQ(frame_package(Bytes{0x00, 0x02, 0x53}).status().code(), lib::ErrorCode::kParseError);
  // A header-only package is valid (size 3, empty payload).
  auto empty = frame_package(Bytes{0x00, 0x03, 0x50});
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->payload.empty());
}

TEST(RtdeTypes, NamesAndSizes) {
  EXPECT_EQ(data_type_from_string("VECTOR6UINT32"), DataType::kVector6Uint32);
  EXPECT_EQ(data_type_from_string("vector6d"), DataType::kNotFound);  // case matters on the wire
  EXPECT_EQ(wire_size(DataType::kVector6d), 48u);
  EXPECT_EQ(wire_size(DataType::kVector6Int32), 24u);
  EXPECT_EQ(wire_size(DataType::kBool), 1u);
  EXPECT_EQ(wire_size(DataType::kInUse), 0u);
  EXPECT_EQ(to_string(DataType::kUint64), "UINT64");
}

TEST(RtdeEncoders, RefuseOversizedPackages) {
  std::array<std::uint8_t, 8> small{};
  EXPECT_EQ(encode_setup_inputs(small, "input_int_register_0").status().code(), lib::ErrorCode::kCapacityExceeded);
  std::vector<std::uint8_t> big(70000);
  const std::string names(65535, 'a');
  EXPECT_EQ(encode_setup_inputs(big, names).status().code(), lib::ErrorCode::kCapacityExceeded);
  EXPECT_EQ(encode_text_message(big, std::string(256, 'x'), "s", MessageLevel::kInfo).status().code(),
            lib::ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace cgrasp::hal::ur
