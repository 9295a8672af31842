// WorldConfig: the octree world model's parameters, all sized at init.
//
// Units: metres and bytes; frame W (world). The workspace box bounds everything the model
// stores from a camera frame: endpoints outside it are never occupied, rays are clipped to it,
// and its size sizes the per-frame voxel bitmaps (see docs/world.md for the arithmetic).
// Real-time safety: loading allocates (init only); validate() does not.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

#include "cgrasp/lib/config.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::world {

// What the collision view treats never-observed voxels as. The map itself always keeps
// unknown distinct from free; this only shapes OctreeCollisionView::geometry.
enum class UnknownPolicy : std::uint8_t {
  kOccupiedInWorkspace,  // unknown voxels inside the workspace collide (unknown is never free)
  kFree,                 // only occupied voxels collide (FCL's native behaviour; no derived tree)
  // Unknown voxels collide only in the shadows of observed surfaces: within shadow_depth_m
  // behind an observed point (the robot's own points included), along the ray from the sensor
  // that saw it. The hidden back of an object lies there; unknown space no ray came near
  // (beside the field of view, behind the sensor) does not collide. The default: on the pick
  // benchmark it picks as often as kFree and keeps hidden sides as obstacles (docs/pipeline.md).
  kOccupiedInShadows,
};

// The config file's names: "occupied_in_workspace", "free", "occupied_in_shadows".
[[nodiscard]] std::string_view to_string(UnknownPolicy policy) noexcept;
[[nodiscard]] std::optional<UnknownPolicy> unknown_policy_from_string(std::string_view name) noexcept;

// Upper bounds of the sizes read from configuration (each sizes buffers at init).
inline constexpr std::size_t kMaxPointsPerFrame = std::size_t{1} << 22;  // 13 full 640x480 frames
inline constexpr std::size_t kMaxRobotShapes = 1024;
inline constexpr std::size_t kMaxKnownObjects = 1024;
inline constexpr std::size_t kMaxKnownTriangles = std::size_t{1} << 22;       // 320 MiB of storage and tree
inline constexpr std::uint64_t kMinMemoryCapBytes = std::uint64_t{1} << 20;   // 1 MiB
inline constexpr std::uint64_t kMaxMemoryCapBytes = std::uint64_t{64} << 30;  // 64 GiB

struct WorldConfig {
  double resolution_m = 0.02;                      // leaf voxel edge
  lib::Vector3 workspace_min_W{-1.0, -1.0, -0.1};  // axis-aligned box in W
  lib::Vector3 workspace_max_W{1.0, 1.0, 1.5};
  double max_range_m = 3.0;                                   // sensor range; longer rays are truncated
  std::size_t memory_cap_bytes = 512u << 20;                  // octree memoryUsage() + the model's buffers
  std::size_t max_points_per_frame = std::size_t{640} * 480;  // integrate() refuses larger frames
  // Points outside the workspace (or beyond max_range_m, truncated) still clear the free space
  // their rays cross inside the box. false = stock OctoMap's bounding-box behaviour (such rays
  // are dropped), kept for comparison with insertPointCloud.
  bool outside_points_clear = true;
  int threads = 2;  // 1 or 2; the ray casting is split across them
  // OctoMap's sensor model (probabilities, as octomap::OcTree's setters take them).
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamping_min = 0.1192;
  double clamping_max = 0.971;
  double occupancy_threshold = 0.5;
  UnknownPolicy unknown_policy = UnknownPolicy::kOccupiedInShadows;
  double shadow_depth_m = 0.3;          // kOccupiedInShadows: how far a shadow reaches
  std::size_t max_robot_shapes = 64;    // self-filter capacity (capsules)
  double self_filter_padding_m = 0.02;  // added to every capsule radius
  std::size_t max_known_objects = 64;   // known-object filter capacity
  // Triangles of the known objects' meshes, all together (0: no mesh); storage and tree take
  // 80 bytes a triangle, reserved at create(): 5 MiB for the default, a few CAD parts.
  std::size_t max_known_triangles = 65536;
  // Points this close to a known object's surface (or inside it) are the object's: 1 cm is over
  // 4 sigma of the Xtion's depth noise at 1.3 m (1.425e-3 z^2 m, docs/camera.md).
  double known_object_margin_m = 0.01;
};

// kInvalidArgument naming the field: resolution in [1 mm, 1 m], workspace min < max and finite,
// range > 0, probabilities in (0,1) with clamping_min < 0.5 < clamping_max, threads 1 or 2,
// max_points_per_frame in [1, kMaxPointsPerFrame], max_robot_shapes <= kMaxRobotShapes,
// max_known_objects <= kMaxKnownObjects, max_known_triangles <= kMaxKnownTriangles,
// known_object_margin_m in [0, 0.1], shadow_depth_m in [0.01, 2].
[[nodiscard]] lib::Status validate(const WorldConfig& config) noexcept;

// Reads the keys of WorldConfig from a YAML map (names as the fields; workspace_min_W /
// workspace_max_W as [x, y, z]; unknown_policy "occupied_in_workspace" | "occupied_in_shadows" |
// "free").
// Missing keys keep their defaults; unknown keys and invalid values are errors naming the key.
// Ranges checked as read: resolution_m [0.001, 1], workspace corners [-1000, 1000] m,
// max_range_m [0.01, 100], memory_cap_bytes [kMinMemoryCapBytes, kMaxMemoryCapBytes],
// max_points_per_frame [1, kMaxPointsPerFrame], threads [1, 2], prob_hit and clamping_max
// [0.5, 1], prob_miss and clamping_min [0, 0.5], occupancy_threshold [0, 1], max_robot_shapes
// [0, kMaxRobotShapes], self_filter_padding_m [0, 1], max_known_objects [0, kMaxKnownObjects],
// max_known_triangles [0, kMaxKnownTriangles], known_object_margin_m [0, 0.1], shadow_depth_m
// [0.01, 2]; validate() then the open bounds.
[[nodiscard]] lib::Status read_world_config(lib::ConfigReader& reader, WorldConfig& config);
[[nodiscard]] lib::Result<WorldConfig> load_world_config(const std::filesystem::path& file);

}  // namespace cgrasp::world
