#include "cgrasp/lib/cpu_time.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace cgrasp::lib {
namespace {

// Spinning on this thread advances its CPU clock, and the process's by at least as much.
TEST(CpuTime, SpinningAdvancesTheThreadAndTheProcessClocks) {
  // The process clock is read first at the start and last at the end, so every moment the
  // thread's span covers lies inside the process's span.
  const double process_before_ms = process_cpu_ms();
  const double thread_before_ms = thread_cpu_ms();
  ASSERT_GT(thread_before_ms, 0.0);
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  volatile double sink = 0.0;
  while (thread_cpu_ms() - thread_before_ms < 5.0 && std::chrono::steady_clock::now() < give_up) {
    for (int i = 0; i < 10000; ++i) sink = sink + 1e-9 * i;
  }
  const double thread_spent_ms = thread_cpu_ms() - thread_before_ms;
  const double process_spent_ms = process_cpu_ms() - process_before_ms;
  EXPECT_GE(thread_spent_ms, 5.0);
  // 0.1 ms of slack: the two clocks are separate kernel samples of the scheduler's runtime.
  EXPECT_GE(process_spent_ms, thread_spent_ms - 0.1);
}

}  // namespace
}  // namespace cgrasp::lib
