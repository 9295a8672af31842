// Reads an OMPL benchmark log back into per-planner runs: the file that
// ompl::tools::Benchmark::saveResultsToFile writes (and ompl_benchmark_statistics.py and
// Planner Arena read; MoveIt's benchmark writes the same layout), so that the Fig. 5 plots of
// benchmark_plots.hpp can be drawn from logs that another process or another tool wrote (the
// isolated comparison of tests/bench/motion/plan_bench.cpp runs each planner in a child).
//
// Layout, one experiment per file:
//   header lines: "Experiment NAME" (required), "N experiment properties" + N lines, "<<<|" ...
//     "|>>>" blocks (setup and CPU information), "N enum type(s)" + N lines; other header lines
//     (version, host, seed, limits) are skipped;
//   "N planners", then per planner: its name; "N common properties" + N lines; "N properties
//     for each run" + N lines "name TYPE"; "N runs" + N rows with one "value; " per property
//     (empty where a run did not record it); optionally "N progress properties for each run" +
//     N names + "M runs" + M rows; a line ".".
// Per run, as run_comparison() fills PlannerRuns:
//   solved      "solved BOOLEAN" set and "approximate solution BOOLEAN" not set (OMPL writes
//               solved = haveExactSolutionPath(), so an approximate run already has solved 0);
//   time_s      "time REAL" (0 when empty);
//   length_rad / simplified_length_rad: "solution length REAL" / "simplified solution length
//               REAL" of solved runs (MoveIt's logs: "path_plan_length REAL" /
//               "path_simplify_length REAL"); empty or non-finite values are left out.
// Planner names lose OMPL's "geometric_" prefix (as run_comparison names them); a baseline's
// suffix ("_plainFCL") is in the experiment name only ("narrow_plainFCL"), not in its log's
// planner name; merge_benchmark_logs() names them as run_comparison does.
// Offline code: allocates, reads a file.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/planner_benchmark.hpp"

namespace cgrasp::motion {

// The log's experiment as a ComparisonResult: scene = the experiment's name, planners in the
// log's order, log_file = path. A file that is missing, not regular or over
// kMaxBenchmarkLogBytes is refused as read_input_file() says (input_file.hpp);
// kParseError "FILE:LINE: reason" for a malformed log (truncated, a count that does not match
// the lines that follow, a value that is not a number of its property's type, a row with the
// wrong number of values, a missing "solved BOOLEAN" or "time REAL" property, content after
// the last planner).
[[nodiscard]] lib::Result<ComparisonResult> read_benchmark_log(const std::filesystem::path& path);
// The same from the log's text; source_name stands in for the file in messages and log_file.
[[nodiscard]] lib::Result<ComparisonResult> parse_benchmark_log(std::string_view text, std::string_view source_name);

// Logs of comparisons as their plots show them, one result per scene: logs of the same
// experiment are joined (planners in the order given), and a log whose experiment is
// "<scene>_<suffix>" with <scene> the experiment of another given log (run_comparison's
// baselines: "narrow_plainFCL") joins that scene with its planners named "<planner>_<suffix>",
// as run_comparison names them. Scenes in the order of their first log; log_file = that log.
[[nodiscard]] std::vector<ComparisonResult> merge_benchmark_logs(std::vector<ComparisonResult> logs);

}  // namespace cgrasp::motion
