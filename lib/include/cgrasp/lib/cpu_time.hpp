// CPU time used so far by the calling thread and by the whole process (every thread), in
// milliseconds, from the kernel's CLOCK_THREAD_CPUTIME_ID and CLOCK_PROCESS_CPUTIME_ID. The
// difference of two readings is what the work between them cost; on a shared machine wall
// time adds the wait for a core. 0 if the clock cannot be read. No heap allocation; safe on
// real-time paths.
#pragma once

namespace cgrasp::lib {

[[nodiscard]] double thread_cpu_ms() noexcept;
[[nodiscard]] double process_cpu_ms() noexcept;

}  // namespace cgrasp::lib
