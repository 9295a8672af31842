// Meshes as collision objects (mesh_tree.hpp): the segment-triangle and point-triangle
// distances against dense sampling, the box-triangle test against FCL, and in both checkers a
// mesh against plain FCL's BVHModel<OBBRSS> on random states, a mesh cube giving the box's
// verdicts, no heap per check, bad meshes refused by name.
#include <gtest/gtest.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "../../motion/src/mesh_tree.hpp"
#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/motion/batch_collision_checker.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cluttered_scene.hpp"
#include "primitive_scene.hpp"
#include "ur5_fixture.hpp"

namespace cgrasp::motion {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kRandomStates = 3000;  // plain FCL under ASan is ~10x slower
#else
constexpr int kRandomStates = 30000;
#endif

using test::load_ur5;
using test::pose;
using test::Ur5;

lib::Vector3 random_point(std::mt19937_64& rng, double half_m) {
  std::uniform_real_distribution<double> u(-half_m, half_m);
  return {u(rng), u(rng), u(rng)};
}

// min over a grid of points of the segment and of the triangle: an upper bound of the
// distance, within the grid's spacing of it.
double sampled_distance(const lib::Vector3& p, const lib::Vector3& q, const lib::Vector3& a, const lib::Vector3& b,
                        const lib::Vector3& c, int n) {
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s <= n; ++s) {
    const lib::Vector3 x = p + (q - p) * (double(s) / n);
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j)
        best = std::min(best, (x - (a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n))).norm());
    }
  }
  return best;
}

TEST(MeshTree, SegmentTriangleDistanceMatchesDenseSampling) {
  std::mt19937_64 rng(3);
  constexpr int kGrid = 60;
  int meeting = 0;
  for (int k = 0; k < 400; ++k) {
    const lib::Vector3 a = random_point(rng, 0.5), b = random_point(rng, 0.5), c = random_point(rng, 0.5);
    const lib::Vector3 p = random_point(rng, 0.5), q = random_point(rng, 0.5);
    const double exact = std::sqrt(detail::segment_triangle_distance_sq(p, q, a, b, c));
    const double sampled = sampled_distance(p, q, a, b, c, kGrid);
    // Spacing of the grids: the longest edge over kGrid, for each of the two grids.
    const double spacing = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm(), (q - p).norm()}) / kGrid;
    EXPECT_LE(exact, sampled + 1e-12) << k;
    EXPECT_LE(sampled, exact + 2.0 * spacing) << k;
    meeting += exact == 0.0 ? 1 : 0;
    // A point is a segment of no length.
    EXPECT_NEAR(std::sqrt(detail::point_triangle_distance_sq(p, a, b, c)),
                std::sqrt(detail::segment_triangle_distance_sq(p, p, a, b, c)), 1e-12);
  }
  EXPECT_GT(meeting, 20);  // crossings are exercised
  // A degenerate triangle (a segment) is its edges.
  const lib::Vector3 a(0, 0, 0), b(1, 0, 0);
  EXPECT_NEAR(detail::segment_triangle_distance_sq({0.5, 0.3, -1}, {0.5, 0.3, 1}, a, b, 0.5 * (a + b)), 0.09, 1e-12);
}

TEST(MeshTree, BoxTriangleAgreesWithFcl) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> size(0.02, 0.3);
  const fcl::CollisionRequest<double> request;
  int total = 0, overlaps = 0;
  for (int k = 0; k < 20000; ++k) {
    const lib::Vector3 a = random_point(rng, 0.3), b = random_point(rng, 0.3), c = random_point(rng, 0.3);
    const lib::Isometry3 X = pose(random_point(rng, 0.2), 3.0 * size(rng), random_point(rng, 1.0));
    const lib::Vector3 half(size(rng), size(rng), size(rng));
    const detail::Obb box{X.translation(), X.linear(), half};
    // Only where the answer is robust: the same for the box shrunk and grown by 1e-6 m.
    const bool ours = detail::obb_triangle_overlap(box, a, b, c);
    const detail::Obb inner{box.center, box.R, half.array() - 1e-6};
    const detail::Obb outer{box.center, box.R, half.array() + 1e-6};
    if (detail::obb_triangle_overlap(inner, a, b, c) != detail::obb_triangle_overlap(outer, a, b, c)) continue;
    fcl::BVHModel<fcl::OBBRSS<double>> triangle;
    triangle.beginModel();
    triangle.addTriangle(a, b, c);
    triangle.endModel();
    fcl::Box<double> fb(2.0 * half);
    fcl::CollisionResult<double> result;
    const bool fcl_hit = fcl::collide(&fb, X, &triangle, fcl::Transform3<double>::Identity(), request, result) > 0;
    ASSERT_EQ(ours, fcl_hit) << k;
    ++total;
    overlaps += ours ? 1 : 0;
  }
  EXPECT_GT(total, 19000);
  EXPECT_GT(overlaps, total / 10);
  EXPECT_LT(overlaps, total - total / 10);
}

// The scene of the exact checks' tests with the crate (12 triangles) and the ball (1280) as
// meshes, and a second tessellated ball (1280 triangles, turned) where the arm reaches it.
std::vector<CollisionObject> mesh_scene() {
  std::vector<CollisionObject> objects = test::objects_within_reach();
  for (CollisionObject& o : objects) {
    if (o.name == "crate") o = CollisionObject::triangle_mesh("crate", o.X_WO, test::box_mesh(o.size_m));
    if (o.name == "ball") o = CollisionObject::triangle_mesh("ball", o.X_WO, test::ball_mesh(o.radius_m, 3));
  }
  lib::Isometry3 X = pose({-0.35, -0.3, 0.45}, 0.7, {1, 1, 0});
  objects.push_back(CollisionObject::triangle_mesh("globe", X, test::ball_mesh(0.1, 3)));
  return objects;
}

CollisionChecker make_single(const Ur5& ur5, const std::vector<CollisionObject>& objects) {
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  if (!checker.ok()) std::abort();
  for (const CollisionObject& o : objects) {
    if (!checker->add_object(o).ok()) std::abort();
  }
  return std::move(checker).value();
}

TEST(MeshObjects, BothCheckersAgreeWithPlainFclOnRandomStates) {
  const Ur5 ur5 = load_ur5();
  const std::vector<CollisionObject> objects = mesh_scene();
  const CollisionChecker single = make_single(ur5, objects);
  std::vector<BatchCollisionChecker> batches;
  for (const auto unit : {BatchCollisionChecker::VectorUnit::kBaseline, BatchCollisionChecker::VectorUnit::kAvx2,
                          BatchCollisionChecker::VectorUnit::kAvx512}) {
    if (!BatchCollisionChecker::cpu_has(unit)) {
      std::printf("not compared: this CPU has no %s unit\n", BatchCollisionChecker::name(unit));
      continue;
    }
    auto batch = BatchCollisionChecker::create(ur5.robot, ur5.model, objects, unit);
    ASSERT_TRUE(batch.ok()) << batch.status().message();
    batches.push_back(std::move(batch).value());
  }
  std::mt19937_64 rng(43);
  std::vector<JointVector> states(kRandomStates);
  for (auto& q : states) q = test::random_state(ur5.robot.limits(), rng);
  std::vector<std::vector<std::uint8_t>> verdicts;
  for (const BatchCollisionChecker& batch : batches) {
    std::vector<std::uint8_t> free(states.size(), 2);
    ASSERT_TRUE(batch.check(states, free).ok());
    verdicts.push_back(std::move(free));
  }
  std::array<int, 6> mesh_hits{};  // per object index < 6
  for (std::size_t i = 0; i < states.size(); ++i) {
    const CheckResult r = single.check(states[i]);
    const CheckResult fcl = single.check_plain_fcl(states[i]);
    ASSERT_EQ(r.free(), fcl.free()) << "state " << i << ": " << describe(single, r) << " / " << describe(single, fcl);
    for (std::size_t u = 0; u < batches.size(); ++u) {
      ASSERT_EQ(verdicts[u][i] == 1, r.free())
          << BatchCollisionChecker::name(batches[u].vector_unit()) << " state " << i;
    }
    if (r.verdict == StateVerdict::kStaticObstacle) ++mesh_hits[static_cast<std::size_t>(r.other)];
  }
  std::printf("object hits (table crate post ball globe): %d %d %d %d %d of %d\n", mesh_hits[0], mesh_hits[1],
              mesh_hits[2], mesh_hits[3], mesh_hits[4], kRandomStates);
  for (int k : {1, 3, 4}) EXPECT_GT(mesh_hits[static_cast<std::size_t>(k)], kRandomStates / 500) << objects[k].name;
}

TEST(MeshObjects, MeshCubeGivesTheBoxVerdicts) {
  const Ur5 ur5 = load_ur5();
  // Boxes too small for any body to lie inside them without touching a face (a mesh is a
  // surface), placed where the arm reaches.
  const lib::Isometry3 X = pose({0.35, 0.2, 0.3}, 0.5, {1, 2, 3});
  const lib::Vector3 size(0.08, 0.05, 0.06);
  const CollisionChecker as_box = make_single(ur5, {CollisionObject::box("cube", X, size)});
  const std::vector<CollisionObject> meshes = {CollisionObject::triangle_mesh("cube", X, test::box_mesh(size))};
  const CollisionChecker as_mesh = make_single(ur5, meshes);
  auto batch = BatchCollisionChecker::create(ur5.robot, ur5.model, meshes);
  ASSERT_TRUE(batch.ok());
  std::mt19937_64 rng(44);
  std::vector<JointVector> states(kRandomStates);
  for (auto& q : states) q = test::random_state(ur5.robot.limits(), rng);
  std::vector<std::uint8_t> free(states.size(), 2);
  ASSERT_TRUE(batch->check(states, free).ok());
  int hits = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const CheckResult box = as_box.check(states[i]);
    ASSERT_EQ(as_mesh.check(states[i]).verdict, box.verdict) << "state " << i;
    ASSERT_EQ(free[i] == 1, box.free()) << "state " << i;
    hits += box.verdict == StateVerdict::kStaticObstacle ? 1 : 0;
  }
  std::printf("cube hits: %d of %d\n", hits, kRandomStates);
  EXPECT_GT(hits, kRandomStates / 1000);
}

TEST(MeshObjects, CheckAllocatesNothing) {
  const Ur5 ur5 = load_ur5();
  const std::vector<CollisionObject> objects = mesh_scene();
  const CollisionChecker single = make_single(ur5, objects);
  auto batch = BatchCollisionChecker::create(ur5.robot, ur5.model, objects);
  ASSERT_TRUE(batch.ok());
  std::mt19937_64 rng(45);
  std::vector<JointVector> states(2000);
  for (auto& q : states) q = test::random_state(ur5.robot.limits(), rng);
  std::vector<std::uint8_t> free(states.size(), 2);
  int free_count = 0;
  lib::AllocationProbe probe;
  for (const auto& q : states) free_count += single.is_valid(q) ? 1 : 0;
  const auto batch_free = batch->check(states, free);
  EXPECT_EQ(probe.allocations(), 0u);
  ASSERT_TRUE(batch_free.ok());
  EXPECT_EQ(static_cast<int>(*batch_free), free_count);
  EXPECT_GT(free_count, 0);
  EXPECT_LT(free_count, 2000);
}

TEST(MeshObjects, BadMeshesAreRefusedByName) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  const lib::Isometry3 X = lib::Isometry3::Identity();
  auto bad_index = std::make_shared<TriangleMesh>(*test::box_mesh({0.1, 0.1, 0.1}));
  bad_index->triangles[3][1] = 8;
  auto flat = std::make_shared<TriangleMesh>();
  flat->vertices_O = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat->triangles = {{0, 1, 2}, {0, 0, 1}};
  auto far = std::make_shared<TriangleMesh>(*test::box_mesh({0.1, 0.1, 0.1}));
  far->vertices_O[5].x() = 1001.0;
  auto nan = std::make_shared<TriangleMesh>(*test::box_mesh({0.1, 0.1, 0.1}));
  nan->vertices_O[2].z() = std::numeric_limits<double>::quiet_NaN();
  auto empty = std::make_shared<TriangleMesh>();
  const struct {
    CollisionObject object;
    const char* cause;
  } cases[] = {
      {CollisionObject::triangle_mesh("index", X, bad_index), "triangle 3 names vertex 8 of 8"},
      {CollisionObject::triangle_mesh("flat", X, flat), "only degenerate triangles"},
      {CollisionObject::triangle_mesh("far", X, far), "vertex 5"},
      {CollisionObject::triangle_mesh("nan", X, nan), "vertex 2"},
      {CollisionObject::triangle_mesh("empty", X, empty), "0 vertices and 0 triangles"},
      {CollisionObject::triangle_mesh("none", X, nullptr), "mesh is missing"},
  };
  for (const auto& c : cases) {
    const lib::Status status = checker->add_object(c.object);
    EXPECT_EQ(status.code(), lib::ErrorCode::kInvalidArgument) << c.object.name;
    EXPECT_NE(status.message().find("'" + c.object.name + "'"), std::string::npos) << status.message();
    EXPECT_NE(status.message().find(c.cause), std::string::npos) << status.message();
    const std::vector<CollisionObject> one = {c.object};
    EXPECT_FALSE(BatchCollisionChecker::create(ur5.robot, ur5.model, one).ok()) << c.object.name;
  }
  EXPECT_EQ(checker->static_obstacle_count(), 0u);
  // A mesh cannot be attached.
  AttachedBody held;
  held.object = CollisionObject::triangle_mesh("held", X, test::box_mesh({0.05, 0.05, 0.05}));
  held.link = kToolLink;
  const lib::Status attach = checker->attach(held);
  EXPECT_FALSE(attach.ok());
  EXPECT_NE(attach.message().find("'held': a mesh cannot be attached"), std::string::npos) << attach.message();
}

}  // namespace
}  // namespace cgrasp::motion
