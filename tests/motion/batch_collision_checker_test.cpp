// BatchCollisionChecker: its verdicts against the single-state CollisionChecker and plain FCL on
// random states (free, in self-collision, against an object), with an extra ball on the tool
// link (how an attached object enters), at contact (states a 1e-12 step either side of the
// boundary found by bisection on a joint-space line) and 0.1 mm beyond it; partial packets,
// states that are not finite or outside the limits, a short verdict span, a bad object, and no
// heap per call; segment_free against the single check of every step. The random, attached-ball
// and contact cases run on every vector unit this CPU has (the units it lacks are named on
// stdout).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/motion/batch_collision_checker.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cluttered_scene.hpp"
#include "primitive_scene.hpp"
#include "ur5_fixture.hpp"

namespace cgrasp::motion {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kRandomStates = 4000;  // plain FCL under ASan is ~10x slower
constexpr int kContacts = 40;
#else
constexpr int kRandomStates = 40000;
constexpr int kContacts = 300;
#endif

using test::load_ur5;
using test::pose;
using test::Ur5;

// The objects within the arm's reach and a board far out of it (the reach cull drops it).
std::vector<CollisionObject> scene_objects() {
  std::vector<CollisionObject> objects = test::objects_within_reach();
  objects.push_back(CollisionObject::box("far board", pose({5.0, 0.0, 0.5}, 0.3, {0, 1, 1}), {0.3, 2.0, 0.02}));
  return objects;
}

using VectorUnit = BatchCollisionChecker::VectorUnit;

std::vector<std::uint8_t> batch_verdicts(const BatchCollisionChecker& batch, const std::vector<JointVector>& states) {
  std::vector<std::uint8_t> free(states.size(), 2);
  auto count = batch.check(states, free);
  if (!count.ok()) std::abort();
  return free;
}

std::vector<VectorUnit> units_of_this_cpu() {
  std::vector<VectorUnit> units;
  for (const VectorUnit unit : {VectorUnit::kBaseline, VectorUnit::kAvx2, VectorUnit::kAvx512}) {
    if (BatchCollisionChecker::cpu_has(unit)) {
      units.push_back(unit);
    } else {
      std::printf("not compared: this CPU has no %s unit\n", BatchCollisionChecker::name(unit));
    }
  }
  return units;
}

struct Checkers {
  CollisionChecker single;
  BatchCollisionChecker batch;
  std::vector<BatchCollisionChecker> per_unit;  // one per unit of units_of_this_cpu()
};

Checkers make_checkers(const Ur5& ur5, const CollisionModel& model) {
  auto single = CollisionChecker::create(ur5.robot, model, OctreeObstacles{});
  if (!single.ok()) std::abort();
  const std::vector<CollisionObject> objects = scene_objects();
  for (const CollisionObject& o : objects) {
    if (!single->add_object(o).ok()) std::abort();
  }
  auto batch = BatchCollisionChecker::create(ur5.robot, model, objects);
  if (!batch.ok()) std::abort();
  std::vector<BatchCollisionChecker> per_unit;
  for (const VectorUnit unit : units_of_this_cpu()) {
    auto on_unit = BatchCollisionChecker::create(ur5.robot, model, objects, unit);
    if (!on_unit.ok() || on_unit->vector_unit() != unit) std::abort();
    per_unit.push_back(std::move(on_unit).value());
  }
  return {std::move(single).value(), std::move(batch).value(), std::move(per_unit)};
}

// Every unit's verdicts are the default checker's.
void expect_every_unit_agrees(const Checkers& c, const std::vector<JointVector>& states,
                              const std::vector<std::uint8_t>& free) {
  for (const BatchCollisionChecker& on_unit : c.per_unit) {
    const std::vector<std::uint8_t> unit_free = batch_verdicts(on_unit, states);
    for (std::size_t i = 0; i < states.size(); ++i) {
      ASSERT_EQ(unit_free[i], free[i]) << BatchCollisionChecker::name(on_unit.vector_unit()) << ", state " << i;
    }
  }
}

TEST(BatchCollisionChecker, AgreesWithSingleCheckAndFclOnRandomStates) {
  const Ur5 ur5 = load_ur5();
  // The model as shipped and with padding (every body grown by 2 mm; at 1 cm the neighbouring
  // wrist bodies always touch).
  CollisionModel padded = ur5.model;
  padded.padding_m = 0.002;
  for (const CollisionModel* model : {&ur5.model, static_cast<const CollisionModel*>(&padded)}) {
    const Checkers c = make_checkers(ur5, *model);
    EXPECT_EQ(c.batch.object_count(), 5u);
    std::mt19937_64 rng(41);
    std::vector<JointVector> states(kRandomStates);
    for (auto& q : states) q = test::random_state(ur5.robot.limits(), rng);
    const std::vector<std::uint8_t> free = batch_verdicts(c.batch, states);
    expect_every_unit_agrees(c, states, free);
    int self = 0;
    int object = 0;
    int free_count = 0;
    for (std::size_t i = 0; i < states.size(); ++i) {
      const CheckResult single = c.single.check(states[i]);
      ASSERT_EQ(free[i] == 1, single.free()) << "state " << i << ": single " << to_string(single.verdict);
      ASSERT_EQ(free[i] == 1, c.single.is_valid_plain_fcl(states[i])) << "state " << i;
      self += single.verdict == StateVerdict::kSelfCollision ? 1 : 0;
      object += single.verdict == StateVerdict::kStaticObstacle ? 1 : 0;
      free_count += single.free() ? 1 : 0;
    }
    // Each kind of verdict is common enough that its path was exercised.
    std::printf("padding %.3f m: %d self, %d object, %d free of %d\n", model->padding_m, self, object, free_count,
                kRandomStates);
    EXPECT_GT(self, kRandomStates / 50);
    EXPECT_GT(object, kRandomStates / 50);
    EXPECT_GT(free_count, kRandomStates / 20);
  }
}

// An extra body on the tool link, as an attached object enters: a ball (a capsule of zero
// length) held below the fingers, with self pairs to the bodies of links 0..3.
TEST(BatchCollisionChecker, ExtraBallOnTheToolLinkAgrees) {
  const Ur5 ur5 = load_ur5();
  std::vector<CollisionBody> bodies = ur5.model.bodies;
  bodies.push_back(CollisionBody::capsule("held ball", 6, {0, 0, 0.26}, {0, 0, 0.26}, 0.05));
  auto model = CollisionModel::create(bodies, 3, {}, 0.0);
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  const int ball = model->find("held ball");
  int ball_pairs = 0;
  for (const auto& [a, b] : model->self_pairs) ball_pairs += (a == ball || b == ball) ? 1 : 0;
  ASSERT_GT(ball_pairs, 0);
  const Checkers c = make_checkers(ur5, *model);
  std::mt19937_64 rng(45);
  std::vector<JointVector> states(kRandomStates / 4);
  for (auto& q : states) q = test::random_state(ur5.robot.limits(), rng);
  const std::vector<std::uint8_t> free = batch_verdicts(c.batch, states);
  expect_every_unit_agrees(c, states, free);
  int ball_hits = 0;
  int free_count = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const CheckResult single = c.single.check(states[i]);
    ASSERT_EQ(free[i] == 1, single.free()) << "state " << i << ": single " << to_string(single.verdict);
    ball_hits += (!single.free() && (single.body == ball || single.other == ball)) ? 1 : 0;
    free_count += single.free() ? 1 : 0;
  }
  EXPECT_GT(ball_hits, 0);
  EXPECT_GT(free_count, 0);
}

// From a free state towards a colliding one, the verdict changes at some t; bisection on the
// single check to 1e-12 brackets it. The batch must agree with the single check at both ends
// of the bracket (states within about 1e-12 m of contact), and with plain FCL where the arm has
// moved at most 0.1 mm beyond them.
TEST(BatchCollisionChecker, AgreesAtContact) {
  const Ur5 ur5 = load_ur5();
  const Checkers c = make_checkers(ur5, ur5.model);
  std::mt19937_64 rng(42);
  std::vector<JointVector> states;
  int fcl_compared = 0;
  // How far beyond the bracket (a bound on any body point's motion) FCL is asked: its GJK
  // tolerance does not resolve contact to a micrometre, and along a joint-space line the depth
  // grows slower than the bound.
  constexpr double kBeyond_m = 1e-4;
  while (static_cast<int>(states.size()) < 4 * kContacts) {
    const JointVector from = test::random_state(ur5.robot.limits(), rng);
    const JointVector to = test::random_state(ur5.robot.limits(), rng);
    if (!c.single.is_valid(from) || c.single.is_valid(to)) continue;
    double lo = 0.0;
    double hi = 1.0;
    while (hi - lo > 1e-12) {
      const double mid = 0.5 * (lo + hi);
      (c.single.is_valid(from + mid * (to - from)) ? lo : hi) = mid;
    }
    const double beyond = kBeyond_m / c.single.displacement_bound_m(from, to);
    const JointVector free_side = from + (lo - beyond) * (to - from);
    const JointVector hit_side = from + (hi + beyond) * (to - from);
    EXPECT_EQ(c.single.is_valid(free_side), c.single.is_valid_plain_fcl(free_side));
    EXPECT_EQ(c.single.is_valid(hit_side), c.single.is_valid_plain_fcl(hit_side));
    fcl_compared += 2;
    for (const double t : {lo, hi}) states.push_back(from + t * (to - from));
    states.push_back(free_side);
    states.push_back(hit_side);
  }
  const std::vector<std::uint8_t> free = batch_verdicts(c.batch, states);
  expect_every_unit_agrees(c, states, free);
  int contact_free = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    ASSERT_EQ(free[i] == 1, c.single.is_valid(states[i])) << "state " << i << " (" << i % 4 << " of its bracket)";
    contact_free += (i % 4 == 0 && free[i] == 1) ? 1 : 0;
  }
  EXPECT_EQ(contact_free, kContacts);  // every bracket's free end is free for both
  EXPECT_EQ(fcl_compared, 2 * kContacts);
}

// segment_free against the single check of every step; a free segment checks every step once,
// a colliding one stops at its packet.
TEST(BatchCollisionChecker, SegmentFreeIsEveryStepFree) {
  const Ur5 ur5 = load_ur5();
  const Checkers c = make_checkers(ur5, ur5.model);
  std::mt19937_64 rng(46);
  int free_segments = 0;
  int colliding_segments = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const JointVector a = test::random_state(ur5.robot.limits(), rng);
    if (!c.single.is_valid(a)) continue;
    // Short and long segments, from one step to more than a packet's worth of strides.
    const JointVector b = a + 0.3 * (test::random_state(ur5.robot.limits(), rng) - a);
    const int steps = 1 + trial % 70;
    bool every_step_free = true;
    for (int i = 1; i <= steps; ++i) {
      every_step_free = every_step_free && c.single.is_valid(segment_step(a, b, i, steps));
    }
    std::size_t checked = 0;
    const bool free = c.batch.segment_free(a, b, steps, &checked);
    ASSERT_EQ(free, every_step_free) << "trial " << trial << ", " << steps << " steps";
    if (free) {
      EXPECT_EQ(checked, static_cast<std::size_t>(steps));
      ++free_segments;
    } else {
      EXPECT_GE(checked, 1u);
      EXPECT_LE(checked, static_cast<std::size_t>(steps));
      ++colliding_segments;
    }
  }
  EXPECT_GT(free_segments, 20);
  EXPECT_GT(colliding_segments, 20);
  // steps below 1 check b alone.
  const JointVector q = JointVector::Zero();
  std::size_t checked = 0;
  EXPECT_EQ(c.batch.segment_free(q, q, 0, &checked), c.single.is_valid(q));
  EXPECT_EQ(checked, 1u);
}

TEST(BatchCollisionChecker, PartialPacketsAndInvalidStates) {
  const Ur5 ur5 = load_ur5();
  const Checkers c = make_checkers(ur5, ur5.model);
  std::mt19937_64 rng(43);
  std::vector<JointVector> states;
  for (int i = 0; i < 21; ++i) states.push_back(test::random_state(ur5.robot.limits(), rng));
  states[3][2] = std::numeric_limits<double>::quiet_NaN();
  states[10][0] = ur5.robot.limits().position_max_rad[0] + 0.1;
  states[20][5] = std::numeric_limits<double>::infinity();
  std::vector<std::uint8_t> free(states.size(), 2);
  auto count = c.batch.check(states, free);
  ASSERT_TRUE(count.ok());
  std::size_t expected = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(free[i] == 1, c.single.is_valid(states[i])) << "state " << i;
    expected += c.single.is_valid(states[i]) ? 1 : 0;
  }
  EXPECT_EQ(*count, expected);
  EXPECT_EQ(free[3], 0);
  EXPECT_EQ(free[10], 0);
  EXPECT_EQ(free[20], 0);
  // A short verdict span is refused and nothing written.
  std::vector<std::uint8_t> short_out(states.size() - 1, 7);
  const auto refused = c.batch.check(states, short_out);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), lib::ErrorCode::kInvalidArgument);
  for (const std::uint8_t v : short_out) EXPECT_EQ(v, 7);
}

TEST(BatchCollisionChecker, BadObjectIsRefusedByName) {
  const Ur5 ur5 = load_ur5();
  const std::vector<CollisionObject> objects = {
      CollisionObject::box("negative crate", lib::Isometry3::Identity(), {0.1, -0.2, 0.1})};
  auto batch = BatchCollisionChecker::create(ur5.robot, ur5.model, objects);
  ASSERT_FALSE(batch.ok());
  EXPECT_NE(batch.status().to_string().find("negative crate"), std::string::npos) << batch.status().to_string();
}

TEST(BatchCollisionChecker, DefaultUnitIsTheWidest) {
  const Ur5 ur5 = load_ur5();
  auto batch = BatchCollisionChecker::create(ur5.robot, ur5.model, scene_objects());
  ASSERT_TRUE(batch.ok());
  EXPECT_EQ(batch->vector_unit(), BatchCollisionChecker::widest_vector_unit());
  EXPECT_TRUE(BatchCollisionChecker::cpu_has(batch->vector_unit()));
}

TEST(BatchCollisionChecker, AUnitTheCpuLacksIsRefused) {
  const Ur5 ur5 = load_ur5();
  const std::vector<CollisionObject> objects = scene_objects();
  for (const VectorUnit unit : {VectorUnit::kAvx2, VectorUnit::kAvx512}) {
    if (BatchCollisionChecker::cpu_has(unit)) continue;
    auto refused = BatchCollisionChecker::create(ur5.robot, ur5.model, objects, unit);
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.status().code(), lib::ErrorCode::kUnavailable);
    EXPECT_NE(refused.status().to_string().find(BatchCollisionChecker::name(unit)), std::string::npos);
    return;
  }
  GTEST_SKIP() << "this CPU has every vector unit, so none can be refused here";
}

TEST(BatchCollisionChecker, CheckAllocatesNothing) {
  const Ur5 ur5 = load_ur5();
  const Checkers c = make_checkers(ur5, ur5.model);
  std::mt19937_64 rng(44);
  std::vector<JointVector> states(2003);
  for (auto& q : states) q = test::random_state(ur5.robot.limits(), rng);
  std::vector<std::uint8_t> free(states.size());
  lib::AllocationProbe probe;
  auto count = c.batch.check(states, free);
  EXPECT_EQ(probe.allocations(), 0u);
  ASSERT_TRUE(count.ok());
  EXPECT_GT(*count, 0u);
  EXPECT_LT(*count, states.size());
}

}  // namespace
}  // namespace cgrasp::motion
