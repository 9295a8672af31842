#include "cgrasp/hal/can/candump_log.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "cgrasp/hal/can/can_error.hpp"

namespace cgrasp::hal::can {
namespace {

std::string line_of(const CanFrame& f) {
  std::array<char, kCandumpLineBytes> buf{};
  const std::size_t n = format_candump_line(f, "vcan0", buf);
  return std::string(buf.data(), n);
}

TEST(CandumpLog, FormatsLikeCandumpL) {
  CanFrame f = make_frame(0x123, 4, {0xDE, 0xAD, 0xBE, 0xEF});
  f.timestamp_ns = 1436509052249713000LL;
  EXPECT_EQ(line_of(f), "(1436509052.249713) vcan0 123#DEADBEEF\n");
  CanFrame ext;
  ext.can_id = 0x1ABCDEF0 | kExtendedFlag;
  ext.len = 0;
  EXPECT_EQ(line_of(ext), "(0.000000) vcan0 1ABCDEF0#\n");
  CanFrame rtr = make_frame(0x701, 0);
  rtr.can_id |= kRemoteFlag;
  EXPECT_EQ(line_of(rtr), "(0.000000) vcan0 701#R\n");
  EXPECT_EQ(line_of(make_bus_off_frame()), "(0.000000) vcan0 20000040#0000000000000000\n");
}

TEST(CandumpLog, ParsesWhatItWrites) {
  for (const CanFrame& f : {make_frame(0x601, 8, {0x40, 0x00, 0x10, 0, 0, 0, 0, 0}), make_bus_off_frame(),
                            make_frame(0x000, 2, {0x01, 0x10})}) {
    const auto parsed = parse_candump_line(line_of(f));
    ASSERT_TRUE(parsed.ok()) << parsed.status().to_string();
    EXPECT_EQ(parsed->can_id, f.can_id);
    EXPECT_EQ(parsed->len, f.len);
    EXPECT_EQ(parsed->data, f.data);
  }
  EXPECT_FALSE(parse_candump_line("garbage").ok());
  EXPECT_FALSE(parse_candump_line("(1.000000) vcan0 12#00").ok());
  EXPECT_FALSE(parse_candump_line("(1.000000) vcan0 123#0").ok());
  EXPECT_FALSE(parse_candump_line("(1.000000) vcan0 123#001122334455667788").ok());
}

// Cases of fuzz_candump: seconds that overflow the nanosecond timestamp, and fields that
// from_chars reads only in part, are refused.
TEST(CandumpLog, FuzzTimestampBeyondInt64NanosecondsIsRefused) {
  const auto huge = parse_candump_line("(14365090521.000000) vcan0 123#00");
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.status().message(), "candump line: timestamp beyond the year 2262");
  const auto last = parse_candump_line("(9223372035.999999) vcan0 123#00");
  ASSERT_TRUE(last.ok()) << last.status().to_string();
  EXPECT_EQ(last->timestamp_ns, 9'223'372'035'999'999'000);
  EXPECT_FALSE(parse_candump_line("(-1.000000) vcan0 123#00").ok());
  EXPECT_FALSE(parse_candump_line("(.000000) vcan0 123#00").ok());
  EXPECT_FALSE(parse_candump_line("(1.5) vcan0 123#00").ok());  // candump writes six digits
}

TEST(CandumpLog, FuzzPartlyHexFieldsAreRefused) {
  EXPECT_FALSE(parse_candump_line("(1.000000) vcan0 12G#00").ok());
  EXPECT_FALSE(parse_candump_line("(1.000000) vcan0 123#0G").ok());
  EXPECT_FALSE(parse_candump_line("(1a.000000) vcan0 123#00").ok());
  // The remote flag is the 'R' payload, never a bit of an 8-digit id.
  EXPECT_FALSE(parse_candump_line("(1.000000) vcan0 40000123#00").ok());
  EXPECT_TRUE(parse_candump_line("(1.000000) vcan0 1FFFFFFF#00").ok());
}

TEST(CandumpLog, WriterAppendsLines) {
  const std::string path = ::testing::TempDir() + "candump_test.log";
  CandumpLogWriter w;
  ASSERT_TRUE(w.open(path.c_str(), "virtual").ok());
  ASSERT_TRUE(w.write(make_frame(0x181, 6, {0x37, 0x02, 0x10, 0x27, 0, 0})).ok());
  ASSERT_TRUE(w.write(make_frame(0x701, 1, {0x05})).ok());
  w.close();
  std::ifstream in(path);
  std::string a, b;
  std::getline(in, a);
  std::getline(in, b);
  EXPECT_EQ(a, "(0.000000) virtual 181#370210270000");
  EXPECT_EQ(b, "(0.000000) virtual 701#05");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace cgrasp::hal::can
