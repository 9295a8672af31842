#include "frame_voxels.hpp"

#include <algorithm>
#include <numeric>

namespace cgrasp::world::detail {
namespace {

std::uint64_t spread3(std::uint64_t v) noexcept {
  v &= 0xFFFFu;
  v = (v | (v << 16)) & 0x0000FF0000FFull;
  v = (v | (v << 8)) & 0x00F00F00F00Full;
  v = (v | (v << 4)) & 0x0C30C30C30C3ull;
  v = (v | (v << 2)) & 0x249249249249ull;
  return v;
}

}  // namespace

std::uint64_t morton_encode(const octomap::OcTreeKey& key) noexcept {
  return spread3(key[0]) | (spread3(key[1]) << 1) | (spread3(key[2]) << 2);
}

void FrameVoxels::init(const octomap::OcTreeKey& min_key, const octomap::OcTreeKey& max_key, bool with_shadows) {
  min_key_ = min_key;
  max_key_ = max_key;
  for (int a = 0; a < 3; ++a) {
    block0_[a] = min_key[a] >> kBlockBits;
    blocks_[a] = (max_key[a] >> kBlockBits) - block0_[a] + 1;
  }
  block_count_ = std::size_t{blocks_[0]} * blocks_[1] * blocks_[2];
  for (unsigned i = 0; i < kBlockEdge; ++i) spread_[i] = static_cast<unsigned>(spread3(i));

  std::vector<std::uint32_t> grid_index(block_count_);
  std::iota(grid_index.begin(), grid_index.end(), 0u);
  std::vector<std::uint64_t> code(block_count_);
  for (std::size_t g = 0; g < block_count_; ++g) {
    const unsigned bx = block0_[0] + static_cast<unsigned>(g % blocks_[0]);
    const unsigned by = block0_[1] + static_cast<unsigned>((g / blocks_[0]) % blocks_[1]);
    const unsigned bz = block0_[2] + static_cast<unsigned>(g / (std::size_t{blocks_[0]} * blocks_[1]));
    code[g] = spread3(bx) | (spread3(by) << 1) | (spread3(bz) << 2);
  }
  std::sort(grid_index.begin(), grid_index.end(), [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
  rank_of_block_.assign(block_count_, 0);
  block_morton_.assign(block_count_, 0);
  for (int a = 0; a < 3; ++a) block_coord_[a].assign(block_count_, 0);
  for (std::size_t rank = 0; rank < block_count_; ++rank) {
    const std::uint32_t g = grid_index[rank];
    rank_of_block_[g] = static_cast<std::uint32_t>(rank);
    block_morton_[rank] = code[g];
    block_coord_[0][rank] = static_cast<std::uint16_t>(block0_[0] + g % blocks_[0]);
    block_coord_[1][rank] = static_cast<std::uint16_t>(block0_[1] + (g / blocks_[0]) % blocks_[1]);
    block_coord_[2][rank] = static_cast<std::uint16_t>(block0_[2] + g / (std::size_t{blocks_[0]} * blocks_[1]));
  }
  const std::size_t words = block_count_ * kBlockWords;
  occupied_ = std::make_unique<std::atomic<std::uint64_t>[]>(words);
  free_ = std::make_unique<std::atomic<std::uint64_t>[]>(words);
  if (with_shadows) {
    shadow_ = std::make_unique<std::atomic<std::uint64_t>[]>(words);
  } else {
    shadow_.reset();
  }
  clear();
  clear_shadows();
}

std::size_t FrameVoxels::bitmap_bytes(const octomap::OcTreeKey& min_key, const octomap::OcTreeKey& max_key) noexcept {
  std::size_t blocks = 1;
  for (int a = 0; a < 3; ++a) blocks *= (max_key[a] >> kBlockBits) - (min_key[a] >> kBlockBits) + 1;
  return blocks * kBlockWords * sizeof(std::uint64_t);
}

std::size_t FrameVoxels::bytes() const noexcept {
  const std::size_t bitmaps = shadow_ ? 3 : 2;
  return bitmaps * block_count_ * kBlockWords * sizeof(std::uint64_t) +
         block_count_ * (sizeof(std::uint32_t) + sizeof(std::uint64_t) + 3 * sizeof(std::uint16_t));
}

void FrameVoxels::clear() noexcept {
  const std::size_t words = block_count_ * kBlockWords;
  for (std::size_t i = 0; i < words; ++i) {
    occupied_[i].store(0, std::memory_order_relaxed);
    free_[i].store(0, std::memory_order_relaxed);
  }
}

void FrameVoxels::clear_shadows() noexcept {
  if (!shadow_) return;
  const std::size_t words = block_count_ * kBlockWords;
  for (std::size_t i = 0; i < words; ++i) shadow_[i].store(0, std::memory_order_relaxed);
}

}  // namespace cgrasp::world::detail
