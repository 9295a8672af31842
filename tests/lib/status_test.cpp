#include "cgrasp/lib/status.hpp"

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::lib {
namespace {

TEST(Status, DefaultIsOk) {
  const Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.code(), ErrorCode::kOk);
  EXPECT_EQ(s.message(), "");
  EXPECT_EQ(s.to_string(), "ok");
}

TEST(Status, CarriesCodeAndMessage) {
  const Status s(ErrorCode::kTimeout, "search budget of 10 ms expired");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), ErrorCode::kTimeout);
  EXPECT_EQ(s.message(), "search budget of 10 ms expired");
  EXPECT_EQ(s.to_string(), "timeout: search budget of 10 ms expired");
}

TEST(Status, LongMessageIsTruncatedVisibly) {
  const std::string long_message(2 * Status::kMaxMessageBytes, 'x');
  const Status s(ErrorCode::kInternal, long_message);
  EXPECT_EQ(s.message().size(), Status::kMaxMessageBytes);
  EXPECT_EQ(s.message().substr(s.message().size() - 3), "...");
}

TEST(Status, MakeErrorPastTheCapacityIsCutVisibly) {
  const std::string long_name(2 * Status::kMaxMessageBytes, 'n');
  const Status s = make_error(ErrorCode::kNotFound, "%s: not found", long_name.c_str());
  ASSERT_EQ(s.message().size(), Status::kMaxMessageBytes);
  EXPECT_EQ(s.message().substr(0, 3), "nnn");
  EXPECT_EQ(s.message().substr(s.message().size() - 3), "...");
  // Exactly the capacity: kept whole.
  const std::string fits(Status::kMaxMessageBytes - std::string_view(": not found").size(), 'f');
  EXPECT_EQ(make_error(ErrorCode::kNotFound, "%s: not found", fits.c_str()).message(), fits + ": not found");
}

TEST(Status, MakeErrorFormatsWithoutAllocating) {
  AllocationProbe probe;
  const Status s = make_error(ErrorCode::kCapacityExceeded, "%d points > capacity %d", 40000, 30000);
  EXPECT_EQ(probe.allocations(), 0u);
  EXPECT_EQ(s.code(), ErrorCode::kCapacityExceeded);
  EXPECT_EQ(s.message(), "40000 points > capacity 30000");
}

TEST(Status, EveryCodeHasAName) {
  for (int c = 0; c <= static_cast<int>(ErrorCode::kInternal); ++c) {
    EXPECT_NE(to_string(static_cast<ErrorCode>(c)), "unknown") << c;
  }
}

Result<int> half_of_even(int v) {
  if (v % 2 != 0) return make_error(ErrorCode::kInvalidArgument, "%d is odd", v);
  return v / 2;
}

Status quarter(int v, int& out) {
  CGRASP_ASSIGN_OR_RETURN(const int h, half_of_even(v));
  CGRASP_ASSIGN_OR_RETURN(out, half_of_even(h));
  return Status::ok_status();
}

TEST(Result, HoldsValueOrError) {
  const Result<int> good = half_of_even(8);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 4);
  const Result<int> bad = half_of_even(7);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(bad.status().message(), "7 is odd");
  EXPECT_EQ(bad.value_or(-1), -1);
}

TEST(Result, MacrosPropagateTheFirstError) {
  int out = 0;
  EXPECT_TRUE(quarter(8, out).ok());
  EXPECT_EQ(out, 2);
  const Status s = quarter(6, out);
  EXPECT_EQ(s.code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "3 is odd");
}

TEST(Result, OkStatusWithoutValueBecomesInternalError) {
  const Result<int> r{Status::ok_status()};
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kInternal);
}

TEST(ResultDeathTest, ValueOfErrorAborts) {
  const Result<int> bad = half_of_even(1);
  EXPECT_DEATH({ (void)bad.value(); }, "");
}

}  // namespace
}  // namespace cgrasp::lib
