#include "cgrasp/lib/invariant.hpp"

#include <gtest/gtest.h>

namespace cgrasp::lib {
namespace {

int checked_index(int index, int size) {
  CGRASP_INVARIANT(index >= 0 && index < size, "index inside the buffer");
  return index;
}

TEST(Invariant, HoldingConditionContinues) { EXPECT_EQ(checked_index(2, 4), 2); }

TEST(InvariantDeathTest, BrokenConditionAbortsNamingFileLineAndCondition) {
  EXPECT_DEATH(
      checked_index(4, 4),
      "invariant_test\\.cpp:[0-9]+: invariant failed: index >= 0 && index < size \\(index inside the buffer\\)");
}

}  // namespace
}  // namespace cgrasp::lib
