// libFuzzer target for the OMPL benchmark log reader: any text is read as a log (the reader
// the file path also uses), then merged as plan plot merges logs. A log is accepted or refused
// with a Status naming its line, never a crash, hang or undefined behaviour; an accepted log
// has one time per run and a length only for solved runs.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "cgrasp/motion/benchmark_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cgrasp::motion;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto log = parse_benchmark_log(text, "fuzz.log");
  if (!log.ok()) return 0;
  for (const PlannerRuns& p : log->planners) {
    if (p.time_s.size() != p.solved.size()) __builtin_trap();
    std::size_t solved = 0;
    for (bool s : p.solved) solved += s ? 1 : 0;
    if (p.length_rad.size() > solved || p.simplified_length_rad.size() > solved) __builtin_trap();
  }
  std::vector<ComparisonResult> logs;
  logs.push_back(*log);
  logs.push_back(std::move(*log));
  logs.back().scene += "_baseline";
  const std::vector<ComparisonResult> merged = merge_benchmark_logs(std::move(logs));
  if (merged.size() != 1) __builtin_trap();
  return 0;
}
