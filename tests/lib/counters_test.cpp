#include "cgrasp/lib/counters.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "cgrasp/lib/alloc_probe.hpp"

namespace cgrasp::lib {
namespace {

TEST(Counters, RegisterFindIncrement) {
  CounterRegistry registry(4);
  auto c = registry.counter("grasp: collision_rejects");
  ASSERT_TRUE(c.ok());
  AllocationProbe probe;
  (*c)->increment();
  (*c)->increment(2);
  EXPECT_EQ(probe.allocations(), 0u);
  EXPECT_EQ((*c)->value(), 3u);
  const Counter* found = registry.find("grasp: collision_rejects");
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->value(), 3u);
  auto again = registry.counter("grasp: collision_rejects");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, *c);
  EXPECT_EQ(registry.size(), 1u);
}

TEST(Counters, RejectsBadNamesAndOverflow) {
  CounterRegistry registry(1);
  EXPECT_EQ(registry.counter("no_module").status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(registry.counter(": event").status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(registry.counter(std::string(80, 'a') + ": b").status().code(), ErrorCode::kInvalidArgument);
  ASSERT_TRUE(registry.counter("can: rx_frames").ok());
  EXPECT_EQ(registry.counter("can: tx_frames").status().code(), ErrorCode::kCapacityExceeded);
}

TEST(Counters, ConcurrentIncrementsAllCount) {
  CounterRegistry registry(2);
  Counter* c = *registry.counter("test: hits");
  std::thread a([c] {
    for (int i = 0; i < 10000; ++i) c->increment();
  });
  std::thread b([c] {
    for (int i = 0; i < 10000; ++i) c->increment();
  });
  a.join();
  b.join();
  EXPECT_EQ(c->value(), 20000u);
}

}  // namespace
}  // namespace cgrasp::lib
