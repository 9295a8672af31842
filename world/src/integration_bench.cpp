#include "cgrasp/world/integration_bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <octomap/OcTree.h>

#include "cgrasp/lib/cpu_time.hpp"
#include "cgrasp/lib/time.hpp"
#include "cgrasp/world/world_model.hpp"

namespace cgrasp::world {
namespace {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size();
  return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

Timing summarize(std::string method, std::vector<double> ms, std::vector<double> cpu_ms = {},
                 std::vector<double> caller_cpu_ms = {}) {
  Timing t;
  t.method = std::move(method);
  t.runs = static_cast<int>(ms.size());
  if (ms.empty()) return t;
  std::sort(ms.begin(), ms.end());
  const std::size_t n = ms.size();
  t.median_ms = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  t.p99_ms = ms[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.99 * double(n))) - 1)];
  t.min_ms = ms.front();
  t.median_cpu_ms = median_of(std::move(cpu_ms));
  t.median_caller_cpu_ms = median_of(std::move(caller_cpu_ms));
  return t;
}

double median(std::vector<double> v) { return v.empty() ? 0.0 : summarize("", std::move(v)).median_ms; }

int state_of(const octomap::OcTree& tree, const octomap::OcTreeNode* node) {
  if (node == nullptr) return 2;
  return tree.isNodeOccupied(node) ? 0 : 1;
}

struct KeyRange {
  octomap::OcTreeKey min, max;
};

// Calls fn(voxel key, leaf) for every leaf voxel of `tree` inside `ws` (pruned leaves expanded).
template <typename Fn>
void for_each_voxel(const octomap::OcTree& tree, const KeyRange& ws, Fn&& fn) {
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const unsigned size = 1u << (16 - it.getDepth());
    const octomap::OcTreeKey key = it.getKey();
    unsigned lo[3], hi[3];
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      const unsigned l = key[a] & ~(size - 1);
      lo[a] = std::max<unsigned>(l, ws.min[a]);
      hi[a] = std::min<unsigned>(l + size - 1, ws.max[a]);
      empty |= lo[a] > hi[a];
    }
    if (empty) continue;
    for (unsigned x = lo[0]; x <= hi[0]; ++x)
      for (unsigned y = lo[1]; y <= hi[1]; ++y)
        for (unsigned z = lo[2]; z <= hi[2]; ++z)
          fn(octomap::OcTreeKey(octomap::key_type(x), octomap::key_type(y), octomap::key_type(z)), &*it);
  }
}

Confusion compare(const octomap::OcTree& stock, const octomap::OcTree& ours, const KeyRange& ws) {
  Confusion c;
  for_each_voxel(stock, ws, [&](const octomap::OcTreeKey& k, const octomap::OcTreeNode* leaf) {
    ++c.counts[state_of(stock, leaf)][state_of(ours, ours.search(k))];
  });
  for_each_voxel(ours, ws, [&](const octomap::OcTreeKey& k, const octomap::OcTreeNode* leaf) {
    if (stock.search(k) == nullptr) ++c.counts[2][state_of(ours, leaf)];
  });
  return c;
}

struct StockRun {
  double ms = 0.0;
  double cpu_ms = 0.0;
  std::unique_ptr<octomap::OcTree> tree;
};

StockRun run_stock(const BenchFrame& frame, const WorldConfig& config, bool discretize) {
  octomap::Pointcloud cloud;
  cloud.reserve(frame.points_C.size());
  for (const Eigen::Vector3f& p : frame.points_C) {
    if (!p.allFinite() || p.z() <= 0.0f) continue;
    const Eigen::Vector3d w = frame.X_WC * p.cast<double>();
    cloud.push_back(float(w.x()), float(w.y()), float(w.z()));
  }
  StockRun run;
  run.tree = std::make_unique<octomap::OcTree>(config.resolution_m);
  octomap::OcTree& tree = *run.tree;
  tree.setProbHit(config.prob_hit);
  tree.setProbMiss(config.prob_miss);
  tree.setClampingThresMin(config.clamping_min);
  tree.setClampingThresMax(config.clamping_max);
  tree.setOccupancyThres(config.occupancy_threshold);
  octomap::point3d bmin(float(config.workspace_min_W.x()), float(config.workspace_min_W.y()),
                        float(config.workspace_min_W.z()));
  octomap::point3d bmax(float(config.workspace_max_W.x()), float(config.workspace_max_W.y()),
                        float(config.workspace_max_W.z()));
  tree.setBBXMin(bmin);  // 1.9.7 takes non-const references
  tree.setBBXMax(bmax);
  tree.useBBXLimit(true);
  const Eigen::Vector3d o = frame.X_WC.translation();
  const double cpu_start = lib::process_cpu_ms();
  const lib::TimePoint start = lib::SteadyClock::now();
  tree.insertPointCloud(cloud, octomap::point3d(float(o.x()), float(o.y()), float(o.z())), config.max_range_m,
                        /*lazy_eval=*/false, discretize);
  run.ms = lib::to_ms(lib::SteadyClock::now() - start);
  run.cpu_ms = lib::process_cpu_ms() - cpu_start;
  return run;
}

}  // namespace

double Confusion::occupied_agreement_of_stock() const noexcept {
  const std::uint64_t stock_occ = counts[0][0] + counts[0][1] + counts[0][2];
  return stock_occ ? double(counts[0][0]) / double(stock_occ) : 1.0;
}
double Confusion::occupied_agreement_of_ours() const noexcept {
  const std::uint64_t ours_occ = counts[0][0] + counts[1][0] + counts[2][0];
  return ours_occ ? double(counts[0][0]) / double(ours_occ) : 1.0;
}
double BenchRow::speedup() const noexcept {
  if (timings.size() < 3 || timings[2].median_ms <= 0.0) return 0.0;
  return timings[0].median_ms / timings[2].median_ms;
}

namespace {

// run_integration_bench()'s steps.

// The maps of frame 0 (ours into an emptied map, stock's first runs), for memory and the
// confusion tables.
lib::Status measure_frame0_maps(WorldModel& first, const BenchFrame& frame0, const WorldConfig& config,
                                const octomap::OcTree* stock_tree, const octomap::OcTree* stock_discrete_tree,
                                BenchRow& row) {
  first.clear();
  CGRASP_RETURN_IF_ERROR(first.integrate(frame0.points_C, frame0.X_WC));
  row.endpoint_voxels = first.last_stats().endpoint_voxels;
  row.free_voxels = first.last_stats().free_voxels;
  row.rays = first.last_stats().rays;
  row.ours_tree_bytes = first.tree_bytes();
  const lib::TimePoint view_start = lib::SteadyClock::now();
  const OctreeCollisionView view = first.collision_view();
  row.view_build_ms = lib::to_ms(lib::SteadyClock::now() - view_start);
  // The figure times the derived tree's build: a view that wraps the live map instead timed nothing.
  if (!view.geometry || !view.unknown_is_occupied || view.octree.get() == &first.octree()) {
    return lib::make_error(lib::ErrorCode::kInternal,
                           "world bench: collision_view() under kOccupiedInWorkspace built no derived tree");
  }
  if (stock_tree != nullptr) {
    row.stock_tree_bytes = stock_tree->memoryUsage();
    KeyRange ws;
    const auto& mn = config.workspace_min_W;
    const auto& mx = config.workspace_max_W;
    ws.min = stock_tree->coordToKey(octomap::point3d(float(mn.x()), float(mn.y()), float(mn.z())));
    ws.max = stock_tree->coordToKey(octomap::point3d(float(mx.x()), float(mx.y()), float(mx.z())));
    row.vs_stock = compare(*stock_tree, first.octree(), ws);
    row.vs_stock_discretized = compare(*stock_discrete_tree, first.octree(), ws);
  }
  return lib::Status::ok_status();
}

// One input at one resolution: stock's runs, ours (first frame with 2 and 1 threads, steady map)
// and the maps of frame 0.
lib::Result<BenchRow> bench_input_at(const BenchInput& input, double resolution_m, const BenchOptions& options) {
  WorldConfig config = input.config;
  config.resolution_m = resolution_m;
  config.outside_points_clear = false;
  config.unknown_policy = UnknownPolicy::kOccupiedInWorkspace;
  config.memory_cap_bytes = std::size_t{4} << 30;
  WorldConfig single = config;
  single.threads = 1;
  CGRASP_ASSIGN_OR_RETURN(std::unique_ptr<WorldModel> first, WorldModel::create(config));
  CGRASP_ASSIGN_OR_RETURN(std::unique_ptr<WorldModel> one_thread, WorldModel::create(single));
  CGRASP_ASSIGN_OR_RETURN(std::unique_ptr<WorldModel> steady, WorldModel::create(config));

  BenchRow row;
  row.input = input.name;
  row.resolution_m = resolution_m;
  row.ours_buffer_bytes = first->buffer_bytes();
  const BenchFrame& frame0 = input.frames.front();
  for (const Eigen::Vector3f& p : frame0.points_C) row.points += p.allFinite() ? 1 : 0;

  std::vector<double> stock_ms, stock_discrete_ms, first_ms, single_ms, steady_ms, cast, predict, apply;
  std::vector<double> stock_cpu, stock_discrete_cpu, first_cpu, single_cpu, steady_cpu;
  std::vector<double> first_caller, single_caller, steady_caller;
  const auto timed = [](WorldModel& m, const BenchFrame& f, std::vector<double>& cpu, std::vector<double>& caller) {
    const double c0 = lib::process_cpu_ms();
    const double t0 = lib::thread_cpu_ms();
    const lib::Status st = m.integrate(f.points_C, f.X_WC);
    caller.push_back(lib::thread_cpu_ms() - t0);
    cpu.push_back(lib::process_cpu_ms() - c0);
    return st;
  };
  std::unique_ptr<octomap::OcTree> stock_tree, stock_discrete_tree;
  for (int i = 0; i < options.stock_runs; ++i) {
    const BenchFrame& f = input.frames[std::size_t(i) % input.frames.size()];
    StockRun a = run_stock(f, config, false);
    stock_ms.push_back(a.ms);
    stock_cpu.push_back(a.cpu_ms);
    StockRun b = run_stock(f, config, true);
    stock_discrete_ms.push_back(b.ms);
    stock_discrete_cpu.push_back(b.cpu_ms);
    if (i == 0) {
      stock_tree = std::move(a.tree);
      stock_discrete_tree = std::move(b.tree);
    }
  }
  for (int i = 0; i < options.runs; ++i) {
    const BenchFrame& f = input.frames[std::size_t(i) % input.frames.size()];
    first->clear();
    CGRASP_RETURN_IF_ERROR(timed(*first, f, first_cpu, first_caller));
    first_ms.push_back(first->last_stats().total_ms);
    cast.push_back(first->last_stats().cast_ms);
    predict.push_back(first->last_stats().predict_ms);
    apply.push_back(first->last_stats().apply_ms);
    one_thread->clear();
    CGRASP_RETURN_IF_ERROR(timed(*one_thread, f, single_cpu, single_caller));
    single_ms.push_back(one_thread->last_stats().total_ms);
    CGRASP_RETURN_IF_ERROR(timed(*steady, f, steady_cpu, steady_caller));
    steady_ms.push_back(steady->last_stats().total_ms);
  }
  row.steady_tree_bytes = steady->tree_bytes();
  row.timings.push_back(summarize("stock insertPointCloud", stock_ms, stock_cpu, stock_cpu));
  row.timings.push_back(summarize("stock, discretize=true", stock_discrete_ms, stock_discrete_cpu, stock_discrete_cpu));
  row.timings.push_back(summarize("ours, first frame, 2 threads", first_ms, first_cpu, first_caller));
  row.timings.push_back(summarize("ours, first frame, 1 thread", single_ms, single_cpu, single_caller));
  row.timings.push_back(summarize("ours, steady map, 2 threads", steady_ms, steady_cpu, steady_caller));
  row.phase_cast_ms = median(cast);
  row.phase_predict_ms = median(predict);
  row.phase_apply_ms = median(apply);

  CGRASP_RETURN_IF_ERROR(measure_frame0_maps(*first, frame0, config, stock_tree.get(), stock_discrete_tree.get(), row));
  return row;
}

}  // namespace

lib::Result<std::vector<BenchRow>> run_integration_bench(const std::vector<BenchInput>& inputs,
                                                         const BenchOptions& options) {
  std::vector<BenchRow> rows;
  for (const BenchInput& input : inputs) {
    if (input.frames.empty())
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "bench input '%s' has no frames", input.name.c_str());
    for (const double resolution_m : options.resolutions_m) {
      CGRASP_ASSIGN_OR_RETURN(BenchRow row, bench_input_at(input, resolution_m, options));
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

void print_bench_table(const std::vector<BenchRow>& rows) {
  std::printf(
      "\nIntegration of one frame (ms wall clock; cpu med = median process CPU time of a run, all "
      "threads; crit med = median CPU time of the calling thread, the critical path when both cores are free; first "
      "frame = into an empty map; p99 of n runs is the max for n < 100; speedup = stock "
      "median / this median)\n");
  std::printf("%-28s %5s  %-30s %5s %9s %9s %9s %9s %9s %8s\n", "input", "res", "method", "runs", "median", "p99",
              "min", "cpu med", "crit med", "speedup");
  for (const BenchRow& r : rows) {
    for (std::size_t i = 0; i < r.timings.size(); ++i) {
      const Timing& t = r.timings[i];
      const double speedup = t.median_ms > 0.0 ? r.timings[0].median_ms / t.median_ms : 0.0;
      std::printf("%-28s %3.0fcm  %-30s %5d %9.2f %9.2f %9.2f %9.2f %9.2f %7.1fx\n", r.input.c_str(),
                  r.resolution_m * 100, t.method.c_str(), t.runs, t.median_ms, t.p99_ms, t.min_ms, t.median_cpu_ms,
                  t.median_caller_cpu_ms, speedup);
    }
  }
  std::printf("\nOur first frame by phase (medians, ms) and work\n");
  std::printf("%-28s %5s %8s %8s %8s %9s %10s %10s %10s\n", "input", "res", "cast", "predict", "apply", "points",
              "endpoints", "rays", "free");
  for (const BenchRow& r : rows) {
    std::printf("%-28s %3.0fcm %8.2f %8.2f %8.2f %9llu %10llu %10llu %10llu\n", r.input.c_str(), r.resolution_m * 100,
                r.phase_cast_ms, r.phase_predict_ms, r.phase_apply_ms, (unsigned long long)r.points,
                (unsigned long long)r.endpoint_voxels, (unsigned long long)r.rays, (unsigned long long)r.free_voxels);
  }
  std::printf(
      "\nMemory (bytes): octree memoryUsage() after one frame, ours vs stock; our fixed buffers; our map "
      "after all runs; collision view build\n");
  std::printf("%-28s %5s %12s %12s %12s %12s %10s\n", "input", "res", "ours tree", "stock tree", "our buffers",
              "steady tree", "view ms");
  for (const BenchRow& r : rows) {
    std::printf("%-28s %3.0fcm %12llu %12llu %12llu %12llu %10.2f\n", r.input.c_str(), r.resolution_m * 100,
                (unsigned long long)r.ours_tree_bytes, (unsigned long long)r.stock_tree_bytes,
                (unsigned long long)r.ours_buffer_bytes, (unsigned long long)r.steady_tree_bytes, r.view_build_ms);
  }
  const char* names[3] = {"occupied", "free", "unknown"};
  for (const BenchRow& r : rows) {
    for (int which = 0; which < 2; ++which) {
      const Confusion& c = which == 0 ? r.vs_stock : r.vs_stock_discretized;
      std::printf("\nConfusion, %s %.0fcm: rows stock%s, columns ours (voxels)\n", r.input.c_str(),
                  r.resolution_m * 100, which == 0 ? "" : " (discretize=true)");
      std::printf("%-10s %12s %12s %12s\n", "", names[0], names[1], names[2]);
      for (int s = 0; s < 3; ++s) {
        std::printf("%-10s", names[s]);
        for (int o = 0; o < 3; ++o) {
          if (s == 2 && o == 2) {
            std::printf(" %12s", "-");
          } else {
            std::printf(" %12llu", (unsigned long long)c.counts[s][o]);
          }
        }
        std::printf("\n");
      }
      std::printf("occupied agreement: %.4f of stock's occupied voxels, %.4f of ours\n",
                  c.occupied_agreement_of_stock(), c.occupied_agreement_of_ours());
    }
  }
}

}  // namespace cgrasp::world
