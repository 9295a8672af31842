#include "cgrasp/lib/cpu_time.hpp"

#include <ctime>

namespace cgrasp::lib {
namespace {

double cpu_ms(clockid_t clock) noexcept {
  timespec t{};
  if (clock_gettime(clock, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

}  // namespace

double thread_cpu_ms() noexcept { return cpu_ms(CLOCK_THREAD_CPUTIME_ID); }
double process_cpu_ms() noexcept { return cpu_ms(CLOCK_PROCESS_CPUTIME_ID); }

}  // namespace cgrasp::lib
