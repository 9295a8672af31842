#include "cgrasp/lib/cleanup_status.hpp"

#include <string>

#include <gtest/gtest.h>

namespace cgrasp::lib {
namespace {

TEST(WithCleanup, AFailedCleanupIsAddedToTheFailureItFollows) {
  const Status s = with_cleanup(Status(ErrorCode::kTimeout, "servo program did not start"), "the stop command",
                                Status(ErrorCode::kUnavailable, "connection reset"));
  EXPECT_EQ(s.code(), ErrorCode::kTimeout) << "the first failure's code stays";
  EXPECT_EQ(s.message(), "servo program did not start; the stop command failed too: connection reset");
}

TEST(WithCleanup, ACleanCleanupOrNoFailureLeavesTheStatusAsItIs) {
  const Status failure(ErrorCode::kIoError, "read failed");
  EXPECT_EQ(with_cleanup(failure, "closing", Status::ok_status()).message(), "read failed");
  EXPECT_TRUE(with_cleanup(Status::ok_status(), "closing", Status(ErrorCode::kIoError, "x")).ok());
}

TEST(WithCleanup, ALongChainIsTruncatedNotOverrun) {
  const std::string long_text(Status::kMaxMessageBytes, 'a');
  const Status s = with_cleanup(Status(ErrorCode::kInternal, long_text), "cleanup", Status(ErrorCode::kInternal, "b"));
  EXPECT_EQ(s.code(), ErrorCode::kInternal);
  EXPECT_LE(s.message().size(), Status::kMaxMessageBytes);
  EXPECT_EQ(s.message().substr(s.message().size() - 3), "...");
}

}  // namespace
}  // namespace cgrasp::lib
