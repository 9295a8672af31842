// Allocation probe for tests: counts heap allocations made while a probe is alive.
//
// Linking cgrasp::alloc_probe replaces the global operator new / delete (all forms) with
// versions that count; production binaries do not link it. Counting is per thread by default
// (kThisThread), or across every thread (kAllThreads) for code that uses worker threads.
// Usage:
//   cgrasp::lib::AllocationProbe probe;
//   hot_path();
//   EXPECT_EQ(probe.allocations(), 0u);
#pragma once

#include <cstddef>
#include <cstdint>

namespace cgrasp::lib {

class AllocationProbe {
 public:
  enum class Scope { kThisThread, kAllThreads };
  explicit AllocationProbe(Scope scope = Scope::kThisThread) noexcept;
  AllocationProbe(const AllocationProbe&) = delete;
  AllocationProbe& operator=(const AllocationProbe&) = delete;
  ~AllocationProbe() = default;

  // Allocations and bytes requested since construction (or the last reset()).
  [[nodiscard]] std::uint64_t allocations() const noexcept;
  [[nodiscard]] std::uint64_t bytes() const noexcept;
  void reset() noexcept;

 private:
  Scope scope_;
  std::uint64_t start_allocations_;
  std::uint64_t start_bytes_;
};

}  // namespace cgrasp::lib
