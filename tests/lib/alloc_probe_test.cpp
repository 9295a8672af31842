#include "cgrasp/lib/alloc_probe.hpp"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

namespace cgrasp::lib {
namespace {

// Keeps the optimiser from removing allocations whose results are unused.
template <typename T>
void keep(T&& value) {
  asm volatile("" : : "r"(&value) : "memory");
}

TEST(AllocationProbe, CatchesADeliberateAllocation) {
  AllocationProbe probe;
  auto p = std::make_unique<std::array<char, 100>>();
  keep(p);
  EXPECT_EQ(probe.allocations(), 1u);
  EXPECT_GE(probe.bytes(), 100u);
}

TEST(AllocationProbe, CatchesContainerGrowth) {
  AllocationProbe probe;
  std::vector<int> v;
  for (int i = 0; i < 100; ++i) v.push_back(i);
  keep(v);
  EXPECT_GE(probe.allocations(), 1u);
}

TEST(AllocationProbe, ZeroForAPathThatMakesNone) {
  std::array<int, 256> values{};
  AllocationProbe probe;
  std::iota(values.begin(), values.end(), 0);
  const int sum = std::accumulate(values.begin(), values.end(), 0);
  keep(sum);
  EXPECT_EQ(probe.allocations(), 0u);
  EXPECT_EQ(probe.bytes(), 0u);
}

TEST(AllocationProbe, ResetStartsCountingAgain) {
  AllocationProbe probe;
  auto a = std::make_unique<int>(1);
  keep(a);
  probe.reset();
  EXPECT_EQ(probe.allocations(), 0u);
}

TEST(AllocationProbe, ThisThreadIgnoresOtherThreadsButAllThreadsSeesThem) {
  AllocationProbe mine(AllocationProbe::Scope::kThisThread);
  AllocationProbe all(AllocationProbe::Scope::kAllThreads);
  std::thread worker;  // constructed before the probes' baseline would not matter: count below
  const std::uint64_t mine_before = mine.allocations();
  worker = std::thread([] {
    auto p = std::make_unique<std::string>(200, 'x');
    keep(p);
  });
  worker.join();
  // Starting a thread allocates its state in this thread, so compare only the worker's share.
  EXPECT_GE(all.allocations(), mine.allocations() + 1);
  EXPECT_LE(mine.allocations() - mine_before, 2u);
}

TEST(AllocationProbe, CountsAlignedAndArrayForms) {
  struct alignas(64) Wide {
    char bytes[64];
  };
  AllocationProbe probe;
  auto w = std::make_unique<Wide>();
  auto a = std::make_unique<int[]>(10);
  keep(w);
  keep(a);
  EXPECT_EQ(probe.allocations(), 2u);
}

}  // namespace
}  // namespace cgrasp::lib
