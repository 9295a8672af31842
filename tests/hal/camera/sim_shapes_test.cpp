#include "cgrasp/hal/camera/sim_shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cgrasp::hal::sim {
namespace {

using lib::Vector3;
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SimShapes, RayHitsSphereBoxAndCapsuleAtHandComputedDistances) {
  EXPECT_NEAR(ray_distance(make_sphere(0.1), {0, 0, -1}, {0, 0, 1}, 10), 0.9, 1e-12);
  EXPECT_EQ(ray_distance(make_sphere(0.1), {0, 0.11, -1}, {0, 0, 1}, 10), kInf);
  EXPECT_EQ(ray_distance(make_sphere(0.1), {0, 0, -1}, {0, 0, 1}, 0.5), kInf);  // beyond max_t

  const Shape box = make_box({0.1, 0.2, 0.3});
  EXPECT_NEAR(ray_distance(box, {-1, 0.05, 0}, {1, 0, 0}, 10), 0.9, 1e-12);
  EXPECT_NEAR(ray_distance(box, {0, 0, 2}, {0, 0, -1}, 10), 1.7, 1e-12);
  EXPECT_EQ(ray_distance(box, {-1, 0.21, 0}, {1, 0, 0}, 10), kInf);
  const Vector3 diag = Vector3(1, 1, 0).normalized();
  EXPECT_NEAR(ray_distance(box, {-1, -1, 0}, diag, 10), std::sqrt(2.0) * 0.9, 1e-12);  // enters x = -0.1

  const Shape capsule = make_capsule(0.02, 0.05);
  EXPECT_NEAR(ray_distance(capsule, {1, 0, 0}, {-1, 0, 0}, 10), 0.98, 1e-12);
  // At z = 0.06 the ray meets the upper cap sphere at x = sqrt(0.02^2 - 0.01^2).
  EXPECT_NEAR(ray_distance(capsule, {1, 0, 0.06}, {-1, 0, 0}, 10), 1 - std::sqrt(0.0003), 1e-12);
  EXPECT_NEAR(ray_distance(capsule, {0, 0, 1}, {0, 0, -1}, 10), 1 - 0.07, 1e-12);
}

TEST(SimShapes, RayHitsRevolvedSolidsOnSidesCapsAndCones) {
  const Shape cyl = make_cylinder(0.05, 0.2);
  EXPECT_NEAR(ray_distance(cyl, {1, 0, 0.1}, {-1, 0, 0}, 10), 0.95, 1e-12);
  EXPECT_NEAR(ray_distance(cyl, {0.02, 0, 1}, {0, 0, -1}, 10), 0.8, 1e-12);    // top disk
  EXPECT_NEAR(ray_distance(cyl, {0.0, 0.03, -1}, {0, 0, 1}, 10), 1.0, 1e-12);  // bottom disk
  EXPECT_EQ(ray_distance(cyl, {1, 0, 0.25}, {-1, 0, 0}, 10), kInf);
  const Vector3 d = Vector3(-1, 0, -1).normalized();  // 45 deg down onto the top, 1 cm in from the rim
  EXPECT_NEAR(ray_distance(cyl, {1.04, 0, 1.2}, d, 10), std::sqrt(2.0) * 1.0, 1e-9);
  EXPECT_NEAR(ray_distance(cyl, {1.06, 0, 1.2}, d, 10), std::sqrt(2.0) * 1.01, 1e-9);  // misses the top, hits the side

  const Shape cone = make_revolved({{0, 0}, {0.1, 0}, {0, 0.1}});
  EXPECT_NEAR(ray_distance(cone, {1, 0, 0.05}, {-1, 0, 0}, 10), 0.95, 1e-12);
  EXPECT_NEAR(ray_distance(cone, {0, 1, 0.02}, {0, -1, 0}, 10), 0.92, 1e-12);

  // A tube with a floor (the mug body): straight down the middle reaches the floor.
  const Shape tube = make_revolved({{0, 0}, {0.04, 0}, {0.04, 0.1}, {0.035, 0.1}, {0.035, 0.01}, {0, 0.01}});
  EXPECT_NEAR(ray_distance(tube, {0, 0, 1}, {0, 0, -1}, 10), 0.99, 1e-12);
  EXPECT_NEAR(ray_distance(tube, {0.0375, 0, 1}, {0, 0, -1}, 10), 0.9, 1e-12);    // rim annulus
  EXPECT_NEAR(ray_distance(tube, {0.02, 0, 0.05}, {1, 0, 0}, 10), 0.015, 1e-12);  // inner wall from inside
}

TEST(SimShapes, ContainsHandPickedPoints) {
  const Shape tube = make_revolved({{0, 0}, {0.04, 0}, {0.04, 0.1}, {0.035, 0.1}, {0.035, 0.01}, {0, 0.01}});
  EXPECT_FALSE(contains(tube, {0, 0, 0.05}));      // the hollow
  EXPECT_TRUE(contains(tube, {0.0375, 0, 0.05}));  // the wall
  EXPECT_TRUE(contains(tube, {0, 0.02, 0.005}));   // the floor
  EXPECT_FALSE(contains(tube, {0.045, 0, 0.05}));
  EXPECT_FALSE(contains(tube, {0, 0, -0.001}));
  EXPECT_TRUE(contains(make_box({0.1, 0.2, 0.3}), {0.09, -0.19, 0.29}));
  EXPECT_FALSE(contains(make_box({0.1, 0.2, 0.3}), {0.11, 0, 0}));
  EXPECT_TRUE(contains(make_capsule(0.02, 0.05), {0.01, 0.01, 0.06}));
  EXPECT_FALSE(contains(make_capsule(0.02, 0.05), {0.015, 0.015, 0.06}));
}

TEST(SimShapes, PlacedShapeTransformsRaysAndBounds) {
  lib::Isometry3 X_WS = lib::Isometry3::Identity();
  X_WS.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3::UnitY()).toRotationMatrix();  // axis z -> +x
  X_WS.translation() = Vector3(0.3, 0, 0.5);
  const PlacedShape cyl(make_cylinder(0.05, 0.2), X_WS);  // from x 0.3 to 0.5, radius 0.05 about y=0,z=0.5
  EXPECT_NEAR(cyl.bounds_W().min().x(), 0.3, 1e-12);
  EXPECT_NEAR(cyl.bounds_W().max().x(), 0.5, 1e-12);
  EXPECT_NEAR(cyl.bounds_W().max().z(), 0.55, 1e-12);
  EXPECT_NEAR(cyl.ray_distance_W({0.4, 0, 2}, {0, 0, -1}, 10), 1.45, 1e-12);
  EXPECT_EQ(cyl.ray_distance_W({0.6, 0, 2}, {0, 0, -1}, 10), kInf);
  EXPECT_TRUE(cyl.contains_W({0.45, 0.0, 0.52}));
  EXPECT_FALSE(cyl.contains_W({0.55, 0.0, 0.5}));
}

TEST(SimShapes, SurfaceSamplesLieOnTheSurfaceAndAreUniformByArea) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 2000; ++i) EXPECT_NEAR(sample_surface(make_sphere(0.1), rng).norm(), 0.1, 1e-12);
  const Shape box = make_box({0.1, 0.2, 0.3});
  for (int i = 0; i < 2000; ++i) {
    const Vector3 p = sample_surface(box, rng);
    EXPECT_NEAR((p.cwiseAbs().array() / box.half_extents_m.array()).maxCoeff(), 1.0, 1e-12);
  }
  // Cylinder r 0.05, h 0.2: lateral 2 pi r h over the total 2 pi r (h + r) = 0.8.
  const Shape cyl = make_cylinder(0.05, 0.2);
  EXPECT_NEAR(surface_area_m2(cyl), 2 * std::numbers::pi * 0.05 * 0.25, 1e-12);
  int lateral = 0;
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) {
    const Vector3 p = sample_surface(cyl, rng);
    const double r = std::hypot(p.x(), p.y());
    const bool on_side = std::abs(r - 0.05) < 1e-9;
    const bool on_cap = (std::abs(p.z()) < 1e-12 || std::abs(p.z() - 0.2) < 1e-12) && r <= 0.05 + 1e-12;
    EXPECT_TRUE(on_side || on_cap);
    lateral += on_side && !on_cap ? 1 : 0;
  }
  EXPECT_NEAR(lateral / static_cast<double>(kN), 0.8, 0.015);
  // On a disk cap the radius of a uniform sample has mean 2/3 R.
  double mean_r = 0;
  int caps = 0;
  for (int i = 0; i < kN; ++i) {
    const Vector3 p = sample_surface(cyl, rng);
    if (std::abs(p.z() - 0.2) < 1e-12) {
      mean_r += std::hypot(p.x(), p.y());
      ++caps;
    }
  }
  EXPECT_NEAR(mean_r / caps, 2.0 / 3.0 * 0.05, 0.001);
}

}  // namespace
}  // namespace cgrasp::hal::sim
