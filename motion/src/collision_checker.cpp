#include "cgrasp/motion/collision_checker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <octomap/OcTree.h>

#include "cgrasp/lib/invariant.hpp"
#include "cgrasp/world/octree_collision_view.hpp"
#include "clearance_grid.hpp"
#include "exact_geometry.hpp"
#include "mesh_tree.hpp"

namespace cgrasp::motion {

const char* to_string(StateVerdict v) noexcept {
  switch (v) {
    case StateVerdict::kFree: return "free";
    case StateVerdict::kNotFinite: return "not finite";
    case StateVerdict::kOutsideLimits: return "outside the joint limits";
    case StateVerdict::kSelfCollision: return "in self-collision";
    case StateVerdict::kStaticObstacle: return "against a static obstacle";
    case StateVerdict::kOctree: return "against the map";
  }
  return "unknown";
}

namespace {

// Bodies per arm; per-check scratch lives on the stack in arrays of this size.
constexpr int kMaxBodies = 32;
constexpr std::size_t kMaxSelfPairs = kMaxBodies * (kMaxBodies - 1) / 2;
// Obstacles per packet pass of the box cull (CollisionChecker::Impl::first_object_hit).
constexpr std::size_t kObjectLanes = 8;
// octomap's key space: 16 levels below the root.
constexpr int kTreeDepth = 16;

struct StaticObstacle {
  CollisionObject object;
  detail::Obb obb;  // the box, or the cylinder's, sphere's or mesh's bounding box
  Eigen::AlignedBox3d aabb_W;
  std::shared_ptr<fcl::CollisionGeometry<double>> geometry;
  std::shared_ptr<const detail::MeshTree> mesh;  // kMesh: its triangles in O
  lib::Isometry3 X_OW = lib::Isometry3::Identity();
};

// A mesh obstacle against a capsule, a box in W (the shape taken into the mesh's frame).
bool mesh_capsule_overlap(const StaticObstacle& o, const detail::Capsule& c) noexcept {
  return o.mesh->capsule_overlap({o.X_OW * c.a, o.X_OW * c.b, c.radius_m});
}
bool mesh_obb_overlap(const StaticObstacle& o, const detail::Obb& box) noexcept {
  return o.mesh->obb_overlap({o.X_OW * box.center, o.X_OW.linear() * box.R, box.half_m});
}

// A body posed in W for one check.
struct PosedBody {
  detail::Capsule capsule;
  detail::Obb box;
  lib::Vector3 core_a;  // the body's clearance core in W (a capsule's own segment)
  lib::Vector3 core_b;
  lib::Vector3 lo;  // world AABB
  lib::Vector3 hi;
};

bool aabb_overlap(const lib::Vector3& lo1, const lib::Vector3& hi1, const lib::Vector3& lo2,
                  const lib::Vector3& hi2) noexcept {
  return (lo1.array() <= hi2.array()).all() && (lo2.array() <= hi1.array()).all();
}

// Distance between two axis-aligned boxes (0 when they overlap): a lower bound on the distance
// between any shapes inside them.
double aabb_gap(const lib::Vector3& lo1, const lib::Vector3& hi1, const lib::Vector3& lo2,
                const lib::Vector3& hi2) noexcept {
  return (lo2 - hi1).cwiseMax(lo1 - hi2).cwiseMax(0.0).norm();
}

// Rounding allowance (m) taken off every distance bound of free_stretch.
constexpr double kBoundSlack_m = 1e-9;

// An attached body's shape posed in W for one check, grown by grow_m.
struct PosedShape {
  CollisionObject::Shape shape = CollisionObject::Shape::kBox;
  detail::Obb obb;            // the box, or the cylinder's or the sphere's bounding box
  detail::Cylinder cylinder;  // kCylinder
  double radius_m = 0.0;      // kSphere
  lib::Vector3 lo;            // world AABB
  lib::Vector3 hi;
};

PosedShape pose_shape(const CollisionObject& o, const lib::Isometry3& X_WO, double grow_m) noexcept {
  PosedShape s;
  s.shape = o.shape;
  const lib::Vector3 c = X_WO.translation();
  switch (o.shape) {
    case CollisionObject::Shape::kBox: s.obb = {c, X_WO.linear(), 0.5 * o.size_m.array() + grow_m}; break;
    case CollisionObject::Shape::kCylinder:
      s.cylinder = {c, X_WO.linear().col(2), o.radius_m + grow_m, 0.5 * o.length_m + grow_m};
      s.obb = {c, X_WO.linear(), lib::Vector3(s.cylinder.radius_m, s.cylinder.radius_m, s.cylinder.half_length_m)};
      break;
    case CollisionObject::Shape::kSphere:
      s.radius_m = o.radius_m + grow_m;
      s.obb = {c, lib::Matrix3::Identity(), lib::Vector3::Constant(s.radius_m)};
      break;
    case CollisionObject::Shape::kMesh: {  // AttachedBody::validate refuses meshes: their box
      const Eigen::AlignedBox3d local = o.local_bounds_O();
      s.shape = CollisionObject::Shape::kBox;
      s.obb = {X_WO * local.center(), X_WO.linear(), 0.5 * local.sizes().array() + grow_m};
      break;
    }
  }
  const lib::Vector3 extent = s.obb.R.cwiseAbs() * s.obb.half_m;
  s.lo = s.obb.center - extent;
  s.hi = s.obb.center + extent;
  return s;
}

bool shape_obb_overlap(const PosedShape& s, const detail::Obb& box) noexcept {
  switch (s.shape) {
    case CollisionObject::Shape::kMesh:  // posed as its box (pose_shape)
    case CollisionObject::Shape::kBox: return detail::obb_obb_overlap(s.obb, box);
    case CollisionObject::Shape::kSphere: return detail::obb_sphere_overlap(box, s.obb.center, s.radius_m);
    case CollisionObject::Shape::kCylinder: return detail::obb_cylinder_overlap(box, s.cylinder);
  }
  return true;
}

bool shape_capsule_overlap(const PosedShape& s, const detail::Capsule& capsule) noexcept {
  switch (s.shape) {
    case CollisionObject::Shape::kMesh:  // posed as its box (pose_shape)
    case CollisionObject::Shape::kBox: return detail::capsule_obb_overlap(capsule, s.obb);
    case CollisionObject::Shape::kSphere: return detail::capsule_sphere_overlap(capsule, s.obb.center, s.radius_m);
    case CollisionObject::Shape::kCylinder: return detail::capsule_cylinder_overlap(capsule, s.cylinder);
  }
  return true;
}

// Against a collision object of the scene. A cylinder against a cylinder or a mesh is tested
// by the attached one's bounding box (conservative: no cylinder-cylinder or cylinder-triangle
// test here).
bool shape_object_overlap(const PosedShape& s, const StaticObstacle& obstacle) noexcept {
  const CollisionObject& o = obstacle.object;
  const detail::Obb& o_obb = obstacle.obb;
  switch (o.shape) {
    case CollisionObject::Shape::kMesh:
      return s.shape == CollisionObject::Shape::kSphere
                 ? mesh_capsule_overlap(obstacle, detail::Capsule{s.obb.center, s.obb.center, s.radius_m})
                 : mesh_obb_overlap(obstacle, s.obb);
    case CollisionObject::Shape::kBox: return shape_obb_overlap(s, o_obb);
    case CollisionObject::Shape::kSphere:  // a ball is a capsule of no length
      return shape_capsule_overlap(s, detail::Capsule{o_obb.center, o_obb.center, o.radius_m});
    case CollisionObject::Shape::kCylinder: {
      const detail::Cylinder cylinder{o.X_WO.translation(), o.X_WO.linear().col(2), o.radius_m, 0.5 * o.length_m};
      if (s.shape == CollisionObject::Shape::kSphere) {
        return detail::capsule_cylinder_overlap(detail::Capsule{s.obb.center, s.obb.center, s.radius_m}, cylinder);
      }
      return detail::obb_cylinder_overlap(s.obb, cylinder);
    }
  }
  return true;
}

// One octree as the checks read it: the tight box of its occupied cubes, and the occupied
// nodes at one depth (cells of cell_m, aligned with the octree) in a dense grid over that box,
// so a body's descent starts near the leaves instead of at the root (null where nothing below
// is occupied). Built at init time; read-only after.
struct OctreeIndex {
  OctreeObstacles world;
  bool present = false;  // false: nothing of this octree collides
  float occupied_log_odds = 0.0f;
  double resolution_m = 0.0;
  lib::Vector3 occupied_lo;
  lib::Vector3 occupied_hi;
  std::vector<const octomap::OcTreeNode*> grid;
  Eigen::Vector3i grid_origin = Eigen::Vector3i::Zero();  // cell index of grid[0]
  Eigen::Vector3i grid_size = Eigen::Vector3i::Zero();
  double cell_m = 0.0;

  // An octree without occupied bounds holds nothing that collides (present stays false).
  static lib::Result<OctreeIndex> build(OctreeObstacles obstacles) {
    OctreeIndex index;
    if (obstacles.octree && !obstacles.occupied_bounds_W.isEmpty()) {
      if (!obstacles.geometry) {
        return lib::make_error(lib::ErrorCode::kInvalidArgument, "octree given without its fcl::OcTree geometry");
      }
      index.present = true;
      index.occupied_log_odds = obstacles.octree->getOccupancyThresLog();
      index.resolution_m = obstacles.octree->getResolution();
      index.occupied_lo = obstacles.occupied_bounds_W.min();
      index.occupied_hi = obstacles.occupied_bounds_W.max();
    }
    index.world = std::move(obstacles);
    if (index.present) index.build_grid();
    return index;
  }

  // Whether a box lo..hi can meet an occupied cube (the bounds' cull).
  [[nodiscard]] bool bounds_meet(const lib::Vector3& lo, const lib::Vector3& hi) const noexcept {
    return present && aabb_overlap(lo, hi, occupied_lo, occupied_hi);
  }

  void build_grid() {
    const octomap::OcTree& tree = *world.octree;
    // Cells of 8 leaves (16 cm at 2 cm), coarser when the bounds would need over 2^20 cells.
    int depth = kTreeDepth - 3;
    for (;; --depth) {
      cell_m = resolution_m * static_cast<double>(1 << (kTreeDepth - depth));
      const Eigen::Vector3i lo = (occupied_lo / cell_m).array().floor().cast<int>();
      const Eigen::Vector3i hi = (occupied_hi / cell_m).array().floor().cast<int>();
      grid_origin = lo;
      grid_size = hi - lo + Eigen::Vector3i::Ones();
      if (double(grid_size.x()) * grid_size.y() * grid_size.z() <= double(1 << 20) || depth == 1) break;
    }
    grid.assign(std::size_t(grid_size.x()) * grid_size.y() * grid_size.z(), nullptr);
    for (auto it = tree.begin_leafs(depth); it != tree.end_leafs(); ++it) {
      if (it->getLogOdds() < occupied_log_odds) continue;
      const double h = 0.5 * it.getSize();
      const lib::Vector3 c(it.getX(), it.getY(), it.getZ());
      // A pruned leaf above the grid depth covers several cells; each cell then tests its own
      // part of that cube, which together are exactly the cube.
      const Eigen::Vector3i lo = ((c.array() - h + 0.25 * cell_m) / cell_m).floor().cast<int>();
      const Eigen::Vector3i hi = ((c.array() + h - 0.25 * cell_m) / cell_m).floor().cast<int>();
      for (int x = std::max(lo.x(), grid_origin.x()); x <= std::min(hi.x(), grid_origin.x() + grid_size.x() - 1); ++x) {
        for (int y = std::max(lo.y(), grid_origin.y()); y <= std::min(hi.y(), grid_origin.y() + grid_size.y() - 1);
             ++y) {
          for (int z = std::max(lo.z(), grid_origin.z()); z <= std::min(hi.z(), grid_origin.z() + grid_size.z() - 1);
               ++z) {
            grid[cell_index(x - grid_origin.x(), y - grid_origin.y(), z - grid_origin.z())] = &*it;
          }
        }
      }
    }
  }
  [[nodiscard]] std::size_t cell_index(int x, int y, int z) const noexcept {
    return (std::size_t(z) * grid_size.y() + y) * grid_size.x() + x;
  }

  // Descent of the octomap tree below one grid cell, pruning subtrees that are not occupied or
  // that the body does not touch. An explicit stack (7 siblings per level at most) keeps it
  // allocation-free.
  // hits(lo, hi): whether the shape (inside the box body_lo..body_hi) meets that cube.
  template <typename HitsCube>
  bool subtree_hits(const lib::Vector3& body_lo, const lib::Vector3& body_hi, const HitsCube& hits,
                    const octomap::OcTreeNode* root, const lib::Vector3& root_center, double root_half) const noexcept {
    using Node = octomap::OcTreeNode;
    struct Entry {
      const Node* node;
      lib::Vector3 center;
      double half_m;
    };
    const octomap::OcTree& tree = *world.octree;
    std::array<Entry, kTreeDepth * 8 + 1> stack;
    int top = 0;
    stack[top++] = {root, root_center, root_half};
    while (top > 0) {
      const Entry e = stack[--top];
      if (e.node->getLogOdds() < occupied_log_odds) continue;  // inner value = max of children
      const lib::Vector3 lo = e.center.array() - e.half_m;
      const lib::Vector3 hi = e.center.array() + e.half_m;
      if (!aabb_overlap(lo, hi, body_lo, body_hi)) continue;
      if (!hits(lo, hi)) continue;
      if (!tree.nodeHasChildren(e.node)) return true;  // an occupied leaf the body touches
      const double child_half = 0.5 * e.half_m;
      for (unsigned c = 0; c < 8; ++c) {
        if (!tree.nodeChildExists(e.node, c)) continue;
        const lib::Vector3 offset((c & 1) ? child_half : -child_half, (c & 2) ? child_half : -child_half,
                                  (c & 4) ? child_half : -child_half);
        stack[top++] = {tree.getNodeChild(e.node, c), e.center + offset, child_half};
      }
    }
    return false;
  }

  template <typename HitsCube>
  bool octree_hits(const lib::Vector3& body_lo, const lib::Vector3& body_hi, const HitsCube& hits) const noexcept {
    const Eigen::Vector3i lo = ((body_lo / cell_m).array().floor().cast<int>() - grid_origin.array()).max(0);
    const Eigen::Vector3i hi =
        ((body_hi / cell_m).array().floor().cast<int>() - grid_origin.array()).min(grid_size.array() - 1);
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const octomap::OcTreeNode* node = grid[cell_index(x, y, z)];
          if (node == nullptr) continue;
          const lib::Vector3 center =
              (Eigen::Vector3i(x, y, z) + grid_origin).cast<double>().array() * cell_m + 0.5 * cell_m;
          if (subtree_hits(body_lo, body_hi, hits, node, center, 0.5 * cell_m)) return true;
        }
      }
    }
    return false;
  }
};

}  // namespace

struct CollisionChecker::Impl {
  RobotModel robot;
  CollisionModel model;
  OctreeIndex map;  // the arm's octree
  // The attached bodies' octree (set_attached_octree), and what describe() calls it; without
  // it they take map.
  std::optional<OctreeIndex> attached_map;
  std::string attached_map_name;
  [[nodiscard]] const OctreeIndex& attached_octree() const noexcept { return attached_map ? *attached_map : map; }
  std::vector<std::shared_ptr<fcl::CollisionGeometry<double>>> body_geometry;  // padded
  JointVector sweep_radius_m = JointVector::Zero();                            // max over bodies of body_sweep_m
  std::vector<JointVector> body_sweep_m;                                       // per body, per joint

  // Per body and joint j: a bound on the distance of any point of the (padded) body from joint
  // j's axis, in every configuration (0 for joints that do not move it). Joint j turns about
  // the z axis of L(j-1), which is fixed in L(j) (turning about an axis leaves it in place):
  // for a body on link j the distance is the body's own farthest distance from that line (at
  // a capsule's end points plus its radius, at a box's corners: distance to a line is convex).
  // For a body on link k > j: the distance of L(j)'s origin from the line, plus the link
  // origins' fixed distances (DH: sqrt(a^2 + d^2)) from L(j) to L(k), plus the body's farthest
  // point from L(k)'s origin.
  // Per joint j: a bound on the distance from joint j's axis of the given points of link
  // `link` (grown by grow), in every configuration (0 for joints that do not move the link).
  // Joint j turns about the z axis of L(j-1), which is fixed in L(j) (turning about an axis
  // leaves it in place): for points on link j the bound is their own farthest distance from
  // that line (distance to a line is convex, so the extreme points suffice). For a link k > j:
  // the distance of L(j)'s origin from the line, plus the link origins' fixed distances (DH:
  // sqrt(a^2 + d^2)) from L(j) to L(k), plus the farthest point from L(k)'s origin.
  JointVector axis_distance_bounds(const LinkPoses& X_BL, int link, const std::vector<lib::Vector3>& points,
                                   double grow) const {
    std::array<double, kNumLinkFrames> step{};  // |L(k-1) L(k)|
    for (int k = 1; k < kNumLinkFrames; ++k) step[k] = (X_BL[k - 1].inverse() * X_BL[k]).translation().norm();
    double reach = 0.0;  // farthest point from L(link)'s origin
    for (const lib::Vector3& p : points) reach = std::max(reach, p.norm() + grow);
    JointVector r = JointVector::Zero();
    for (int j = 1; j <= link; ++j) {
      // Joint j's axis in L(j): through p0 along u.
      const lib::Isometry3 X_j_jm1 = (X_BL[j - 1].inverse() * X_BL[j]).inverse();
      const lib::Vector3 p0 = X_j_jm1.translation();
      const lib::Vector3 u = X_j_jm1.linear().col(2);
      const auto line_distance = [&](const lib::Vector3& p_Lj) {
        const lib::Vector3 d = p_Lj - p0;
        return (d - d.dot(u) * u).norm();
      };
      double bound = 0.0;
      if (link == j) {
        for (const lib::Vector3& p : points) bound = std::max(bound, line_distance(p) + grow);
      } else {
        bound = line_distance(lib::Vector3::Zero()) + reach;
        for (int k = j + 1; k <= link; ++k) bound += step[k];
      }
      r[j - 1] = bound;
    }
    return r;
  }

  // Sweep radii (every body point, radius included) and the clearance cores with their rates.
  void compute_sweep_radii() {
    LinkPoses X_BL;
    robot.link_poses(JointVector::Zero(), X_BL);
    body_sweep_m.assign(model.bodies.size(), JointVector::Zero());
    core.assign(model.bodies.size(), Core{});
    core_a_L.assign(model.bodies.size(), lib::Vector3::Zero());
    core_b_L.assign(model.bodies.size(), lib::Vector3::Zero());
    core_rate_m.assign(model.bodies.size(), JointVector::Zero());
    sweep_radius_m.setZero();
    const double pad = model.padding_m;
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
      const CollisionBody& b = model.bodies[i];
      // The body's extreme points in L(link) (capsule: end points, grown by the radius).
      std::vector<lib::Vector3> points;
      double grow = 0.0;
      Core& c = core[i];
      if (b.shape == CollisionBody::Shape::kCapsule) {
        c.a_S = lib::Vector3(0, 0, -0.5 * b.length_m);
        c.b_S = lib::Vector3(0, 0, 0.5 * b.length_m);
        c.radius_m = b.radius_m + pad;
        points = {b.X_LS * c.a_S, b.X_LS * c.b_S};
        grow = c.radius_m;
      } else {
        const lib::Vector3 h = 0.5 * b.size_m.array() + pad;
        for (int k = 0; k < 8; ++k) {
          points.push_back(b.X_LS *
                           lib::Vector3((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z()));
        }
        // Bounding capsule: the segment through the longest axis, the other two half-sizes'
        // hypotenuse as radius.
        int axis = 0;
        h.maxCoeff(&axis);
        c.a_S = -h[axis] * lib::Vector3::Unit(axis);
        c.b_S = h[axis] * lib::Vector3::Unit(axis);
        c.radius_m = std::sqrt(h.squaredNorm() - h[axis] * h[axis]);
      }
      core_a_L[i] = b.X_LS * c.a_S;
      core_b_L[i] = b.X_LS * c.b_S;
      body_sweep_m[i] = axis_distance_bounds(X_BL, b.link, points, grow);
      sweep_radius_m = sweep_radius_m.cwiseMax(body_sweep_m[i]);
      core_rate_m[i] = axis_distance_bounds(X_BL, b.link, {b.X_LS * c.a_S, b.X_LS * c.b_S}, 0.0);
    }
    // A pair moves relative to itself only through the joints between its two links; the first
    // of them turns about an axis fixed in the lower link, and if that link's core lies on the
    // axis (a solid of revolution about it) that joint cannot change the pair's distance.
    // Pieces of each core (fractions dense towards both ends, where a body meets its
    // neighbours), each with its own rate: a pair that the whole core's rate limits is
    // re-bounded piece by piece (the part near a joint moves slowly).
    piece_rate_m.assign(model.bodies.size(), {});
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
      const CollisionBody& b = model.bodies[i];
      for (int p = 0; p < kPieces; ++p) {
        const lib::Vector3 a_L = b.X_LS * piece_point(i, p);
        const lib::Vector3 b_L = b.X_LS * piece_point(i, p + 1);
        piece_rate_m[i][static_cast<std::size_t>(p)] = axis_distance_bounds(X_BL, b.link, {a_L, b_L}, 0.0);
      }
    }
    pair_rate_m.assign(model.self_pairs.size(), JointVector::Zero());
    pair_mask.assign(model.self_pairs.size(), JointVector::Zero());
    pair_high.assign(model.self_pairs.size(), 0);
    for (std::size_t k = 0; k < model.self_pairs.size(); ++k) {
      auto [lo, hi] = model.self_pairs[k];
      if (model.bodies[lo].link > model.bodies[hi].link) std::swap(lo, hi);
      const int lo_link = model.bodies[lo].link;
      JointVector mask = JointVector::Ones();
      for (int j = 1; j <= lo_link; ++j) mask[j - 1] = 0.0;
      const CollisionBody& low = model.bodies[lo];
      const lib::Vector3 a_L = low.X_LS * core[lo].a_S;
      const lib::Vector3 b_L = low.X_LS * core[lo].b_S;
      const bool on_axis = a_L.head<2>().norm() <= 1e-12 && b_L.head<2>().norm() <= 1e-12;
      if (on_axis && lo_link < kNumJoints) mask[lo_link] = 0.0;
      pair_mask[k] = mask;
      pair_high[k] = hi;
      pair_rate_m[k] = core_rate_m[hi].cwiseProduct(mask);
    }
  }

  static constexpr int kPieces = 8;
  // Point p of 0..kPieces along body i's core (shape frame).
  [[nodiscard]] lib::Vector3 piece_point(std::size_t i, int p) const noexcept {
    return core[i].a_S + (core[i].b_S - core[i].a_S) * kPieceAt[static_cast<std::size_t>(p)];
  }
  static constexpr std::array<double, kPieces + 1> kPieceAt = {0.0,     1.0 / 16, 1.0 / 8,   1.0 / 4, 1.0 / 2,
                                                               3.0 / 4, 7.0 / 8,  15.0 / 16, 1.0};

  // A body's clearance core: a segment (shape frame) and radius enclosing the body.
  struct Core {
    lib::Vector3 a_S = lib::Vector3::Zero();
    lib::Vector3 b_S = lib::Vector3::Zero();
    double radius_m = 0.0;
  };
  std::vector<Core> core;
  std::vector<lib::Vector3> core_a_L;  // per body: its core's ends in its link frame
  std::vector<lib::Vector3> core_b_L;
  std::vector<JointVector> core_rate_m;                  // per body, per joint: how fast its core moves (m/rad)
  std::vector<JointVector> pair_rate_m;                  // per self pair: how fast the pair can close (m/rad)
  std::vector<JointVector> pair_mask;                    // per self pair: 1 for the joints that move it, else 0
  std::vector<int> pair_high;                            // per self pair: the body on the higher link
  std::vector<std::array<JointVector, 8>> piece_rate_m;  // per body, per core piece
  detail::ClearanceGrid clearance;

  // True when the clearance grid proves body i clear of every occupied leaf.
  bool octree_clear_by_bounds(int i, const PosedBody& p) const noexcept {
    if (clearance.empty()) return false;
    const Core& c = core[static_cast<std::size_t>(i)];
    // Jumps may stop a micrometre above what the answer needs.
    return clearance.segment_bound_m(p.core_a, p.core_b, c.radius_m + 1e-6) - c.radius_m > kBoundSlack_m;
  }

  std::vector<StaticObstacle> obstacles;
  // The obstacles' world boxes as arrays (structure of arrays, padded to kObjectLanes with
  // boxes at infinity), so one body's gaps to all of them are a few packet operations.
  std::array<std::vector<double, Eigen::aligned_allocator<double>>, 3> object_lo;
  std::array<std::vector<double, Eigen::aligned_allocator<double>>, 3> object_hi;

  void add_object_box(const Eigen::AlignedBox3d& box_W) {
    const std::size_t k = obstacles.size() - 1;
    if (k % kObjectLanes == 0) {
      for (int a = 0; a < 3; ++a) {
        object_lo[a].resize(k + kObjectLanes, std::numeric_limits<double>::infinity());
        object_hi[a].resize(k + kObjectLanes, -std::numeric_limits<double>::infinity());
      }
    }
    for (int a = 0; a < 3; ++a) {
      object_lo[a][k] = box_W.min()[a];
      object_hi[a][k] = box_W.max()[a];
    }
  }

  // The first obstacle that body i touches, or -1: the body's box gaps to every obstacle's box
  // in chunks of kObjectLanes, then the exact test where a gap is not positive.
  int first_object_hit(int i, const PosedBody& p) const noexcept {
    using Chunk = Eigen::Array<double, kObjectLanes, 1>;
    using Map = Eigen::Map<const Chunk, Eigen::Aligned16>;
    const std::size_t count = obstacles.size();
    for (std::size_t base = 0; base < count; base += kObjectLanes) {
      Chunk gap = (Map(&object_lo[0][base]) - p.hi.x()).max(p.lo.x() - Map(&object_hi[0][base]));
      gap = gap.max(Map(&object_lo[1][base]) - p.hi.y()).max(p.lo.y() - Map(&object_hi[1][base]));
      gap = gap.max(Map(&object_lo[2][base]) - p.hi.z()).max(p.lo.z() - Map(&object_hi[2][base]));
      if (gap.minCoeff() > 0.0) continue;
      for (std::size_t k = base; k < std::min(count, base + kObjectLanes); ++k) {
        if (gap[static_cast<Eigen::Index>(k - base)] <= 0.0 && static_collides(i, p, obstacles[k])) {
          return static_cast<int>(k);
        }
      }
    }
    return -1;
  }
  // Attached bodies (attached_body.hpp) with what the checks need of them.
  struct Attached {
    AttachedBody body;
    std::array<bool, kMaxBodies> allowed{};                    // per arm body: contact allowed
    JointVector sweep_m = JointVector::Zero();                 // as body_sweep_m, for the attached shape
    std::shared_ptr<fcl::CollisionGeometry<double>> geometry;  // padded, for the plain FCL baseline
  };
  std::vector<Attached> attached;

  // sweep_radius_m over the arm's bodies and the attached ones.
  void update_sweep_radius() noexcept {
    sweep_radius_m.setZero();
    for (const JointVector& s : body_sweep_m) sweep_radius_m = sweep_radius_m.cwiseMax(s);
    for (const Attached& a : attached) sweep_radius_m = sweep_radius_m.cwiseMax(a.sweep_m);
  }

  // The first contact of an attached body: an arm body it may not touch, a collision object,
  // the octree. extra_m[n + k] grows attached body k (n arm bodies; null: none).
  CheckResult check_attached(const JointVector& q, const double* extra_m,
                             const std::array<PosedBody, kMaxBodies>& posed) const noexcept {
    LinkPoses X_WL;
    robot.link_poses(q, X_WL, robot.X_WB());
    const std::size_t n = model.bodies.size();
    for (std::size_t k = 0; k < attached.size(); ++k) {
      const Attached& a = attached[k];
      const double grow = model.padding_m + (extra_m != nullptr ? extra_m[n + k] : 0.0);
      const PosedShape s = pose_shape(a.body.object, X_WL[static_cast<std::size_t>(a.body.link)] * a.body.X_LO, grow);
      const int index = static_cast<int>(k);
      for (std::size_t i = 0; i < n; ++i) {
        if (a.allowed[i] || !aabb_overlap(s.lo, s.hi, posed[i].lo, posed[i].hi)) continue;
        const bool hit = model.bodies[i].shape == CollisionBody::Shape::kCapsule
                             ? shape_capsule_overlap(s, posed[i].capsule)
                             : shape_obb_overlap(s, posed[i].box);
        if (hit) return {StateVerdict::kSelfCollision, static_cast<int>(i), -1, index};
      }
      for (std::size_t o = 0; o < obstacles.size(); ++o) {
        const StaticObstacle& obstacle = obstacles[o];
        if (aabb_overlap(s.lo, s.hi, obstacle.aabb_W.min(), obstacle.aabb_W.max()) &&
            shape_object_overlap(s, obstacle)) {
          return {StateVerdict::kStaticObstacle, -1, static_cast<int>(o), index};
        }
      }
      const auto hits_cube = [&s](const lib::Vector3& lo, const lib::Vector3& hi) {
        return shape_obb_overlap(s, detail::Obb{0.5 * (lo + hi), lib::Matrix3::Identity(), 0.5 * (hi - lo)});
      };
      const OctreeIndex& octree = attached_octree();
      if (a.body.check_octree && octree.bounds_meet(s.lo, s.hi) && octree.octree_hits(s.lo, s.hi, hits_cube)) {
        return {StateVerdict::kOctree, -1, -1, index};
      }
    }
    return {};
  }

  mutable std::atomic<std::uint64_t> checks{0};  // atomics: safe to bump from const checks
  mutable std::atomic<std::uint64_t> collisions{0};

  Impl(RobotModel r, CollisionModel m) : robot(std::move(r)), model(std::move(m)) {}

  // The check with body i grown by extra_m[i] (null: the model's own geometry).
  CheckResult check(const JointVector& q, const double* extra_m) const noexcept;

  // extra_m[i] grows body i beyond the model's padding (margin checks; null: none).
  void pose_bodies(const JointVector& q, const double* extra_m,
                   std::array<PosedBody, kMaxBodies>& posed) const noexcept {
    LinkPoses X_WL;
    robot.link_poses(q, X_WL, robot.X_WB());
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
      const double pad = model.padding_m + (extra_m != nullptr ? extra_m[i] : 0.0);
      const CollisionBody& b = model.bodies[i];
      PosedBody& p = posed[i];
      const lib::Isometry3& X_WL_i = X_WL[b.link];
      p.core_a = X_WL_i * core_a_L[i];
      p.core_b = X_WL_i * core_b_L[i];
      if (b.shape == CollisionBody::Shape::kCapsule) {
        p.capsule = {p.core_a, p.core_b, b.radius_m + pad};
        p.lo = p.capsule.a.cwiseMin(p.capsule.b).array() - p.capsule.radius_m;
        p.hi = p.capsule.a.cwiseMax(p.capsule.b).array() + p.capsule.radius_m;
      } else {
        p.box = {X_WL_i * b.X_LS.translation(), X_WL_i.linear() * b.X_LS.linear(), 0.5 * b.size_m.array() + pad};
        const lib::Vector3 extent = p.box.R.cwiseAbs() * p.box.half_m;
        p.lo = p.box.center - extent;
        p.hi = p.box.center + extent;
      }
    }
  }

  bool body_hits_aabb(int i, const PosedBody& p, const lib::Vector3& lo, const lib::Vector3& hi) const noexcept {
    return model.bodies[i].shape == CollisionBody::Shape::kCapsule ? detail::capsule_aabb_overlap(p.capsule, lo, hi)
                                                                   : detail::obb_aabb_overlap(p.box, lo, hi);
  }

  bool self_pair_collides(int i, int j, const PosedBody& a, const PosedBody& b) const noexcept {
    const bool ca = model.bodies[i].shape == CollisionBody::Shape::kCapsule;
    const bool cb = model.bodies[j].shape == CollisionBody::Shape::kCapsule;
    if (!aabb_overlap(a.lo, a.hi, b.lo, b.hi)) return false;
    if (ca && cb) return detail::capsule_capsule_overlap(a.capsule, b.capsule);
    if (ca) return detail::capsule_obb_overlap(a.capsule, b.box);
    if (cb) return detail::capsule_obb_overlap(b.capsule, a.box);
    return detail::obb_obb_overlap(a.box, b.box);
  }

  bool static_collides(int i, const PosedBody& p, const StaticObstacle& o) const noexcept {
    if (!aabb_overlap(p.lo, p.hi, o.aabb_W.min(), o.aabb_W.max())) return false;
    const bool capsule = model.bodies[i].shape == CollisionBody::Shape::kCapsule;
    if (o.object.shape == CollisionObject::Shape::kMesh) {
      return capsule ? mesh_capsule_overlap(o, p.capsule) : mesh_obb_overlap(o, p.box);
    }
    if (o.object.shape == CollisionObject::Shape::kBox) {
      return capsule ? detail::capsule_obb_overlap(p.capsule, o.obb) : detail::obb_obb_overlap(p.box, o.obb);
    }
    if (o.object.shape == CollisionObject::Shape::kSphere) {
      return capsule ? detail::capsule_sphere_overlap(p.capsule, o.obb.center, o.object.radius_m)
                     : detail::obb_sphere_overlap(p.box, o.obb.center, o.object.radius_m);
    }
    // Cylinders: our certificate GJK (FCL's allocates per call).
    const detail::Cylinder cylinder{o.object.X_WO.translation(), o.object.X_WO.linear().col(2), o.object.radius_m,
                                    0.5 * o.object.length_m};
    return capsule ? detail::capsule_cylinder_overlap(p.capsule, cylinder)
                   : detail::obb_cylinder_overlap(p.box, cylinder);
  }

  bool octree_collides(int i, const PosedBody& p) const noexcept {
    return map.octree_hits(
        p.lo, p.hi, [&](const lib::Vector3& lo, const lib::Vector3& hi) { return body_hits_aabb(i, p, lo, hi); });
  }
};

CollisionChecker::CollisionChecker(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;
CollisionChecker::~CollisionChecker() = default;

namespace {

// A primitive's shape grown by pad_m as FCL holds it, as pose_shape grows it: a collision
// object's own (pad 0) or an attached body's padded one. Meshes are not primitives (add_object
// builds their BVH; AttachedBody::validate refuses them).
std::shared_ptr<fcl::CollisionGeometry<double>> primitive_geometry(const CollisionObject& o, double pad_m) {
  switch (o.shape) {
    case CollisionObject::Shape::kCylinder:
      return std::make_shared<fcl::Cylinder<double>>(o.radius_m + pad_m, o.length_m + 2.0 * pad_m);
    case CollisionObject::Shape::kSphere: return std::make_shared<fcl::Sphere<double>>(o.radius_m + pad_m);
    case CollisionObject::Shape::kBox:
    case CollisionObject::Shape::kMesh: break;
  }
  return std::make_shared<fcl::Box<double>>(o.size_m + lib::Vector3::Constant(2.0 * pad_m));
}

// What the checker needs of a view (nothing for a null or empty one).
OctreeObstacles obstacles_of(const std::shared_ptr<const world::OctreeCollisionView>& view) {
  OctreeObstacles obstacles;
  if (view && !view->empty()) {
    obstacles.octree = view->octree;
    obstacles.geometry = view->geometry;
    obstacles.occupied_bounds_W = view->occupied_bounds_W;
  }
  return obstacles;
}

}  // namespace

lib::Result<CollisionChecker> CollisionChecker::create(const RobotModel& robot, const CollisionModel& model,
                                                       const std::shared_ptr<const world::OctreeCollisionView>& view) {
  return create(robot, model, obstacles_of(view));
}

lib::Result<CollisionChecker> CollisionChecker::create(const RobotModel& robot, const CollisionModel& model,
                                                       OctreeObstacles world) {
  if (model.bodies.empty() || model.bodies.size() > static_cast<std::size_t>(kMaxBodies)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "collision model has %zu bodies, need 1..%d",
                           model.bodies.size(), kMaxBodies);
  }
  auto impl = std::make_unique<Impl>(robot, model);
  CGRASP_ASSIGN_OR_RETURN(impl->map, OctreeIndex::build(std::move(world)));
  impl->compute_sweep_radii();
  for (const CollisionBody& b : impl->model.bodies) {
    const double pad = impl->model.padding_m;
    if (b.shape == CollisionBody::Shape::kCapsule) {
      impl->body_geometry.push_back(std::make_shared<fcl::Capsule<double>>(b.radius_m + pad, b.length_m));
    } else {
      impl->body_geometry.push_back(std::make_shared<fcl::Box<double>>(b.size_m + lib::Vector3::Constant(2.0 * pad)));
    }
  }
  return CollisionChecker(std::move(impl));
}

lib::Status CollisionChecker::add_object(const CollisionObject& object) {
  CGRASP_RETURN_IF_ERROR(object.validate());
  StaticObstacle o;
  o.object = object;
  const lib::Isometry3& X_WO = object.X_WO;
  switch (object.shape) {
    case CollisionObject::Shape::kBox:
      o.obb = {X_WO.translation(), X_WO.linear(), 0.5 * object.size_m};
      o.geometry = primitive_geometry(object, 0.0);
      break;
    case CollisionObject::Shape::kCylinder:
      o.obb = {X_WO.translation(), X_WO.linear(),
               lib::Vector3(object.radius_m, object.radius_m, 0.5 * object.length_m)};
      o.geometry = primitive_geometry(object, 0.0);
      break;
    case CollisionObject::Shape::kSphere:
      o.obb = {X_WO.translation(), lib::Matrix3::Identity(), lib::Vector3::Constant(object.radius_m)};
      o.geometry = primitive_geometry(object, 0.0);
      break;
    case CollisionObject::Shape::kMesh: {
      const Eigen::AlignedBox3d local = object.local_bounds_O();
      o.obb = {X_WO * local.center(), X_WO.linear(), 0.5 * local.sizes()};
      o.mesh = std::make_shared<const detail::MeshTree>(detail::MeshTree::build(*object.mesh));
      o.X_OW = X_WO.inverse();
      // The plain FCL baseline: the triangles in a tree of OBB-RSS volumes.
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSS<double>>>();
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(object.mesh->triangles.size());
      for (const auto& t : object.mesh->triangles) triangles.emplace_back(t[0], t[1], t[2]);
      if (bvh->beginModel() != fcl::BVH_OK || bvh->addSubModel(object.mesh->vertices_O, triangles) != fcl::BVH_OK ||
          bvh->endModel() != fcl::BVH_OK) {
        return lib::make_error(lib::ErrorCode::kInternal, "collision object '%s': FCL refused its mesh",
                               object.name.c_str());
      }
      o.geometry = std::move(bvh);
      break;
    }
  }
  const lib::Vector3 extent = o.obb.R.cwiseAbs() * o.obb.half_m;
  o.aabb_W = Eigen::AlignedBox3d(o.obb.center - extent, o.obb.center + extent);
  impl_->obstacles.push_back(std::move(o));
  impl_->add_object_box(impl_->obstacles.back().aabb_W);
  return lib::Status::ok_status();
}

lib::Status CollisionChecker::add_static_box(const lib::Isometry3& X_WO, const lib::Vector3& size_m) {
  return add_object(CollisionObject::box("box " + std::to_string(impl_->obstacles.size()), X_WO, size_m));
}

lib::Status CollisionChecker::add_static_cylinder(const lib::Isometry3& X_WO, double radius_m, double length_m) {
  return add_object(
      CollisionObject::cylinder("cylinder " + std::to_string(impl_->obstacles.size()), X_WO, radius_m, length_m));
}

lib::Status CollisionChecker::set_attached_octree(const std::shared_ptr<const world::OctreeCollisionView>& view,
                                                  std::string name) {
  return set_attached_octree(obstacles_of(view), std::move(name));
}

lib::Status CollisionChecker::set_attached_octree(OctreeObstacles octree, std::string name) {
  if (name.empty()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "the attached bodies' octree needs a name for the reasons");
  }
  CGRASP_ASSIGN_OR_RETURN(OctreeIndex index, OctreeIndex::build(std::move(octree)));
  impl_->attached_map = std::move(index);
  impl_->attached_map_name = std::move(name);
  return lib::Status::ok_status();
}

const std::string& CollisionChecker::attached_octree_name() const noexcept { return impl_->attached_map_name; }

const CollisionObject& CollisionChecker::object(std::size_t k) const noexcept {
  CGRASP_INVARIANT(k < impl_->obstacles.size(), "collision object index out of range");
  return impl_->obstacles[k].object;
}

std::size_t CollisionChecker::static_obstacle_count() const noexcept { return impl_->obstacles.size(); }

lib::Status CollisionChecker::attach(const AttachedBody& body) {
  Impl& m = *impl_;
  CGRASP_RETURN_IF_ERROR(body.validate(m.model));
  const auto same_name = [&body](const Impl::Attached& a) { return a.body.object.name == body.object.name; };
  const auto existing = std::find_if(m.attached.begin(), m.attached.end(), same_name);
  const std::size_t count = m.model.bodies.size() + m.attached.size() + (existing == m.attached.end() ? 1 : 0);
  if (count > static_cast<std::size_t>(kMaxBodies)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "attached body '%s': the checker holds at most %d bodies",
                           body.object.name.c_str(), kMaxBodies);
  }
  Impl::Attached a;
  a.body = body;
  for (const std::string& name : body.allowed_contacts) a.allowed[static_cast<std::size_t>(m.model.find(name))] = true;
  // The corners of the shape's bounding box on the link bound how far it moves per joint.
  const PosedShape s = pose_shape(body.object, body.X_LO, m.model.padding_m);
  std::vector<lib::Vector3> corners;
  corners.reserve(8);
  const lib::Vector3 h = s.obb.half_m;
  for (int k = 0; k < 8; ++k) {
    corners.push_back(s.obb.center + s.obb.R * lib::Vector3((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(),
                                                            (k & 4) ? h.z() : -h.z()));
  }
  LinkPoses X_BL;
  m.robot.link_poses(JointVector::Zero(), X_BL);
  a.sweep_m = m.axis_distance_bounds(X_BL, body.link, corners, 0.0);
  a.geometry = primitive_geometry(body.object, m.model.padding_m);
  if (existing != m.attached.end()) {
    *existing = std::move(a);
  } else {
    m.attached.push_back(std::move(a));
  }
  m.update_sweep_radius();
  return lib::Status::ok_status();
}

lib::Result<CollisionObject> CollisionChecker::detach(std::string_view name, const JointVector& q) {
  Impl& m = *impl_;
  const auto found = std::find_if(m.attached.begin(), m.attached.end(),
                                  [name](const Impl::Attached& a) { return a.body.object.name == name; });
  if (found == m.attached.end()) {
    return lib::make_error(lib::ErrorCode::kNotFound, "detach: no attached body '%.*s'",
                           static_cast<int>(std::min<std::size_t>(name.size(), 64)), name.data());
  }
  if (!q.allFinite()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "detach '%s': the joint state is not finite",
                           found->body.object.name.c_str());
  }
  CollisionObject placed = found->body.in_world(m.robot, q);
  CGRASP_RETURN_IF_ERROR(add_object(placed));
  m.attached.erase(found);
  m.update_sweep_radius();
  return placed;
}

std::size_t CollisionChecker::attached_count() const noexcept { return impl_->attached.size(); }

const AttachedBody& CollisionChecker::attached(std::size_t k) const noexcept {
  CGRASP_INVARIANT(k < impl_->attached.size(), "attached body index out of range");
  return impl_->attached[k].body;
}

std::string describe(const CollisionChecker& checker, const CheckResult& result) {
  if (result.free()) return to_string(result.verdict);
  const std::vector<CollisionBody>& bodies = checker.model().bodies;
  const auto body_name = [&bodies](int i) { return bodies[static_cast<std::size_t>(i)].name; };
  std::string s = result.attached >= 0
                      ? "attached '" + checker.attached(static_cast<std::size_t>(result.attached)).object.name + "'"
                  : result.body >= 0 ? body_name(result.body)
                                     : std::string("the arm");
  s += ' ';
  s += to_string(result.verdict);
  const int with = result.attached >= 0 ? result.body : result.other;
  if (result.verdict == StateVerdict::kSelfCollision && with >= 0) s += " with " + body_name(with);
  if (result.verdict == StateVerdict::kStaticObstacle && result.other >= 0) {
    s += " '" + checker.object(static_cast<std::size_t>(result.other)).name + "'";
  }
  if (result.verdict == StateVerdict::kOctree && result.attached >= 0 && !checker.attached_octree_name().empty()) {
    s += " (" + checker.attached_octree_name() + ")";
  }
  return s;
}

CheckResult CollisionChecker::check(const JointVector& q) const noexcept { return impl_->check(q, nullptr); }

bool CollisionChecker::is_free_within(const JointVector& q, const JointVector& reach_rad) const noexcept {
  if (!reach_rad.allFinite() || reach_rad.minCoeff() < 0.0) return false;
  std::array<double, kMaxBodies> extra;
  const std::size_t n = impl_->body_sweep_m.size();
  for (std::size_t i = 0; i < n; ++i) extra[i] = impl_->body_sweep_m[i].dot(reach_rad);
  for (std::size_t k = 0; k < impl_->attached.size(); ++k) extra[n + k] = impl_->attached[k].sweep_m.dot(reach_rad);
  return impl_->check(q, extra.data()).free();
}

JointVector CollisionChecker::sweep_radius_m() const noexcept { return impl_->sweep_radius_m; }

double CollisionChecker::displacement_bound_m(const JointVector& a, const JointVector& b) const noexcept {
  return impl_->sweep_radius_m.dot((b - a).cwiseAbs());
}

CheckResult CollisionChecker::Impl::check(const JointVector& q, const double* extra_m) const noexcept {
  const Impl& m = *this;
  m.checks.fetch_add(1, std::memory_order_relaxed);
  CheckResult r;
  if (!q.allFinite()) {
    r.verdict = StateVerdict::kNotFinite;
  } else if (!m.robot.limits().contains(q)) {
    r.verdict = StateVerdict::kOutsideLimits;
  } else {
    std::array<PosedBody, kMaxBodies> posed;
    m.pose_bodies(q, extra_m, posed);
    const int n = static_cast<int>(m.model.bodies.size());
    // Self pairs first (a few AABB and segment tests, far cheaper than an octree descent), then
    // the world, proximal bodies first: the faster order on uniform states
    // (bench_motion_collision; the figures are in docs/benchmarks.md).
    // Both culls first compute every box gap without a branch (most pairs are apart, and a
    // branch per pair mispredicts), then test exactly only where the boxes meet.
    const std::size_t pairs = m.model.self_pairs.size();
    std::array<double, kMaxSelfPairs> pair_gap;
    for (std::size_t k = 0; k < pairs; ++k) {
      const PosedBody& a = posed[m.model.self_pairs[k].first];
      const PosedBody& b = posed[m.model.self_pairs[k].second];
      pair_gap[k] = (b.lo - a.hi).cwiseMax(a.lo - b.hi).maxCoeff();
    }
    for (std::size_t k = 0; k < pairs && r.free(); ++k) {
      if (pair_gap[k] > 0.0) continue;
      const auto [i, j] = m.model.self_pairs[k];
      if (m.self_pair_collides(i, j, posed[i], posed[j])) r = {StateVerdict::kSelfCollision, i, j};
    }
    for (int i = 0; i < n && r.free(); ++i) {
      if (!m.model.bodies[i].check_world) continue;
      const int hit = m.first_object_hit(i, posed[i]);
      if (hit >= 0) r = {StateVerdict::kStaticObstacle, i, hit};
      if (r.free() && m.map.bounds_meet(posed[i].lo, posed[i].hi) &&
          (extra_m != nullptr || !m.octree_clear_by_bounds(i, posed[i])) && m.octree_collides(i, posed[i])) {
        r = {StateVerdict::kOctree, i, -1};
      }
    }
    if (r.free() && !m.attached.empty()) r = m.check_attached(q, extra_m, posed);
  }
  if (!r.free()) m.collisions.fetch_add(1, std::memory_order_relaxed);
  return r;
}

bool CollisionChecker::is_valid(const JointVector& q) const noexcept { return check(q).free(); }

bool CollisionChecker::build_clearance(double min_cell_m, double margin_m, std::size_t max_cells) {
  Impl& m = *impl_;
  if (!m.map.present) return false;
  return m.clearance.build(*m.map.world.octree, m.map.occupied_log_odds, m.map.occupied_lo, m.map.occupied_hi,
                           min_cell_m, margin_m, max_cells);
}

bool CollisionChecker::has_clearance() const noexcept { return !impl_->clearance.empty(); }

// One function of about 100 lines on purpose: the world loop and the self-pair loop share the
// running tau and exact_only, and each bound is skipped by what the earlier ones already
// limited (the world first, distal bodies first), so split into steps they would pass both
// back and forth at every pair.
double CollisionChecker::free_stretch(const JointVector& q, const JointVector& delta_rad, double cap,
                                      double floor) const noexcept {
  const Impl& m = *impl_;
  // No stretch bounds for attached bodies: the exact verdict alone.
  if (!m.attached.empty()) return m.check(q, nullptr).free() ? 0.0 : -1.0;
  m.checks.fetch_add(1, std::memory_order_relaxed);
  const auto collided = [&m]() {
    m.collisions.fetch_add(1, std::memory_order_relaxed);
    return -1.0;
  };
  if (!q.allFinite() || !m.robot.limits().contains(q)) return collided();
  if (!delta_rad.allFinite() || !(cap >= 0.0)) cap = 0.0;
  std::array<PosedBody, kMaxBodies> posed;
  m.pose_bodies(q, nullptr, posed);
  const JointVector speed = delta_rad.cwiseAbs();
  double tau = cap;
  // Below the floor a stretch is not wanted: the rest is the exact check alone.
  bool exact_only = !(tau >= floor) || tau <= 0.0;
  // A distance bound d (m) against a closing rate (m per unit t) limits tau to d / rate.
  const auto limit = [&](double d, double rate) {
    if (rate > 0.0) tau = std::min(tau, std::max(0.0, d - kBoundSlack_m) / rate);
    if (tau < floor || tau <= 0.0) exact_only = true;
  };
  const auto core_a = [&](int i) -> const lib::Vector3& { return posed[i].core_a; };
  const auto core_b = [&](int i) -> const lib::Vector3& { return posed[i].core_b; };
  // The world first, distal bodies first: the gripper meets obstacles first and, moving
  // fastest, limits tau most, so what follows needs less of a bound (the grid jumps further,
  // most pairs pass on their boxes' gap).
  const int n = static_cast<int>(m.model.bodies.size());
  for (int i = n - 1; i >= 0; --i) {
    if (!m.model.bodies[i].check_world) continue;
    const PosedBody& p = posed[i];
    const double rate = m.core_rate_m[static_cast<std::size_t>(i)].dot(speed);
    for (std::size_t k = 0; k < m.obstacles.size(); ++k) {
      const StaticObstacle& o = m.obstacles[k];
      if (aabb_overlap(p.lo, p.hi, o.aabb_W.min(), o.aabb_W.max())) {
        if (m.static_collides(i, p, o)) return collided();
        limit(0.0, rate);
      } else if (!exact_only) {
        limit(aabb_gap(p.lo, p.hi, o.aabb_W.min(), o.aabb_W.max()), rate);
      }
    }
    if (!m.map.present) continue;
    const bool boxes_meet = m.map.bounds_meet(p.lo, p.hi);
    if (exact_only) {
      if (boxes_meet && !m.octree_clear_by_bounds(i, p) && m.octree_collides(i, p)) return collided();
      continue;
    }
    double d = boxes_meet ? 0.0 : aabb_gap(p.lo, p.hi, m.map.occupied_lo, m.map.occupied_hi);
    if (!boxes_meet && rate * tau <= d - kBoundSlack_m) continue;
    if (!m.clearance.empty()) {
      const double radius = m.core[static_cast<std::size_t>(i)].radius_m;
      // A bound past what keeps tau is not needed: the grid may stop refining there.
      d = std::max(d, m.clearance.segment_bound_m(core_a(i), core_b(i), radius + rate * tau + 1e-6) - radius);
    }
    if (d <= kBoundSlack_m) {
      if (boxes_meet && m.octree_collides(i, p)) return collided();
      d = 0.0;
    }
    limit(d, rate);
  }
  // Self pairs.
  for (std::size_t k = 0; k < m.model.self_pairs.size(); ++k) {
    const auto [i, j] = m.model.self_pairs[k];
    const PosedBody& a = posed[i];
    const PosedBody& b = posed[j];
    const bool boxes_meet = aabb_overlap(a.lo, a.hi, b.lo, b.hi);
    if (exact_only) {
      if (boxes_meet && m.self_pair_collides(i, j, a, b)) return collided();
      continue;
    }
    const double rate = m.pair_rate_m[k].dot(speed);
    double d = boxes_meet ? 0.0 : aabb_gap(a.lo, a.hi, b.lo, b.hi);
    if (!boxes_meet && rate * tau <= d - kBoundSlack_m) continue;  // cannot limit tau
    const double cores = std::sqrt(detail::segment_segment_distance_sq(core_a(i), core_b(i), core_a(j), core_b(j))) -
                         m.core[static_cast<std::size_t>(i)].radius_m - m.core[static_cast<std::size_t>(j)].radius_m;
    d = std::max(d, cores);
    if (d <= kBoundSlack_m) {
      if (boxes_meet && m.self_pair_collides(i, j, a, b)) return collided();
      d = 0.0;
    }
    if (rate > 0.0 && d > kBoundSlack_m && (d - kBoundSlack_m) / rate < tau) {
      // This pair limits tau: bound it piece by piece along the higher link's core.
      const int high = m.pair_high[k];
      const int low = high == i ? j : i;
      const auto hs = static_cast<std::size_t>(high);
      const double radii = m.core[hs].radius_m + m.core[static_cast<std::size_t>(low)].radius_m;
      const lib::Vector3 la = core_a(low);
      const lib::Vector3 lb = core_b(low);
      double pieces = std::numeric_limits<double>::infinity();
      // Piece points along the core in W (the core is a segment, so they are its affine images).
      const auto piece_W = [&](int p) {
        return lib::Vector3(core_a(high) + (core_b(high) - core_a(high)) * Impl::kPieceAt[static_cast<std::size_t>(p)]);
      };
      lib::Vector3 from = piece_W(0);
      for (int p = 0; p < Impl::kPieces && pieces > (d - kBoundSlack_m) / rate; ++p) {
        const lib::Vector3 to = piece_W(p + 1);
        const double dp = std::sqrt(detail::segment_segment_distance_sq(from, to, la, lb)) - radii - kBoundSlack_m;
        const double rp = m.piece_rate_m[hs][static_cast<std::size_t>(p)].cwiseProduct(m.pair_mask[k]).dot(speed);
        if (dp <= 0.0)
          pieces = 0.0;
        else if (rp > 0.0)
          pieces = std::min(pieces, dp / rp);
        from = to;
      }
      if (pieces > (d - kBoundSlack_m) / rate) {
        limit(pieces * rate + kBoundSlack_m, rate);
        continue;
      }
    }
    limit(d, rate);
  }
  return exact_only ? 0.0 : tau;
}

CheckResult CollisionChecker::check_plain_fcl(const JointVector& q) const {
  const Impl& m = *impl_;
  if (!q.allFinite()) return {StateVerdict::kNotFinite, -1, -1};
  if (!m.robot.limits().contains(q)) return {StateVerdict::kOutsideLimits, -1, -1};
  LinkPoses X_BL;
  m.robot.link_poses(q, X_BL);
  const int n = static_cast<int>(m.model.bodies.size());
  std::vector<fcl::Transform3<double>> X_WS(n);
  for (int i = 0; i < n; ++i) {
    X_WS[i] = m.robot.X_WB() * X_BL[m.model.bodies[i].link] * m.model.bodies[i].X_LS;
  }
  const fcl::CollisionRequest<double> request;
  const auto collide = [&](const fcl::CollisionGeometry<double>* a, const fcl::Transform3<double>& Xa,
                           const fcl::CollisionGeometry<double>* b, const fcl::Transform3<double>& Xb) {
    fcl::CollisionResult<double> result;
    return fcl::collide(a, Xa, b, Xb, request, result) > 0;
  };
  for (const auto& [i, j] : m.model.self_pairs) {
    if (collide(m.body_geometry[i].get(), X_WS[i], m.body_geometry[j].get(), X_WS[j])) {
      return {StateVerdict::kSelfCollision, i, j};
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!m.model.bodies[i].check_world) continue;
    for (std::size_t k = 0; k < m.obstacles.size(); ++k) {
      if (collide(m.body_geometry[i].get(), X_WS[i], m.obstacles[k].geometry.get(), m.obstacles[k].object.X_WO)) {
        return {StateVerdict::kStaticObstacle, i, static_cast<int>(k)};
      }
    }
    if (m.map.present &&
        collide(m.body_geometry[i].get(), X_WS[i], m.map.world.geometry.get(), fcl::Transform3<double>::Identity())) {
      return {StateVerdict::kOctree, i, -1};
    }
  }
  // Attached bodies: the arm's bodies they may not touch, the objects, their octree.
  const OctreeIndex& attached_octree = m.attached_octree();
  for (std::size_t k = 0; k < m.attached.size(); ++k) {
    const Impl::Attached& a = m.attached[k];
    const int index = static_cast<int>(k);
    const fcl::Transform3<double> X_WO = m.robot.X_WB() * X_BL[static_cast<std::size_t>(a.body.link)] * a.body.X_LO;
    for (int i = 0; i < n; ++i) {
      if (!a.allowed[static_cast<std::size_t>(i)] &&
          collide(a.geometry.get(), X_WO, m.body_geometry[i].get(), X_WS[i])) {
        return {StateVerdict::kSelfCollision, i, -1, index};
      }
    }
    for (std::size_t o = 0; o < m.obstacles.size(); ++o) {
      if (collide(a.geometry.get(), X_WO, m.obstacles[o].geometry.get(), m.obstacles[o].object.X_WO)) {
        return {StateVerdict::kStaticObstacle, -1, static_cast<int>(o), index};
      }
    }
    if (a.body.check_octree && attached_octree.present &&
        collide(a.geometry.get(), X_WO, attached_octree.world.geometry.get(), fcl::Transform3<double>::Identity())) {
      return {StateVerdict::kOctree, -1, -1, index};
    }
  }
  return {};
}

bool CollisionChecker::is_valid_plain_fcl(const JointVector& q) const { return check_plain_fcl(q).free(); }

std::uint64_t CollisionChecker::checks() const noexcept { return impl_->checks.load(std::memory_order_relaxed); }
std::uint64_t CollisionChecker::collisions() const noexcept {
  return impl_->collisions.load(std::memory_order_relaxed);
}
void CollisionChecker::reset_counters() noexcept {
  impl_->checks.store(0, std::memory_order_relaxed);
  impl_->collisions.store(0, std::memory_order_relaxed);
}
const RobotModel& CollisionChecker::robot() const noexcept { return impl_->robot; }
const CollisionModel& CollisionChecker::model() const noexcept { return impl_->model; }

}  // namespace cgrasp::motion
