#include "cgrasp/hal/camera/sim_objects.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cgrasp::hal::sim {
namespace {

using lib::Isometry3;
using lib::Vector3;

Isometry3 translation(double x, double y, double z) {
  Isometry3 X = Isometry3::Identity();
  X.translation() = Vector3(x, y, z);
  return X;
}

// Pose of a capsule (axis = local z) spanning segment a-b.
Isometry3 segment_pose(const Vector3& a, const Vector3& b) {
  Isometry3 X = Isometry3::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3::UnitZ(), (b - a).normalized()).toRotationMatrix();
  X.translation() = 0.5 * (a + b);
  return X;
}

struct Part {
  Shape shape;
  Isometry3 X_OS;
};

std::vector<Part> bottle(double w, double h) {
  const double r = 0.5 * w;
  const double neck_r = std::max(0.3 * r, 0.008);
  const double body_h = 0.6 * h;
  const double shoulder_h = 0.15 * h;
  return {{make_cylinder(r, body_h), Isometry3::Identity()},
          {make_revolved({{0, body_h}, {r, body_h}, {neck_r, body_h + shoulder_h}, {neck_r, h}, {0, h}}),
           Isometry3::Identity()}};
}

std::vector<Part> mug(double w, double h) {
  const double r = 0.5 * w;
  const double wall = std::max(0.004, 0.06 * r);
  const double bottom = 0.008;
  std::vector<Part> parts = {
      {make_revolved({{0, 0}, {r, 0}, {r, h}, {r - wall, h}, {r - wall, bottom}, {0, bottom}}), Isometry3::Identity()}};
  // Handle: a C of capsules in the x-z plane whose ends sink into the wall.
  const double arc_r = 0.3 * h;
  const double tube_r = std::clamp(0.12 * arc_r, 0.004, 0.008);
  const double end_angle = 75.0 * std::numbers::pi / 180.0;
  const double centre_x = r - 0.5 * wall - arc_r * std::cos(end_angle);
  constexpr int kSegments = 6;
  Vector3 previous = Vector3::Zero();
  for (int k = 0; k <= kSegments; ++k) {
    const double a = -end_angle + 2.0 * end_angle * k / kSegments;
    const Vector3 p(centre_x + arc_r * std::cos(a), 0.0, 0.5 * h + arc_r * std::sin(a));
    if (k > 0) parts.push_back({make_capsule(tube_r, 0.5 * (p - previous).norm()), segment_pose(previous, p)});
    previous = p;
  }
  return parts;
}

std::vector<Part> wine_glass(double w, double h) {
  const double bowl_r = 0.5 * w;
  const double foot_r = 0.75 * bowl_r;
  const double foot_t = 0.006;
  const double stem_r = 0.004;
  const double stem_top = 0.45 * h;
  const double glass_t = 0.002;
  constexpr int kBowlSegments = 6;
  const auto bowl_radius = [&](double xi) {
    return stem_r + (bowl_r - stem_r) * std::sin(0.6 * std::numbers::pi * xi);
  };
  const auto bowl_z = [&](double xi) { return stem_top + xi * (h - stem_top); };
  std::vector<Eigen::Vector2d> profile = {
      {0, 0}, {foot_r, 0}, {foot_r, foot_t}, {stem_r, foot_t + 0.004}, {stem_r, stem_top}};
  for (int k = 1; k <= kBowlSegments; ++k)
    profile.emplace_back(bowl_radius(1.0 * k / kBowlSegments), bowl_z(1.0 * k / kBowlSegments));
  for (int k = kBowlSegments; k >= 1; --k) {
    const double xi = 1.0 * k / kBowlSegments;
    profile.emplace_back(bowl_radius(xi) - glass_t, k == 1 ? bowl_z(xi) + 0.003 : bowl_z(xi));
  }
  profile.emplace_back(0.0, bowl_z(1.0 / kBowlSegments) + 0.003);
  return {{make_revolved(std::move(profile)), Isometry3::Identity()}};
}

std::vector<Part> drill(double w, double h) {
  Isometry3 handle = translation(-0.05 * h, 0.0, 0.43 * h);
  handle.linear() = Eigen::AngleAxisd(15.0 * std::numbers::pi / 180.0, Vector3::UnitY()).toRotationMatrix();
  Isometry3 barrel = translation(0.30 * h, 0.0, 0.83 * h);
  barrel.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3::UnitY()).toRotationMatrix();  // z -> +x
  return {{make_box(Vector3(0.225 * h, 0.55 * w, 0.09 * h)), translation(0.0, 0.0, 0.09 * h)},
          {make_box(Vector3(0.11 * h, 0.4 * w, 0.27 * h)), handle},
          {make_box(Vector3(0.3 * h, 0.5 * w, 0.16 * h)), translation(0.05 * h, 0.0, 0.84 * h)},
          {make_cylinder(0.25 * w, 0.2 * h), barrel}};
}

}  // namespace

std::string_view to_string(ObjectKind kind) noexcept {
  switch (kind) {
    case ObjectKind::kCylinder: return "cylinder";
    case ObjectKind::kBox: return "box";
    case ObjectKind::kSphere: return "sphere";
    case ObjectKind::kBottle: return "bottle";
    case ObjectKind::kMug: return "mug";
    case ObjectKind::kWineGlass: return "wine_glass";
    case ObjectKind::kDrill: return "drill";
  }
  return "unknown";
}

lib::Result<ObjectKind> parse_object_kind(std::string_view name) noexcept {
  for (ObjectKind k : kAllObjectKinds) {
    if (to_string(k) == name) return k;
  }
  return lib::make_error(lib::ErrorCode::kNotFound,
                         "unknown object kind '%.*s' (cylinder, box, sphere, bottle, mug, wine_glass, drill)",
                         static_cast<int>(std::min<std::size_t>(name.size(), 40)), name.data());
}

lib::Result<std::vector<PlacedShape>> build_object_parts(const ObjectTruth& t) {
  const bool sizes_ok = std::isfinite(t.width_m) && std::isfinite(t.depth_m) && std::isfinite(t.height_m) &&
                        t.width_m > 0 && t.depth_m > 0 && t.height_m > 0;
  if (!sizes_ok) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "object sizes w=%g d=%g h=%g m must be finite and > 0",
                           t.width_m, t.depth_m, t.height_m);
  }
  if (!t.X_WO.matrix().allFinite())
    return lib::Status(lib::ErrorCode::kInvalidArgument, "object pose X_WO is not finite");
  std::vector<Part> parts;
  const double w = t.width_m;
  const double h = t.height_m;
  switch (t.kind) {
    case ObjectKind::kCylinder: parts = {{make_cylinder(0.5 * w, h), Isometry3::Identity()}}; break;
    case ObjectKind::kBox:
      parts = {{make_box(Vector3(0.5 * t.depth_m, 0.5 * w, 0.5 * h)), translation(0, 0, 0.5 * h)}};
      break;
    case ObjectKind::kSphere: parts = {{make_sphere(0.5 * w), translation(0, 0, 0.5 * w)}}; break;
    case ObjectKind::kBottle: parts = bottle(w, h); break;
    case ObjectKind::kMug: parts = mug(w, h); break;
    case ObjectKind::kWineGlass: parts = wine_glass(w, h); break;
    case ObjectKind::kDrill: parts = drill(w, h); break;
  }
  std::vector<PlacedShape> placed;
  placed.reserve(parts.size());
  for (Part& p : parts) placed.emplace_back(std::move(p.shape), t.X_WO * p.X_OS);
  return placed;
}

}  // namespace cgrasp::hal::sim
