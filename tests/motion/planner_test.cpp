// Planner: OMPL setup, BiTRRT parameters that really take, paths whose every segment is free,
// typed errors for bad queries, the state cap, reuse across queries, every registered planner
// on an easy query, the straight segment first, margin checks and certified free stretches of
// motion validation, racing searches, flat nearest-neighbour trees.
// The UR5 against an octree (grasp motions, bad input) is in grasp_motion_test.cpp.
#include "cgrasp/motion/planner.hpp"

#include <gtest/gtest.h>

#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "cgrasp/motion/planner_registry.hpp"
#include "cgrasp/motion/time_parameterization.hpp"

namespace cgrasp::motion {
namespace {

JointLimits box_limits(double half_range_rad = M_PI) {
  JointLimits limits;
  limits.position_min_rad = JointVector::Constant(-half_range_rad);
  limits.position_max_rad = JointVector::Constant(half_range_rad);
  limits.velocity_max_rad_s = JointVector::Constant(3.0);
  limits.acceleration_max_rad_s2 = JointVector::Constant(6.0);
  return limits;
}

// A wall at |q0| < 0.2 with one hole (|q1 - 1| < 0.4, |q2| < 0.4): a narrow passage in 6-D.
bool wall_with_hole(const JointVector& q) {
  if (std::abs(q[0]) >= 0.2) return true;
  return std::abs(q[1] - 1.0) < 0.4 && std::abs(q[2]) < 0.4;
}

// The same wall grown by kGrow_rad, what the planners of the path tests check against: states
// no more than 0.01 rad apart that are free of it cannot have a state of the true wall
// between them, so their paths are free of wall_with_hole at any resolution (checked at 0.001
// rad). Checked against the wall itself, a discrete step may clip a corner of the hole.
constexpr double kGrow_rad = 0.01;
bool grown_wall_with_hole(const JointVector& q) {
  if (std::abs(q[0]) >= 0.2 + kGrow_rad) return true;
  return std::abs(q[1] - 1.0) < 0.4 - kGrow_rad && std::abs(q[2]) < 0.4 - kGrow_rad;
}

// A goal sealed in a shell: no path exists.
bool sealed_goal(const JointVector& q) {
  const double r = (q - JointVector::Constant(1.5)).norm();
  return r < 0.3 || r > 0.5;
}

JointVector at(double q0, double q1 = 0.0) {
  JointVector q = JointVector::Zero();
  q[0] = q0;
  q[1] = q1;
  return q;
}

// Every segment of the path is free when checked ten times finer than the planner did.
void expect_path_free(const JointPath& path, const StateValidityFn& valid, double step_rad) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = (path[i] - path[i - 1]).norm();
    const int n = static_cast<int>(std::ceil(len / step_rad));
    for (int k = 0; k <= n; ++k) {
      const JointVector q = path[i - 1] + (path[i] - path[i - 1]) * (n == 0 ? 0.0 : double(k) / n);
      ASSERT_TRUE(valid(q)) << "segment " << i << " step " << k;
    }
  }
}

#if defined(__SANITIZE_ADDRESS__)
constexpr double kPlannerTime_s = 2.0;
#else
constexpr double kPlannerTime_s = 0.5;
#endif

class PlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); }
};

TEST_F(PlannerTest, BiTrrtParametersTakeByTheirOmplNames) {
  PlannerConfig config;
  config.bitrrt.range = 0.7;
  config.bitrrt.temp_change_factor = 0.25;
  config.bitrrt.init_temperature = 50.0;
  config.bitrrt.frontier_threshold = 0.05;
  config.bitrrt.frontier_node_ratio = 0.2;
  config.bitrrt.cost_threshold = 1e6;
  auto planner = Planner::create(box_limits(), wall_with_hole, config);
  ASSERT_TRUE(planner.ok()) << planner.status().to_string();
  const auto params = (*planner)->planner_params();
  auto value = [&](const std::string& name) {
    for (const auto& [k, v] : params) {
      if (k == name) return std::stod(v);
    }
    ADD_FAILURE() << "no parameter " << name;
    return std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_DOUBLE_EQ(value("range"), 0.7);
  EXPECT_DOUBLE_EQ(value("temp_change_factor"), 0.25);
  EXPECT_DOUBLE_EQ(value("init_temperature"), 50.0);
  EXPECT_DOUBLE_EQ(value("frontier_threshold"), 0.05);
  EXPECT_DOUBLE_EQ(value("frontier_node_ratio"), 0.2);
  EXPECT_DOUBLE_EQ(value("cost_threshold"), 1e6);

  // A misspelt name is an error, not silently dropped as OMPL would.
  PlannerConfig typo;
  typo.params = {{"temperature_change_factor", "0.2"}};
  auto bad = Planner::create(box_limits(), wall_with_hole, typo);
  ASSERT_EQ(bad.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("temperature_change_factor"), std::string_view::npos);
  PlannerConfig unknown;
  unknown.planner = "RRTMagic";
  EXPECT_EQ(Planner::create(box_limits(), wall_with_hole, unknown).status().code(), lib::ErrorCode::kNotFound);
}

TEST_F(PlannerTest, NarrowPassagePathIsFreeAndSimplified) {
  auto planner = Planner::create(box_limits(), grown_wall_with_hole);
  ASSERT_TRUE(planner.ok());
  const JointVector start = at(-1.0);
  const JointVector goal = at(1.0);
  auto result = (*planner)->plan(start, goal, {.time_limit_s = 5.0});
  ASSERT_TRUE(result.ok()) << result.status().to_string();
  EXPECT_EQ(result->path.front(), start);
  EXPECT_EQ(result->path.back(), goal);
  expect_path_free(result->raw_path, wall_with_hole, 0.001);
  expect_path_free(result->path, wall_with_hole, 0.001);
  EXPECT_LE(result->length_rad, result->raw_length_rad + 1e-12);
  EXPECT_LE(result->path.size(), result->raw_path.size());
  // Through the hole: at least 2 + 2 * 0.6 rad (start to hole edge and back), so > straight line.
  EXPECT_GT(result->length_rad, 2.0);
  EXPECT_GT(result->validity_checks, 0u);
  // The simplification's share of the checks: some when it ran, never more than all of them.
  EXPECT_LT(result->simplify_checks, result->validity_checks);
  if (result->raw_path.size() > 2) {
    EXPECT_GT(result->simplify_checks, 0u);
  }

  // The trajectory of the path stays on it and within the limits.
  auto traj = time_parameterize(result->path, box_limits());
  ASSERT_TRUE(traj.ok());
  for (const JointVector& q : traj->positions) ASSERT_TRUE(wall_with_hole(q));
}

TEST_F(PlannerTest, FlatNearestNeighborTreesFindFreePaths) {
  for (const char* name : {"BiTRRT", "RRTConnect"}) {
    PlannerConfig config;
    config.planner = name;
    config.nearest_neighbors = NearestNeighbors::kFlat;
    auto planner = Planner::create(box_limits(), grown_wall_with_hole, config);
    ASSERT_TRUE(planner.ok()) << name << ": " << planner.status().to_string();
    for (int i = 0; i < 3; ++i) {  // reused: each query starts from empty trees
      auto result = (*planner)->plan(at(-1.0, 0.1 * i), at(1.0), {.time_limit_s = 5.0});
      ASSERT_TRUE(result.ok()) << name << ": " << result.status().to_string();
      EXPECT_FALSE(result->direct);
      expect_path_free(result->raw_path, wall_with_hole, 0.001);
      expect_path_free(result->path, wall_with_hole, 0.001);
    }
  }
  // A planner whose trees cannot be replaced is an error naming it.
  PlannerConfig kpiece;
  kpiece.planner = "KPIECE1";
  kpiece.nearest_neighbors = NearestNeighbors::kFlat;
  auto bad = Planner::create(box_limits(), wall_with_hole, kpiece);
  ASSERT_EQ(bad.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("KPIECE1"), std::string_view::npos) << bad.status().message();
}

TEST_F(PlannerTest, ReusedAcrossQueriesWithoutGrowingMemory) {
  auto planner = Planner::create(box_limits(), wall_with_hole);
  ASSERT_TRUE(planner.ok());
  for (int i = 0; i < 20; ++i) {
    const double side = i % 2 == 0 ? 1.0 : -1.0;
    auto result = (*planner)->plan(at(-side, 0.1 * i), at(side, -0.05 * i), {.time_limit_s = 5.0});
    ASSERT_TRUE(result.ok()) << i << ": " << result.status().to_string();
  }
  // The tree of each query is freed by the next: after a direct query only a few states live.
  ASSERT_TRUE((*planner)->plan(at(-1.0), at(-1.0, 0.1)).ok());
  EXPECT_LE((*planner)->live_states(), 32u);
}

TEST_F(PlannerTest, RacingSearchesRunOnTheirOwnThreadsAndFindFreePaths) {
  // Which threads the searches check states on, per query.
  std::mutex mutex;
  std::set<std::thread::id> threads;
  const StateValidityFn valid = [&](const JointVector& q) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      threads.insert(std::this_thread::get_id());
    }
    return grown_wall_with_hole(q);
  };
  PlannerConfig config;
  config.parallel_searches = 2;
  auto planner = Planner::create(box_limits(), valid, config);
  ASSERT_TRUE(planner.ok()) << planner.status().to_string();
  for (int i = 0; i < 6; ++i) {
    const double side = i % 2 == 0 ? 1.0 : -1.0;
    const JointVector start = at(-side, 0.05 * i);
    const JointVector goal = at(side, -0.05 * i);
    threads.clear();
    auto result = (*planner)->plan(start, goal, {.time_limit_s = 5.0});
    ASSERT_TRUE(result.ok()) << i << ": " << result.status().to_string();
    EXPECT_EQ(result->path.front(), start);
    EXPECT_EQ(result->path.back(), goal);
    expect_path_free(result->raw_path, wall_with_hole, 0.001);
    expect_path_free(result->path, wall_with_hole, 0.001);
    // The calling thread checks the start and goal; each search validates the start on its own
    // thread before it grows a tree.
    EXPECT_GE(threads.size(), 3u) << i;
  }
  // Both searches' trees are freed by the next query.
  ASSERT_TRUE((*planner)->plan(at(-1.0), at(-1.0, 0.1)).ok());
  EXPECT_LE((*planner)->live_states(), 32u);

  for (const int bad : {0, kMaxParallelSearches + 1}) {
    PlannerConfig wrong;
    wrong.parallel_searches = bad;
    EXPECT_EQ(Planner::create(box_limits(), wall_with_hole, wrong).status().code(), lib::ErrorCode::kInvalidArgument)
        << bad;
  }
}

TEST_F(PlannerTest, MultipleGoalsDropTheInvalidOnes) {
  auto planner = Planner::create(box_limits(), wall_with_hole);
  ASSERT_TRUE(planner.ok());
  const JointVector goals[] = {at(0.0, 0.0) /* in the wall */, at(5.0) /* outside limits */, at(1.0, 0.5)};
  auto result = (*planner)->plan(at(-1.0), goals, {.time_limit_s = 5.0});
  ASSERT_TRUE(result.ok()) << result.status().to_string();
  EXPECT_EQ(result->goal_index, 2u);
  EXPECT_EQ(result->path.back(), goals[2]);
}

TEST_F(PlannerTest, BadQueriesAreTypedErrors) {
  auto planner = Planner::create(box_limits(), wall_with_hole);
  ASSERT_TRUE(planner.ok());
  Planner& p = **planner;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(p.plan(at(0.0), at(1.0)).status().code(), lib::ErrorCode::kInvalidArgument);  // start in the wall
  EXPECT_NE(p.plan(at(0.0), at(1.0)).status().message().find("start in collision"), std::string_view::npos);
  EXPECT_EQ(p.plan(at(-1.0), at(0.1)).status().code(), lib::ErrorCode::kInvalidArgument);  // goal in the wall
  EXPECT_NE(p.plan(at(-1.0), at(0.1)).status().message().find("goal in collision"), std::string_view::npos);
  EXPECT_EQ(p.plan(at(-1.0), at(4.0)).status().code(), lib::ErrorCode::kOutOfRange);
  EXPECT_EQ(p.plan(at(nan), at(1.0)).status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(p.plan(at(-1.0), at(1.0, nan)).status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(p.plan(at(-1.0), at(1.0), {.time_limit_s = 0.0}).status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(p.plan(at(-1.0), at(1.0), {.time_limit_s = nan}).status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(p.plan(at(-1.0), std::span<const JointVector>{}).status().code(), lib::ErrorCode::kInvalidArgument);
}

TEST_F(PlannerTest, NoPathIsTimeoutAndTheStateCapStopsTheSearch) {
  auto planner = Planner::create(box_limits(), sealed_goal);
  ASSERT_TRUE(planner.ok());
  auto timeout = (*planner)->plan(JointVector::Zero(), JointVector::Constant(1.5), {.time_limit_s = 0.2});
  EXPECT_EQ(timeout.status().code(), lib::ErrorCode::kTimeout) << timeout.status().to_string();

  PlannerConfig capped;
  capped.max_states = 500;
  auto small = Planner::create(box_limits(), sealed_goal, capped);
  ASSERT_TRUE(small.ok());
  auto capped_result = (*small)->plan(JointVector::Zero(), JointVector::Constant(1.5), {.time_limit_s = 30.0});
  EXPECT_EQ(capped_result.status().code(), lib::ErrorCode::kCapacityExceeded) << capped_result.status().to_string();
  // Stopped near the cap (a planner iteration may allocate a few states past it).
  EXPECT_LE((*small)->live_states(), 500u + 64u);
}

TEST_F(PlannerTest, AFreeStraightSegmentIsThePlan) {
  auto planner = Planner::create(box_limits(), grown_wall_with_hole);
  ASSERT_TRUE(planner.ok());
  const JointVector start = at(0.5, -1.0);
  const JointVector goal = at(1.5, 1.0);
  auto direct = (*planner)->plan(start, goal);
  ASSERT_TRUE(direct.ok()) << direct.status().to_string();
  EXPECT_TRUE(direct->direct);
  ASSERT_EQ(direct->path.size(), 2u);
  EXPECT_EQ(direct->path.front(), start);
  EXPECT_EQ(direct->path.back(), goal);
  EXPECT_DOUBLE_EQ(direct->length_rad, (goal - start).norm());
  // Turned off, the planner searches (and still finds a free path).
  auto searched = (*planner)->plan(start, goal, {.try_direct = false});
  ASSERT_TRUE(searched.ok());
  EXPECT_FALSE(searched->direct);
  expect_path_free(searched->path, wall_with_hole, 0.001);
  // Through the wall the straight segment is not taken.
  auto through = (*planner)->plan(at(-1.0), at(1.0), {.time_limit_s = 5.0});
  ASSERT_TRUE(through.ok());
  EXPECT_FALSE(through->direct);
  expect_path_free(through->path, wall_with_hole, 0.001);
}

// grown_wall_with_hole's margin test: the box of joint states within reach of q is free when
// it is off the grown wall or inside its hole.
bool grown_wall_with_hole_within(const JointVector& q, const JointVector& reach) {
  if (std::abs(q[0]) - reach[0] >= 0.2 + kGrow_rad) return true;
  return std::abs(q[1] - 1.0) + reach[1] < 0.4 - kGrow_rad && std::abs(q[2]) + reach[2] < 0.4 - kGrow_rad;
}

struct SegmentAgreement {
  int valid = 0;  // segments the proving planner accepts
  int agree = 0;  // segments where both planners give the same verdict
};

// 2000 random segments checked by a planner that proves stretches free and by the stepwise
// one: every segment the first accepts must be free of the wall at 0.001 rad. With
// free_starts_only, segments starting on the grown wall are skipped.
SegmentAgreement compare_segments(const Planner& proving, const Planner& stepwise, std::uint64_t seed,
                                  bool free_starts_only) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  SegmentAgreement out;
  for (int i = 0; i < 2000; ++i) {
    JointVector a;
    JointVector b;
    for (int j = 0; j < kNumJoints; ++j) {
      a[j] = u(rng);
      b[j] = u(rng);
    }
    if (free_starts_only && !grown_wall_with_hole(a)) continue;
    const bool proved = proving.check_motion(a, b);
    out.agree += proved == stepwise.check_motion(a, b) ? 1 : 0;
    if (!proved) continue;
    ++out.valid;
    expect_path_free({a, b}, wall_with_hole, 0.001);
  }
  return out;
}

TEST_F(PlannerTest, MarginChecksProveStretchesAndNeverPassAWall) {
  // Sweep radii 1 rad/rad: steps of at most sqrt(6) x 0.004 < 0.01 rad in joint space.
  PlannerConfig stepwise_config;
  stepwise_config.sweep_radius_m = JointVector::Ones();
  stepwise_config.motion_resolution_rad = 0.004;
  PlannerConfig config = stepwise_config;
  config.margin.free_within = grown_wall_with_hole_within;
  config.margin.max_margin_m = 0.5;
  auto planner = Planner::create(box_limits(), grown_wall_with_hole, config);
  ASSERT_TRUE(planner.ok()) << planner.status().to_string();
  auto stepwise = Planner::create(box_limits(), grown_wall_with_hole, stepwise_config);
  ASSERT_TRUE(stepwise.ok());
  // Segments checked both ways: with margins never valid where a fine stepwise check is not.
  const auto [valid, agree] = compare_segments(**planner, **stepwise, 3, false);
  EXPECT_GT(valid, 100);
  // A proved stretch is free everywhere, an unproved one is checked at every step: the same
  // verdict as the stepwise validator (same steps, no margins) on every segment.
  EXPECT_EQ(agree, 2000);
  auto result = (*planner)->plan(at(-1.0), at(1.0), {.time_limit_s = 5.0});
  ASSERT_TRUE(result.ok()) << result.status().to_string();
  EXPECT_GT(result->margin_checks, 0u);
  expect_path_free(result->raw_path, wall_with_hole, 0.001);
  expect_path_free(result->path, wall_with_hole, 0.001);

  PlannerConfig bad = config;
  bad.sweep_radius_m[2] = -1.0;
  EXPECT_EQ(Planner::create(box_limits(), wall_with_hole, bad).status().code(), lib::ErrorCode::kInvalidArgument);
}

// grown_wall_with_hole's certified stretch along delta: -1 on the grown wall; otherwise how far
// (in units of delta) q can move before it could reach the grown wall (outside the slab) or
// leave the hole (inside it).
double grown_wall_with_hole_stretch(const JointVector& q, const JointVector& delta, double cap, double /*floor*/) {
  if (!grown_wall_with_hole(q)) return -1.0;
  const auto room = [](double gap, double speed) { return speed > 0.0 ? std::max(0.0, gap) / speed : 1e9; };
  const double slab = 0.2 + kGrow_rad;
  const double hole = 0.4 - kGrow_rad;
  double tau = cap;
  if (std::abs(q[0]) >= slab) {
    tau = std::min(tau, room(std::abs(q[0]) - slab, std::abs(delta[0])));
  } else {
    tau = std::min({tau, room(hole - std::abs(q[1] - 1.0), std::abs(delta[1])) * 0.999,
                    room(hole - std::abs(q[2]), std::abs(delta[2])) * 0.999});
  }
  return tau;
}

TEST_F(PlannerTest, FreeStretchesCoverSegmentsAndNeverPassAWall) {
  PlannerConfig stepwise_config;
  stepwise_config.sweep_radius_m = JointVector::Ones();
  stepwise_config.motion_resolution_rad = 0.004;
  PlannerConfig config = stepwise_config;
  config.free_stretch = grown_wall_with_hole_stretch;
  auto planner = Planner::create(box_limits(), grown_wall_with_hole, config);
  ASSERT_TRUE(planner.ok()) << planner.status().to_string();
  auto stepwise = Planner::create(box_limits(), grown_wall_with_hole, stepwise_config);
  ASSERT_TRUE(stepwise.ok());
  const auto [valid, agree] = compare_segments(**planner, **stepwise, 5, true);
  EXPECT_GT(valid, 100);
  EXPECT_GT(agree, 0);
  // Fewer checks than the stepwise validator for the same query, and paths free of the wall.
  auto result = (*planner)->plan(at(-1.0), at(1.0), {.time_limit_s = 5.0});
  ASSERT_TRUE(result.ok()) << result.status().to_string();
  EXPECT_GT(result->stretch_checks, 0u);
  EXPECT_GE(result->validity_checks, result->stretch_checks);
  expect_path_free(result->raw_path, wall_with_hole, 0.001);
  expect_path_free(result->path, wall_with_hole, 0.001);
  JointVector far_a = at(0.5, -1.0);
  JointVector far_b = at(1.5, 1.0);
  auto direct = (*planner)->plan(far_a, far_b);
  ASSERT_TRUE(direct.ok());
  EXPECT_TRUE(direct->direct);
  auto direct_stepwise = (*stepwise)->plan(far_a, far_b);
  ASSERT_TRUE(direct_stepwise.ok());
  EXPECT_LT(direct->validity_checks * 10, direct_stepwise->validity_checks);

  PlannerConfig both = config;
  both.margin.free_within = grown_wall_with_hole_within;
  EXPECT_EQ(Planner::create(box_limits(), wall_with_hole, both).status().code(), lib::ErrorCode::kInvalidArgument);
}

// A batch segment check that checks every step one by one against the grown wall: the
// validator must ask it with the steps of the motion resolution, its verdicts decide, and its
// states count as checks.
TEST_F(PlannerTest, SegmentChecksTakeTheResolutionsStepsAndDecide) {
  PlannerConfig config;
  config.sweep_radius_m = JointVector::Ones();
  config.motion_resolution_rad = 0.004;
  std::atomic<std::size_t> calls{0};
  std::atomic<int> wrong_steps{0};
  config.segment_free = [&](const JointVector& a, const JointVector& b, int steps, std::size_t* checked) {
    ++calls;
    // The sweep's steps: ceil(r . |b - a| / (|r| resolution)).
    const double wanted = std::ceil(JointVector::Ones().dot((b - a).cwiseAbs()) / (std::sqrt(6.0) * 0.004));
    if (steps != std::max(1, static_cast<int>(wanted))) ++wrong_steps;
    for (int i = steps; i >= 1; --i) {
      ++*checked;
      if (!grown_wall_with_hole(segment_step(a, b, i, steps))) return false;
    }
    return true;
  };
  auto planner = Planner::create(box_limits(), grown_wall_with_hole, config);
  ASSERT_TRUE(planner.ok()) << planner.status().to_string();
  auto result = (*planner)->plan(at(-1.0), at(1.0), {.time_limit_s = 5.0});
  ASSERT_TRUE(result.ok()) << result.status().to_string();
  EXPECT_GT(calls.load(), 0u);
  EXPECT_EQ(wrong_steps.load(), 0);
  EXPECT_GT(result->segment_states, 0u);
  EXPECT_GE(result->validity_checks, result->segment_states);
  expect_path_free(result->raw_path, wall_with_hole, 0.001);
  expect_path_free(result->path, wall_with_hole, 0.001);

  PlannerConfig with_stretches = config;
  with_stretches.free_stretch = grown_wall_with_hole_stretch;
  EXPECT_EQ(Planner::create(box_limits(), wall_with_hole, with_stretches).status().code(),
            lib::ErrorCode::kInvalidArgument);
  PlannerConfig with_margins = config;
  with_margins.margin.free_within = grown_wall_with_hole_within;
  EXPECT_EQ(Planner::create(box_limits(), wall_with_hole, with_margins).status().code(),
            lib::ErrorCode::kInvalidArgument);
}

// Restarts: a first attempt far too short for the narrow passage (1 us) makes the search start
// again from an empty tree, with doubling time, until it finds the hole; the path is as free as
// without restarts. A negative or non-finite restart time is refused.
TEST_F(PlannerTest, RestartsStartTheSearchAgainUntilItFinds) {
  auto planner = Planner::create(box_limits(), grown_wall_with_hole);
  ASSERT_TRUE(planner.ok());
  auto result = (*planner)->plan(at(-1.0), at(1.0), {.time_limit_s = 5.0, .restart_after_s = 1e-6});
  ASSERT_TRUE(result.ok()) << result.status().to_string();
  EXPECT_GT(result->restarts, 0);
  expect_path_free(result->raw_path, wall_with_hole, 0.001);
  expect_path_free(result->path, wall_with_hole, 0.001);
  auto without = (*planner)->plan(at(-1.0), at(1.0), {.time_limit_s = 5.0});
  ASSERT_TRUE(without.ok());
  EXPECT_EQ(without->restarts, 0);
  for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    auto refused = (*planner)->plan(at(-1.0), at(1.0), {.restart_after_s = bad});
    ASSERT_FALSE(refused.ok()) << bad;
    EXPECT_EQ(refused.status().code(), lib::ErrorCode::kInvalidArgument);
  }
}

TEST_F(PlannerTest, EveryRegisteredPlannerRunsAndMoveItsSolve) {
  // Planned around a ball of 0.31 rad, checked against one of 0.3 (as grown_wall_with_hole).
  auto planner = Planner::create(box_limits(), [](const JointVector& q) { return q.norm() > 0.31; });
  ASSERT_TRUE(planner.ok());
  const auto moveit = moveit_planner_names();
  EXPECT_EQ(moveit.size(), 23u);
  for (const std::string_view name : geometric_planner_names()) {
    ASSERT_TRUE((*planner)->set_planner(std::string(name)).ok()) << name;
    // The ball blocks the straight line (an unblocked one leaves informed samplers, whose
    // informed set is then a line, sampling forever: SORRTstar does). Optimising planners use
    // their whole time, so it is short (longer under ASan, where FMT, BFMT and LBTRRT missed
    // 0.5 s on the loaded machine).
    const bool in_moveit = std::find(moveit.begin(), moveit.end(), name) != moveit.end();
    auto result = (*planner)->plan(at(-1.0), at(1.0), {.time_limit_s = kPlannerTime_s});
    // Randomised planners miss now and then (LBTRRT under ASan on the loaded machine): a
    // MoveIt planner gets three attempts.
    for (int attempt = 1; attempt < 3 && in_moveit && !result.ok(); ++attempt) {
      result = (*planner)->plan(at(-1.0), at(1.0), {.time_limit_s = kPlannerTime_s});
    }
    if (result.ok()) {
      EXPECT_EQ(result->path.back(), at(1.0)) << name;
      expect_path_free(
          result->path, [](const JointVector& q) { return q.norm() > 0.3; }, 0.001);
    } else if (in_moveit) {
      ADD_FAILURE() << name << ": " << result.status().to_string();
    } else {  // e.g. SST, made for kinodynamic planning, often ends approximate: a typed error
      const auto code = result.status().code();
      EXPECT_TRUE(code == lib::ErrorCode::kNoSolution || code == lib::ErrorCode::kTimeout) << name;
    }
  }
  for (const std::string_view name : moveit) {
    EXPECT_TRUE(make_planner(name, (*planner)->simple_setup().getSpaceInformation()).ok()) << name;
  }
  // For the comparison: the same planner (same name) without progress properties, which
  // OMPL's Benchmark would sample from another thread (planner_registry.hpp).
  int with_progress = 0;
  for (const std::string_view name : geometric_planner_names()) {
    auto normal = make_planner(name, (*planner)->simple_setup().getSpaceInformation());
    auto quiet = make_planner(name, (*planner)->simple_setup().getSpaceInformation(), false);
    ASSERT_TRUE(normal.ok() && quiet.ok()) << name;
    EXPECT_EQ((*quiet)->getName(), (*normal)->getName());
    EXPECT_TRUE((*quiet)->getPlannerProgressProperties().empty()) << name;
    with_progress += (*normal)->getPlannerProgressProperties().empty() ? 0 : 1;
  }
  EXPECT_GT(with_progress, 0);
}

}  // namespace
}  // namespace cgrasp::motion
