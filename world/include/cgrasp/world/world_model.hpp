// WorldModel: the cell as an OctoMap occupancy octree, updated from camera frames.
//
// Frames and units: points_C in the camera frame C (metres), X_WC the camera pose in W, the
// sensor origin is X_WC.translation(). Everything the model stores lies in the workspace box.
// Occupied, free and unknown stay distinct in the map (OctoMap log-odds with clamping);
// what the planner treats unknown as is WorldConfig::unknown_policy (see
// octree_collision_view.hpp). Under kOccupiedInShadows the model also keeps, across frames, a
// bitmap of the voxels behind each frame's observed points (up to shadow_depth_m along the
// sensor's ray); clear() and load_bt() empty it (a .bt file holds no sensor origins, so a
// loaded map has no shadows until frames are integrated).
//
// integrate() does what OctoMap's insertPointCloud(discretize) does, restricted to the
// workspace and range, in a fraction of the time: endpoints are discretized to voxels and
// deduplicated in a preallocated bitmap, one ray is cast per endpoint voxel (split across the
// configured threads), free voxels are deduplicated in a second bitmap (endpoints win over
// free, as in OcTree::computeUpdate), and the update is applied in one Morton-ordered walk of
// the tree that visits each touched node once, updating inner nodes and pruning on the way
// (as a non-lazy updateNode does). docs/benchmarks.md, "World integration", has the measured numbers.
//
// Memory: memory_usage_bytes() = octree memoryUsage() (OctoMap's own formula, tracked exactly)
// + the model's buffers, and never exceeds WorldConfig::memory_cap_bytes. Before applying a
// frame, a read-only pass over the same keys counts the nodes and child arrays the update
// would allocate (an exact upper bound: pruning can only lower it); if the total would pass the
// cap the frame is refused with kCapacityExceeded and the map is left exactly as it was.
//
// Real-time safety: create() and load_bt() allocate; after them integrate(),
// insert_occupied(), queries and the self-filter/known-object/target setters make no heap allocation
// except the octree's own node allocations (tests/world prove it with AllocationProbe).
// collision_view() may (re)build the derived collision tree (allocates; once per map change).
// Not thread-safe: one thread drives a WorldModel (it uses its own worker thread inside).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <octomap/OcTree.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/world/octree_collision_view.hpp"
#include "cgrasp/world/world_config.hpp"

namespace cgrasp::world {

enum class Occupancy : std::uint8_t { kFree, kOccupied, kUnknown };

// What a collision view does with the target (set_target_box / set_target_shadow_box):
// kLeftOut: the target box and the never-observed voxels of its shadow box are not obstacles
// (for the final approach, the fingers closing and the lift, which touch the object);
// kObstacle: they stay obstacles like the rest of the map (for the transit to the pre-grasp,
// which must not pass through the object or its hidden back);
// kLeftOutObservedOnly: the target box left out as in kLeftOut, and every never-observed voxel
// free whatever the unknown policy: only voxels the camera saw occupied collide (for the object
// in the hand, which sensed obstacles beside it must block, its own shadow not).
enum class TargetInView : std::uint8_t { kLeftOut, kObstacle, kLeftOutObservedOnly };

// A robot part for the self-filter, in W: the points within radius_m (+ padding) of the
// segment a_W-b_W are the robot's own. a_W == b_W is a sphere.
struct Capsule {
  lib::Vector3 a_W = lib::Vector3::Zero();
  lib::Vector3 b_W = lib::Vector3::Zero();
  double radius_m = 0.0;
};

// A known object's triangle mesh, as shape_msgs/Mesh: vertices in O (metres) and triangles as
// index triples into them. Shared, immutable, between the objects that use it.
struct KnownMesh {
  std::vector<lib::Vector3> vertices_O;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// A known solid of the cell in W (a table, a fixture: what the planner checks exactly as a
// collision object) for the known-object filter. Box: full edge lengths size_m centred on X_WO;
// cylinder: radius_m, length_m along O's z, centred on X_WO; sphere: radius_m about X_WO's origin;
// mesh: the triangles of *mesh posed by X_WO, a surface (see set_known_objects).
struct KnownObject {
  enum class Shape : std::uint8_t { kBox, kCylinder, kSphere, kMesh };
  std::string name;  // for messages (the index names an unnamed object)
  Shape shape = Shape::kBox;
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  lib::Vector3 size_m = lib::Vector3::Zero();
  double radius_m = 0.0;
  double length_m = 0.0;
  std::shared_ptr<const KnownMesh> mesh;  // kMesh
};

// Voxel counts inside a query box (leaf voxels whose centres lie in the box).
struct BoxOccupancy {
  std::uint64_t occupied = 0;
  std::uint64_t free = 0;
  std::uint64_t unknown = 0;
};

// What the last integrate() did. Point counts partition the input frame.
struct IntegrationStats {
  std::uint64_t points_in = 0;
  std::uint64_t nan = 0;            // a NaN coordinate (an organized cloud's holes): skipped
  std::uint64_t infinite = 0;       // an infinite coordinate, none NaN (no camera's output): skipped
  std::uint64_t behind_camera = 0;  // z <= 0 in C: skipped
  std::uint64_t self_filtered = 0;  // inside a robot capsule: ray cast, endpoint not occupied
  // Inside the workspace and range, not the robot's, on a known object (within
  // known_object_margin_m of it): ray cast, endpoint neither occupied nor shadowing.
  std::uint64_t known_object_filtered = 0;
  std::uint64_t beyond_range = 0;        // truncated at max_range_m (or dropped, see config)
  std::uint64_t outside_workspace = 0;   // endpoint outside the box (ray clipped, or dropped)
  std::uint64_t endpoints = 0;           // points whose voxel is marked occupied
  std::uint64_t endpoint_voxels = 0;     // unique occupied voxels
  std::uint64_t rays = 0;                // rays cast (one per unique endpoint voxel)
  std::uint64_t shadow_voxels = 0;       // kOccupiedInShadows: voxels newly marked as in a shadow
  std::uint64_t free_voxels = 0;         // unique free voxels updated
  std::uint64_t predicted_bytes = 0;     // growth bound computed before applying
  std::int64_t tree_bytes_delta = 0;     // actual growth (pruning can make it negative)
  std::uint64_t octree_allocations = 0;  // heap allocations OctoMap made (nodes, child arrays)
  double cast_ms = 0.0;                  // transform, filter, dedupe, ray casting
  double predict_ms = 0.0;               // memory prediction pass
  double apply_ms = 0.0;                 // tree update
  double total_ms = 0.0;
};

class WorldModel {
 public:
  // Validates the config, sizes every buffer (kCapacityExceeded when the buffers alone exceed
  // memory_cap_bytes) and starts the worker thread when threads == 2.
  static lib::Result<std::unique_ptr<WorldModel>> create(const WorldConfig& config);
  ~WorldModel();
  WorldModel(const WorldModel&) = delete;
  WorldModel& operator=(const WorldModel&) = delete;

  // Integrates one camera frame. Non-finite points and points with z <= 0 are skipped and
  // counted (last_stats()); an empty frame (or one with no valid point) is ok and changes
  // nothing. kInvalidArgument: X_WC not rigid or its origin outside the octree's key range;
  // kCapacityExceeded: more than max_points_per_frame points, or the update would pass the
  // memory cap (map unchanged in both cases).
  lib::Status integrate(std::span<const Eigen::Vector3f> points_C, const lib::Isometry3& X_WC);

  // Marks the voxels of known geometry occupied (one hit each), without ray casting (e.g. a
  // MotionBenchMaker scene sampled from its primitives). Points outside the workspace and
  // non-finite points are skipped and counted as in integrate(); same memory rule.
  lib::Status insert_occupied(std::span<const Eigen::Vector3f> points_W);

  // Self-filter: points of later frames inside these shapes (radius + self_filter_padding_m)
  // are the robot's own: their rays still clear space, their endpoints are not occupied. The
  // shapes also keep the robot's volume out of the collision view's unknown fill.
  // kCapacityExceeded beyond max_robot_shapes, kInvalidArgument for non-finite or negative radii.
  lib::Status set_self_filter(std::span<const Capsule> shapes_W);
  void clear_self_filter() noexcept;

  // Known-object filter: points of later frames inside one of these solids or within
  // WorldConfig::known_object_margin_m of its surface belong to a known object, which the
  // planner checks exactly: their rays still clear space, their endpoints are neither occupied
  // nor cast a shadow, so the map holds only what is sensed beside the known objects (an object
  // standing on the table keeps the points higher than the margin above it). What a known
  // object hides is not marked as a shadow.
  // A mesh is a surface, as for the planner's checks: its points are those within the margin of
  // a triangle; a point deeper inside a closed mesh is not filtered (sensed points lie on
  // surfaces, so the surface and its margin hold every point the camera gives of the object).
  // Its triangles are copied into storage sized at create() (max_known_triangles, under a tree
  // of boxes); triangles of area at most 1e-12 m^2 are left out.
  // kCapacityExceeded beyond max_known_objects, or when the meshes' triangles together exceed
  // max_known_triangles (naming the object that passes it); kInvalidArgument naming the object
  // for a pose that is not finite and rigid, a size not in (0, 1000] m, a mesh missing, without
  // triangles, with a vertex not finite or beyond 1000 m of O, an index out of range or no
  // triangle of area. On error the previous objects stay. Allocates nothing.
  lib::Status set_known_objects(std::span<const KnownObject> objects_W);
  void clear_known_objects() noexcept;

  // Target object: voxels in this box (W) are left out of the collision view, so the final
  // approach and the fingers closing around the object are not blocked by the object itself
  // or by its unseen back. The map still holds their true occupancy (occupancy() is
  // unaffected; in_target() tells them apart). The points form: their bounding box grown by
  // margin_m. kInvalidArgument for an empty or non-finite box / no finite point.
  lib::Status set_target_box(const Eigen::AlignedBox3d& box_W);
  lib::Status set_target_points(std::span<const Eigen::Vector3f> points_W, double margin_m);
  // The target's shadow: never-observed voxels in this box (W) count as the target's hidden
  // part and are left out of the collision view like the target box; observed voxels in it
  // (occupied or free) keep their state, so a table or another object seen there still
  // collides. Matters where unknown collides (kOccupiedInWorkspace, kOccupiedInShadows). clear_target() clears
  // it too. kInvalidArgument for an empty or non-finite box.
  lib::Status set_target_shadow_box(const Eigen::AlignedBox3d& box_W);
  void clear_target() noexcept;
  [[nodiscard]] bool in_target(const lib::Vector3& p_W) const noexcept;

  // Occupancy of the leaf voxel containing p_W; points outside the octree's range are unknown.
  [[nodiscard]] Occupancy occupancy(const lib::Vector3& p_W) const noexcept;
  // Counts leaf voxels with centres in box_W (clipped to the workspace), by state.
  [[nodiscard]] BoxOccupancy occupancy_in_box(const Eigen::AlignedBox3d& box_W) const noexcept;
  // True if any occupied voxel has its centre in box_W (stops at the first).
  [[nodiscard]] bool any_occupied_in_box(const Eigen::AlignedBox3d& box_W) const noexcept;

  [[nodiscard]] const octomap::OcTree& octree() const noexcept { return *tree_; }
  // The planner's view (see octree_collision_view.hpp): cheap when nothing changed since the
  // last call; otherwise rebuilds the derived collision tree (kOccupiedInWorkspace or a target
  // region), which allocates. Its cost is in the world bench. Each TargetInView has its own
  // cached view; a view holds its own trees, so one built before a target change stays valid
  // (and unchanged) after it, but not after integrate() when it is the live map itself: with
  // no target and no self-filter, under UnknownPolicy::kFree, or for kLeftOutObservedOnly
  // under any policy.
  [[nodiscard]] OctreeCollisionView collision_view(TargetInView target = TargetInView::kLeftOut) const;

  // .bt (OctoMap binary, opens in octovis). load_bt: kNotFound, kParseError for a file that is
  // not a .bt, is truncated or holds another tree type, kInvalidArgument for another
  // resolution, kCapacityExceeded if it does not fit the cap; the current map is kept on error.
  [[nodiscard]] lib::Status save_bt(const std::filesystem::path& file) const;
  lib::Status load_bt(const std::filesystem::path& file);

  // Empties the map (keeps buffers, self-filter and target).
  void clear() noexcept;

  [[nodiscard]] std::size_t memory_usage_bytes() const noexcept { return tree_bytes_ + buffer_bytes_; }
  [[nodiscard]] std::size_t tree_bytes() const noexcept { return tree_bytes_; }
  [[nodiscard]] std::size_t buffer_bytes() const noexcept { return buffer_bytes_; }
  // Bumped by every change of the map or of what the collision view excludes.
  [[nodiscard]] std::uint64_t generation() const noexcept { return generation_; }
  [[nodiscard]] const IntegrationStats& last_stats() const noexcept { return stats_; }
  [[nodiscard]] const WorldConfig& config() const noexcept { return config_; }

 private:
  struct Impl;
  explicit WorldModel(const WorldConfig& config);
  // Predicts, then applies the voxels marked for this frame; refuses past the memory cap.
  lib::Status apply_marked();

  WorldConfig config_;
  std::shared_ptr<octomap::OcTree> tree_;
  std::unique_ptr<Impl> impl_;
  std::size_t tree_bytes_ = 0;
  std::size_t buffer_bytes_ = 0;
  std::uint64_t generation_ = 1;
  IntegrationStats stats_;
};

[[nodiscard]] const char* to_string(Occupancy occupancy) noexcept;

}  // namespace cgrasp::world
