// A simulated scene: one or more objects on a table, each with its full ground truth (including
// the side a camera cannot see), for rendering with SimulatedXtion and for scoring grasps and
// trajectories.
//
// Frames: W is the world; the table top is the plane z = table_top_z_m, +z up. Each object's
// frame O has its origin on the table top (see sim_objects.hpp). Units: metres, radians.
// Real-time safety: building a scene allocates; object_contains(), object_at(), cast_ray() and
// the bounds accessors allocate nothing and may be called from several threads at once.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "cgrasp/hal/camera/sim_objects.hpp"
#include "cgrasp/hal/camera/sim_shapes.hpp"

namespace cgrasp::hal::sim {

struct TableSpec {
  lib::Vector3 top_centre_W = lib::Vector3(0.5, 0.0, 0.0);  // the centre of the top face
  double length_x_m = 1.0;
  double width_y_m = 1.2;
  double thickness_m = 0.04;
};

// Ranges a random scene draws from (uniformly, min <= value <= max). Positions are of the
// object's footprint centre on the table top, in W; sizes as in ObjectTruth.
struct SceneRandomization {
  double x_min_m = 0.42, x_max_m = 0.58;
  double y_min_m = -0.10, y_max_m = 0.10;
  double yaw_min_rad = -3.141592653589793, yaw_max_rad = 3.141592653589793;
  double width_min_m = 0.04, width_max_m = 0.08;
  double height_min_m = 0.08, height_max_m = 0.20;
  double box_depth_ratio_max = 1.5;  // a box's long side is width * U(1, this)
  TableSpec table;
};

// kInvalidArgument naming the first range that is not finite, reversed, or (for sizes) not > 0,
// or a table that does not contain the position range.
[[nodiscard]] lib::Status validate(const SceneRandomization& r) noexcept;

// Ranges of a clutter scene (make_clutter_scene): object_count_min..max objects, each of a kind
// drawn uniformly from kAllObjectKinds with yaw and sizes from objects' ranges; objects.x/y are
// the range of the footprint centres. Footprints (each object's bounds in the table plane) keep
// min_gap_m from each other; an object that finds no free place in max_tries_per_object
// position draws ends the scene with an error.
// The clutter's default ranges: a single object's sizes and yaws over a table region wide
// enough for six objects and within the cell's reach.
[[nodiscard]] inline SceneRandomization clutter_object_ranges() noexcept {
  SceneRandomization r;
  r.x_min_m = 0.35;
  r.x_max_m = 0.65;
  r.y_min_m = -0.20;
  r.y_max_m = 0.20;
  return r;
}

struct ClutterRandomization {
  SceneRandomization objects = clutter_object_ranges();
  int object_count_min = 3;
  int object_count_max = 6;
  double min_gap_m = 0.015;
  int max_tries_per_object = 500;
};

inline constexpr int kMaxSceneObjects = 32;
// kInvalidArgument naming the first bad value: validate(objects), counts outside
// 1..kMaxSceneObjects or reversed, a gap not finite or < 0, tries outside 1..1e6.
[[nodiscard]] lib::Status validate(const ClutterRandomization& r) noexcept;

struct RayHit {
  enum class Surface { kNone, kObject, kTable };
  double distance_m = std::numeric_limits<double>::infinity();
  Surface surface = Surface::kNone;
  std::size_t object = 0;  // for kObject: the index in Scene::objects() of the object hit
  [[nodiscard]] bool hit() const noexcept { return surface != Surface::kNone; }
};

// One true object of a scene: its truth, its solid parts in W (their union is the object) and
// their bounds.
struct SceneObject {
  ObjectTruth truth;
  std::vector<PlacedShape> parts;
  Aabb bounds_W;

  // p_W inside or on this object (its hidden back side included).
  [[nodiscard]] bool contains(const lib::Vector3& p_W) const noexcept;
  // n points uniform by area on the object's outer surface (surfaces of a part buried in
  // another part are excluded), deterministic per seed; out_W is overwritten.
  void sample_surface(std::size_t n, std::uint64_t seed, std::vector<Eigen::Vector3f>& out_W) const;
};

// The object of truth with its parts placed (build_object_parts).
[[nodiscard]] lib::Result<SceneObject> make_scene_object(const ObjectTruth& truth);

class Scene {
 public:
  // Precondition: objects is not empty and every object has parts; objects do not overlap
  // (cast_ray and object_at then name the one object at a point).
  Scene(std::vector<SceneObject> objects, const TableSpec& table);

  [[nodiscard]] std::span<const SceneObject> objects() const noexcept { return objects_; }
  // The first object's truth (the only one of a single-object scene).
  [[nodiscard]] const ObjectTruth& object() const noexcept { return objects_.front().truth; }
  [[nodiscard]] const PlacedShape& table() const noexcept { return table_; }
  [[nodiscard]] double table_top_z_m() const noexcept { return table_top_z_m_; }
  // Axis-aligned bounds of every true object together, in W.
  [[nodiscard]] const Aabb& object_bounds_W() const noexcept { return object_bounds_W_; }

  // p_W inside or on a true object (hidden back sides included); the table is not part.
  [[nodiscard]] bool object_contains(const lib::Vector3& p_W) const noexcept { return object_at(p_W) >= 0; }
  // The index in objects() of the object containing p_W, or -1.
  [[nodiscard]] int object_at(const lib::Vector3& p_W) const noexcept;
  // First surface (an object or the table) along origin_W + t * direction_W, t in
  // (0, max_distance_m); direction_W must be a unit vector.
  [[nodiscard]] RayHit cast_ray(const lib::Vector3& origin_W, const lib::Vector3& direction_W,
                                double max_distance_m) const noexcept {
    return cast_ray(origin_W, direction_W, direction_W.cwiseInverse(), max_distance_m, true);
  }
  // For renderers: inverse_direction_W = 1 / direction_W precomputed, and consider_object
  // false for rays known to miss object_bounds_W() (only the table is tested).
  [[nodiscard]] RayHit cast_ray(const lib::Vector3& origin_W, const lib::Vector3& direction_W,
                                const lib::Vector3& inverse_direction_W, double max_distance_m,
                                bool consider_object) const noexcept;

 private:
  std::vector<SceneObject> objects_;
  PlacedShape table_;
  double table_top_z_m_;
  Aabb object_bounds_W_;
};

// A scene with the object placed and sized per truth on the given table.
[[nodiscard]] lib::Result<Scene> build_scene(const ObjectTruth& truth, const TableSpec& table = {});

// A random scene of the given kind: yaw, position and sizes drawn from ranges with
// std::mt19937_64(seed); the same seed always gives the same scene on a given platform.
[[nodiscard]] lib::Result<Scene> make_scene(ObjectKind kind, std::uint64_t seed, const SceneRandomization& ranges = {});

// A random clutter scene (ClutterRandomization): the count, then per object its kind, sizes
// and pose, drawn with std::mt19937_64(seed) in a fixed order; the same seed always gives the
// same scene on a given platform. kInvalidArgument for bad ranges; kNoSolution naming the
// object when one finds no free place (the region is too small for the count and the gap).
[[nodiscard]] lib::Result<Scene> make_clutter_scene(std::uint64_t seed, const ClutterRandomization& ranges = {});

// Fixed scenes for the CLI and the pipeline: "cylinder", "box", "sphere", "bottle", "mug",
// "wine_glass", "drill" (mid-range sizes at (0.5, 0, 0) with a yaw that shows their features)
// and "default" (the mug). kNotFound lists the names.
[[nodiscard]] lib::Result<Scene> make_named_scene(std::string_view name);
[[nodiscard]] std::span<const std::string_view> named_scenes() noexcept;

}  // namespace cgrasp::hal::sim
