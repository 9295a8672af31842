// Applying one frame's voxel updates to an octomap::OcTree in a single ordered walk.
//
// Keys arrive in ascending Morton order (FrameVoxels::for_each), which is the tree's depth-first
// order, so consecutive keys share their path from the root down to the depth where their
// codes first differ. Both walkers keep that path and only descend the part that changes:
// each touched node is visited once per frame instead of twice per key (search + recursion)
// as in OcTree::updateNode.
//
// BatchUpdater reproduces updateNode(key, occupied, lazy_eval = false) key by key: the
// clamping early-out on leaves already saturated in the update's direction, expansion of
// pruned leaves, inner nodes set to the maximum of their children and pruned when collapsible
// as the walk leaves them. GrowthPredictor walks the same keys without touching the tree and
// returns the bytes the update could add under OctoMap's memoryUsage() formula (a node per
// created child, a child-pointer array per node that gains children); pruning is ignored, so
// it is an upper bound and exact when nothing prunes.
// Real-time safety: no allocation besides the octree's own nodes (BatchUpdater only).
#pragma once

#include <cstddef>
#include <cstdint>

#include <octomap/OcTree.h>

namespace cgrasp::world::detail {

inline constexpr int kTreeDepth = 16;
inline constexpr std::size_t kNodeBytes = sizeof(octomap::OcTreeNode);
inline constexpr std::size_t kChildArrayBytes = sizeof(octomap::OcTreeNode* [8]);

[[nodiscard]] inline unsigned child_digit(std::uint64_t morton, int depth) noexcept {
  return static_cast<unsigned>(morton >> (3 * (kTreeDepth - 1 - depth))) & 7u;
}
// Depth of the deepest node two different codes share (0 = only the root).
[[nodiscard]] inline int shared_depth(std::uint64_t a, std::uint64_t b) noexcept {
  const int high_bit = 63 - __builtin_clzll(a ^ b);
  return kTreeDepth - 1 - high_bit / 3;
}

// OctoMap's memoryUsage() formula for a tree with `nodes` nodes of which `inner` have children.
[[nodiscard]] std::size_t octree_bytes(std::size_t nodes, std::size_t inner) noexcept;
// Number of nodes with children (one traversal; after loads and other bulk edits).
[[nodiscard]] std::size_t count_inner_nodes(const octomap::OcTree& tree) noexcept;

class GrowthPredictor {
 public:
  explicit GrowthPredictor(const octomap::OcTree& tree) noexcept;
  void add(std::uint64_t morton, bool occupied) noexcept;
  [[nodiscard]] std::size_t bytes() const noexcept { return bytes_; }

 private:
  enum class Kind : std::uint8_t { kReal, kNew, kExpandedLeaf };
  struct Level {
    const octomap::OcTreeNode* real = nullptr;  // kReal
    float log_odds = 0.0f;                      // kExpandedLeaf (and real leaves)
    Kind kind = Kind::kReal;
    bool has_children = false;  // children exist or were (virtually) made
  };
  bool saturated(float log_odds, bool occupied) const noexcept;

  const octomap::OcTree& tree_;
  Level path_[kTreeDepth + 1];
  int top_ = -1;  // deepest valid level of path_, -1 before the first key
  std::uint64_t previous_ = 0;
  std::size_t bytes_ = 0;
};

class BatchUpdater {
 public:
  BatchUpdater(octomap::OcTree& tree, bool prune) noexcept;
  void add(std::uint64_t morton, const octomap::OcTreeKey& key, bool occupied);
  // Finalizes the inner nodes still on the path; call once after the last add().
  void finish();
  // Change in the number of nodes with children since construction.
  [[nodiscard]] std::int64_t inner_delta() const noexcept { return inner_delta_; }
  // Heap allocations the octree made for this batch (nodes and child-pointer arrays).
  [[nodiscard]] std::uint64_t allocations() const noexcept { return allocations_; }

 private:
  void close_levels_below(int depth);
  void finalize(octomap::OcTreeNode* node);

  octomap::OcTree& tree_;
  bool prune_;
  float hit_log_odds_, miss_log_odds_;
  octomap::OcTreeNode* path_[kTreeDepth + 1] = {};
  int top_ = -1;
  std::uint64_t previous_ = 0;
  std::int64_t inner_delta_ = 0;
  std::uint64_t allocations_ = 0;
};

}  // namespace cgrasp::world::detail
