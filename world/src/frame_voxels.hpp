// FrameVoxels: the voxels one frame touches, as two bitmaps (occupied endpoints, free) over
// the workspace's key box, laid out so that reading them in memory order yields keys in
// ascending Morton order, i.e. the octree's own depth-first order. With shadows, a third bitmap
// in the same layout keeps the voxels behind observed surfaces (UnknownPolicy::
// kOccupiedInShadows) across frames: only clear_shadows() empties it.
//
// Layout: the key box is cut into aligned blocks of 32^3 voxels; blocks are ranked by the
// Morton code of their block coordinates and a voxel's bit inside its block is the Morton code
// of its low 5 key bits. Since blocks are aligned, Morton(key) = (Morton(block) << 15) | bit.
// Marking is thread-safe (atomic fetch_or); reading and clearing happen on one thread after
// the marking threads joined. Sized at init (init() allocates); nothing allocates afterwards.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <octomap/OcTreeKey.h>

namespace cgrasp::world::detail {

// Interleaves the low 16 bits of x, y, z as OctoMap's child index does (x lowest).
[[nodiscard]] std::uint64_t morton_encode(const octomap::OcTreeKey& key) noexcept;

class FrameVoxels {
 public:
  static constexpr int kBlockBits = 5;
  static constexpr unsigned kBlockEdge = 1u << kBlockBits;
  static constexpr std::size_t kBlockVoxels = std::size_t{1} << (3 * kBlockBits);
  static constexpr std::size_t kBlockWords = kBlockVoxels / 64;

  // Covers keys in [min_key, max_key] (inclusive, per axis); with_shadows adds the shadow
  // bitmap. Allocates.
  void init(const octomap::OcTreeKey& min_key, const octomap::OcTreeKey& max_key, bool with_shadows);
  [[nodiscard]] std::size_t bytes() const noexcept;
  // Bytes of one bitmap over the key box, before init (for sizing against a memory cap).
  [[nodiscard]] static std::size_t bitmap_bytes(const octomap::OcTreeKey& min_key,
                                                const octomap::OcTreeKey& max_key) noexcept;

  [[nodiscard]] bool contains(const octomap::OcTreeKey& k) const noexcept {
    return k[0] >= min_key_[0] && k[0] <= max_key_[0] && k[1] >= min_key_[1] && k[1] <= max_key_[1] &&
           k[2] >= min_key_[2] && k[2] <= max_key_[2];
  }
  // Precondition: contains(k).
  [[nodiscard]] std::size_t bit_of(const octomap::OcTreeKey& k) const noexcept {
    const unsigned bx = (k[0] >> kBlockBits) - block0_[0];
    const unsigned by = (k[1] >> kBlockBits) - block0_[1];
    const unsigned bz = (k[2] >> kBlockBits) - block0_[2];
    const std::size_t rank = rank_of_block_[(bz * blocks_[1] + by) * blocks_[0] + bx];
    const unsigned local = spread_[k[0] & (kBlockEdge - 1)] | (spread_[k[1] & (kBlockEdge - 1)] << 1) |
                           (spread_[k[2] & (kBlockEdge - 1)] << 2);
    return rank * kBlockVoxels + local;
  }

  // Sets the bit; true if it was clear before (the caller is the first to claim the voxel).
  bool claim_occupied(std::size_t bit) noexcept { return claim(occupied_.get(), bit); }
  bool claim_free(std::size_t bit) noexcept { return claim(free_.get(), bit); }
  [[nodiscard]] bool occupied(std::size_t bit) const noexcept {
    return (occupied_[bit / 64].load(std::memory_order_relaxed) >> (bit % 64)) & 1u;
  }
  // Precondition: init() with shadows.
  bool claim_shadow(std::size_t bit) noexcept { return claim(shadow_.get(), bit); }
  [[nodiscard]] bool has_shadows() const noexcept { return shadow_ != nullptr; }

  // Calls fn(morton, key, is_occupied) for every marked voxel in ascending Morton order;
  // free bits also set in the occupied map are skipped (endpoints win). With clear_after, the
  // bitmaps are zeroed as they are read.
  template <typename Fn>
  void for_each(Fn&& fn, bool clear_after);
  // Zeroes whatever was marked (not the shadows).
  void clear() noexcept;
  // Calls fn(key) for every shadow voxel (nothing without shadows).
  template <typename Fn>
  void for_each_shadow(Fn&& fn) const;
  void clear_shadows() noexcept;

 private:
  static bool claim(std::atomic<std::uint64_t>* words, std::size_t bit) noexcept {
    const std::uint64_t mask = std::uint64_t{1} << (bit % 64);
    std::atomic<std::uint64_t>& w = words[bit / 64];
    if (w.load(std::memory_order_relaxed) & mask) return false;  // cheap test before the RMW
    return (w.fetch_or(mask, std::memory_order_relaxed) & mask) == 0;
  }

  octomap::OcTreeKey min_key_, max_key_;
  unsigned block0_[3] = {0, 0, 0};
  unsigned blocks_[3] = {0, 0, 0};
  std::size_t block_count_ = 0;
  std::vector<std::uint32_t> rank_of_block_;   // dense block grid -> Morton rank
  std::vector<std::uint64_t> block_morton_;    // rank -> Morton code of block coordinates
  std::vector<std::uint16_t> block_coord_[3];  // rank -> absolute block coordinate
  std::unique_ptr<std::atomic<std::uint64_t>[]> occupied_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> free_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> shadow_;  // nullptr without shadows
  unsigned spread_[kBlockEdge] = {};                      // 5 bits -> every third bit
};

// Extracts every third bit of v (bits 0, 3, 6, ...), the inverse of spreading.
[[nodiscard]] inline unsigned compact3(std::uint32_t v) noexcept {
  v &= 0x09249249u;
  v = (v ^ (v >> 2)) & 0x030C30C3u;
  v = (v ^ (v >> 4)) & 0x0300F00Fu;
  v = (v ^ (v >> 8)) & 0xFF0000FFu;
  v = (v ^ (v >> 16)) & 0x000003FFu;
  return v;
}

template <typename Fn>
void FrameVoxels::for_each(Fn&& fn, bool clear_after) {
  for (std::size_t rank = 0; rank < block_count_; ++rank) {
    std::atomic<std::uint64_t>* occ = occupied_.get() + rank * kBlockWords;
    std::atomic<std::uint64_t>* fre = free_.get() + rank * kBlockWords;
    const std::uint64_t block_code = block_morton_[rank] << (3 * kBlockBits);
    const unsigned base[3] = {unsigned(block_coord_[0][rank]) << kBlockBits,
                              unsigned(block_coord_[1][rank]) << kBlockBits,
                              unsigned(block_coord_[2][rank]) << kBlockBits};
    for (std::size_t w = 0; w < kBlockWords; ++w) {
      const std::uint64_t o = occ[w].load(std::memory_order_relaxed);
      const std::uint64_t f = fre[w].load(std::memory_order_relaxed) & ~o;
      std::uint64_t any = o | f;
      if (any == 0) continue;
      if (clear_after) {
        occ[w].store(0, std::memory_order_relaxed);
        fre[w].store(0, std::memory_order_relaxed);
      }
      while (any != 0) {
        const unsigned b = static_cast<unsigned>(__builtin_ctzll(any));
        any &= any - 1;
        const unsigned local = static_cast<unsigned>(w * 64 + b);
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(base[0] | compact3(local)),
                                     static_cast<octomap::key_type>(base[1] | compact3(local >> 1)),
                                     static_cast<octomap::key_type>(base[2] | compact3(local >> 2)));
        fn(block_code | local, key, ((o >> b) & 1u) != 0);
      }
    }
  }
}

template <typename Fn>
void FrameVoxels::for_each_shadow(Fn&& fn) const {
  if (!shadow_) return;
  for (std::size_t rank = 0; rank < block_count_; ++rank) {
    const std::atomic<std::uint64_t>* words = shadow_.get() + rank * kBlockWords;
    const unsigned base[3] = {unsigned(block_coord_[0][rank]) << kBlockBits,
                              unsigned(block_coord_[1][rank]) << kBlockBits,
                              unsigned(block_coord_[2][rank]) << kBlockBits};
    for (std::size_t w = 0; w < kBlockWords; ++w) {
      std::uint64_t bits = words[w].load(std::memory_order_relaxed);
      while (bits != 0) {
        const unsigned b = static_cast<unsigned>(__builtin_ctzll(bits));
        bits &= bits - 1;
        const unsigned local = static_cast<unsigned>(w * 64 + b);
        fn(octomap::OcTreeKey(static_cast<octomap::key_type>(base[0] | compact3(local)),
                              static_cast<octomap::key_type>(base[1] | compact3(local >> 1)),
                              static_cast<octomap::key_type>(base[2] | compact3(local >> 2))));
      }
    }
  }
}

}  // namespace cgrasp::world::detail
