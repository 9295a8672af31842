// The Morton-ordered batch walk against OctoMap's own updateNode, key by key.
#include "octree_batch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "frame_voxels.hpp"

namespace cgrasp::world::detail {
namespace {

struct Update {
  std::uint64_t morton;
  octomap::OcTreeKey key;
  bool occupied;
};

// A frame: a dense free block (prunable), a scattered set of occupied keys inside it.
std::vector<Update> make_frame(std::mt19937& rng, unsigned base) {
  std::vector<Update> updates;
  std::uniform_int_distribution<int> coin(0, 9);
  for (unsigned x = 0; x < 24; ++x) {
    for (unsigned y = 0; y < 16; ++y) {
      for (unsigned z = 0; z < 8; ++z) {
        const octomap::OcTreeKey k(octomap::key_type(base + x), octomap::key_type(base + y),
                                   octomap::key_type(base + z));
        const int c = coin(rng);
        if (c == 0) continue;  // untouched this frame
        updates.push_back({morton_encode(k), k, c == 1});
      }
    }
  }
  std::sort(updates.begin(), updates.end(), [](const Update& a, const Update& b) { return a.morton < b.morton; });
  return updates;
}

void expect_same_values(const octomap::OcTree& a, const octomap::OcTree& b, unsigned base) {
  for (unsigned x = 0; x < 32; ++x) {
    for (unsigned y = 0; y < 32; ++y) {
      for (unsigned z = 0; z < 16; ++z) {
        const octomap::OcTreeKey k(octomap::key_type(base + x), octomap::key_type(base + y),
                                   octomap::key_type(base + z));
        const octomap::OcTreeNode* na = a.search(k);
        const octomap::OcTreeNode* nb = b.search(k);
        ASSERT_EQ(na == nullptr, nb == nullptr) << x << " " << y << " " << z;
        if (na != nullptr) {
          ASSERT_FLOAT_EQ(na->getLogOdds(), nb->getLogOdds()) << x << " " << y << " " << z;
        }
      }
    }
  }
}

TEST(OctreeBatch, MatchesUpdateNodeKeyByKeyOverManyFrames) {
  std::mt19937 rng(42);
  octomap::OcTree stock(0.02), ours(0.02);
  std::size_t inner = 0;
  const unsigned base = 32768 - 12;  // straddles the root's split on every axis
  for (int frame = 0; frame < 12; ++frame) {
    const std::vector<Update> updates = make_frame(rng, base);
    for (const Update& u : updates) stock.updateNode(u.key, u.occupied, /*lazy_eval=*/false);

    GrowthPredictor predictor(ours);
    for (const Update& u : updates) predictor.add(u.morton, u.occupied);
    const std::size_t before = ours.memoryUsage();
    BatchUpdater updater(ours, /*prune=*/true);
    for (const Update& u : updates) updater.add(u.morton, u.key, u.occupied);
    updater.finish();
    inner = std::size_t(std::int64_t(inner) + updater.inner_delta());
    const std::size_t after = ours.memoryUsage();
    EXPECT_EQ(octree_bytes(ours.size(), inner), after) << "frame " << frame;
    EXPECT_EQ(count_inner_nodes(ours), inner);
    EXPECT_LE(after, before + predictor.bytes()) << "frame " << frame;
    expect_same_values(stock, ours, base);
    if (HasFatalFailure()) return;
  }
  // Inner nodes hold the maximum of their children, as after updateInnerOccupancy().
  octomap::OcTree copy(ours);
  copy.updateInnerOccupancy();
  for (auto a = ours.begin_tree(), b = copy.begin_tree(); a != ours.end_tree(); ++a, ++b) {
    ASSERT_FLOAT_EQ(a->getLogOdds(), b->getLogOdds());
  }
}

TEST(OctreeBatch, PredictionIsExactWithoutPruning) {
  std::mt19937 rng(7);
  octomap::OcTree tree(0.01);
  std::size_t inner = 0;
  for (int frame = 0; frame < 5; ++frame) {
    const std::vector<Update> updates = make_frame(rng, 1000u + 5u * unsigned(frame));
    GrowthPredictor predictor(tree);
    for (const Update& u : updates) predictor.add(u.morton, u.occupied);
    const std::size_t before = tree.memoryUsage();
    BatchUpdater updater(tree, /*prune=*/false);
    for (const Update& u : updates) updater.add(u.morton, u.key, u.occupied);
    updater.finish();
    inner = std::size_t(std::int64_t(inner) + updater.inner_delta());
    EXPECT_EQ(tree.memoryUsage() - before, predictor.bytes()) << "frame " << frame;
    EXPECT_EQ(octree_bytes(tree.size(), inner), tree.memoryUsage());
  }
}

TEST(OctreeBatch, PredictsExpansionOfPrunedLeaves) {
  octomap::OcTree tree(0.05);
  // Saturate an 8^3 block free so it prunes to one leaf, then hit a voxel inside it.
  std::vector<Update> block;
  for (unsigned x = 0; x < 8; ++x)
    for (unsigned y = 0; y < 8; ++y)
      for (unsigned z = 0; z < 8; ++z) {
        const octomap::OcTreeKey k(octomap::key_type(32768 + x), octomap::key_type(32768 + y),
                                   octomap::key_type(32768 + z));
        block.push_back({morton_encode(k), k, false});
      }
  std::sort(block.begin(), block.end(), [](const Update& a, const Update& b) { return a.morton < b.morton; });
  for (int i = 0; i < 10; ++i) {
    BatchUpdater u(tree, true);
    for (const Update& b : block) u.add(b.morton, b.key, b.occupied);
    u.finish();
  }
  const std::size_t pruned_size = tree.size();
  // Free again: saturated, nothing changes and nothing is predicted.
  GrowthPredictor again(tree);
  for (const Update& b : block) again.add(b.morton, false);
  EXPECT_EQ(again.bytes(), 0u);
  // One occupied voxel: three expansions (8^3 leaf -> 4^3 -> 2^3 -> voxels) of 8 nodes each.
  GrowthPredictor hit(tree);
  hit.add(block[0].morton, true);
  const std::size_t before = tree.memoryUsage();
  BatchUpdater u(tree, true);
  u.add(block[0].morton, block[0].key, true);
  u.finish();
  EXPECT_EQ(tree.memoryUsage() - before, hit.bytes());
  EXPECT_EQ(tree.size(), pruned_size + 3 * 8);
  EXPECT_EQ(u.allocations(), 3u * 9u);
  // One hit on a saturated free voxel: clamping minimum plus the hit's log-odds.
  EXPECT_FLOAT_EQ(tree.search(block[0].key)->getLogOdds(), tree.getClampingThresMinLog() + tree.getProbHitLog());
  EXPECT_FLOAT_EQ(tree.search(block[1].key)->getLogOdds(), tree.getClampingThresMinLog());
}

}  // namespace
}  // namespace cgrasp::world::detail
