#include "cgrasp/hal/camera/sim_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

namespace cgrasp::hal::sim {
namespace {

using lib::ErrorCode;
using lib::Vector3;

Vector3 in_world(const Scene& s, const Vector3& p_O) { return s.object().X_WO * p_O; }

TEST(SimScene, EveryKindBuildsRestsOnTheTableAndIsDeterministicPerSeed) {
  const SceneRandomization ranges;
  for (ObjectKind kind : kAllObjectKinds) {
    SCOPED_TRACE(std::string(to_string(kind)));
    auto a = make_scene(kind, 42, ranges);
    auto b = make_scene(kind, 42, ranges);
    auto c = make_scene(kind, 43, ranges);
    ASSERT_TRUE(a.ok() && b.ok() && c.ok());
    EXPECT_TRUE(a->object().X_WO.isApprox(b->object().X_WO, 0.0));
    EXPECT_EQ(a->object().width_m, b->object().width_m);
    EXPECT_FALSE(a->object().X_WO.isApprox(c->object().X_WO, 1e-6));
    EXPECT_NEAR(a->object_bounds_W().min().z(), a->table_top_z_m(), 1e-9);
    EXPECT_GE(a->object().width_m, ranges.width_min_m);
    EXPECT_LE(a->object().width_m, ranges.width_max_m);
    const Vector3 p = a->object().X_WO.translation();
    EXPECT_TRUE(p.x() >= ranges.x_min_m && p.x() <= ranges.x_max_m && p.y() >= ranges.y_min_m &&
                p.y() <= ranges.y_max_m);
    if (kind == ObjectKind::kSphere) {
      EXPECT_EQ(a->object().height_m, a->object().width_m);
    }
    if (kind == ObjectKind::kBox) {
      EXPECT_GE(a->object().depth_m, a->object().width_m);
      EXPECT_LE(a->object().depth_m, ranges.box_depth_ratio_max * a->object().width_m);
    }
    std::vector<Eigen::Vector3f> s1, s2;
    a->objects().front().sample_surface(500, 9, s1);
    b->objects().front().sample_surface(500, 9, s2);
    ASSERT_EQ(s1.size(), 500u);
    EXPECT_EQ(s1, s2);
  }
}

TEST(SimScene, SizesStayInNarrowRanges) {
  SceneRandomization r;
  r.width_min_m = 0.05;
  r.width_max_m = 0.055;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    auto s = make_scene(ObjectKind::kCylinder, seed, r);
    ASSERT_TRUE(s.ok());
    EXPECT_GE(s->object().width_m, 0.05);
    EXPECT_LE(s->object().width_m, 0.055);
    // The cylinder's footprint diameter equals its width whatever the yaw.
    EXPECT_NEAR(s->object_bounds_W().sizes().x(), s->object().width_m, 1e-9);
  }
}

TEST(SimScene, ObjectContainsHandPickedPointsOfTheMug) {
  auto s = make_named_scene("mug");  // width 0.08, height 0.10
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->object_contains(in_world(*s, {0, 0, 0.05})));      // inside the cup: empty
  EXPECT_TRUE(s->object_contains(in_world(*s, {0, 0, 0.004})));      // the floor
  EXPECT_TRUE(s->object_contains(in_world(*s, {0, -0.038, 0.05})));  // the wall (r 0.036..0.04)
  EXPECT_FALSE(s->object_contains(in_world(*s, {0, -0.045, 0.05})));
  EXPECT_FALSE(s->object_contains(in_world(*s, {0, 0, -0.01})));  // under it: the table, not the object
  // The handle's apex lies on +x of O at mid height, about 0.06 m from the axis.
  bool handle = false;
  for (double x = 0.045; x < 0.075; x += 0.001) handle = handle || s->object_contains(in_world(*s, {x, 0, 0.05}));
  EXPECT_TRUE(handle);
  EXPECT_FALSE(s->object_contains(in_world(*s, {0.05, 0, 0.05})));  // the hole of the handle
}

TEST(SimScene, ObjectContainsHandPickedPointsOfTheWineGlassAndBottle) {
  auto g = make_named_scene("wine_glass");  // bowl radius 0.0375, stem radius 0.004, stem top 0.081
  ASSERT_TRUE(g.ok());
  EXPECT_TRUE(g->object_contains(in_world(*g, {0, 0, 0.05})));      // stem
  EXPECT_FALSE(g->object_contains(in_world(*g, {0.01, 0, 0.05})));  // beside the stem
  EXPECT_TRUE(g->object_contains(in_world(*g, {0.02, 0, 0.003})));  // foot
  EXPECT_FALSE(g->object_contains(in_world(*g, {0, 0, 0.15})));     // inside the bowl
  auto b = make_named_scene("bottle");                              // radius 0.0325, height 0.22, neck radius 0.00975
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(b->object_contains(in_world(*b, {0, 0, 0.1})));
  EXPECT_TRUE(b->object_contains(in_world(*b, {0, 0.009, 0.21})));
  EXPECT_FALSE(b->object_contains(in_world(*b, {0, 0.02, 0.21})));
  EXPECT_FALSE(b->object_contains(in_world(*b, {0, 0, 0.225})));
}

// For rays from camera-like positions: just before the first object hit the point is outside
// the object, just after it inside. Ties ray casting and containment together for every kind.
TEST(SimScene, RayHitsAgreeWithContainmentOnEveryKind) {
  for (ObjectKind kind : kAllObjectKinds) {
    SCOPED_TRACE(std::string(to_string(kind)));
    auto s = make_scene(kind, 5);
    ASSERT_TRUE(s.ok());
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    const Vector3 centre = s->object_bounds_W().center();
    int object_hits = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vector3 eye = centre + Vector3(u(rng) * 0.8, u(rng) * 0.8, 0.3 + std::abs(u(rng)) * 0.6);
      const Vector3 target = centre + 0.6 * s->object_bounds_W().sizes().cwiseProduct(Vector3(u(rng), u(rng), u(rng)));
      const Vector3 d = (target - eye).normalized();
      const RayHit hit = s->cast_ray(eye, d, 5.0);
      if (hit.surface != RayHit::Surface::kObject) continue;
      ++object_hits;
      EXPECT_FALSE(s->object_contains(eye + (hit.distance_m - 1e-5) * d));
      EXPECT_TRUE(s->object_contains(eye + (hit.distance_m + 1e-5) * d));
    }
    EXPECT_GT(object_hits, 1000);
  }
}

TEST(SimScene, TableIsHitBesideTheObject) {
  auto s = make_named_scene("cylinder");
  ASSERT_TRUE(s.ok());
  const RayHit hit = s->cast_ray({0.2, 0.3, 1.0}, {0, 0, -1}, 5.0);
  EXPECT_EQ(hit.surface, RayHit::Surface::kTable);
  EXPECT_NEAR(hit.distance_m, 1.0, 1e-12);
  const RayHit top = s->cast_ray({0.5, 0.0, 1.0}, {0, 0, -1}, 5.0);
  EXPECT_EQ(top.surface, RayHit::Surface::kObject);
  EXPECT_NEAR(top.distance_m, 1.0 - 0.14, 1e-12);
  EXPECT_FALSE(s->cast_ray({0.5, 0.0, 1.0}, {0, 0, 1}, 5.0).hit());
}

TEST(SimScene, SurfaceSamplesSkipBuriedFaces) {
  auto s = make_named_scene("bottle");
  ASSERT_TRUE(s.ok());
  std::vector<Eigen::Vector3f> pts;
  s->objects().front().sample_surface(20000, 3, pts);
  const lib::Isometry3 X_OW = s->object().X_WO.inverse();
  int buried = 0;
  for (const auto& p : pts) {
    const Vector3 p_O = X_OW * p.cast<double>();
    // The disk where body and shoulder meet (z = 0.6 h = 0.132) is inside the bottle.
    if (std::abs(p_O.z() - 0.132) < 1e-6 && std::hypot(p_O.x(), p_O.y()) < 0.0325 - 1e-4) ++buried;
    EXPECT_TRUE(s->object_bounds_W().exteriorDistance(p.cast<double>()) < 1e-6);
  }
  EXPECT_EQ(buried, 0);
}

TEST(SimScene, BadRangesAndNamesAreTypedErrors) {
  SceneRandomization r;
  r.width_min_m = 0.1;
  r.width_max_m = 0.05;
  EXPECT_EQ(make_scene(ObjectKind::kMug, 1, r).status().code(), ErrorCode::kInvalidArgument);
  r = SceneRandomization{};
  r.x_max_m = std::nan("");
  EXPECT_EQ(make_scene(ObjectKind::kMug, 1, r).status().code(), ErrorCode::kInvalidArgument);
  r = SceneRandomization{};
  r.y_max_m = 2.0;
  EXPECT_EQ(make_scene(ObjectKind::kMug, 1, r).status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(make_named_scene("teapot").status().code(), ErrorCode::kNotFound);
  EXPECT_EQ(parse_object_kind("teapot").status().code(), ErrorCode::kNotFound);
  for (ObjectKind k : kAllObjectKinds) EXPECT_EQ(*parse_object_kind(to_string(k)), k);
  for (std::string_view name : named_scenes()) EXPECT_TRUE(make_named_scene(name).ok()) << name;
  ObjectTruth t;
  t.width_m = -1;
  EXPECT_EQ(build_scene(t).status().code(), ErrorCode::kInvalidArgument);
}

// Footprints (bounds in the table plane) of two objects of a scene, the gap between them.
double footprint_gap_m(const SceneObject& a, const SceneObject& b) {
  const Eigen::Vector2d gap = (a.bounds_W.min().head<2>() - b.bounds_W.max().head<2>())
                                  .cwiseMax(b.bounds_W.min().head<2>() - a.bounds_W.max().head<2>());
  return gap.maxCoeff();  // > 0: apart along the axis with the larger gap
}

TEST(SimClutter, ScenesHoldThreeToSixObjectsApartOnTheTableDeterministicPerSeed) {
  const ClutterRandomization ranges;
  std::map<std::size_t, int> counts;
  std::set<ObjectKind> kinds;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    SCOPED_TRACE(seed);
    auto a = make_clutter_scene(seed, ranges);
    ASSERT_TRUE(a.ok()) << a.status().to_string();
    const std::span<const SceneObject> objects = a->objects();
    ++counts[objects.size()];
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const ObjectTruth& t = objects[i].truth;
      kinds.insert(t.kind);
      const Vector3 p = t.X_WO.translation();
      EXPECT_GE(p.x(), ranges.objects.x_min_m);
      EXPECT_LE(p.x(), ranges.objects.x_max_m);
      EXPECT_GE(p.y(), ranges.objects.y_min_m);
      EXPECT_LE(p.y(), ranges.objects.y_max_m);
      EXPECT_NEAR(objects[i].bounds_W.min().z(), a->table_top_z_m(), 1e-9);
      EXPECT_GE(t.width_m, ranges.objects.width_min_m);
      EXPECT_LE(t.width_m, ranges.objects.width_max_m);
      for (std::size_t j = 0; j < i; ++j) EXPECT_GE(footprint_gap_m(objects[i], objects[j]), ranges.min_gap_m - 1e-12);
    }
    if (seed % 30 == 0) {
      auto b = make_clutter_scene(seed, ranges);
      ASSERT_TRUE(b.ok());
      ASSERT_EQ(b->objects().size(), objects.size());
      for (std::size_t i = 0; i < objects.size(); ++i) {
        EXPECT_EQ(b->objects()[i].truth.kind, objects[i].truth.kind);
        EXPECT_TRUE(b->objects()[i].truth.X_WO.isApprox(objects[i].truth.X_WO, 0.0));
        EXPECT_EQ(b->objects()[i].truth.height_m, objects[i].truth.height_m);
      }
    }
  }
  EXPECT_EQ(counts.size(), 4u);  // 3, 4, 5 and 6 objects all occur
  EXPECT_EQ(counts.begin()->first, 3u);
  EXPECT_EQ(counts.rbegin()->first, 6u);
  EXPECT_EQ(kinds.size(), std::size(kAllObjectKinds));
  auto other = make_clutter_scene(1, ranges);
  auto first = make_clutter_scene(0, ranges);
  ASSERT_TRUE(other.ok() && first.ok());
  EXPECT_FALSE(other->objects()[0].truth.X_WO.isApprox(first->objects()[0].truth.X_WO, 1e-6));
}

// Rays from above onto every object's centre hit that object first; rays through the gaps hit
// the table; containment names the object a point lies in, and no other.
TEST(SimClutter, RaysHitTheNearestObjectAndContainmentIsPerObject) {
  auto s = make_clutter_scene(4);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  const std::span<const SceneObject> objects = s->objects();
  ASSERT_GE(objects.size(), 3u);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits_per_object[kMaxSceneObjects] = {};
  int object_hits = 0, grazing = 0;
  for (int n = 0; n < 4000; ++n) {
    // Eyes above every object (none is taller than 0.25 m), some low enough to look between them.
    const Vector3 eye(0.5 + 0.8 * u(rng), 0.8 * u(rng), 0.45 + 0.2 * u(rng));
    const std::size_t target = static_cast<std::size_t>(n) % objects.size();
    const Aabb& b = objects[target].bounds_W;
    const Vector3 aim = b.center() + 0.5 * b.sizes().cwiseProduct(Vector3(u(rng), u(rng), u(rng)));
    const Vector3 d = (aim - eye).normalized();
    const RayHit hit = s->cast_ray(eye, d, 5.0);
    if (hit.surface != RayHit::Surface::kObject) continue;
    ASSERT_LT(hit.object, objects.size());
    ++hits_per_object[hit.object];
    // Just past the hit lies inside the object hit (a ray grazing a 2 mm glass wall may have
    // left it again 10 um on: none, but never another object), just before it inside none.
    const Vector3 inside = eye + (hit.distance_m + 1e-5) * d;
    const int at = s->object_at(inside);
    EXPECT_TRUE(at == static_cast<int>(hit.object) || at == -1) << at << " for " << hit.object;
    EXPECT_EQ(objects[hit.object].contains(inside), at >= 0);
    grazing += at == -1;
    ++object_hits;
    EXPECT_FALSE(s->object_contains(eye + (hit.distance_m - 1e-5) * d));
    // No object along the ray before the hit (sampled every 2 mm).
    for (double t = 0.002; t < hit.distance_m - 1e-5; t += 0.002) ASSERT_EQ(s->object_at(eye + t * d), -1) << t;
  }
  EXPECT_LE(grazing, object_hits / 200) << "of " << object_hits;
  for (std::size_t i = 0; i < objects.size(); ++i) EXPECT_GT(hits_per_object[i], 0) << "object " << i;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Vector3 centre_W = objects[i].truth.X_WO * Vector3(0, 0, 0.003);  // every kind has a solid base there
    EXPECT_EQ(s->object_at(centre_W), static_cast<int>(i));
    for (std::size_t j = 0; j < objects.size(); ++j) EXPECT_EQ(objects[j].contains(centre_W), i == j);
    const RayHit down = s->cast_ray(objects[i].truth.X_WO * Vector3(0, 0, 0.5), {0, 0, -1}, 5.0);
    ASSERT_EQ(down.surface, RayHit::Surface::kObject);
    EXPECT_EQ(down.object, i);
  }
  // Off the objects' bounds: the table.
  const RayHit table = s->cast_ray({0.5, 0.45, 1.0}, {0, 0, -1}, 5.0);
  EXPECT_EQ(table.surface, RayHit::Surface::kTable);
}

TEST(SimClutter, BadRangesAndARegionTooSmallAreTypedErrors) {
  ClutterRandomization r;
  r.object_count_min = 0;
  EXPECT_EQ(make_clutter_scene(1, r).status().code(), ErrorCode::kInvalidArgument);
  r = ClutterRandomization{};
  r.object_count_min = 5;
  r.object_count_max = 4;
  EXPECT_EQ(make_clutter_scene(1, r).status().code(), ErrorCode::kInvalidArgument);
  r = ClutterRandomization{};
  r.object_count_max = kMaxSceneObjects + 1;
  EXPECT_EQ(make_clutter_scene(1, r).status().code(), ErrorCode::kInvalidArgument);
  r = ClutterRandomization{};
  r.min_gap_m = -0.01;
  EXPECT_EQ(make_clutter_scene(1, r).status().code(), ErrorCode::kInvalidArgument);
  r = ClutterRandomization{};
  r.objects.x_max_m = 2.0;  // beyond the table
  EXPECT_EQ(make_clutter_scene(1, r).status().code(), ErrorCode::kInvalidArgument);
  r = ClutterRandomization{};
  r.max_tries_per_object = 0;
  EXPECT_EQ(make_clutter_scene(1, r).status().code(), ErrorCode::kInvalidArgument);
  // Six objects on a 4 x 4 cm region cannot stand 1.5 cm apart.
  r = ClutterRandomization{};
  r.object_count_min = r.object_count_max = 6;
  r.objects.x_min_m = 0.48;
  r.objects.x_max_m = 0.52;
  r.objects.y_min_m = -0.02;
  r.objects.y_max_m = 0.02;
  const lib::Status crowded = make_clutter_scene(1, r).status();
  EXPECT_EQ(crowded.code(), ErrorCode::kNoSolution);
  EXPECT_NE(crowded.message().find("no free place"), std::string_view::npos) << crowded.to_string();
}

}  // namespace
}  // namespace cgrasp::hal::sim
