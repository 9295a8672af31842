#include "cgrasp/grasp/grasp_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cgrasp/lib/alloc_probe.hpp"
#include "synthetic_cloud.hpp"

namespace cgrasp::grasp {
namespace {

const Eigen::Vector3f kCamera(0.f, -0.5f, 0.6f);

GraspInput input_of(const std::vector<Eigen::Vector3f>& cloud) {
  GraspInput in;
  in.points_F = cloud;
  in.p_camera_F = kCamera.cast<double>();
  return in;
}

std::unique_ptr<GraspPlanner> planner(const GraspConfig& config = {}) {
  auto p = GraspPlanner::create(config);
  EXPECT_TRUE(p.ok()) << p.status().to_string();
  return std::move(p).value();
}

// The checks of the quality benchmark, on a cylinder whose whole surface is known.
// camera: nullopt for an estimated sensor, which says nothing of the side the hand may come from.
void expect_valid(const Grasp& g, const test::Cylinder& cyl, const GraspConfig& config,
                  const std::optional<Eigen::Vector3d>& camera = kCamera.cast<double>()) {
  const CShape shape = CShape::from(config.gripper);
  const Eigen::Isometry3f X_GF = g.X_FG.inverse().cast<float>();
  int enveloped = 0;
  for (const Eigen::Vector3f& p_F : cyl.surface(0.002f)) {
    const Eigen::Vector3f p = X_GF * p_F;
    EXPECT_FALSE(shape.collides(p.x(), p.y(), p.z()))
        << "true surface point inside the hand: " << p_F.transpose() << " (in G: " << p.transpose() << ")";
    enveloped += shape.envelops(p.x(), p.y(), p.z());
  }
  EXPECT_GT(enveloped, 20) << "the object is not between the fingers";
  // Reachable from the camera side: the hand approaches away from the camera.
  if (camera) {
    EXPECT_GT(g.approach_F.dot(g.X_FG.translation() - *camera), 0.0);
  }
  EXPECT_NEAR(g.X_FG.linear().determinant(), 1.0, 1e-5);
}

TEST(GraspPlanner, GraspsACylinderOnATable) {
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  auto p = planner();
  auto r = p->plan(input_of(cloud), lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->points.planes, 1);
  EXPECT_GT(r->points.unseen, 0u);
  EXPECT_GT(r->grasp.width_m, 0.04);  // the 60 mm cylinder, seen partly
  EXPECT_LT(r->grasp.width_m, p->config().gripper.max_opening_m);
  EXPECT_FALSE(r->enveloped_F.empty());
  expect_valid(r->grasp, cyl, p->config());
}

TEST(GraspPlanner, SegmentedCylinderWithoutTable) {
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, false);
  auto p = planner();
  auto r = p->plan(input_of(cloud), lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->points.planes, 0);
  expect_valid(r->grasp, cyl, p->config());
}

TEST(GraspPlanner, StageTimesInWallAndCpuAddUpToTheTotals) {
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  auto p = planner();
  auto r = p->plan(input_of(cloud), lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  for (const StageTimes* t : {&r->times, &r->cpu_times}) {
    const double stages[] = {t->crop_ms,   t->voxel_ms,   t->planes_ms, t->cluster_ms,
                             t->unseen_ms, t->normals_ms, t->search_ms};
    double sum = 0.0;
    for (double ms : stages) {
      EXPECT_GE(ms, 0.0);
      sum += ms;
    }
    EXPECT_GT(t->search_ms, 0.0);
    // The stages run one after the other inside plan(): together at most the total (the checks
    // between stages are not in any stage).
    EXPECT_LE(sum, t->total_ms + 1e-3);
    // Most of the CPU time is in the stages; the wall time between them may also hold a wait
    // for a core on a loaded machine.
    if (t == &r->cpu_times) {
      EXPECT_GT(sum, 0.5 * t->total_ms);
    }
  }
  // A thread cannot use more CPU than the wall time it ran (one thread, 10 us of clock skew).
  EXPECT_LE(r->cpu_times.total_ms, r->times.total_ms + 0.01);
  EXPECT_EQ(p->last().cpu_times.total_ms, r->cpu_times.total_ms);
}

TEST(GraspPlanner, RepeatableAndAllocationFreeAfterCreate) {
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  auto p = planner();
  auto first = p->plan(input_of(cloud), lib::Deadline::never());
  ASSERT_TRUE(first.ok());
  const Eigen::Vector3d t0 = first->grasp.X_FG.translation();
  lib::AllocationProbe probe;
  auto second = p->plan(input_of(cloud), lib::Deadline::after(std::chrono::seconds(5)));
  const auto allocations = probe.allocations();
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(allocations, 0u) << "plan() allocated " << probe.bytes() << " bytes";
  EXPECT_TRUE(second->grasp.X_FG.translation().isApprox(t0));
  // The failing paths allocate nothing either.
  const std::vector<Eigen::Vector3f> nan(100, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  probe.reset();
  EXPECT_FALSE(p->plan(input_of(nan), lib::Deadline::never()).ok());
  EXPECT_EQ(probe.allocations(), 0u);
}

TEST(GraspPlanner, RankedGraspsAreDistinctValidSortedAndCapped) {
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  for (const int cap : {1, 3, 8}) {
    GraspConfig config;
    config.max_ranked_grasps = cap;
    auto p = planner(config);
    (void)p->plan(input_of(cloud), lib::Deadline::never());  // warm-up: first-touch paths
    lib::AllocationProbe probe;
    auto r = p->plan(input_of(cloud), lib::Deadline::never());
    const auto allocations = probe.allocations();
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    EXPECT_EQ(allocations, 0u) << "plan() with " << cap << " ranked grasps allocated " << probe.bytes() << " bytes";
    const std::span<const Grasp> ranked = r->ranked;
    ASSERT_GE(ranked.size(), 1u);
    ASSERT_LE(ranked.size(), static_cast<std::size_t>(cap));
    EXPECT_TRUE(ranked[0].X_FG.isApprox(r->grasp.X_FG));
    EXPECT_EQ(ranked[0].score_sigma, r->grasp.score_sigma);
    for (std::size_t i = 0; i < ranked.size(); ++i) {
      SCOPED_TRACE(testing::Message() << "cap " << cap << ", ranked[" << i << "]");
      expect_valid(ranked[i], cyl, config);
      if (i > 0) {
        EXPECT_GE(ranking_score(ranked[i - 1], config.sigma_preference),
                  ranking_score(ranked[i], config.sigma_preference));
      }
      for (std::size_t j = 0; j < i; ++j) EXPECT_TRUE(distinct_grasps(ranked[i], ranked[j], config)) << "same as " << j;
    }
    // A cylinder seen from one side offers several approaches 20 deg apart: the planner's
    // alternatives are real (this fails if the search stops at the paper's first normal).
    if (cap > 1) {
      EXPECT_GE(ranked.size(), 2u);
    }
  }
}

TEST(GraspPlanner, RankingScoreFollowsTheSigmaPreference) {
  Grasp a, b;
  a.score_sigma = 0.2;
  b.score_sigma = 0.5;
  EXPECT_LT(ranking_score(a, SigmaPreference::kLargest), ranking_score(b, SigmaPreference::kLargest));
  EXPECT_GT(ranking_score(a, SigmaPreference::kSmallest), ranking_score(b, SigmaPreference::kSmallest));
}

TEST(GraspPlanner, DistinctMeansAnotherApproachOrAnotherPlace) {
  GraspConfig config;  // 20 deg, 30 mm
  Grasp a, b;
  b.X_FG.translation() = lib::Vector3(0.02, 0.0, 0.0);  // same approach, 20 mm away
  EXPECT_FALSE(distinct_grasps(a, b, config));
  b.X_FG.translation() = lib::Vector3(0.04, 0.0, 0.0);  // 40 mm away
  EXPECT_TRUE(distinct_grasps(a, b, config));
  b.X_FG.translation() = lib::Vector3::Zero();
  b.approach_F = lib::Vector3(std::sin(0.5), 0.0, std::cos(0.5));  // 28.6 deg
  EXPECT_TRUE(distinct_grasps(a, b, config));
  b.approach_F = lib::Vector3(std::sin(0.2), 0.0, std::cos(0.2));  // 11.5 deg
  EXPECT_FALSE(distinct_grasps(a, b, config));
}

TEST(GraspPlanner, ObjectWiderThanTheHandIsOutOfRange) {
  // A 200 mm ball: every cross-section the fingers could span is wider than the 110 mm opening.
  const auto cloud = test::sphere_view({0.f, 0.f, 0.1f}, 0.1f, kCamera);
  auto p = planner();
  auto r = p->plan(input_of(cloud), lib::Deadline::never());
  ASSERT_FALSE(r.ok()) << "grasp at " << r->grasp.X_FG.translation().transpose() << " width " << r->grasp.width_m;
  EXPECT_EQ(r.status().code(), lib::ErrorCode::kOutOfRange) << r.status().to_string();
  // The reason whole, to its last count (about 200 bytes with the gripper's name).
  const std::string_view why = r.status().message();
  EXPECT_NE(why.find("wider than 'lacquey_fetch' opens"), std::string_view::npos) << why;
  EXPECT_TRUE(why.ends_with(" variance)")) << why;
}

TEST(GraspPlanner, AnObjectTheHandFitsIsTriedBeforeALargerOneItDoesNot) {
  // The 200 mm ball of the test above, and a 60 mm cylinder 0.3 m away: the ball has more
  // points, but only the cylinder can be held.
  test::Cylinder cyl;
  cyl.cx = 0.3f;
  auto cloud = test::sphere_view({0.f, 0.f, 0.1f}, 0.1f, kCamera);
  const auto second = test::cylinder_scene(cyl, kCamera, false);
  cloud.insert(cloud.end(), second.begin(), second.end());
  auto p = planner();
  GraspInput in = input_of(cloud);
  in.search_every_object = true;
  auto r = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_EQ(r->objects.size(), 2u);
  EXPECT_EQ(r->object_index, 0u);
  EXPECT_TRUE(r->objects[0].searched);
  EXPECT_TRUE(r->objects[0].status.ok());
  EXPECT_NEAR(r->objects[0].cluster.centroid_F.x(), 0.3f, 0.03f);
  EXPECT_TRUE(r->objects[1].searched);
  EXPECT_EQ(r->objects[1].status.code(), lib::ErrorCode::kOutOfRange) << r->objects[1].status.to_string();
  expect_valid(r->grasp, cyl, p->config());
  // Without search_every_object the ball is not searched once the cylinder has a grasp.
  in.search_every_object = false;
  auto first = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(first.ok());
  EXPECT_FALSE(first->objects[1].searched);
  EXPECT_TRUE(first->grasp.X_FG.isApprox(r->grasp.X_FG));
}

// Two cylinders on a table, 0.3 m apart: the first (at the origin, the table's points with it)
// is searched first.
struct TwoCylinders {
  test::Cylinder first, second;
  std::vector<Eigen::Vector3f> cloud;
};
TwoCylinders two_cylinders() {
  TwoCylinders t;
  t.second.cx = 0.3f;
  t.second.radius_m = 0.025f;
  t.cloud = test::cylinder_scene(t.first, kCamera, true);
  const auto second = test::cylinder_scene(t.second, kCamera, false);
  t.cloud.insert(t.cloud.end(), second.begin(), second.end());
  return t;
}

// Two cylinders far apart: first_object 1 lists both but searches only the second; past the
// last object there is nothing to search.
TEST(GraspPlanner, FirstObjectSkipsTheEarlierObjectsOfTheOrder) {
  const TwoCylinders scene = two_cylinders();
  const std::vector<Eigen::Vector3f>& cloud = scene.cloud;
  auto p = planner();
  GraspInput in = input_of(cloud);
  auto from_first = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(from_first.ok()) << from_first.status().to_string();
  ASSERT_EQ(from_first->objects.size(), 2u);
  EXPECT_EQ(from_first->object_index, 0u);
  const Eigen::Vector3f second_centroid = from_first->objects[1].cluster.centroid_F;
  in.first_object = 1;
  auto from_second = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(from_second.ok()) << from_second.status().to_string();
  ASSERT_EQ(from_second->objects.size(), 2u);
  EXPECT_FALSE(from_second->objects[0].searched);
  EXPECT_TRUE(from_second->objects[1].searched);
  EXPECT_EQ(from_second->object_index, 1u);
  EXPECT_LT((from_second->grasp.X_FG.translation().cast<float>() - second_centroid).head<2>().norm(), 0.05f);
  in.first_object = 2;
  auto past = p->plan(in, lib::Deadline::never());
  EXPECT_EQ(past.status().code(), lib::ErrorCode::kNotFound) << past.status().to_string();
}

// A caller's filter (reachability, in a pick) that accepts a grasp when accept(grasp) says so,
// and records what it was told and asked.
class RecordingFilter final : public GraspFilter {
 public:
  explicit RecordingFilter(std::function<bool(const Grasp&)> accept) : accept_(std::move(accept)) {}
  lib::Status begin_object(std::span<const Eigen::Vector3f> object_F,
                           std::span<const Eigen::Vector3f> unseen_F) override {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const Eigen::Vector3f& p : object_F) sum += p;
    begun_centroids.push_back(sum / static_cast<float>(object_F.size()));
    unseen_sizes.push_back(unseen_F.size());
    return lib::Status::ok_status();
  }
  bool accepts(const Grasp& grasp) override {
    const bool ok = accept_(grasp);
    (ok ? accepted : rejected).push_back(grasp);
    return ok;
  }
  std::vector<Eigen::Vector3f> begun_centroids;
  std::vector<std::size_t> unseen_sizes;
  std::vector<Grasp> accepted, rejected;

 private:
  std::function<bool(const Grasp&)> accept_;
};

// The filter is asked of every grasp before it is ranked: a rejected best grasp makes the
// search go on to other approaches on the same object, an object whose every grasp is rejected
// gives way to the next one, and when nothing is accepted the error says so.
TEST(GraspPlanner, AFilterDecidesWhichGraspsAreRankedAndTheSearchGoesOnPastItsRejects) {
  const TwoCylinders scene = two_cylinders();
  const test::Cylinder& a = scene.first;
  const std::vector<Eigen::Vector3f>& cloud = scene.cloud;
  auto p = planner();
  GraspInput in = input_of(cloud);
  auto plain = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(plain.ok()) << plain.status().to_string();
  ASSERT_EQ(plain->object_index, 0u);
  const Grasp unfiltered_best = plain->grasp;

  // Not the unfiltered best's approach: other approaches on the first cylinder.
  const double min_angle_rad = 0.5;
  const auto angle_to_best_rad = [&unfiltered_best](const Grasp& g) {
    return std::acos(std::clamp(g.approach_F.dot(unfiltered_best.approach_F), -1.0, 1.0));
  };
  RecordingFilter other_approach([&](const Grasp& g) { return angle_to_best_rad(g) > min_angle_rad; });
  in.filter = &other_approach;
  auto r = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->object_index, 0u);
  ASSERT_EQ(other_approach.begun_centroids.size(), 1u);
  EXPECT_NEAR(other_approach.begun_centroids[0].x(), 0.0f, 0.03f);
  EXPECT_GT(other_approach.unseen_sizes[0], 0u);
  EXPECT_GE(other_approach.rejected.size(), 1u);
  EXPECT_EQ(r->search.filter_rejects, other_approach.rejected.size());
  for (const Grasp& g : r->ranked) {
    EXPECT_GT(angle_to_best_rad(g), min_angle_rad);
    const auto asked = std::find_if(other_approach.accepted.begin(), other_approach.accepted.end(),
                                    [&g](const Grasp& x) { return x.X_FG.isApprox(g.X_FG); });
    EXPECT_NE(asked, other_approach.accepted.end()) << "a ranked grasp the filter was not asked of";
  }
  expect_valid(r->grasp, a, p->config());

  // Nothing on the first cylinder (x near 0): the second is searched and its grasp returned.
  RecordingFilter second_only([](const Grasp& g) { return g.X_FG.translation().x() > 0.15; });
  in.filter = &second_only;
  auto on_second = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(on_second.ok()) << on_second.status().to_string();
  EXPECT_EQ(on_second->object_index, 1u);
  ASSERT_EQ(second_only.begun_centroids.size(), 2u);
  EXPECT_NEAR(second_only.begun_centroids[1].x(), 0.3f, 0.03f);
  EXPECT_EQ(on_second->objects[0].status.code(), lib::ErrorCode::kNoSolution);
  EXPECT_NE(on_second->objects[0].status.message().find("rejected"), std::string_view::npos)
      << on_second->objects[0].status.to_string();
  EXPECT_LE(second_only.rejected.size(), 2 * kMaxFilterRejects);

  RecordingFilter none([](const Grasp&) { return false; });
  in.filter = &none;
  auto nothing = p->plan(in, lib::Deadline::never());
  EXPECT_EQ(nothing.status().code(), lib::ErrorCode::kNoSolution);
  EXPECT_NE(nothing.status().message().find("rejected"), std::string_view::npos) << nothing.status().to_string();
  EXPECT_EQ(none.begun_centroids.size(), 2u);
}

TEST(GraspPlanner, TheHandNeitherHitsNorClosesOnANeighbour) {
  // A 40 mm cylinder 25 mm beside the 60 mm target: many approaches to the target would put a
  // finger in it or close the fingers on both.
  const test::Cylinder target;
  test::Cylinder neighbour;
  neighbour.cx = 0.075f;
  neighbour.radius_m = 0.02f;
  neighbour.height_m = 0.12f;
  auto cloud = test::cylinder_scene(target, kCamera, false);
  const auto second = test::cylinder_scene(neighbour, kCamera, false);
  cloud.insert(cloud.end(), second.begin(), second.end());
  auto p = planner();
  GraspInput in = input_of(cloud);
  in.target_F = lib::Vector3(0.0, 0.0, 0.1);
  auto r = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_GT(r->search.neighbour_hits, 0u);  // the test ran
  expect_valid(r->grasp, target, p->config());
  const CShape hand = CShape::from(p->config().gripper);
  const Eigen::Isometry3f X_GF = r->grasp.X_FG.inverse().cast<float>();
  for (const Eigen::Vector3f& p_F : neighbour.surface(0.002f)) {
    const Eigen::Vector3f q = X_GF * p_F;
    EXPECT_FALSE(hand.occupies_closed(q.x(), q.y(), q.z()))
        << "neighbour point in the closed hand: " << p_F.transpose();
  }
  for (const Grasp& g : r->ranked) {
    const Eigen::Isometry3f X = g.X_FG.inverse().cast<float>();
    for (const Eigen::Vector3f& p_F : second) {
      const Eigen::Vector3f q = X * p_F;
      EXPECT_FALSE(hand.occupies_closed(q.x(), q.y(), q.z())) << "ranked grasp closes on the neighbour";
    }
  }
}

TEST(GraspPlanner, AViewpointInTheTablePlaneIsReplacedByAnEstimateAndSaysWhy) {
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  auto p = planner();
  GraspInput in = input_of(cloud);
  in.p_camera_F = lib::Vector3(0.4, 0.4, 0.0);  // a frame origin on the table, as a cell frame's
  in.camera_is_measured = false;
  auto r = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_TRUE(r->viewpoint.estimated);
  EXPECT_NE(r->viewpoint.why_not_sensor.message().find("support plane"), std::string_view::npos);
  EXPECT_NEAR(r->viewpoint.p_camera_F.z(), p->config().estimated_camera_distance_m + 0.07, 0.05);
  expect_valid(r->grasp, cyl, p->config(), std::nullopt);
  // A measured sensor there is the caller's error.
  in.camera_is_measured = true;
  auto measured = p->plan(in, lib::Deadline::never());
  ASSERT_FALSE(measured.ok());
  EXPECT_EQ(measured.status().code(), lib::ErrorCode::kInvalidArgument);
  // A good viewpoint from a file is kept.
  in = input_of(cloud);
  in.camera_is_measured = false;
  auto kept = p->plan(in, lib::Deadline::never());
  ASSERT_TRUE(kept.ok());
  EXPECT_FALSE(kept->viewpoint.estimated);
  EXPECT_TRUE(kept->viewpoint.p_camera_F.isApprox(kCamera.cast<double>()));
}

TEST(GraspPlanner, AViewpointInsideAClosedCloudWithoutTableAsksForTheSensor) {
  const test::Cylinder cyl;
  const std::vector<Eigen::Vector3f> closed = cyl.surface(0.004f);  // every side, as a mesh sample
  auto p = planner();
  GraspInput in = input_of(closed);
  in.p_camera_F = lib::Vector3(0.0, 0.0, 0.07);
  in.camera_is_measured = false;
  auto r = p->plan(in, lib::Deadline::never());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("give the sensor position"), std::string_view::npos) << r.status().to_string();
}

TEST(GraspPlanner, ThinBoxCornerIsGraspable) {
  // The corner of a 200 x 200 x 150 mm box on a table: the C-shape may pinch it diagonally,
  // with the fingers beside the two faces; the table is never entered.
  auto cloud = test::box_view({0.f, 0.f, 0.075f}, {0.1f, 0.1f, 0.075f}, kCamera);
  for (float x = -0.3f; x <= 0.3f; x += 0.005f) {
    for (float y = -0.3f; y <= 0.3f; y += 0.005f) {
      if (std::fabs(x) > 0.1f || std::fabs(y) > 0.1f) cloud.emplace_back(x, y, 0.f);
    }
  }
  auto p = planner();
  auto r = p->plan(input_of(cloud), lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const CShape shape = CShape::from(p->config().gripper);
  const Eigen::Isometry3f X_GF = r->grasp.X_FG.inverse().cast<float>();
  for (float x = -0.1f; x <= 0.1f; x += 0.004f) {
    for (float y = -0.1f; y <= 0.1f; y += 0.004f) {
      for (float z = 0.f; z <= 0.15f; z += 0.004f) {
        const bool surface = std::fabs(x) > 0.098f || std::fabs(y) > 0.098f || z < 0.002f || z > 0.148f;
        if (!surface) continue;
        const Eigen::Vector3f q = X_GF * Eigen::Vector3f(x, y, z);
        EXPECT_FALSE(shape.collides(q.x(), q.y(), q.z())) << x << " " << y << " " << z;
      }
    }
  }
  // Every hand sample stays above the table (z = 0).
  for (float yy = -shape.r2_m; yy <= shape.r2_m; yy += 0.005f) {
    for (float zz = -shape.r2_m; zz <= shape.r2_m; zz += 0.005f) {
      if (!shape.in_c_c(0.f, yy, zz)) continue;
      EXPECT_GT((r->grasp.X_FG.cast<float>() * Eigen::Vector3f(0.f, yy, zz)).z(), 0.f);
    }
  }
}

// A grasp of a ball lying on the table (z = 0): no point of its whole surface (the observed
// cloud and the hidden half, sampled every step_m) in the hand, more than 20 between the
// fingers, and every point of the C's solid (sampled every step_m) above min_hand_z_m.
void expect_holds_ball_above_table(const Grasp& g, const CShape& shape, const Eigen::Vector3f& centre, float radius,
                                   const std::vector<Eigen::Vector3f>& cloud, float step_m, float min_hand_z_m) {
  const Eigen::Isometry3f X_GF = g.X_FG.inverse().cast<float>();
  const std::vector<Eigen::Vector3f> hidden = test::sphere_view(centre, radius, -kCamera, step_m);
  int enveloped = 0;
  for (const std::vector<Eigen::Vector3f>* half : std::array<const std::vector<Eigen::Vector3f>*, 2>{&hidden, &cloud}) {
    for (const Eigen::Vector3f& p_F : *half) {
      if (p_F.z() < 0.001f) continue;  // table points
      const Eigen::Vector3f q = X_GF * p_F;
      EXPECT_FALSE(shape.collides(q.x(), q.y(), q.z())) << p_F.transpose();
      enveloped += shape.envelops(q.x(), q.y(), q.z());
    }
  }
  EXPECT_GT(enveloped, 20);
  for (float xx : {-0.5f * shape.width_m, 0.5f * shape.width_m}) {
    for (float yy = -shape.r2_m; yy <= shape.r2_m; yy += step_m) {
      for (float zz = -shape.r2_m; zz <= shape.r2_m; zz += step_m) {
        if (!shape.in_c_c(xx, yy, zz)) continue;
        EXPECT_GT((g.X_FG.cast<float>() * Eigen::Vector3f(xx, yy, zz)).z(), min_hand_z_m) << yy << " " << zz;
      }
    }
  }
}

TEST(GraspPlanner, BallOnATableIsGraspedWithTheHandAboveTheTable) {
  // A 70 mm ball on a table: only a C-shape whose axis stands along the table normal (fingers
  // sweeping parallel to the table) reaches round it; the search must find it and never touch
  // the ball's full surface (hidden side included) or dip below the table top.
  const Eigen::Vector3f centre(0.f, 0.f, 0.035f);
  const float radius = 0.035f;
  auto cloud = test::sphere_view(centre, radius, kCamera, 0.003f);
  std::erase_if(cloud, [](const Eigen::Vector3f& p) { return p.z() < 0.002f; });
  for (float x = -0.3f; x <= 0.3f; x += 0.005f) {
    for (float y = -0.3f; y <= 0.3f; y += 0.005f) {
      const Eigen::Vector3f q(x, y, 0.f);
      if (x * x + y * y < 0.01f * 0.01f) continue;  // under the ball
      // Hidden behind the ball from the camera: the segment to the camera passes through it.
      const Eigen::Vector3f d = (kCamera - q).normalized();
      const float along = (centre - q).dot(d);
      if (along > 0.f && (q + along * d - centre).norm() < radius) continue;
      cloud.push_back(q);
    }
  }
  auto p = planner();
  auto r = p->plan(input_of(cloud), lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->points.planes, 1);
  const CShape shape = CShape::from(p->config().gripper);
  for (const Grasp& g : r->ranked) expect_holds_ball_above_table(g, shape, centre, radius, cloud, 0.004f, 0.f);
}

// A 50 mm ball under the 2F-85 with its full body: at the first contact its fingers reach
// 46 mm past the C's centre, through the table; the hand stops short along the approach, the
// fingertips above the table, and still holds the ball from both sides.
TEST(GraspPlanner, AHandOverALowBallStopsShortOfTheTable) {
  auto gripper = load_gripper(std::filesystem::path(CGRASP_SOURCE_DIR) / "grasp/grippers/robotiq_2f85_full_body.yaml");
  ASSERT_TRUE(gripper.ok()) << gripper.status().to_string();
  GraspConfig config;
  config.gripper = *gripper;
  const Eigen::Vector3f centre(0.f, 0.f, 0.025f);
  const float radius = 0.025f;
  auto cloud = test::sphere_view(centre, radius, kCamera, 0.003f);
  std::erase_if(cloud, [](const Eigen::Vector3f& p) { return p.z() < 0.002f; });
  for (float x = -0.3f; x <= 0.3f; x += 0.005f) {
    for (float y = -0.3f; y <= 0.3f; y += 0.005f) {
      if (x * x + y * y > 0.03f * 0.03f) cloud.emplace_back(x, y, 0.f);
    }
  }
  auto p = planner(config);
  auto r = p->plan(input_of(cloud), lib::Deadline::never());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_GT(r->search.table_lifts, 0u);
  const CShape shape = CShape::from(p->config().gripper);
  // The whole hand, fingertips included, stays table_clearance_m above the table (1 mm for
  // the sampling of the outline).
  expect_holds_ball_above_table(r->grasp, shape, centre, radius, cloud, 0.002f,
                                static_cast<float>(config.table_clearance_m) - 0.001f);
}

TEST(GraspPlanner, ExpiredBudgetIsATypedTimeoutBeforeTheSearch) {
  // How late plan() returns is measured in bench_grasp_speed (a timed unit test would be flaky).
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  auto p = planner();
  auto r = p->plan(input_of(cloud), lib::Deadline::after(std::chrono::nanoseconds(1)));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), lib::ErrorCode::kTimeout) << r.status().to_string();
  EXPECT_EQ(p->last().search.normals_tried, 0u);
}

TEST(GraspPlanner, TinyBudgetsGiveATypedTimeoutOrAValidBestSoFar) {
  // Budgets from nothing to about the natural time cut plan() in different stages (which one
  // depends on the machine's speed and load, so the test asserts the outcome, never a time):
  // every result is kTimeout saying "within budget" or a valid grasp, allocation-free, and the
  // planner is intact for the next call.
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  auto p = planner();
  ASSERT_TRUE(p->plan(input_of(cloud), lib::Deadline::never()).ok());  // first touches of the buffers
  int timeouts = 0, grasps = 0;
  for (int budget_us : {0, 1, 5, 20, 50, 100, 200, 400, 700, 1000, 1500, 2000, 3000, 5000, 8000}) {
    for (int repeat = 0; repeat < 2; ++repeat) {
      lib::AllocationProbe probe;
      auto r = p->plan(input_of(cloud), lib::Deadline::after(std::chrono::microseconds(budget_us)));
      const auto allocations = probe.allocations();
      EXPECT_EQ(allocations, 0u) << "budget " << budget_us << " us: plan() allocated " << probe.bytes() << " bytes";
      if (!r.ok()) {
        ++timeouts;
        EXPECT_EQ(r.status().code(), lib::ErrorCode::kTimeout)
            << "budget " << budget_us << " us: " << r.status().to_string();
        EXPECT_NE(r.status().to_string().find("within budget"), std::string::npos) << r.status().to_string();
        continue;
      }
      ++grasps;
      EXPECT_FALSE(r->ranked.empty());
      EXPECT_TRUE(r->ranked[0].X_FG.isApprox(r->grasp.X_FG));
      expect_valid(r->grasp, cyl, p->config());
    }
  }
  EXPECT_EQ(timeouts + grasps, 30);
  RecordProperty("timeouts", timeouts);  // both outcomes, in --gtest_output=xml
  RecordProperty("grasps", grasps);
  auto after = p->plan(input_of(cloud), lib::Deadline::never());
  ASSERT_TRUE(after.ok()) << after.status().to_string();
  expect_valid(after->grasp, cyl, p->config());
  EXPECT_FALSE(after->budget_expired);
}

TEST(GraspPlanner, BadInputsAreTypedErrors) {
  auto p = planner();
  const std::vector<Eigen::Vector3f> none;
  EXPECT_EQ(p->plan(input_of(none), lib::Deadline::never()).status().code(), lib::ErrorCode::kInvalidArgument);
  const std::vector<Eigen::Vector3f> nan(640, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(p->plan(input_of(nan), lib::Deadline::never()).status().code(), lib::ErrorCode::kInvalidArgument);
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  GraspInput in = input_of(cloud);
  in.p_camera_F.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(p->plan(in, lib::Deadline::never()).status().code(), lib::ErrorCode::kInvalidArgument);
  in = input_of(cloud);
  in.width = 7;
  in.height = 3;
  EXPECT_EQ(p->plan(in, lib::Deadline::never()).status().code(), lib::ErrorCode::kInvalidArgument);
  std::vector<Eigen::Vector3f> table;
  for (float x = -0.3f; x <= 0.3f; x += 0.005f) {
    for (float y = -0.3f; y <= 0.3f; y += 0.005f) table.emplace_back(x, y, 0.f);
  }
  EXPECT_EQ(p->plan(input_of(table), lib::Deadline::never()).status().code(), lib::ErrorCode::kNotFound);
}

TEST(GraspPlanner, InputOverCapacityIsRefusedNotTruncated) {
  GraspConfig config;
  config.max_input_points = 1000;
  auto p = planner(config);
  const test::Cylinder cyl;
  const auto cloud = test::cylinder_scene(cyl, kCamera, true);
  ASSERT_GT(cloud.size(), 1000u);
  EXPECT_EQ(p->plan(input_of(cloud), lib::Deadline::never()).status().code(), lib::ErrorCode::kCapacityExceeded);
}

TEST(GraspPlanner, InvalidConfigIsRefusedAtCreate) {
  GraspConfig config;
  config.gripper.r2_m = 0.01;
  EXPECT_EQ(GraspPlanner::create(config).status().code(), lib::ErrorCode::kInvalidArgument);
  for (const int bad : {0, kMaxRankedGrasps + 1}) {
    GraspConfig ranked;
    ranked.max_ranked_grasps = bad;
    EXPECT_EQ(GraspPlanner::create(ranked).status().code(), lib::ErrorCode::kInvalidArgument) << bad;
  }
  GraspConfig separation;
  separation.ranked_min_separation_m = -0.01;
  EXPECT_EQ(GraspPlanner::create(separation).status().code(), lib::ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace cgrasp::grasp
