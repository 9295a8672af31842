// CollisionChecker: is a joint state of the arm free of self-collision, of static obstacles and
// of the world octree?
//
// Geometry: CollisionModel bodies (capsules and boxes on the link frames) posed by one FK pass,
// in W through X_WB. World: an octree (occupied leaves are cubes; unknown and free cells never
// collide, as in fcl::OcTree) plus collision objects (boxes, cylinders, spheres, triangle
// meshes) in W.
// Objects: every body's box against all objects' boxes a packet at a time (Eigen arrays), the
// exact test only where they meet.
// Fast path (is_valid): per body a world AABB, culled against the octree's occupied bounds,
// then a descent of the octomap tree that skips subtrees whose maximum occupancy is below the
// threshold or whose cube is farther from the body than zero (exact segment-box distance for
// capsules, separating axes for boxes), and exact tests at occupied leaves. Self pairs use exact
// segment-segment / segment-box / box-box tests; cylinders a GJK that answers "free" only with a
// separating direction as certificate (exact_geometry.hpp).
// Attached bodies (attach) are checked against the checker's octree, or against an octree of
// their own (set_attached_octree: the map of observed voxels for the object in the hand, while
// the arm keeps a map where unknown space may collide).
// Baseline (is_valid_plain_fcl): every body against the whole fcl::OcTree, the static obstacles
// and the self pairs with plain fcl::collide, no culling (for the exactness test and bench),
// and every attached body against the arm's bodies it may not touch, the objects and its octree.
// Exactness: the fast path calls a state free only if no geometry overlaps or touches it.
//
// Thread safety: after create() and add_static_*(), every const member may be called from any
// number of threads; per-check scratch lives on the caller's stack. is_valid and check make no
// heap allocation (AllocationProbe test); the plain FCL baseline may allocate.
// Units: metres, radians.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/attached_body.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/collision_object.hpp"
#include "cgrasp/motion/joint_types.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace octomap {
class OcTree;
}
namespace fcl {
template <typename S>
class OcTree;
template <typename S>
class CollisionGeometry;
}  // namespace fcl

namespace cgrasp::world {
struct OctreeCollisionView;
}

namespace cgrasp::motion {

// The octree as the checker needs it (what world::OctreeCollisionView carries).
struct OctreeObstacles {
  std::shared_ptr<const octomap::OcTree> octree;        // for the culled descent
  std::shared_ptr<const fcl::OcTree<double>> geometry;  // for the plain FCL baseline
  Eigen::AlignedBox3d occupied_bounds_W;                // bounds of occupied cubes; empty ok
};

// Why a state is not valid (first reason found).
enum class StateVerdict : std::uint8_t {
  kFree = 0,
  kNotFinite,
  kOutsideLimits,
  kSelfCollision,
  kStaticObstacle,
  kOctree,
};
// What the verdict says of the state, as a phrase: "free", "in self-collision", "against the
// map", ...
[[nodiscard]] const char* to_string(StateVerdict v) noexcept;
struct CheckResult {
  StateVerdict verdict = StateVerdict::kFree;
  int body = -1;   // the arm body involved (index into CollisionModel::bodies)
  int other = -1;  // the other body for self collision, the static obstacle index otherwise
  // The attached body involved (index into the checker's attached bodies), else -1. With it,
  // body is the arm body it meets (kSelfCollision) or -1.
  int attached = -1;
  [[nodiscard]] bool free() const noexcept { return verdict == StateVerdict::kFree; }
};

class CollisionChecker;
// The verdict as a phrase naming what meets what: "fingers against a static obstacle 'table'",
// "attached 'target' in self-collision with wrist_1", "attached 'target' against the map
// (observed voxels)" (the attached bodies' octree by its name), "free". Allocates.
[[nodiscard]] std::string describe(const CollisionChecker& checker, const CheckResult& result);

class CollisionChecker {
 public:
  // view may be null (no octree). Copies the robot and collision models.
  static lib::Result<CollisionChecker> create(const RobotModel& robot, const CollisionModel& model,
                                              const std::shared_ptr<const world::OctreeCollisionView>& view);
  static lib::Result<CollisionChecker> create(const RobotModel& robot, const CollisionModel& model,
                                              OctreeObstacles world);

  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;
  ~CollisionChecker();

  // Collision objects in W (init time, not thread-safe): checked exactly, closed form against
  // capsules (segment distances: Ericson 5.1.9, and the segment-box distance) and boxes
  // (separating axes; a sphere by its closest box point), cylinders by the certificate GJK of
  // exact_geometry.hpp, meshes triangle by triangle below a tree of boxes in O (segment-triangle
  // distance, box-triangle separating axes: mesh_tree.hpp; the plain FCL baseline holds the mesh
  // as a BVHModel<OBBRSS>). Object k's verdict is kStaticObstacle with other = k.
  // The object's validate() errors (kInvalidArgument).
  lib::Status add_object(const CollisionObject& object);
  // The same for an unnamed box of full edge lengths size_m centred on X_WO, a cylinder of
  // radius and length along O's z centred on X_WO.
  lib::Status add_static_box(const lib::Isometry3& X_WO, const lib::Vector3& size_m);
  lib::Status add_static_cylinder(const lib::Isometry3& X_WO, double radius_m, double length_m);
  [[nodiscard]] std::size_t static_obstacle_count() const noexcept;
  // Object k (k < static_obstacle_count(), else abort).
  [[nodiscard]] const CollisionObject& object(std::size_t k) const noexcept;

  // Attached bodies (attached_body.hpp; init time, not thread-safe, allocates): body moves with
  // its link in every check that follows (check, is_valid, is_free_within, displacement_bound_m
  // and sweep_radius_m grow to cover it; free_stretch then certifies no stretch: 0 or -1).
  // A body of a name already attached replaces it. kInvalidArgument: body.validate(model()),
  // or more bodies than the checker holds (arm and attached bodies together).
  lib::Status attach(const AttachedBody& body);
  // Detaches the body of that name where it is at q: it stays in the world as collision object
  // in_world(q) (returned), checked like add_object's. kNotFound for no such body,
  // kInvalidArgument for a q that is not finite.
  lib::Result<CollisionObject> detach(std::string_view name, const JointVector& q);
  [[nodiscard]] std::size_t attached_count() const noexcept;
  // The octree the attached bodies with check_octree meet instead of the checker's own, which
  // the arm's bodies keep (init time, not thread-safe, allocates; it applies to bodies attached
  // before and after). A null or empty view: nothing of an octree for them. Its occupied bounds
  // and descent grid are built here as create() builds the arm's; no clearance grid, which only
  // the arm's bodies use (free_stretch with attached bodies is the exact verdict). name says in
  // describe() which map an attached body met: "attached 'target' against the map (name)".
  // kInvalidArgument for an empty name or an octree without its fcl::OcTree geometry.
  lib::Status set_attached_octree(const std::shared_ptr<const world::OctreeCollisionView>& view, std::string name);
  lib::Status set_attached_octree(OctreeObstacles octree, std::string name);
  // set_attached_octree's name; empty while attached bodies meet the checker's own octree.
  [[nodiscard]] const std::string& attached_octree_name() const noexcept;
  // Attached body k (k < attached_count(), else abort).
  [[nodiscard]] const AttachedBody& attached(std::size_t k) const noexcept;

  // True when q is finite, within the limits and collision free. Const, thread-safe, no heap.
  [[nodiscard]] bool is_valid(const JointVector& q) const noexcept;
  // The same verdict with the reason.
  [[nodiscard]] CheckResult check(const JointVector& q) const noexcept;
  // True when every state q' with |q'_j - q_j| <= reach_rad_j for every joint is free: each
  // body is grown by how far its points can move within that box of joint space (its own
  // sweep radii dotted with reach_rad; proximal bodies grow less than the gripper). False for
  // a negative or non-finite reach. Const, thread-safe, no heap.
  [[nodiscard]] bool is_free_within(const JointVector& q, const JointVector& reach_rad) const noexcept;
  // Per joint, a bound (m) on the distance of any body point from that joint's axis, valid in
  // every configuration: moving joint j by dq moves no body point further than r_j |dq|.
  [[nodiscard]] JointVector sweep_radius_m() const noexcept;
  // sum_j r_j |b_j - a_j|: no body point moves further than this along the straight joint
  // segment a-b (m).
  [[nodiscard]] double displacement_bound_m(const JointVector& a, const JointVector& b) const noexcept;

  // Init time (not thread-safe, allocates): lower bounds on the distance to the octree's
  // occupied cubes, on a grid of cells >= min_cell_m (a power-of-two multiple of the leaf)
  // over the occupied bounds grown by margin_m, at most max_cells cells (coarser otherwise);
  // clearance_grid.hpp. With it, is_valid skips the octree descent of a body the bounds prove
  // clear, and free_stretch certifies longer stretches. False (nothing changes) when there is
  // no octree or the grid cannot be built.
  bool build_clearance(double min_cell_m = 0.02, double margin_m = 0.3, std::size_t max_cells = std::size_t{1} << 21);
  [[nodiscard]] bool has_clearance() const noexcept;

  // A certified free stretch around q along delta_rad: -1 when q is not valid (same verdict as
  // is_valid); otherwise tau in [0, cap] such that every state q + t delta_rad with |t| <= tau
  // is free, continuously (not only at sampled states). tau comes from lower bounds on each
  // body's distance to the world (clearance grid, occupied bounds, static obstacles' boxes) and
  // on each self pair's distance, over how fast the motion can close them: a body's core
  // (its capsule's segment; a box's bounding capsule) moves at most core_rate . |delta| per
  // unit t, a self pair closes at most through the joints between its two links (none through
  // a joint whose axis a core of the lower link lies on). tau = 0 when some bound is 0 (q is
  // still free). A non-finite delta or cap < 0 gives cap 0. A stretch below floor is not
  // wanted: once tau falls below it the rest is an exact check only and the answer is 0 (free)
  // or -1. Const, thread-safe, no heap.
  [[nodiscard]] double free_stretch(const JointVector& q, const JointVector& delta_rad, double cap,
                                    double floor = 0.0) const noexcept;

  // Baseline: the same question answered with plain fcl::collide, no culling, attached bodies
  // included (against the attached bodies' octree when one is set). An attached cylinder
  // meeting a cylinder or mesh object is where the fast path is conservative (its bounding
  // box), so there the baseline may call free what check() does not.
  [[nodiscard]] bool is_valid_plain_fcl(const JointVector& q) const;
  [[nodiscard]] CheckResult check_plain_fcl(const JointVector& q) const;

  // Checks answered by check()/is_valid() (relaxed atomics: approximate under contention).
  [[nodiscard]] std::uint64_t checks() const noexcept;
  [[nodiscard]] std::uint64_t collisions() const noexcept;
  void reset_counters() noexcept;

  [[nodiscard]] const RobotModel& robot() const noexcept;
  [[nodiscard]] const CollisionModel& model() const noexcept;

 private:
  struct Impl;
  explicit CollisionChecker(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgrasp::motion
