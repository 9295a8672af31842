// CollisionChecker: exactness against plain FCL on a cluttered octree (with and without the
// clearance grid), certified free stretches, the grid's distance bounds, no heap per check,
// thread safety, bad input; the exact primitives against FCL's narrowphase.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>

#include "../../motion/src/clearance_grid.hpp"
#include "../../motion/src/exact_geometry.hpp"
#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/world/octree_collision_view.hpp"
#include "cluttered_scene.hpp"
#include "ur5_fixture.hpp"

namespace cgrasp::motion {
namespace {

const std::filesystem::path kRobots = CGRASP_MOTION_ROBOTS_DIR;

using test::load_ur5;
using test::Ur5;

#if defined(__SANITIZE_ADDRESS__)
constexpr int kExactnessStates = 10000;  // plain FCL under ASan is ~10x slower
#else
constexpr int kExactnessStates = 100000;
#endif

TEST(Collision, ModelFromYaml) {
  const Ur5 ur5 = load_ur5();
  EXPECT_EQ(ur5.model.bodies.size(), 11u);
  // No pair of neighbouring links is checked.
  for (const auto& [i, j] : ur5.model.self_pairs) {
    EXPECT_GE(std::abs(ur5.model.bodies[i].link - ur5.model.bodies[j].link), 2);
  }
  EXPECT_FALSE(ur5.model.self_pairs.empty());
  EXPECT_EQ(CollisionModel::from_yaml(kRobots / "missing.yaml").status().code(), lib::ErrorCode::kNotFound);
}

// Every point of every body (capsule end caps and their rims, box corners) moves no further
// along a straight joint segment than displacement_bound_m says.
TEST(Collision, SweepRadiiBoundHowFarEveryBodyPointMoves) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  const JointVector r = checker->sweep_radius_m();
  for (int j = 0; j < kNumJoints; ++j) EXPECT_GT(r[j], 0.05) << j;
  EXPECT_LT(r[0], 1.5);  // a UR5 with a gripper reaches about 1.1 m from its base axis
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> step(-0.5, 0.5);
  // Points of a body in its shape frame S: capsule ends +- radius along x, y, z; box corners.
  const auto body_points = [&](const CollisionBody& b) {
    std::vector<lib::Vector3> pts;
    const double pad = ur5.model.padding_m;
    if (b.shape == CollisionBody::Shape::kCapsule) {
      for (const double end : {-0.5 * b.length_m, 0.5 * b.length_m}) {
        for (int axis = 0; axis < 3; ++axis) {
          for (const double sign : {-1.0, 1.0}) {
            lib::Vector3 p(0, 0, end);
            p[axis] += sign * (b.radius_m + pad);
            pts.push_back(p);
          }
        }
      }
    } else {
      for (int c = 0; c < 8; ++c) {
        const lib::Vector3 h = 0.5 * b.size_m.array() + pad;
        pts.emplace_back((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(), (c & 4) ? h.z() : -h.z());
      }
    }
    return pts;
  };
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const JointVector a = test::random_state(ur5.robot.limits(), rng);
    JointVector b = a;
    for (int j = 0; j < kNumJoints; ++j) b[j] += step(rng);
    const double bound = checker->displacement_bound_m(a, b);
    LinkPoses X_a;
    ur5.robot.link_poses(a, X_a, ur5.robot.X_WB());
    for (const double t : {0.25, 0.5, 1.0}) {
      LinkPoses X_t;
      ur5.robot.link_poses(a + t * (b - a), X_t, ur5.robot.X_WB());
      for (const CollisionBody& body : ur5.model.bodies) {
        for (const lib::Vector3& p_S : body_points(body)) {
          const lib::Vector3 pa = X_a[body.link] * body.X_LS * p_S;
          const lib::Vector3 pt = X_t[body.link] * body.X_LS * p_S;
          const double moved = (pt - pa).norm();
          ASSERT_LE(moved, t * bound + 1e-12) << body.name << " trial " << trial;
          worst_ratio = std::max(worst_ratio, moved / (t * bound));
        }
      }
    }
  }
  // The bound is not vacuous: some point comes within a factor 3 of it.
  EXPECT_GT(worst_ratio, 0.33);
}

// A state free within a box of joint space proves every state of that box (corners included,
// where bodies move farthest), checked with plain FCL. World part only: with the self pairs,
// the base and upper-arm capsules of ur5.yaml stay about 4 mm apart at the shoulder in every
// configuration, so almost any growth of the upper arm collides and no box is proved.
TEST(Collision, FreeWithinCoversItsWholeJointBox) {
  Ur5 ur5 = load_ur5();
  ur5.model.self_pairs.clear();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, test::cluttered_octree());
  ASSERT_TRUE(checker.ok());
  test::add_static_obstacles(*checker);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> reach_of(0.0, 0.06);
  std::uniform_int_distribution<int> coin(0, 1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
#if defined(__SANITIZE_ADDRESS__)
  constexpr int kProved = 40;
#else
  constexpr int kProved = 400;
#endif
  int proved = 0;
  int refused = 0;
  for (int trial = 0; proved < kProved && trial < 200000; ++trial) {
    const JointVector q = test::random_state(ur5.robot.limits(), rng);
    JointVector reach;
    for (int j = 0; j < kNumJoints; ++j) reach[j] = reach_of(rng);
    if (!checker->is_valid(q)) {
      ASSERT_FALSE(checker->is_free_within(q, reach));
      continue;
    }
    if (!checker->is_free_within(q, reach)) {
      ++refused;
      continue;
    }
    ++proved;
    for (int k = 0; k < 10; ++k) {
      JointVector q2 = q;
      for (int j = 0; j < kNumJoints; ++j) q2[j] += (k < 5 ? (coin(rng) ? 1.0 : -1.0) : unit(rng)) * reach[j];
      if (!ur5.robot.limits().contains(q2)) continue;
      ASSERT_TRUE(checker->is_valid_plain_fcl(q2)) << "trial " << trial;
    }
  }
  EXPECT_EQ(proved, kProved);
  EXPECT_GT(refused, 0);
  EXPECT_FALSE(checker->is_free_within(JointVector::Zero(), JointVector::Constant(-0.01)));
}

TEST(Collision, NeverCallsFreeWhatPlainFclCallsColliding) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, test::cluttered_octree());
  ASSERT_TRUE(checker.ok()) << checker.status().to_string();
  test::add_static_obstacles(*checker);
  std::mt19937_64 rng(11);
  int both_free = 0, both_colliding = 0, fcl_only = 0, ours_only = 0;
  int by_reason[6] = {};
  for (int i = 0; i < kExactnessStates; ++i) {
    const JointVector q = test::random_state(ur5.robot.limits(), rng);
    const CheckResult ours = checker->check(q);
    const bool fcl_free = checker->is_valid_plain_fcl(q);
    ++by_reason[static_cast<int>(ours.verdict)];
    if (ours.free() && fcl_free) ++both_free;
    if (!ours.free() && !fcl_free) ++both_colliding;
    if (ours.free() && !fcl_free) {
      ++fcl_only;
      ADD_FAILURE() << "plain FCL collides, ours free at state " << i << ": " << q.transpose();
    }
    if (!ours.free() && fcl_free) ++ours_only;
  }
  std::printf(
      "%d states: both free %d, both colliding %d, FCL-only colliding %d, ours-only "
      "colliding %d; ours by reason: self %d, static %d, octree %d\n",
      kExactnessStates, both_free, both_colliding, fcl_only, ours_only, by_reason[3], by_reason[4], by_reason[5]);
  EXPECT_EQ(fcl_only, 0);
  // The scene must exercise both answers and every kind of contact.
  EXPECT_GT(both_free, kExactnessStates / 20);
  EXPECT_GT(both_colliding, kExactnessStates / 20);
  EXPECT_GT(by_reason[3], 0);
  EXPECT_GT(by_reason[4], 0);
  EXPECT_GT(by_reason[5], 0);
  // Touching contacts may split FCL's GJK from the exact tests; they must stay rare.
  EXPECT_LE(ours_only, kExactnessStates / 1000);
  EXPECT_EQ(checker->checks(), static_cast<std::uint64_t>(kExactnessStates));
}

// The same exactness with the clearance grid, which lets a check skip the octree descent of a
// body whose distance bound is positive.
TEST(Collision, ClearanceGridKeepsTheVerdicts) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, test::cluttered_octree());
  ASSERT_TRUE(checker.ok());
  test::add_static_obstacles(*checker);
  auto plain = CollisionChecker::create(ur5.robot, ur5.model, test::cluttered_octree());
  ASSERT_TRUE(plain.ok());
  test::add_static_obstacles(*plain);
  ASSERT_TRUE(checker->build_clearance(0.02, 0.3));
  EXPECT_TRUE(checker->has_clearance());
  EXPECT_FALSE(plain->has_clearance());
  std::mt19937_64 rng(17);
  int fcl_only = 0, differ = 0, free_count = 0;
  for (int i = 0; i < kExactnessStates; ++i) {
    const JointVector q = test::random_state(ur5.robot.limits(), rng);
    const bool ours = checker->is_valid(q);
    free_count += ours ? 1 : 0;
    differ += ours != plain->is_valid(q) ? 1 : 0;
    if (ours && !checker->is_valid_plain_fcl(q)) {
      ++fcl_only;
      ADD_FAILURE() << "plain FCL collides, ours free at state " << i << ": " << q.transpose();
    }
  }
  EXPECT_EQ(fcl_only, 0);
  EXPECT_EQ(differ, 0);  // the grid only skips descents that would have found nothing
  EXPECT_GT(free_count, kExactnessStates / 20);
}

// Every point's bound is at most its true distance to the occupied leaf cubes (computed by
// brute force over all of them), and inside the grid at most two cell diagonals below it.
TEST(Collision, ClearanceGridNeverOverstatesTheDistance) {
  const OctreeObstacles world = test::cluttered_octree();
  const octomap::OcTree& tree = *world.octree;
  std::vector<std::pair<lib::Vector3, double>> cubes;  // centre, half size
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (tree.isNodeOccupied(*it)) cubes.emplace_back(lib::Vector3(it.getX(), it.getY(), it.getZ()), 0.5 * it.getSize());
  }
  detail::ClearanceGrid grid;
  ASSERT_TRUE(grid.build(tree, tree.getOccupancyThresLog(), world.occupied_bounds_W.min(),
                         world.occupied_bounds_W.max(), 0.03, 0.25, std::size_t{1} << 21));
  EXPECT_DOUBLE_EQ(grid.cell_m(), 0.04);  // 2 cm leaves: the first power of two >= 3 cm
  const auto true_distance = [&](const lib::Vector3& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [c, h] : cubes) {
      best = std::min(best, ((c.array() - h - p.array()).max(p.array() - c.array() - h)).max(0.0).matrix().norm());
    }
    return best;
  };
  std::mt19937_64 rng(19);
  const lib::Vector3 lo = world.occupied_bounds_W.min().array() - 0.4;
  const lib::Vector3 hi = world.occupied_bounds_W.max().array() + 0.4;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto random_point = [&] {
    return lib::Vector3(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                        lo.z() + u(rng) * (hi.z() - lo.z()));
  };
#if defined(__SANITIZE_ADDRESS__)
  constexpr int kPoints = 100;
#else
  constexpr int kPoints = 1000;
#endif
  double worst_slack = 0.0;
  int positive = 0;
  for (int i = 0; i < kPoints; ++i) {
    const lib::Vector3 p = random_point();
    const double bound = grid.point_bound_m(p);
    const double truth = true_distance(p);
    ASSERT_LE(bound, truth) << p.transpose();
    // Tight inside the grid (outside it the bound is the distance to the occupied bounds).
    const bool in_grid = (p.array() >= world.occupied_bounds_W.min().array() - 0.2).all() &&
                         (p.array() <= world.occupied_bounds_W.max().array() + 0.2).all();
    if (in_grid) worst_slack = std::max(worst_slack, truth - bound);
    positive += bound > 0.0 ? 1 : 0;
  }
  EXPECT_LE(worst_slack, 2.0 * std::sqrt(3.0) * grid.cell_m());
  EXPECT_GT(positive, kPoints / 4);
  // Segments: the bound is at most the distance of every one of 1 mm samples along them.
  for (int i = 0; i < kPoints / 10; ++i) {
    const lib::Vector3 a = random_point();
    const lib::Vector3 b = a + 0.5 * (random_point() - a).normalized() * u(rng);
    const double bound = grid.segment_bound_m(a, b);
    const double traced = grid.segment_bound_m(a, b, 0.05);  // long jumps where far from obstacles
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.001));
    for (int k = 0; k <= n; ++k) {
      const double truth = true_distance(a + (b - a) * (double(k) / n));
      ASSERT_LE(bound, truth);
      ASSERT_LE(traced, truth);
    }
  }
}

// free_stretch answers is_valid's verdict, and every state of the stretch it certifies is free
// under plain FCL (its two ends and random states inside).
TEST(Collision, FreeStretchIsFreeAlongItsWholeStretch) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, test::cluttered_octree());
  ASSERT_TRUE(checker.ok());
  test::add_static_obstacles(*checker);
  ASSERT_TRUE(checker->build_clearance(0.02, 0.3));
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> scale_of(0.02, 1.0);
#if defined(__SANITIZE_ADDRESS__)
  constexpr int kStates = 2000;
#else
  constexpr int kStates = 20000;
#endif
  int certified = 0;
  int valid = 0;
  double tau_sum = 0.0;
  for (int i = 0; i < kStates; ++i) {
    const JointVector q = test::random_state(ur5.robot.limits(), rng);
    JointVector delta;
    const double scale = scale_of(rng);
    for (int j = 0; j < kNumJoints; ++j) delta[j] = scale * unit(rng);
    const double tau = checker->free_stretch(q, delta, 1.0);
    ASSERT_EQ(tau >= 0.0, checker->is_valid(q)) << "state " << i;
    ASSERT_LE(tau, 1.0);
    if (tau < 0.0) continue;
    ++valid;
    if (tau == 0.0) continue;
    ++certified;
    tau_sum += tau;
    for (int k = 0; k < 6; ++k) {
      const double t = k == 0 ? tau : k == 1 ? -tau : tau * unit(rng);
      const JointVector q2 = q + t * delta;
      if (!ur5.robot.limits().contains(q2)) continue;
      ASSERT_TRUE(checker->is_valid_plain_fcl(q2)) << "state " << i << " t " << t << " of tau " << tau;
    }
  }
  std::printf("%d states: %d valid, %d with a stretch > 0 (mean %.3f of delta)\n", kStates, valid, certified,
              certified ? tau_sum / certified : 0.0);
  EXPECT_GT(certified, valid / 4);
  // Bad arguments: a non-finite delta or a negative cap certify nothing but keep the verdict.
  EXPECT_EQ(checker->free_stretch(JointVector::Constant(std::nan("")), JointVector::Ones(), 1.0), -1.0);
  JointVector q_free;
  do {
    q_free = test::random_state(ur5.robot.limits(), rng);
  } while (!checker->is_valid(q_free));
  EXPECT_EQ(checker->free_stretch(q_free, JointVector::Constant(std::nan("")), 1.0), 0.0);
  EXPECT_EQ(checker->free_stretch(q_free, JointVector::Ones(), -1.0), 0.0);
}

TEST(Collision, IsValidAllocatesNothing) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, test::cluttered_octree());
  ASSERT_TRUE(checker.ok());
  test::add_static_obstacles(*checker);
  std::mt19937_64 rng(12);
  std::vector<JointVector> states(2000);
  for (auto& q : states) q = test::random_state(ur5.robot.limits(), rng);
  int free_count = 0;
  lib::AllocationProbe probe;
  for (const auto& q : states) {
    free_count += checker->is_valid(q) ? 1 : 0;
    free_count += checker->is_free_within(q, JointVector::Constant(0.02)) ? 1 : 0;
  }
  EXPECT_EQ(probe.allocations(), 0u);
  EXPECT_GT(free_count, 0);
  EXPECT_LT(free_count, 4000);
  // With the clearance grid (built before the probe): checks and free stretches.
  ASSERT_TRUE(checker->build_clearance());
  lib::AllocationProbe probe_clearance;
  double stretch_sum = 0.0;
  for (const auto& q : states) {
    free_count += checker->is_valid(q) ? 1 : 0;
    stretch_sum += std::max(0.0, checker->free_stretch(q, JointVector::Constant(0.1), 1.0));
  }
  EXPECT_EQ(probe_clearance.allocations(), 0u);
  EXPECT_GT(stretch_sum, 0.0);
}

TEST(Collision, ConcurrentChecksAgreeWithSequential) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, test::cluttered_octree());
  ASSERT_TRUE(checker.ok());
  std::mt19937_64 rng(13);
  std::vector<JointVector> states(4000);
  for (auto& q : states) q = test::random_state(ur5.robot.limits(), rng);
  std::vector<char> expected(states.size());
  for (std::size_t i = 0; i < states.size(); ++i) expected[i] = checker->is_valid(states[i]);
  std::vector<char> a(states.size()), b(states.size());
  const CollisionChecker& shared = *checker;
  std::thread t1([&] {
    for (std::size_t i = 0; i < states.size(); ++i) a[i] = shared.is_valid(states[i]);
  });
  std::thread t2([&] {
    for (std::size_t i = states.size(); i-- > 0;) b[i] = shared.is_valid(states[i]);
  });
  t1.join();
  t2.join();
  EXPECT_EQ(a, expected);
  EXPECT_EQ(b, expected);
}

TEST(Collision, BadInputAndEmptyWorld) {
  const Ur5 ur5 = load_ur5();
  auto empty = CollisionChecker::create(ur5.robot, ur5.model, std::shared_ptr<const world::OctreeCollisionView>());
  ASSERT_TRUE(empty.ok());
  JointVector q;
  q << 0.0, -1.57, 1.2, -1.2, -1.57, 0.0;  // a home pose, clear of itself
  EXPECT_TRUE(empty->is_valid(q));
  EXPECT_TRUE(empty->is_valid_plain_fcl(q));
  JointVector nan_q = q;
  nan_q[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(empty->check(nan_q).verdict, StateVerdict::kNotFinite);
  EXPECT_FALSE(empty->is_valid_plain_fcl(nan_q));
  JointVector beyond = q;
  beyond[2] = 3.5;  // elbow limit is +-pi
  EXPECT_EQ(empty->check(beyond).verdict, StateVerdict::kOutsideLimits);
  // Elbow folded back: the wrist meets the upper arm.
  JointVector folded;
  folded << 0.0, -1.57, 3.1, -1.5, 1.57, 0.0;
  EXPECT_EQ(empty->check(folded).verdict, StateVerdict::kSelfCollision);
  EXPECT_FALSE(empty->is_valid_plain_fcl(folded));
  lib::Isometry3 X = lib::Isometry3::Identity();
  X.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(empty->add_static_box(X, lib::Vector3::Ones()).code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(empty->add_static_cylinder(lib::Isometry3::Identity(), -1.0, 1.0).code(), lib::ErrorCode::kInvalidArgument);
  // An empty octree view collides with nothing.
  auto view = std::make_shared<world::OctreeCollisionView>();
  auto tree = std::make_shared<octomap::OcTree>(0.02);
  view->octree = tree;
  view->geometry = std::make_shared<fcl::OcTree<double>>(std::shared_ptr<const octomap::OcTree>(tree));
  auto with_empty_tree = CollisionChecker::create(ur5.robot, ur5.model, view);
  ASSERT_TRUE(with_empty_tree.ok());
  EXPECT_TRUE(with_empty_tree->is_valid(q));
}

TEST(Collision, WorldViewFeedsTheChecker) {
  const Ur5 ur5 = load_ur5();
  const OctreeObstacles o = test::cluttered_octree();
  auto view = std::make_shared<world::OctreeCollisionView>();
  view->octree = o.octree;
  view->geometry = o.geometry;
  view->occupied_bounds_W = o.occupied_bounds_W;
  view->resolution_m = 0.02;
  auto a = CollisionChecker::create(ur5.robot, ur5.model, view);
  auto b = CollisionChecker::create(ur5.robot, ur5.model, o);
  ASSERT_TRUE(a.ok() && b.ok());
  std::mt19937_64 rng(14);
  for (int i = 0; i < 2000; ++i) {
    const JointVector q = test::random_state(ur5.robot.limits(), rng);
    ASSERT_EQ(a->is_valid(q), b->is_valid(q));
  }
}

// The exact primitives against FCL's narrowphase on random pairs (away from touching).
TEST(ExactGeometry, CapsuleBoxAndBoxBoxAgreeWithFcl) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::uniform_real_distribution<double> s(0.02, 0.2);
  const fcl::CollisionRequest<double> request;
  int agree = 0, overlaps = 0, total = 0;
  for (int i = 0; i < 20000; ++i) {
    lib::Isometry3 Xc = lib::Isometry3::Identity();
    Xc.linear() = lib::Quaternion::UnitRandom().toRotationMatrix();
    Xc.translation() = lib::Vector3(u(rng), u(rng), u(rng));
    const double r = s(rng) * 0.5;
    const double len = s(rng);
    lib::Isometry3 Xb = lib::Isometry3::Identity();
    Xb.linear() = lib::Quaternion::UnitRandom().toRotationMatrix();
    Xb.translation() = lib::Vector3(u(rng), u(rng), u(rng));
    const lib::Vector3 size(s(rng), s(rng), s(rng));
    const lib::Vector3 half = Xc.linear().col(2) * (0.5 * len);
    const detail::Capsule cap{Xc.translation() - half, Xc.translation() + half, r};
    const detail::Obb box{Xb.translation(), Xb.linear(), 0.5 * size};
    fcl::Capsule<double> fc(r, len);
    fcl::Box<double> fb(size);
    fcl::CollisionResult<double> res;
    const bool fcl_hit = fcl::collide(&fc, Xc, &fb, Xb, request, res) > 0;
    const bool ours = detail::capsule_obb_overlap(cap, box);
    // Compare only where the answer is robust: shrink/grow the capsule by 1e-6 m.
    const detail::Capsule inner{cap.a, cap.b, r - 1e-6};
    const detail::Capsule outer{cap.a, cap.b, r + 1e-6};
    if (detail::capsule_obb_overlap(inner, box) != detail::capsule_obb_overlap(outer, box)) continue;
    ++total;
    agree += (ours == fcl_hit) ? 1 : 0;
    overlaps += ours ? 1 : 0;
    // Box-box with the capsule's bounding box as the second box.
    const detail::Obb box2{Xc.translation(), Xc.linear(), lib::Vector3(r, r, 0.5 * len + r)};
    fcl::Box<double> fb2(2.0 * box2.half_m);
    fcl::CollisionResult<double> res2;
    EXPECT_EQ(detail::obb_obb_overlap(box2, box), fcl::collide(&fb2, Xc, &fb, Xb, request, res2) > 0);
  }
  EXPECT_EQ(agree, total);
  EXPECT_GT(overlaps, total / 20);
}

TEST(ExactGeometry, CylinderGjkAgreesWithFcl) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  std::uniform_real_distribution<double> s(0.02, 0.2);
  const fcl::CollisionRequest<double> request;
  int total = 0, overlaps = 0, mismatches = 0;
  for (int i = 0; i < 20000; ++i) {
    lib::Isometry3 Xc = lib::Isometry3::Identity();
    Xc.linear() = lib::Quaternion::UnitRandom().toRotationMatrix();
    Xc.translation() = lib::Vector3(u(rng), u(rng), u(rng));
    lib::Isometry3 Xy = lib::Isometry3::Identity();
    Xy.linear() = lib::Quaternion::UnitRandom().toRotationMatrix();
    Xy.translation() = lib::Vector3(u(rng), u(rng), u(rng));
    const double r = 0.5 * s(rng), len = s(rng), cr = 0.5 * s(rng), cl = s(rng);
    const lib::Vector3 size(s(rng), s(rng), s(rng));
    const detail::Cylinder cyl{Xy.translation(), Xy.linear().col(2), cr, 0.5 * cl};
    const lib::Vector3 half = Xc.linear().col(2) * (0.5 * len);
    fcl::Cylinder<double> fy(cr, cl);
    // Robust cases only: the answer must not flip when the capsule grows or shrinks by 1e-6 m.
    const detail::Capsule cap{Xc.translation() - half, Xc.translation() + half, r};
    const detail::Capsule inner{cap.a, cap.b, r - 1e-6};
    const detail::Capsule outer{cap.a, cap.b, r + 1e-6};
    fcl::Capsule<double> fc(r, len);
    fcl::CollisionResult<double> res;
    const bool fcl_hit = fcl::collide(&fc, Xc, &fy, Xy, request, res) > 0;
    if (detail::capsule_cylinder_overlap(inner, cyl) == detail::capsule_cylinder_overlap(outer, cyl)) {
      ++total;
      const bool ours = detail::capsule_cylinder_overlap(cap, cyl);
      overlaps += ours ? 1 : 0;
      mismatches += ours != fcl_hit ? 1 : 0;
      EXPECT_FALSE(fcl_hit && !ours) << "FCL overlaps, ours free";
    }
    const detail::Obb box{Xc.translation(), Xc.linear(), 0.5 * size};
    fcl::Box<double> fb(size);
    fcl::CollisionResult<double> res2;
    const bool fcl_box = fcl::collide(&fb, Xc, &fy, Xy, request, res2) > 0;
    if (fcl_box) {
      EXPECT_TRUE(detail::obb_cylinder_overlap(box, cyl)) << "FCL overlaps, ours free";
    }
  }
  std::printf("capsule-cylinder: %d robust cases, %d overlapping, %d differ from FCL\n", total, overlaps, mismatches);
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(overlaps, total / 20);
}

TEST(ExactGeometry, SegmentBoxDistanceMatchesDenseSampling) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const lib::Vector3 lo(-0.2, -0.1, -0.3);
  const lib::Vector3 hi(0.1, 0.3, 0.2);
  for (int i = 0; i < 2000; ++i) {
    const lib::Vector3 a(u(rng), u(rng), u(rng));
    const lib::Vector3 b(u(rng), u(rng), u(rng));
    double sampled = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 4000; ++k) {
      const lib::Vector3 p = a + (b - a) * (k / 4000.0);
      sampled = std::min(sampled, (p - p.cwiseMax(lo).cwiseMin(hi)).squaredNorm());
    }
    const double exact = detail::segment_aabb_distance_sq(a, b, lo, hi);
    EXPECT_LE(exact, sampled + 1e-15);
    EXPECT_NEAR(std::sqrt(exact), std::sqrt(sampled), 1e-3);
  }
}

}  // namespace
}  // namespace cgrasp::motion
