// Measures WorldModel::integrate against stock octomap::OcTree::insertPointCloud on the same
// frames in the same process, and compares the maps they build (for tests/bench/world and
// `cgrasp world bench`).
//
// Baseline: insertPointCloud(cloud in W, sensor origin, max_range, lazy_eval = false,
// discretize = false), with the OcTree's bounding-box limit set to the workspace, each run into
// an empty tree (the cost of a first frame). The same runs with discretize = true are reported
// too. Ours: integrate() into a cleared model (first frame), and into a map that keeps every
// frame (steady state). The comparison uses outside_points_clear = false, stock's semantics.
// Offline tool: allocates freely; not for control paths.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/world/world_config.hpp"

namespace cgrasp::world {

struct BenchFrame {
  std::vector<Eigen::Vector3f> points_C;
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
};

struct BenchInput {
  std::string name;
  std::vector<BenchFrame> frames;  // cycled through when more runs than frames are asked for
  WorldConfig config;              // workspace, range, resolution (overridden per resolution)
};

struct BenchOptions {
  std::vector<double> resolutions_m = {0.02, 0.01};
  int runs = 30;        // ours, per input and resolution
  int stock_runs = 10;  // stock insertPointCloud (slow), each variant
};

struct Timing {
  std::string method;
  int runs = 0;
  double median_ms = 0.0, p99_ms = 0.0, min_ms = 0.0;  // wall clock
  double median_cpu_ms = 0.0;         // process CPU time (all threads): the work, whatever the contention
  double median_caller_cpu_ms = 0.0;  // CPU time of the calling thread: the critical path on idle cores
};

// Voxel counts by (stock state, our state), states 0 occupied, 1 free, 2 unknown; unknown in
// both is not counted (it is everything else).
struct Confusion {
  std::uint64_t counts[3][3] = {};
  [[nodiscard]] double occupied_agreement_of_stock() const noexcept;  // ours occ / stock occ
  [[nodiscard]] double occupied_agreement_of_ours() const noexcept;   // stock occ / ours occ
};

struct BenchRow {
  std::string input;
  double resolution_m = 0.0;
  std::uint64_t points = 0, endpoint_voxels = 0, free_voxels = 0, rays = 0;
  std::vector<Timing> timings;  // stock, stock discretize, ours first frame (2 threads, 1 thread), ours steady
  double phase_cast_ms = 0.0, phase_predict_ms = 0.0, phase_apply_ms = 0.0;  // medians, ours first frame
  double view_build_ms = 0.0;         // collision_view() with kOccupiedInWorkspace after one frame
  std::uint64_t ours_tree_bytes = 0;  // after one frame
  std::uint64_t stock_tree_bytes = 0;
  std::uint64_t ours_buffer_bytes = 0;
  std::uint64_t steady_tree_bytes = 0;  // after every run in the steady map
  Confusion vs_stock, vs_stock_discretized;
  [[nodiscard]] double speedup() const noexcept;  // stock median / ours first-frame median
};

[[nodiscard]] lib::Result<std::vector<BenchRow>> run_integration_bench(const std::vector<BenchInput>& inputs,
                                                                       const BenchOptions& options);
// Prints the timing table, the confusion tables and memory to stdout.
void print_bench_table(const std::vector<BenchRow>& rows);

}  // namespace cgrasp::world
