// PNG charts of a planner comparison like the paper's Fig. 5: solved runs as bars (high is
// better), computing time and path length as box plots (low is better), one planner per
// column. Drawn with cairo when its headers are there at build time (a binary calling these
// functions then links cairo, PkgConfig::CAIRO); otherwise they return kUnavailable.
// Box plots: box from the first to the third quartile, line at the median, whiskers at the
// most extreme values within 1.5 interquartile ranges, points beyond them drawn as outliers.
// Init/offline code: allocates, writes files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cgrasp/lib/status.hpp"
#include "cgrasp/motion/planner_benchmark.hpp"

namespace cgrasp::motion {

// The file-name stem of a scene's plots: the experiment name comes from a log, so every byte
// but [A-Za-z0-9_-] and an inner '.' becomes '_' (no '/', no "..", no leading '.'), at most
// 96 bytes, "scene" when empty. The plots always land inside the output folder.
[[nodiscard]] std::string plot_file_stem(std::string_view scene);

// Writes <out_dir>/<stem>_solved.png, _time.png, _length.png (stem = plot_file_stem(scene)).
// kIoError when a file cannot be written, kUnavailable without cairo.
[[nodiscard]] lib::Status write_comparison_plots(const ComparisonResult& result, const std::filesystem::path& out_dir);

}  // namespace cgrasp::motion
