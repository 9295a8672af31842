// BatchCollisionChecker: the verdicts of CollisionChecker::is_valid for many joint states at
// once, against collision objects (boxes, cylinders, spheres, meshes in W) and the arm itself, with
// kLanes states in the lanes of each arithmetic operation (structure of arrays, as VAMP does
// with spheres: Thomason, Kingston, Kavraki, "Motions in Microseconds via Vectorized
// Sampling-Based Planning", ICRA 2024). No octree: a scene with sensed voxels uses
// CollisionChecker.
//
// Per packet of kLanes states: the DH chain in lanes (the same branch-free sincos and column
// products as RobotModel::link_poses, so each lane's poses are the scalar ones), every body as
// a segment in W (a capsule's own; a box's enclosing capsule along its longest axis) with its
// box in W, then for each self pair the balls about the two segments, their boxes and the
// segment distance, and for each object a ball about each link's world bodies, then each
// body's box and its separating-axis gap along the object's three axes, all in lanes. A lane
// is decided there only when the pair is farther apart than kDecisionSlack_m (free), or, for
// two capsules, nearer by as much (collision); the lanes left are decided by the exact scalar
// tests of exact_geometry.hpp that CollisionChecker uses, on the same poses (a mesh enters the
// culls as the box of its vertices in O; its lanes left take MeshTree's triangle tests,
// mesh_tree.hpp). Body-object pairs
// the body can never reach (its farthest point from the shoulder against the object's
// distance) are dropped at create(). A packet stops at the first pair once all its lanes
// collide.
//
// Exactness: the verdict is CollisionChecker::is_valid's on the same bodies and objects: the
// poses come from the same operations in the same order, and every lane within kDecisionSlack_m
// of a decision takes the same exact test; the culls' own round-off (1e-15 m) is far inside
// that slack.
// Extra bodies (an object attached to the tool link) enter as further CollisionModel bodies
// with their self pairs: every body is posed from its link frame.
// Thread safety: after create(), const members may be called from any number of threads;
// scratch lives on the caller's stack, no heap per call (tests/motion prove it).
// Units: metres, radians.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/collision_object.hpp"
#include "cgrasp/motion/joint_types.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::motion {
namespace detail {
class MeshTree;
}

class BatchCollisionChecker {
 public:
  static constexpr int kLanes = 8;
  // Below this distance margin (m) a lane's pair goes to the exact scalar test.
  static constexpr double kDecisionSlack_m = 1e-9;

  // The vector unit the packets run on. kBaseline is what every CPU of the target has (SSE2 on
  // x86-64, NEON on aarch64: two doubles per operation); kAvx2 (four) and kAvx512 (eight)
  // exist on x86-64 CPUs that have them. Every unit gives the same verdicts.
  enum class VectorUnit { kBaseline, kAvx2, kAvx512 };
  [[nodiscard]] static VectorUnit widest_vector_unit() noexcept;
  [[nodiscard]] static bool cpu_has(VectorUnit unit) noexcept;
  [[nodiscard]] static const char* name(VectorUnit unit) noexcept;

  // Copies the robot, the model and the objects; runs on the widest unit of this CPU.
  // kInvalidArgument for a model with no bodies or more than 32, or an object whose validate()
  // fails (named).
  static lib::Result<BatchCollisionChecker> create(const RobotModel& robot, const CollisionModel& model,
                                                   std::span<const CollisionObject> objects);
  // The same on a chosen unit; kUnavailable when this CPU does not have it.
  static lib::Result<BatchCollisionChecker> create(const RobotModel& robot, const CollisionModel& model,
                                                   std::span<const CollisionObject> objects, VectorUnit unit);

  // free_out[i] = 1 when states[i] is finite, within the limits and collision free, else 0.
  // Returns the number of free states. kInvalidArgument (nothing written) when free_out is
  // shorter than states. Const, thread-safe, no heap.
  [[nodiscard]] lib::Result<std::size_t> check(std::span<const JointVector> states,
                                               std::span<std::uint8_t> free_out) const noexcept;

  // True when every state a + (b - a) i / steps, i = 1..steps, is free (a itself is not
  // checked; steps < 1 counts as 1). The packets spread their lanes along the segment, every
  // ceil(steps / kLanes)-th state, the first holding b, the later ones filling in the gaps
  // halfway first, so that a collision shows early; it stops at the first packet with one.
  // states_checked (when given) grows by the states checked. Const, thread-safe, no heap.
  [[nodiscard]] bool segment_free(const JointVector& a, const JointVector& b, int steps,
                                  std::size_t* states_checked = nullptr) const noexcept;

  [[nodiscard]] VectorUnit vector_unit() const noexcept { return unit_; }
  [[nodiscard]] std::size_t object_count() const noexcept;
  // Body-object pairs left after the reach cull (of bodies checked against the world).
  [[nodiscard]] std::size_t object_pair_count() const noexcept;

  struct Body;
  struct Object;

 private:
  BatchCollisionChecker() = default;
  // Decides the lanes of one packet; free_out gets 1 or 0 for the first `count` lanes. Inlined
  // into one function per vector unit (Kernels, in the .cpp), each with Lane of its width;
  // packet_check_ points at the one of unit_.
  template <typename Lane>
  void check_packet(const JointVector* states, int count, std::uint8_t* free_out) const noexcept;
  struct Kernels;
  using PacketCheck = void (*)(const BatchCollisionChecker&, const JointVector*, int, std::uint8_t*) noexcept;

  VectorUnit unit_ = VectorUnit::kBaseline;
  PacketCheck packet_check_ = nullptr;

  RobotModel::Description robot_;
  std::vector<Body> bodies_;
  std::vector<std::pair<int, int>> self_pairs_;
  std::vector<Object> objects_;
  std::vector<std::pair<int, int>> object_pairs_;  // (body, object), by object, link, body
  // Runs of object_pairs_ with one object and one link.
  struct PairGroup {
    int object = 0;
    int link = 0;
    std::size_t begin = 0;
    std::size_t end = 0;
  };
  std::vector<PairGroup> pair_groups_;
  // Per link, a ball (centre in the link frame) holding every world body of the link.
  struct LinkBall {
    lib::Vector3 center_L = lib::Vector3::Zero();
    double radius_m = 0.0;
  };
  std::array<LinkBall, kNumLinkFrames> link_balls_{};
};

// The pieces of the checker's tables (plain data; defined here so the vectors above can hold
// them).
struct BatchCollisionChecker::Body {
  int link = 0;
  bool capsule = true;
  lib::Vector3 a_L = lib::Vector3::Zero();  // segment ends in the link frame (box: enclosing)
  lib::Vector3 b_L = lib::Vector3::Zero();
  double radius_m = 0.0;          // capsule's padded radius (box: enclosing)
  double sphere_m = 0.0;          // radius of the ball about the segment's midpoint
  double length_sq_m2 = 0.0;      // the segment's squared length
  double inv_length_sq_m2 = 0.0;  // its inverse, 0 for a ball
  lib::Isometry3 X_LS = lib::Isometry3::Identity();
  lib::Vector3 half_m = lib::Vector3::Zero();  // box: padded half sizes
};
struct BatchCollisionChecker::Object {
  CollisionObject object;
  lib::Vector3 center_W = lib::Vector3::Zero();  // the object's box (a cylinder's, a sphere's, a mesh's)
  lib::Matrix3 R_WO = lib::Matrix3::Identity();
  lib::Vector3 half_m = lib::Vector3::Zero();
  lib::Vector3 lo_W = lib::Vector3::Zero();  // its box in W
  lib::Vector3 hi_W = lib::Vector3::Zero();
  std::shared_ptr<const detail::MeshTree> mesh;  // a mesh's triangles in O
  lib::Isometry3 X_OW = lib::Isometry3::Identity();
};

}  // namespace cgrasp::motion
