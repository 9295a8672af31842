#include "cgrasp/hal/camera/sim_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "cgrasp/lib/invariant.hpp"

namespace cgrasp::hal::sim {
namespace {

PlacedShape make_table(const TableSpec& t) {
  lib::Isometry3 X_WT = lib::Isometry3::Identity();
  X_WT.translation() = t.top_centre_W - lib::Vector3(0, 0, 0.5 * t.thickness_m);
  return PlacedShape(make_box(lib::Vector3(0.5 * t.length_x_m, 0.5 * t.width_y_m, 0.5 * t.thickness_m)), X_WT);
}

lib::Isometry3 pose_on_table(const TableSpec& t, double x_m, double y_m, double yaw_rad) {
  lib::Isometry3 X = lib::Isometry3::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, lib::Vector3::UnitZ()).toRotationMatrix();
  X.translation() = lib::Vector3(x_m, y_m, t.top_centre_W.z());
  return X;
}

lib::Status check_range(const char* name, double lo, double hi, bool positive) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi || (positive && lo <= 0.0)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "scene range %s [%g, %g] must be finite, ordered%s", name,
                           lo, hi, positive ? " and > 0" : "");
  }
  return lib::Status::ok_status();
}

// Truth of a random object of the given kind; the draw order is fixed so that scenes stay the
// same per seed.
ObjectTruth draw_truth(ObjectKind kind, std::mt19937_64& rng, const SceneRandomization& r) {
  const auto draw = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const double x = draw(r.x_min_m, r.x_max_m);
  const double y = draw(r.y_min_m, r.y_max_m);
  const double yaw = draw(r.yaw_min_rad, r.yaw_max_rad);
  const double width = draw(r.width_min_m, r.width_max_m);
  const double height = draw(r.height_min_m, r.height_max_m);
  const double depth_ratio = draw(1.0, r.box_depth_ratio_max);
  ObjectTruth truth;
  truth.kind = kind;
  truth.X_WO = pose_on_table(r.table, x, y, yaw);
  truth.width_m = width;
  truth.depth_m = kind == ObjectKind::kBox ? width * depth_ratio : width;
  truth.height_m = kind == ObjectKind::kSphere ? width : height;
  return truth;
}

constexpr std::array<std::string_view, 8> kNames = {"default", "cylinder", "box",        "sphere",
                                                    "bottle",  "mug",      "wine_glass", "drill"};

}  // namespace

lib::Status validate(const SceneRandomization& r) noexcept {
  CGRASP_RETURN_IF_ERROR(check_range("x_m", r.x_min_m, r.x_max_m, false));
  CGRASP_RETURN_IF_ERROR(check_range("y_m", r.y_min_m, r.y_max_m, false));
  CGRASP_RETURN_IF_ERROR(check_range("yaw_rad", r.yaw_min_rad, r.yaw_max_rad, false));
  CGRASP_RETURN_IF_ERROR(check_range("width_m", r.width_min_m, r.width_max_m, true));
  CGRASP_RETURN_IF_ERROR(check_range("height_m", r.height_min_m, r.height_max_m, true));
  CGRASP_RETURN_IF_ERROR(check_range("box_depth_ratio", 1.0, r.box_depth_ratio_max, true));
  const TableSpec& t = r.table;
  if (!t.top_centre_W.allFinite() || !(t.length_x_m > 0) || !(t.width_y_m > 0) || !(t.thickness_m > 0)) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "table must have a finite centre and positive sizes");
  }
  if (std::abs(r.x_min_m - t.top_centre_W.x()) > 0.5 * t.length_x_m ||
      std::abs(r.x_max_m - t.top_centre_W.x()) > 0.5 * t.length_x_m ||
      std::abs(r.y_min_m - t.top_centre_W.y()) > 0.5 * t.width_y_m ||
      std::abs(r.y_max_m - t.top_centre_W.y()) > 0.5 * t.width_y_m) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "object position range reaches beyond the table");
  }
  return lib::Status::ok_status();
}

lib::Status validate(const ClutterRandomization& r) noexcept {
  CGRASP_RETURN_IF_ERROR(validate(r.objects));
  if (r.object_count_min < 1 || r.object_count_max > kMaxSceneObjects || r.object_count_min > r.object_count_max) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "clutter object count [%d, %d] must be ordered within 1..%d", r.object_count_min,
                           r.object_count_max, kMaxSceneObjects);
  }
  if (!std::isfinite(r.min_gap_m) || r.min_gap_m < 0.0) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "clutter min_gap_m %g must be finite and >= 0",
                           r.min_gap_m);
  }
  if (r.max_tries_per_object < 1 || r.max_tries_per_object > 1'000'000) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "clutter max_tries_per_object %d must be 1..1000000",
                           r.max_tries_per_object);
  }
  return lib::Status::ok_status();
}

bool SceneObject::contains(const lib::Vector3& p_W) const noexcept {
  if (!bounds_W.contains(p_W)) return false;
  for (const PlacedShape& p : parts) {
    if (p.bounds_W().contains(p_W) && p.contains_W(p_W)) return true;
  }
  return false;
}

void SceneObject::sample_surface(std::size_t n, std::uint64_t seed, std::vector<Eigen::Vector3f>& out_W) const {
  out_W.clear();
  out_W.reserve(n);
  std::vector<double> areas;
  for (const PlacedShape& p : parts) areas.push_back(surface_area_m2(p.shape()));
  std::discrete_distribution<std::size_t> pick(areas.begin(), areas.end());
  std::mt19937_64 rng(seed);
  while (out_W.size() < n) {
    const std::size_t i = pick(rng);
    const lib::Vector3 p_W = parts[i].X_WS() * sim::sample_surface(parts[i].shape(), rng);
    // On a part's surface but inside another part: not the object's skin. Faces two parts
    // share (a bottle's body top and neck bottom) sit on both boundaries up to rounding, so
    // a point counts as inside when it or a 1 um nudge of it along any axis is.
    bool buried = false;
    for (std::size_t j = 0; j < parts.size() && !buried; ++j) {
      if (j == i) continue;
      buried = parts[j].contains_W(p_W);
      for (int axis = 0; axis < 3 && !buried; ++axis) {
        const lib::Vector3 nudge = 1e-6 * lib::Vector3::Unit(axis);
        buried = parts[j].contains_W(p_W + nudge) || parts[j].contains_W(p_W - nudge);
      }
    }
    if (!buried) out_W.push_back(p_W.cast<float>());
  }
}

lib::Result<SceneObject> make_scene_object(const ObjectTruth& truth) {
  CGRASP_ASSIGN_OR_RETURN(std::vector<PlacedShape> parts, build_object_parts(truth));
  SceneObject o{truth, std::move(parts), Aabb()};
  for (const PlacedShape& p : o.parts) o.bounds_W.extend(p.bounds_W());
  return o;
}

Scene::Scene(std::vector<SceneObject> objects, const TableSpec& table)
    : objects_(std::move(objects)), table_(make_table(table)), table_top_z_m_(table.top_centre_W.z()) {
  CGRASP_INVARIANT(!objects_.empty(), "a scene holds at least one object");
  for (const SceneObject& o : objects_) {
    CGRASP_INVARIANT(!o.parts.empty(), "a scene object has parts");
    object_bounds_W_.extend(o.bounds_W);
  }
}

int Scene::object_at(const lib::Vector3& p_W) const noexcept {
  if (!object_bounds_W_.contains(p_W)) return -1;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    if (objects_[i].contains(p_W)) return static_cast<int>(i);
  }
  return -1;
}

RayHit Scene::cast_ray(const lib::Vector3& origin_W, const lib::Vector3& direction_W,
                       const lib::Vector3& inverse_direction_W, double max_distance_m,
                       bool consider_object) const noexcept {
  RayHit hit;
  const double t_table = table_.ray_distance_W(origin_W, direction_W, inverse_direction_W, max_distance_m);
  if (t_table < max_distance_m) hit = {t_table, RayHit::Surface::kTable};
  if (!consider_object) return hit;
  constexpr double kMiss = std::numeric_limits<double>::infinity();
  if (ray_box_entry(object_bounds_W_, origin_W, inverse_direction_W, std::min(max_distance_m, hit.distance_m)) == kMiss)
    return hit;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const SceneObject& object = objects_[i];
    if (objects_.size() > 1 && ray_box_entry(object.bounds_W, origin_W, inverse_direction_W,
                                             std::min(max_distance_m, hit.distance_m)) == kMiss) {
      continue;
    }
    for (const PlacedShape& p : object.parts) {
      const double t =
          p.ray_distance_W(origin_W, direction_W, inverse_direction_W, std::min(max_distance_m, hit.distance_m));
      if (t < hit.distance_m) hit = {t, RayHit::Surface::kObject, i};
    }
  }
  return hit;
}

lib::Result<Scene> build_scene(const ObjectTruth& truth, const TableSpec& table) {
  CGRASP_ASSIGN_OR_RETURN(SceneObject object, make_scene_object(truth));
  std::vector<SceneObject> objects;
  objects.push_back(std::move(object));
  return Scene(std::move(objects), table);
}

lib::Result<Scene> make_scene(ObjectKind kind, std::uint64_t seed, const SceneRandomization& r) {
  CGRASP_RETURN_IF_ERROR(validate(r));
  std::mt19937_64 rng(seed);
  return build_scene(draw_truth(kind, rng, r), r.table);
}

lib::Result<Scene> make_clutter_scene(std::uint64_t seed, const ClutterRandomization& r) {
  CGRASP_RETURN_IF_ERROR(validate(r));
  const SceneRandomization& o = r.objects;
  std::mt19937_64 rng(seed);
  const int count = std::uniform_int_distribution<int>(r.object_count_min, r.object_count_max)(rng);
  std::vector<SceneObject> objects;
  objects.reserve(static_cast<std::size_t>(count));
  // Footprints grown by half the gap on every side overlap exactly when two objects lie
  // closer than the gap (their bounds in x and y; bounds are conservative for yawed shapes).
  const auto footprint = [&r](const Aabb& b) {
    const lib::Vector3 grow(0.5 * r.min_gap_m, 0.5 * r.min_gap_m, 0.0);
    return Eigen::AlignedBox2d((b.min() - grow).head<2>(), (b.max() + grow).head<2>());
  };
  for (int k = 0; k < count; ++k) {
    const ObjectKind kind =
        kAllObjectKinds[std::uniform_int_distribution<std::size_t>(0, std::size(kAllObjectKinds) - 1)(rng)];
    ObjectTruth truth = draw_truth(kind, rng, o);
    bool placed = false;
    for (int attempt = 0; attempt < r.max_tries_per_object && !placed; ++attempt) {
      if (attempt > 0) {
        const auto draw = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
        const double x = draw(o.x_min_m, o.x_max_m);
        const double y = draw(o.y_min_m, o.y_max_m);
        truth.X_WO = pose_on_table(o.table, x, y, draw(o.yaw_min_rad, o.yaw_max_rad));
      }
      CGRASP_ASSIGN_OR_RETURN(SceneObject candidate, make_scene_object(truth));
      const Eigen::AlignedBox2d mine = footprint(candidate.bounds_W);
      placed = std::none_of(objects.begin(), objects.end(),
                            [&](const SceneObject& other) { return footprint(other.bounds_W).intersects(mine); });
      if (placed) objects.push_back(std::move(candidate));
    }
    if (!placed) {
      return lib::make_error(lib::ErrorCode::kNoSolution,
                             "clutter seed %llu: no free place for object %d of %d (%.*s, %.3f m wide) in %d tries "
                             "over x %g..%g, y %g..%g m with gap %g m",
                             static_cast<unsigned long long>(seed), k + 1, count,
                             static_cast<int>(to_string(kind).size()), to_string(kind).data(), truth.width_m,
                             r.max_tries_per_object, o.x_min_m, o.x_max_m, o.y_min_m, o.y_max_m, r.min_gap_m);
    }
  }
  return Scene(std::move(objects), o.table);
}

lib::Result<Scene> make_named_scene(std::string_view name) {
  struct Named {
    ObjectKind kind;
    double width_m, depth_m, height_m, yaw_rad;
  };
  Named n{};
  if (name == "default" || name == "mug")
    n = {ObjectKind::kMug, 0.08, 0.08, 0.10, 2.2};
  else if (name == "cylinder")
    n = {ObjectKind::kCylinder, 0.06, 0.06, 0.14, 0.0};
  else if (name == "box")
    n = {ObjectKind::kBox, 0.06, 0.08, 0.12, 0.4};
  else if (name == "sphere")
    n = {ObjectKind::kSphere, 0.07, 0.07, 0.07, 0.0};
  else if (name == "bottle")
    n = {ObjectKind::kBottle, 0.065, 0.065, 0.22, 0.0};
  else if (name == "wine_glass")
    n = {ObjectKind::kWineGlass, 0.075, 0.075, 0.18, 0.0};
  else if (name == "drill")
    n = {ObjectKind::kDrill, 0.05, 0.05, 0.20, 1.2};
  else {
    return lib::make_error(lib::ErrorCode::kNotFound,
                           "unknown scene '%.*s' (default, cylinder, box, sphere, bottle, mug, wine_glass, drill)",
                           static_cast<int>(std::min<std::size_t>(name.size(), 40)), name.data());
  }
  const TableSpec table;
  ObjectTruth truth;
  truth.kind = n.kind;
  truth.X_WO = pose_on_table(table, 0.5, 0.0, n.yaw_rad);
  truth.width_m = n.width_m;
  truth.depth_m = n.depth_m;
  truth.height_m = n.height_m;
  return build_scene(truth, table);
}

std::span<const std::string_view> named_scenes() noexcept { return kNames; }

}  // namespace cgrasp::hal::sim
