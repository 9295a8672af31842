#include "cgrasp/motion/flat_nearest_neighbors.hpp"

#include <algorithm>
#include <limits>

// On x86-64 the scans are also built for AVX2 and the loader picks the CPU's (the default is
// SSE2); elsewhere (aarch64: NEON is the baseline) once.
#if defined(__x86_64__)
#define CGRASP_SCAN_CLONES [[gnu::target_clones("avx2", "default")]]
#else
#define CGRASP_SCAN_CLONES
#endif

namespace cgrasp::motion {
namespace {

// Nodes per block: their distances stay in registers and L1 between the joints' passes.
constexpr std::size_t kBlock = 64;

[[gnu::always_inline]] inline void block_distances(const PackedAxes& axes, const double* q, std::size_t first,
                                                   std::size_t count, double* out) noexcept {
  for (std::size_t i = 0; i < count; ++i) out[i] = 0.0;
  for (std::size_t j = 0; j < axes.size(); ++j) {
    const double* a = axes[j] + first;
    const double qj = q[j];
    for (std::size_t i = 0; i < count; ++i) out[i] += (a[i] - qj) * (a[i] - qj);
  }
}

}  // namespace

CGRASP_SCAN_CLONES std::size_t nearest_packed(const PackedAxes& axes, std::size_t n, const double* q) noexcept {
  double block[kBlock];
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = 0;
  for (std::size_t first = 0; first < n; first += kBlock) {
    const std::size_t count = std::min(kBlock, n - first);
    block_distances(axes, q, first, count, block);
    for (std::size_t i = 0; i < count; ++i) {
      if (block[i] < best) {
        best = block[i];
        best_i = first + i;
      }
    }
  }
  return best_i;
}

CGRASP_SCAN_CLONES void squared_distances_packed(const PackedAxes& axes, const double* q,
                                                 std::span<double> sums) noexcept {
  for (std::size_t first = 0; first < sums.size(); first += kBlock) {
    block_distances(axes, q, first, std::min(kBlock, sums.size() - first), sums.data() + first);
  }
}

}  // namespace cgrasp::motion
