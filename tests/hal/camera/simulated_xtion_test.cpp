#include "cgrasp/hal/camera/simulated_xtion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "cgrasp/lib/alloc_probe.hpp"

namespace cgrasp::hal {
namespace {

using lib::ErrorCode;
using lib::Vector3;

sim::Scene sphere_scene(double radius_m) {
  sim::ObjectTruth t;
  t.kind = sim::ObjectKind::kSphere;
  t.width_m = t.depth_m = t.height_m = 2 * radius_m;
  t.X_WO.translation() = Vector3(0.5, 0, 0);
  return sim::build_scene(t).value();
}

SimulatedXtionConfig config_looking_at(const Vector3& eye, const Vector3& target, double noise = 1.425e-3) {
  SimulatedXtionConfig c;
  c.X_WC = look_at(eye, target).value();
  c.noise_coefficient_per_m = noise;
  return c;
}

bool same_bits(const CameraFrame& a, const CameraFrame& b) {
  return a.points_C.size() == b.points_C.size() &&
         std::memcmp(a.points_C.data(), b.points_C.data(), a.points_C.size() * sizeof(Eigen::Vector3f)) == 0;
}

TEST(LookAt, TargetProjectsToTheOpticalAxisWithImageUpAlongUp) {
  const Vector3 eye(0, 0.3, 0.8), target(0.5, 0, 0.05);
  auto X_WC = look_at(eye, target);
  ASSERT_TRUE(X_WC.ok());
  const Vector3 p_C = X_WC->inverse() * target;
  EXPECT_NEAR(p_C.x(), 0, 1e-12);
  EXPECT_NEAR(p_C.y(), 0, 1e-12);
  EXPECT_NEAR(p_C.z(), (target - eye).norm(), 1e-12);
  EXPECT_LT(X_WC->linear().col(1).dot(Vector3::UnitZ()), 0.0);  // image y (down) points down
  EXPECT_NEAR(X_WC->linear().determinant(), 1.0, 1e-12);
  EXPECT_EQ(look_at(eye, eye).status().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(look_at({0, 0, 1}, {0, 0, 0}).status().code(), ErrorCode::kInvalidArgument);  // straight down
  auto orbit = orbit_camera(target, 0.8, std::numbers::pi / 4, std::numbers::pi);
  ASSERT_TRUE(orbit.ok());
  EXPECT_NEAR((orbit->translation() - target).norm(), 0.8, 1e-12);
  EXPECT_LT(orbit->translation().x(), target.x());  // azimuth pi: on the -x side
  EXPECT_NEAR(orbit->translation().z() - target.z(), 0.8 * std::sqrt(0.5), 1e-12);
}

TEST(SimulatedXtion, ExactDepthOfASphereMatchesTheAnalyticRayDistance) {
  const double r = 0.1;
  const Vector3 centre(0.5, 0, r);
  const Vector3 eye = centre + Vector3(-1.2, 0, 0.3);
  SimulatedXtion cam(sphere_scene(r), config_looking_at(eye, centre, 0.0));
  ASSERT_TRUE(cam.configure().ok());
  CameraFrame frame;
  ASSERT_TRUE(cam.read(frame).ok());
  ASSERT_EQ(frame.width, 640);
  ASSERT_EQ(frame.height, 480);
  ASSERT_TRUE(frame.organized());
  ASSERT_TRUE(frame.X_WC.has_value());
  const lib::Isometry3 X_CW = frame.X_WC->inverse();
  const Vector3 c_C = X_CW * centre;
  int on_sphere = 0;
  for (int v = 200; v < 280; ++v) {
    for (int u = 280; u < 360; ++u) {
      const Eigen::Vector3f& p = frame.points_C[static_cast<std::size_t>(v) * 640 + u];
      const Vector3 d = Vector3((u - 319.5) / 570.3, (v - 239.5) / 570.3, 1).normalized();
      const double b = d.dot(c_C);
      const double disc = b * b - (c_C.squaredNorm() - r * r);
      if (disc < 1e-6) continue;  // rim pixels may see the table
      const double t = b - std::sqrt(disc);
      ASSERT_TRUE(p.allFinite()) << u << "," << v;
      EXPECT_NEAR(p.z(), t * d.z(), 2e-6) << u << "," << v;
      EXPECT_NEAR((p.cast<double>().normalized() - d).norm(), 0.0, 1e-6);
      ++on_sphere;
    }
  }
  EXPECT_GT(on_sphere, 3000);
  // Centre pixel: depth of the near surface, |eye - centre| - r.
  EXPECT_NEAR(frame.points_C[240 * 640 + 320].norm(), (eye - centre).norm() - r, 1e-3);
}

TEST(SimulatedXtion, NoisyDepthOfTheSphereCentreIsWithinNoise) {
  const double r = 0.1;
  const Vector3 centre(0.5, 0, r);
  const Vector3 eye = centre + Vector3(-1.5, 0, 0.5);
  SimulatedXtion cam(sphere_scene(r), config_looking_at(eye, centre));
  ASSERT_TRUE(cam.configure().ok());
  CameraFrame frame;
  ASSERT_TRUE(cam.read(frame).ok());
  const double expected_z = (eye - centre).norm() - r;  // ~1.48 m: sigma ~3.1 mm
  const double sigma = 1.425e-3 * expected_z * expected_z;
  const float z = frame.points_C[240 * 640 + 320].z();
  EXPECT_NEAR(z, expected_z, 4 * sigma);
}

// Normalised residuals (noisy - exact) / (1.425e-3 z^2) of every pixel must be standard normal.
TEST(SimulatedXtion, NoiseSigmaFollowsTheQuadraticModel) {
  auto scene = sim::make_named_scene("mug");
  ASSERT_TRUE(scene.ok());
  SimulatedXtionConfig c;
  c.X_WC = default_camera_pose(*scene);
  c.noise_coefficient_per_m = 0.0;
  SimulatedXtion exact(*scene, c);
  c.noise_coefficient_per_m = 1.425e-3;
  c.seed = 77;
  SimulatedXtion noisy(*scene, c);
  ASSERT_TRUE(exact.configure().ok());
  ASSERT_TRUE(noisy.configure().ok());
  CameraFrame truth, frame;
  ASSERT_TRUE(exact.read(truth).ok());
  ASSERT_TRUE(noisy.read(frame).ok());
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < truth.points_C.size(); ++i) {
    if (!truth.points_C[i].allFinite() || !frame.points_C[i].allFinite()) continue;
    const double z = truth.points_C[i].z();
    const double e = (frame.points_C[i].z() - z) / (1.425e-3 * z * z);
    // Noise is along the ray: the point stays on its pixel's ray.
    ASSERT_NEAR((frame.points_C[i].normalized() - truth.points_C[i].normalized()).norm(), 0.0, 1e-5);
    sum += e;
    sum2 += e * e;
    ++n;
  }
  ASSERT_GT(n, 100000u);
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(std_dev, 1.0, 0.1);   // the brief's bound
  EXPECT_NEAR(std_dev, 1.0, 0.02);  // and what ~250k samples actually give
}

TEST(SimulatedXtion, FramesAreDeterministicPerSeedAndIndependentOfThreads) {
  auto scene = sim::make_named_scene("drill");
  ASSERT_TRUE(scene.ok());
  SimulatedXtionConfig c;
  c.X_WC = default_camera_pose(*scene);
  c.seed = 5;
  SimulatedXtion a(*scene, c), b(*scene, c);
  c.threads = 1;
  SimulatedXtion single(*scene, c);
  c.threads = 2;
  c.seed = 6;
  SimulatedXtion other(*scene, c);
  for (auto* cam : {&a, &b, &single, &other}) ASSERT_TRUE(cam->configure().ok());
  CameraFrame fa, fb, fs, fo, fa2;
  ASSERT_TRUE(a.read(fa).ok());
  ASSERT_TRUE(b.read(fb).ok());
  ASSERT_TRUE(single.read(fs).ok());
  ASSERT_TRUE(other.read(fo).ok());
  EXPECT_TRUE(same_bits(fa, fb));
  EXPECT_TRUE(same_bits(fa, fs));
  EXPECT_FALSE(same_bits(fa, fo));
  ASSERT_TRUE(a.read(fa2).ok());  // the next frame has fresh noise
  EXPECT_FALSE(same_bits(fa, fa2));
  EXPECT_EQ(fa2.sequence, fa.sequence + 1);
  ASSERT_TRUE(a.configure().ok());  // configure restarts the sequence
  ASSERT_TRUE(a.read(fa2).ok());
  EXPECT_TRUE(same_bits(fa, fa2));
}

// Every exact point, mapped to W, lies on the table top or on the true object.
TEST(SimulatedXtion, PointsMapBackOntoTheSceneInW) {
  auto scene = sim::make_named_scene("wine_glass");
  ASSERT_TRUE(scene.ok());
  SimulatedXtionConfig c;
  c.X_WC = default_camera_pose(*scene);
  c.noise_coefficient_per_m = 0;
  SimulatedXtion cam(*scene, c);
  ASSERT_TRUE(cam.configure().ok());
  CameraFrame f;
  ASSERT_TRUE(cam.read(f).ok());
  std::size_t table = 0, object = 0, holes = 0;
  for (const auto& p : f.points_C) {
    if (!p.allFinite()) {
      ++holes;
      continue;
    }
    const Vector3 p_W = *f.X_WC * p.cast<double>();
    if (std::abs(p_W.z() - scene->table_top_z_m()) < 1e-5) {
      ++table;
      continue;
    }
    EXPECT_LT(scene->object_bounds_W().exteriorDistance(p_W), 1e-5);
    ++object;
  }
  EXPECT_GT(object, 2000u);
  EXPECT_GT(table, 100000u);
  EXPECT_GT(holes, 0u);  // beyond the table edge is empty space
}

TEST(SimulatedXtion, DepthsOutsideTheRangeAreHoles) {
  const Vector3 centre(0.5, 0, 0.1);
  SimulatedXtion far(sphere_scene(0.1), config_looking_at(centre + Vector3(-4.0, 0, 0.6), centre));
  SimulatedXtion near(sphere_scene(0.1), config_looking_at(centre + Vector3(-0.45, 0, 0.05), centre));
  ASSERT_TRUE(far.configure().ok());
  ASSERT_TRUE(near.configure().ok());
  CameraFrame ff, fn;
  ASSERT_TRUE(far.read(ff).ok());
  ASSERT_TRUE(near.read(fn).ok());
  EXPECT_FALSE(ff.points_C[240 * 640 + 320].allFinite());  // sphere at ~3.95 m
  EXPECT_FALSE(fn.points_C[240 * 640 + 320].allFinite());  // sphere at ~0.35 m
  for (const CameraFrame* f : {&ff, &fn}) {
    for (const auto& p : f->points_C) {
      if (p.allFinite()) {
        EXPECT_GE(p.z(), 0.5f);
        EXPECT_LE(p.z(), 3.5f);
      }
    }
  }
}

TEST(SimulatedXtion, ReadAllocatesNothing) {
  auto scene = sim::make_named_scene("mug");
  ASSERT_TRUE(scene.ok());
  SimulatedXtionConfig c;
  c.X_WC = default_camera_pose(*scene);
  SimulatedXtion cam(*scene, c);
  ASSERT_TRUE(cam.configure().ok());
  CameraFrame frame;  // capacity reserved here, at init
  ASSERT_TRUE(cam.read(frame).ok());
  lib::AllocationProbe probe(lib::AllocationProbe::Scope::kAllThreads);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(cam.read(frame).ok());
  ASSERT_TRUE(cam.set_pose(c.X_WC).ok());
  ASSERT_TRUE(cam.read(frame).ok());
  EXPECT_EQ(probe.allocations(), 0u);
}

TEST(SimulatedXtion, MisuseIsATypedError) {
  auto scene = sim::make_named_scene("box");
  ASSERT_TRUE(scene.ok());
  SimulatedXtionConfig c;
  c.X_WC = default_camera_pose(*scene);
  SimulatedXtion cam(*scene, c);
  CameraFrame frame;
  EXPECT_EQ(cam.read(frame).code(), ErrorCode::kFailedPrecondition);
  ASSERT_TRUE(cam.configure().ok());
  CameraFrame small(100);
  EXPECT_EQ(cam.read(small).code(), ErrorCode::kCapacityExceeded);
  lib::Isometry3 skewed = c.X_WC;
  skewed.linear()(0, 1) += 0.1;
  EXPECT_EQ(cam.set_pose(skewed).code(), ErrorCode::kInvalidArgument);
  c.X_WC = skewed;
  SimulatedXtion bad_pose(*scene, c);
  EXPECT_EQ(bad_pose.configure().code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(bad_pose.state(), LifecycleState::kError);
  c.X_WC = default_camera_pose(*scene);
  c.intrinsics.fx = -1;
  SimulatedXtion bad_k(*scene, c);
  EXPECT_EQ(bad_k.configure().code(), ErrorCode::kInvalidArgument);
  c.intrinsics = CameraIntrinsics{};
  c.noise_coefficient_per_m = std::nan("");
  SimulatedXtion bad_noise(*scene, c);
  EXPECT_EQ(bad_noise.configure().code(), ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace cgrasp::hal
