#include "octree_batch.hpp"

#include <algorithm>

namespace cgrasp::world::detail {
namespace {

using Node = octomap::OcTreeNode;

std::size_t count_inner_recursive(const octomap::OcTree& tree, const Node* node) noexcept {
  if (!tree.nodeHasChildren(node)) return 0;
  std::size_t inner = 1;
  for (unsigned i = 0; i < 8; ++i) {
    if (tree.nodeChildExists(node, i)) inner += count_inner_recursive(tree, tree.getNodeChild(node, i));
  }
  return inner;
}

}  // namespace

std::size_t octree_bytes(std::size_t nodes, std::size_t inner) noexcept {
  return sizeof(octomap::OcTreeBaseImpl<Node, octomap::AbstractOccupancyOcTree>) + nodes * kNodeBytes +
         inner * kChildArrayBytes;
}

std::size_t count_inner_nodes(const octomap::OcTree& tree) noexcept {
  return tree.getRoot() == nullptr ? 0 : count_inner_recursive(tree, tree.getRoot());
}

GrowthPredictor::GrowthPredictor(const octomap::OcTree& tree) noexcept : tree_(tree) {}

bool GrowthPredictor::saturated(float log_odds, bool occupied) const noexcept {
  return occupied ? log_odds >= tree_.getClampingThresMaxLog() : log_odds <= tree_.getClampingThresMinLog();
}

void GrowthPredictor::add(std::uint64_t morton, bool occupied) noexcept {
  int d = 0;
  if (top_ < 0) {
    const Node* root = tree_.getRoot();
    if (root == nullptr) {
      bytes_ += kNodeBytes;
      path_[0] = Level{nullptr, 0.0f, Kind::kNew, false};
    } else {
      path_[0] = Level{root, root->getLogOdds(), Kind::kReal, tree_.nodeHasChildren(root)};
    }
  } else {
    d = std::min(top_, shared_depth(previous_, morton));
  }
  previous_ = morton;
  for (; d < kTreeDepth; ++d) {
    Level& level = path_[d];
    Level& next = path_[d + 1];
    const unsigned c = child_digit(morton, d);
    if (level.kind == Kind::kNew) {
      if (!level.has_children) bytes_ += kChildArrayBytes;
      level.has_children = true;
      bytes_ += kNodeBytes;
      next = Level{nullptr, 0.0f, Kind::kNew, false};
    } else if (level.kind == Kind::kReal && tree_.nodeHasChildren(level.real)) {
      if (tree_.nodeChildExists(level.real, c)) {
        const Node* child = tree_.getNodeChild(level.real, c);
        next = Level{child, child->getLogOdds(), Kind::kReal, tree_.nodeHasChildren(child)};
      } else {
        bytes_ += kNodeBytes;
        next = Level{nullptr, 0.0f, Kind::kNew, false};
      }
    } else {
      // A leaf above the maximum depth (pruned, or made by an expansion in this frame):
      // saturated in the update's direction means no change, else it is expanded.
      if (!level.has_children) {
        if (saturated(level.log_odds, occupied)) {
          top_ = d;
          return;
        }
        bytes_ += 8 * kNodeBytes + kChildArrayBytes;
        level.has_children = true;
      }
      next = Level{nullptr, level.log_odds, Kind::kExpandedLeaf, false};
    }
  }
  top_ = kTreeDepth;
}

BatchUpdater::BatchUpdater(octomap::OcTree& tree, bool prune) noexcept
    : tree_(tree), prune_(prune), hit_log_odds_(tree.getProbHitLog()), miss_log_odds_(tree.getProbMissLog()) {}

void BatchUpdater::finalize(Node* node) {
  if (!tree_.nodeHasChildren(node)) return;
  if (prune_ && tree_.pruneNode(node)) {
    --inner_delta_;
  } else {
    node->updateOccupancyChildren();
  }
}

void BatchUpdater::close_levels_below(int depth) {
  for (int level = std::min(top_, kTreeDepth - 1); level > depth; --level) finalize(path_[level]);
  top_ = std::min(top_, depth);
}

void BatchUpdater::add(std::uint64_t morton, const octomap::OcTreeKey& key, bool occupied) {
  int d = 0;
  if (top_ < 0) {
    if (tree_.getRoot() == nullptr) {
      // OctoMap creates the root only inside its own update; let it, then take its path.
      tree_.updateNode(key, occupied, /*lazy_eval=*/true);
      Node* node = tree_.getRoot();
      path_[0] = node;
      for (int level = 0; level < kTreeDepth; ++level) {
        node = tree_.getNodeChild(node, child_digit(morton, level));
        path_[level + 1] = node;
      }
      inner_delta_ += kTreeDepth;
      allocations_ += 1 + 2 * kTreeDepth;  // the root, then a child array and a node per level
      top_ = kTreeDepth;
      previous_ = morton;
      return;
    }
    path_[0] = tree_.getRoot();
  } else {
    close_levels_below(shared_depth(previous_, morton));
    d = top_;
  }
  previous_ = morton;
  bool created = false;
  for (; d < kTreeDepth; ++d) {
    Node* node = path_[d];
    const unsigned c = child_digit(morton, d);
    Node* child = nullptr;
    if (created) {
      child = tree_.createNodeChild(node, c);
      ++inner_delta_;
      allocations_ += 2;  // node's child array and the child
    } else if (!tree_.nodeHasChildren(node)) {
      const float lo = node->getLogOdds();
      if (occupied ? lo >= tree_.getClampingThresMaxLog() : lo <= tree_.getClampingThresMinLog()) {
        top_ = d;  // saturated pruned leaf: updateNode returns early here too
        return;
      }
      tree_.expandNode(node);
      ++inner_delta_;
      allocations_ += 9;  // a child array and eight children
      child = tree_.getNodeChild(node, c);
    } else if (tree_.nodeChildExists(node, c)) {
      child = tree_.getNodeChild(node, c);
    } else {
      child = tree_.createNodeChild(node, c);
      ++allocations_;
      created = true;
    }
    path_[d + 1] = child;
  }
  tree_.updateNodeLogOdds(path_[kTreeDepth], occupied ? hit_log_odds_ : miss_log_odds_);
  top_ = kTreeDepth;
}

void BatchUpdater::finish() {
  if (top_ < 0) return;
  close_levels_below(-1);  // every level on the path, the root included
}

}  // namespace cgrasp::world::detail
