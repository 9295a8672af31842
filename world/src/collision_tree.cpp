#include "collision_tree.hpp"

#include <cmath>

#include "octree_batch.hpp"

namespace cgrasp::world::detail {
namespace {

using Node = octomap::OcTreeNode;
enum class Relation : std::uint8_t { kDisjoint, kPartial, kInside };

struct Cube {
  unsigned lo[3];
  unsigned size;  // voxels per edge
};

Relation relate(const Cube& c, const KeyBox& box) noexcept {
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    const unsigned hi = c.lo[a] + c.size - 1;
    if (hi < box.min[a] || c.lo[a] > box.max[a]) return Relation::kDisjoint;
    if (c.lo[a] < box.min[a] || hi > box.max[a]) inside = false;
  }
  return inside ? Relation::kInside : Relation::kPartial;
}

class Builder {
 public:
  Builder(const CollisionTreeSpec& spec, BuildableOcTree& out)
      : spec_(spec),
        map_(*spec.map),
        out_(out),
        resolution_(map_.getResolution()),
        occupied_log_odds_(map_.getOccupancyThresLog()),
        full_log_odds_(out.getClampingThresMaxLog()) {}

  Eigen::AlignedBox3d run() {
    Node* root = out_.ensure_root();
    const Cube all{{0, 0, 0}, 1u << kTreeDepth};
    const Node* src = map_.getRoot();
    Pending top{nullptr, 0, root};
    if (src == nullptr) {
      visit_children(nullptr, false, 0.0f, 0, all, top);
    } else if (!map_.nodeHasChildren(src)) {
      visit_children(nullptr, true, src->getLogOdds(), 0, all, top);
    } else {
      visit_children(src, false, 0.0f, 0, all, top);
    }
    // A root left without children would read as a pruned leaf to setNodeValue (add_shadows),
    // which expands it: its log-odds 0 (p = 0.5, occupied at the default threshold) would be
    // copied to every sibling cube along each shadow voxel's path, from 2 cm up to the map's
    // octants.
    out_.drop_empty_root();
    if (spec_.shadows != nullptr) add_shadows();
    Node* built = out_.getRoot();
    if (built != nullptr && out_.nodeHasChildren(built)) {
      if (!out_.pruneNode(built)) built->updateOccupancyChildren();
    }
    out_.drop_empty_root();
    return bounds_;
  }

 private:
  // The part of the cube excluded from collision: inside / partial / disjoint.
  Relation excluded(const Cube& c) const noexcept {
    Relation result = Relation::kDisjoint;
    if (spec_.target) {
      const Relation r = relate(c, *spec_.target);
      if (r == Relation::kInside) return r;
      if (r == Relation::kPartial) result = r;
    }
    if (spec_.capsules.empty()) return result;
    const Eigen::Vector3f lo = corner(c, 0u, 0u, 0u);
    const float edge = static_cast<float>(c.size * resolution_);
    const Eigen::Vector3f centre = lo + Eigen::Vector3f::Constant(edge / 2);
    const float half_diagonal = edge * 0.8660254f;
    for (const CapsuleF& cap : spec_.capsules) {
      const float d = std::sqrt(cap.distance_squared(centre));
      if (d > cap.radius + half_diagonal) continue;
      bool all_in = true;
      for (unsigned k = 0; k < 8 && all_in; ++k) {
        const Eigen::Vector3f p = lo + Eigen::Vector3f((k & 1) ? edge : 0, (k & 2) ? edge : 0, (k & 4) ? edge : 0);
        all_in = cap.distance_squared(p) <= cap.radius * cap.radius;
      }
      if (all_in) return Relation::kInside;
      result = Relation::kPartial;
    }
    return result;
  }

  Eigen::Vector3f corner(const Cube& c, unsigned dx, unsigned dy, unsigned dz) const noexcept {
    return Eigen::Vector3f(static_cast<float>((double(c.lo[0] + dx) - 32768.0) * resolution_),
                           static_cast<float>((double(c.lo[1] + dy) - 32768.0) * resolution_),
                           static_cast<float>((double(c.lo[2] + dz) - 32768.0) * resolution_));
  }

  bool voxel_excluded(const Cube& c) const noexcept {
    if (spec_.target && relate(c, *spec_.target) != Relation::kDisjoint) return true;
    if (spec_.capsules.empty()) return false;
    const Eigen::Vector3f centre = corner(c, 0u, 0u, 0u) + Eigen::Vector3f::Constant(float(resolution_ / 2));
    for (const CapsuleF& cap : spec_.capsules) {
      if (cap.distance_squared(centre) <= cap.radius * cap.radius) return true;
    }
    return false;
  }

  void add_bounds(const Cube& c) {
    bounds_.extend(Eigen::Vector3d((double(c.lo[0]) - 32768.0) * resolution_, (double(c.lo[1]) - 32768.0) * resolution_,
                                   (double(c.lo[2]) - 32768.0) * resolution_));
    bounds_.extend(Eigen::Vector3d((double(c.lo[0] + c.size) - 32768.0) * resolution_,
                                   (double(c.lo[1] + c.size) - 32768.0) * resolution_,
                                   (double(c.lo[2] + c.size) - 32768.0) * resolution_));
  }

  // The out-tree node of a cube, created only once something below it collides (OctoMap
  // cannot delete a node whose child array was allocated, so nothing is created speculatively).
  struct Pending {
    Pending* parent;
    unsigned child;
    Node* node;
  };
  Node* materialize(Pending& p) {
    if (p.node == nullptr) p.node = out_.createNodeChild(materialize(*p.parent), p.child);
    return p.node;
  }

  // src: the map's node for this cube (nullptr if the map has none, i.e. unknown, or if it is
  // covered by a leaf higher up: then leaf_above and its value apply). `here` is this cube's
  // place in the out-tree.
  void visit(const Node* src, bool leaf_above, float leaf_value, int depth, const Cube& c, Pending& here) {
    const bool is_leaf = leaf_above || (src != nullptr && !map_.nodeHasChildren(src));
    const float value = leaf_above ? leaf_value : (src != nullptr ? src->getLogOdds() : 0.0f);
    const bool unknown = !leaf_above && src == nullptr;
    const Relation ws = relate(c, spec_.workspace);
    // Nothing below can collide: free leaves, unknown outside the fill, inner nodes whose
    // maximum child is below the threshold when unknown does not count.
    if (unknown && (!spec_.unknown_occupied || ws == Relation::kDisjoint)) return;
    if (is_leaf && value < occupied_log_odds_) return;
    if (!is_leaf && !unknown && value < occupied_log_odds_ && (!spec_.unknown_occupied || ws == Relation::kDisjoint))
      return;
    Relation ex = excluded(c);
    if (ex == Relation::kInside) return;
    if (unknown && spec_.unknown_target) {
      // A single voxel is inside or disjoint, so a partial cube always descends to decide.
      const Relation shadow = relate(c, *spec_.unknown_target);
      if (shadow == Relation::kInside) return;
      if (shadow == Relation::kPartial) ex = Relation::kPartial;
    }
    const bool uniform = is_leaf || (unknown && ws == Relation::kInside);
    if (depth == kTreeDepth) {
      if (ex != Relation::kDisjoint && voxel_excluded(c)) return;
      make_full(here, c);
      return;
    }
    if (uniform && ex == Relation::kDisjoint) {
      make_full(here, c);
      return;
    }
    visit_children(is_leaf || unknown ? nullptr : src, is_leaf, value, depth, c, here);
    if (here.node != nullptr && !out_.pruneNode(here.node)) here.node->updateOccupancyChildren();
  }

  void visit_children(const Node* src, bool leaf_above, float leaf_value, int depth, const Cube& c, Pending& here) {
    const unsigned half = c.size / 2;
    for (unsigned i = 0; i < 8; ++i) {
      const Cube sub{{c.lo[0] + ((i & 1) ? half : 0), c.lo[1] + ((i & 2) ? half : 0), c.lo[2] + ((i & 4) ? half : 0)},
                     half};
      const Node* child_src = (src != nullptr && map_.nodeChildExists(src, i)) ? map_.getNodeChild(src, i) : nullptr;
      Pending child{&here, i, nullptr};
      visit(child_src, leaf_above, leaf_value, depth + 1, sub, child);
    }
  }

  // Shadow voxels the map has not observed since they were marked, minus the excluded regions.
  // The first pass left unknown space out (unknown_occupied is false under shadows), so each
  // lands in an empty part of the out-tree; inner values and pruning are redone once after.
  void add_shadows() {
    bool added = false;
    spec_.shadows->for_each_shadow([&](const octomap::OcTreeKey& key) {
      if (map_.search(key) != nullptr) return;
      const Cube c{{key[0], key[1], key[2]}, 1};
      if (spec_.unknown_target && relate(c, *spec_.unknown_target) != Relation::kDisjoint) return;
      if (voxel_excluded(c)) return;
      out_.setNodeValue(key, full_log_odds_, /*lazy_eval=*/true);
      add_bounds(c);
      added = true;
    });
    if (!added) return;
    out_.updateInnerOccupancy();
    out_.prune();
  }

  // The cube collides as a whole: a leaf at its depth.
  void make_full(Pending& here, const Cube& c) {
    materialize(here)->setLogOdds(full_log_odds_);
    add_bounds(c);
  }

  const CollisionTreeSpec& spec_;
  const octomap::OcTree& map_;
  BuildableOcTree& out_;
  double resolution_;
  float occupied_log_odds_;
  float full_log_odds_;
  Eigen::AlignedBox3d bounds_;  // default-constructed: empty
};

void extend_occupied(const octomap::OcTree& map, const Node* node, unsigned lo0, unsigned lo1, unsigned lo2,
                     unsigned size, Eigen::AlignedBox3d& bounds) {
  if (node->getLogOdds() < map.getOccupancyThresLog()) return;  // inner value = max of children
  if (!map.nodeHasChildren(node)) {
    const double r = map.getResolution();
    bounds.extend(Eigen::Vector3d((lo0 - 32768.0) * r, (lo1 - 32768.0) * r, (lo2 - 32768.0) * r));
    bounds.extend(Eigen::Vector3d((lo0 + size - 32768.0) * r, (lo1 + size - 32768.0) * r, (lo2 + size - 32768.0) * r));
    return;
  }
  const unsigned half = size / 2;
  for (unsigned i = 0; i < 8; ++i) {
    if (!map.nodeChildExists(node, i)) continue;
    extend_occupied(map, map.getNodeChild(node, i), lo0 + ((i & 1) ? half : 0), lo1 + ((i & 2) ? half : 0),
                    lo2 + ((i & 4) ? half : 0), half, bounds);
  }
}

}  // namespace

Eigen::AlignedBox3d build_collision_tree(const CollisionTreeSpec& spec, BuildableOcTree& out) {
  return Builder(spec, out).run();
}

Eigen::AlignedBox3d occupied_bounds(const octomap::OcTree& map) {
  Eigen::AlignedBox3d bounds;
  if (map.getRoot() != nullptr) extend_occupied(map, map.getRoot(), 0, 0, 0, 1u << kTreeDepth, bounds);
  return bounds;
}

}  // namespace cgrasp::world::detail
