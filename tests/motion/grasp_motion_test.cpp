// plan_to_grasp and the planner with the UR5 capsule model against the octree of a scene:
// an empty octree still plans and grasps are reached; the bad inputs of the issue (start in
// collision, a goal outside the limits, a zero time limit, an unreachable or NaN grasp pose,
// a grasp inside an obstacle) are typed errors, not crashes. With two views (the object an
// obstacle for the transit, left out for the approach and lift) a grasp around the object is
// reached that one view refuses, and the failure reasons name the body and what it meets. A
// lift the object in the hand blocks straight up is planned around (plan_blocked_lift, plan_lift).
#include "cgrasp/motion/grasp_motion.hpp"

#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cgrasp/motion/attached_body.hpp"
#include "cgrasp/motion/margin_validity.hpp"
#include "cgrasp/motion/planner.hpp"
#include "cgrasp/motion/planning_scene.hpp"
#include "cgrasp/motion/time_parameterization.hpp"

namespace cgrasp::motion {
namespace {

struct Ur5 {
  RobotModel robot;
  CollisionModel model;
};

std::optional<Ur5> load_ur5() {
  const std::string file = std::string(CGRASP_MOTION_ROBOTS_DIR) + "/ur5.yaml";
  auto robot = RobotModel::from_yaml(file);
  auto model = CollisionModel::from_yaml(file);
  if (!robot.ok() || !model.ok()) return std::nullopt;
  return Ur5{*robot, *model};
}

ScenePrimitive wall_box(const lib::Vector3& centre, const lib::Vector3& size) {
  ScenePrimitive p;
  p.shape = PrimitiveShape::kBox;
  p.size_m = size;
  p.X_WP = Eigen::Translation3d(centre) * lib::Isometry3::Identity();
  return p;
}

class Ur5PlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); }
};

TEST_F(Ur5PlannerTest, EmptyOctreeStillPlansAndGraspsAreReached) {
  auto ur5 = load_ur5();
  ASSERT_TRUE(ur5.has_value());
  auto scene = PlanningScene::create(ur5->robot, ur5->model, {});
  ASSERT_TRUE(scene.ok()) << scene.status().to_string();
  const CollisionChecker& checker = (*scene)->checker();
  auto planner = Planner::create(ur5->robot.limits(), [&](const JointVector& q) { return checker.is_valid(q); });
  ASSERT_TRUE(planner.ok());
  JointVector start;
  start << 0.0, -1.2, 1.2, -1.57, -1.57, 0.0;
  ASSERT_TRUE(checker.is_valid(start));
  JointVector goal = start;
  goal[0] = 1.5;
  auto r = (*planner)->plan(start, goal, {.time_limit_s = 2.0});
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  // A grasp pose reached from the start: the tool ends at the pose, approach checked.
  const lib::Isometry3 X_WT = ur5->robot.X_WB() * ur5->robot.forward_kinematics(goal);
  auto g = plan_to_grasp(**planner, ur5->robot, start, X_WT, {}, {.time_limit_s = 2.0});
  ASSERT_TRUE(g.ok()) << g.status().to_string();
  const lib::Isometry3 reached = ur5->robot.X_WB() * ur5->robot.forward_kinematics(g->path.back());
  EXPECT_LT((reached.translation() - X_WT.translation()).norm(), 1e-6);
  const lib::Isometry3 pre = ur5->robot.X_WB() * ur5->robot.forward_kinematics(g->pre_grasp);
  EXPECT_NEAR((pre.translation() - X_WT.translation()).norm(), 0.10, 1e-6);
  EXPECT_LE(g->approach_deviation_m, 0.01);
  auto traj = time_parameterize(g->path, ur5->robot.limits(), {.period_s = 0.002});
  ASSERT_TRUE(traj.ok());
  for (const JointVector& q : traj->positions) ASSERT_TRUE(checker.is_valid(q));
}

// With steps scaled by the arm's motion and the checker's margin checks, the planned path
// around a wall is free under plain FCL at a fine joint step (0.002 rad).
TEST_F(Ur5PlannerTest, MarginCheckedPathIsFreeUnderPlainFcl) {
  auto ur5 = load_ur5();
  ASSERT_TRUE(ur5.has_value());
  JointVector start;
  start << 0.0, -1.2, 1.2, -1.57, -1.57, 0.0;
  JointVector goal = start;
  goal[0] = 1.5;
  const lib::Isometry3 X_WT0 = ur5->robot.X_WB() * ur5->robot.forward_kinematics(start);
  const lib::Isometry3 X_WT1 = ur5->robot.X_WB() * ur5->robot.forward_kinematics(goal);
  // A wall between the two tool positions, as high as the tool.
  const lib::Vector3 mid = 0.5 * (X_WT0.translation() + X_WT1.translation());
  const std::vector<ScenePrimitive> boxes = {wall_box(mid, {0.1, 0.1, 0.3})};
  auto scene = PlanningScene::create(ur5->robot, ur5->model, boxes, {.voxel_m = 0.02});
  ASSERT_TRUE(scene.ok());
  const CollisionChecker& checker = (*scene)->checker();
  ASSERT_TRUE(checker.is_valid(start));
  ASSERT_TRUE(checker.is_valid(goal));
  PlannerConfig config;
  config.sweep_radius_m = checker.sweep_radius_m();
  config.margin = margin_validity(checker);
  auto planner = Planner::create(
      ur5->robot.limits(), [&](const JointVector& q) { return checker.is_valid(q); }, config);
  ASSERT_TRUE(planner.ok());
  auto r = (*planner)->plan(start, goal, {.time_limit_s = 5.0});
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_GT(r->margin_checks, 0u);
  for (std::size_t i = 1; i < r->path.size(); ++i) {
    const JointVector& a = r->path[i - 1];
    const JointVector& b = r->path[i];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.002)));
    for (int k = 0; k <= n; ++k)
      ASSERT_TRUE(checker.is_valid_plain_fcl(a + (b - a) * (double(k) / n))) << i << " " << k;
  }
}

TEST_F(Ur5PlannerTest, BadInputIsATypedErrorNotACrash) {
  auto ur5 = load_ur5();
  ASSERT_TRUE(ur5.has_value());
  JointVector start;
  start << 0.0, -1.2, 1.2, -1.57, -1.57, 0.0;
  const lib::Isometry3 X_WT0 = ur5->robot.X_WB() * ur5->robot.forward_kinematics(start);
  // A box around the start pose's tool: the start is in collision.
  const std::vector<ScenePrimitive> boxes = {wall_box(X_WT0.translation(), {0.2, 0.2, 0.2})};
  auto scene = PlanningScene::create(ur5->robot, ur5->model, boxes, {.voxel_m = 0.02});
  ASSERT_TRUE(scene.ok());
  const CollisionChecker& checker = (*scene)->checker();
  auto planner = Planner::create(ur5->robot.limits(), [&](const JointVector& q) { return checker.is_valid(q); });
  ASSERT_TRUE(planner.ok());
  JointVector free_start = start;
  free_start[0] = 2.5;
  ASSERT_TRUE(checker.is_valid(free_start));

  auto in_collision = (*planner)->plan(start, free_start);
  EXPECT_EQ(in_collision.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(in_collision.status().message().find("start in collision"), std::string_view::npos);

  JointVector outside = free_start;
  outside[2] = 4.0;  // elbow limit is +-pi
  EXPECT_EQ((*planner)->plan(free_start, outside).status().code(), lib::ErrorCode::kOutOfRange);
  EXPECT_EQ((*planner)->plan(free_start, start, {.time_limit_s = 0.0}).status().code(),
            lib::ErrorCode::kInvalidArgument);

  lib::Isometry3 far = X_WT0;
  far.translation() = lib::Vector3(3.0, 0.0, 0.5);  // beyond the UR5's 0.85 m reach
  auto unreachable = plan_to_grasp(**planner, ur5->robot, free_start, far);
  EXPECT_EQ(unreachable.status().code(), lib::ErrorCode::kNoSolution);
  EXPECT_NE(unreachable.status().message().find("unreachable"), std::string_view::npos);

  lib::Isometry3 nan_pose = X_WT0;
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(plan_to_grasp(**planner, ur5->robot, free_start, nan_pose).status().code(),
            lib::ErrorCode::kInvalidArgument);

  // The grasp inside the box: every pre-grasp solution of a pose 5 cm into it collides.
  auto blocked = plan_to_grasp(**planner, ur5->robot, free_start, X_WT0, {.pre_grasp_distances_m = {0.05}});
  EXPECT_FALSE(blocked.ok());
  EXPECT_TRUE(blocked.status().code() == lib::ErrorCode::kInvalidArgument ||
              blocked.status().code() == lib::ErrorCode::kNoSolution)
      << blocked.status().to_string();
}

// A table (top z = 0.09 m) with an object on it (0.04 x 0.04 x 0.08 m, centred at z 0.13 m)
// and a grasp whose fingers enclose the object's top from above: the transit view holds both,
// the approach view only the table.
struct TwoViewCell {
  std::unique_ptr<PlanningScene> transit;
  std::unique_ptr<PlanningScene> approach;
  lib::Isometry3 X_WT = lib::Isometry3::Identity();
  JointVector start = JointVector::Zero();

  // The two scenes' checkers as plan_to_grasp's views.
  GraspMotionViews views() const {
    GraspMotionViews v;
    v.transit.checker = &transit->checker();
    v.approach.checker = &approach->checker();
    return v;
  }
};

std::optional<TwoViewCell> two_view_cell(const Ur5& ur5) {
  const lib::Vector3 object_centre(0.45, 0.10, 0.13);
  const ScenePrimitive table = wall_box({0.45, 0.0, 0.08}, {0.5, 0.8, 0.02});
  const ScenePrimitive object = wall_box(object_centre, {0.04, 0.04, 0.08});
  const std::vector<ScenePrimitive> with_object = {table, object};
  const std::vector<ScenePrimitive> without_object = {table};
  auto transit = PlanningScene::create(ur5.robot, ur5.model, with_object, {.voxel_m = 0.01});
  auto approach = PlanningScene::create(ur5.robot, ur5.model, without_object, {.voxel_m = 0.01});
  if (!transit.ok() || !approach.ok()) return std::nullopt;
  TwoViewCell cell{std::move(transit).value(), std::move(approach).value()};
  // Tool z (the approach) pointing down, the tool point 2 cm below the object's top.
  cell.X_WT =
      Eigen::Translation3d(object_centre + lib::Vector3(0, 0, 0.02)) * Eigen::AngleAxisd(M_PI, lib::Vector3::UnitX());
  cell.start << 0.0, -1.8, 1.4, -1.57, -1.57, 0.0;
  return cell;
}

// The UR5 and its two-view cell, loaded for each test.
class TwoViewCellTest : public Ur5PlannerTest {
 protected:
  void SetUp() override {
    ur5 = load_ur5();
    ASSERT_TRUE(ur5.has_value());
    cell = two_view_cell(*ur5);
    ASSERT_TRUE(cell.has_value());
  }
  std::optional<Ur5> ur5;
  std::optional<TwoViewCell> cell;
};

TEST_F(TwoViewCellTest, TwoViewsReachAGraspAroundTheObjectThatOneViewRefuses) {
  const CollisionChecker& transit = cell->transit->checker();
  const CollisionChecker& approach = cell->approach->checker();
  ASSERT_TRUE(transit.is_valid(cell->start));
  PlannerConfig config;
  config.sweep_radius_m = transit.sweep_radius_m();
  config.free_stretch = [&transit](const JointVector& q, const JointVector& d, double cap, double floor) {
    return transit.free_stretch(q, d, cap, floor);
  };
  auto planner = Planner::create(
      ur5->robot.limits(), [&](const JointVector& q) { return transit.is_valid(q); }, config);
  ASSERT_TRUE(planner.ok());
  const GraspApproach request{.pre_grasp_distances_m = {0.10}, .lift_height_m = 0.08};

  // One view: every grasp solution has the fingers in the object.
  auto one = plan_to_grasp(**planner, ur5->robot, cell->start, cell->X_WT, request, {.time_limit_s = 2.0});
  ASSERT_FALSE(one.ok());
  EXPECT_EQ(one.status().code(), lib::ErrorCode::kInvalidArgument) << one.status().to_string();
  EXPECT_NE(one.status().message().find("grasp"), std::string_view::npos);

  GraspMotionViews views = cell->views();
  views.segment_step_m = config.sweep_radius_m.norm() * config.motion_resolution_rad;
  auto two = plan_to_grasp(**planner, ur5->robot, views, cell->start, cell->X_WT, request, {.time_limit_s = 2.0});
  ASSERT_TRUE(two.ok()) << two.status().to_string();
  EXPECT_EQ(two->pre_grasp_distance_m, 0.10);
  const auto tool_W = [&](const JointVector& q) { return ur5->robot.X_WB() * ur5->robot.forward_kinematics(q); };
  EXPECT_LT((tool_W(two->path.back()).translation() - cell->X_WT.translation()).norm(), 1e-6);
  EXPECT_NEAR((tool_W(two->pre_grasp).translation() - cell->X_WT.translation()).norm(), 0.10, 1e-6);
  const lib::Vector3 lift_W = cell->X_WT.translation() + lib::Vector3(0, 0, 0.08);
  EXPECT_LT((tool_W(two->lift).translation() - lift_W).norm(), 1e-6);
  EXPECT_LE(two->approach_deviation_m, request.max_approach_deviation_m);
  // The transit (every segment but the last) is free with the object; the grasp is free only
  // without it, and so are the approach and the lift.
  ASSERT_GE(two->path.size(), 3u);
  EXPECT_TRUE(two->path[two->path.size() - 2] == two->pre_grasp);
  for (std::size_t i = 0; i + 2 < two->path.size(); ++i) {
    EXPECT_TRUE(segment_free(transit, two->path[i], two->path[i + 1], views.segment_step_m)) << "segment " << i;
  }
  EXPECT_FALSE(transit.is_valid(two->grasp));
  EXPECT_TRUE(approach.is_valid(two->grasp));
  EXPECT_TRUE(segment_free(approach, two->pre_grasp, two->grasp, views.segment_step_m));
  EXPECT_TRUE(segment_free(approach, two->grasp, two->lift, views.segment_step_m));
  EXPECT_GT(two->transit.stretch_checks, 0u);
}

TEST_F(TwoViewCellTest, TwoViewFailuresNameTheBodyAndWhatItMeets) {
  const CollisionChecker& transit = cell->transit->checker();
  const CollisionChecker& approach = cell->approach->checker();
  auto planner = Planner::create(ur5->robot.limits(), [&](const JointVector& q) { return transit.is_valid(q); });
  ASSERT_TRUE(planner.ok());
  int described = 0;
  GraspMotionViews views = cell->views();
  views.approach.describe_contact = [&](const JointVector& q, const CheckResult& why) {
    ++described;
    EXPECT_EQ(approach.check(q).verdict, why.verdict);
    EXPECT_GE(why.body, 0);
    return std::string("the test's table");
  };
  // The tool point 2 cm into the table top: every grasp solution meets the map.
  lib::Isometry3 into_table = cell->X_WT;
  into_table.translation() = lib::Vector3(0.30, -0.20, 0.07);
  auto r = plan_to_grasp(**planner, ur5->robot, views, cell->start, into_table);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), lib::ErrorCode::kNoSolution);
  const std::string_view why = r.status().message();
  EXPECT_NE(why.find("grasp: all"), std::string_view::npos) << why;
  EXPECT_NE(why.find("against the map"), std::string_view::npos) << why;
  EXPECT_NE(why.find("the test's table"), std::string_view::npos) << why;
  EXPECT_EQ(described, 1);
  // Missing views and a bad step are caller errors.
  GraspMotionViews missing = views;
  missing.approach.checker = nullptr;
  EXPECT_EQ(plan_to_grasp(**planner, ur5->robot, missing, cell->start, cell->X_WT).status().code(),
            lib::ErrorCode::kInvalidArgument);
  GraspMotionViews no_step = views;
  no_step.segment_step_m = 0.0;
  EXPECT_EQ(plan_to_grasp(**planner, ur5->robot, no_step, cell->start, cell->X_WT).status().code(),
            lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(plan_to_grasp(**planner, ur5->robot, views, cell->start, cell->X_WT, {.pre_grasp_distances_m = {}})
                .status()
                .code(),
            lib::ErrorCode::kInvalidArgument);
}

// The goals found without the planner are what a plan then reaches, and a pose without goals
// gets, before any planner query, the error plan_to_grasp gives.
TEST_F(TwoViewCellTest, GoalsFoundBeforePlanningAreWhatThePlanReaches) {
  const CollisionChecker& transit = cell->transit->checker();
  const CollisionChecker& approach = cell->approach->checker();
  const GraspMotionViews views = cell->views();
  const GraspApproach request{.pre_grasp_distances_m = {1.5, 0.10}, .lift_height_m = 0.08};
  auto goals = find_grasp_goals(ur5->robot, views, cell->start, cell->X_WT, request);
  ASSERT_TRUE(goals.ok()) << goals.status().to_string();
  EXPECT_EQ(goals->pre_grasp_distance_m, 0.10);  // 1.5 m is out of reach
  ASSERT_FALSE(goals->goals.empty());
  for (const GraspGoal& g : goals->goals) {
    EXPECT_TRUE(transit.is_valid(g.pre_grasp));
    EXPECT_TRUE(approach.is_valid(g.grasp));
    EXPECT_TRUE(segment_free(approach, g.pre_grasp, g.grasp, views.segment_step_m));
    EXPECT_TRUE(segment_free(approach, g.grasp, g.lift, views.segment_step_m));
    EXPECT_LE(g.approach_deviation_m, request.max_approach_deviation_m);
  }
  auto planner = Planner::create(ur5->robot.limits(), [&](const JointVector& q) { return transit.is_valid(q); });
  ASSERT_TRUE(planner.ok());
  auto motion = plan_to_grasp_goals(**planner, *goals, cell->start, {.time_limit_s = 2.0});
  ASSERT_TRUE(motion.ok()) << motion.status().to_string();
  const GraspGoal& reached = goals->goals[motion->transit.goal_index];
  EXPECT_TRUE(motion->pre_grasp == reached.pre_grasp);
  EXPECT_TRUE(motion->path.back() == reached.grasp);
  EXPECT_TRUE(motion->lift == reached.lift);
  EXPECT_EQ(motion->pre_grasp_distance_m, 0.10);

  lib::Isometry3 into_table = cell->X_WT;
  into_table.translation() = lib::Vector3(0.30, -0.20, 0.07);
  auto none = find_grasp_goals(ur5->robot, views, cell->start, into_table);
  ASSERT_FALSE(none.ok());
  const auto planned = plan_to_grasp(**planner, ur5->robot, views, cell->start, into_table);
  EXPECT_EQ(none.status().code(), planned.status().code());
  EXPECT_EQ(none.status().message(), planned.status().message());
  EXPECT_EQ(plan_to_grasp_goals(**planner, GraspGoals{}, cell->start).status().code(),
            lib::ErrorCode::kInvalidArgument);
}

// The pre-grasp distances are tried in order: one beyond the arm's reach falls back to the next.
TEST_F(TwoViewCellTest, PreGraspDistancesAreTriedInOrder) {
  const CollisionChecker& transit = cell->transit->checker();
  auto planner = Planner::create(ur5->robot.limits(), [&](const JointVector& q) { return transit.is_valid(q); });
  ASSERT_TRUE(planner.ok());
  const GraspMotionViews views = cell->views();
  // 1.5 m above the grasp is out of the UR5's reach (0.85 m).
  auto r = plan_to_grasp(**planner, ur5->robot, views, cell->start, cell->X_WT, {.pre_grasp_distances_m = {1.5, 0.07}},
                         {.time_limit_s = 2.0});
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->pre_grasp_distance_m, 0.07);
  auto none = plan_to_grasp(**planner, ur5->robot, views, cell->start, cell->X_WT, {.pre_grasp_distances_m = {1.5}});
  EXPECT_EQ(none.status().code(), lib::ErrorCode::kNoSolution);
  EXPECT_NE(none.status().message().find("unreachable"), std::string_view::npos) << none.status().to_string();
}

// A long box held by its near end (0.20 m along W y from the grasp), a plate 2 cm over its far
// end that the empty hand's straight lift clears: without plan_blocked_lift the grasp has no
// goal and the reason names the attached box; with it the goals carry the lifted IK solutions,
// and plan_lift (a planner over the lift checker) goes around the plate to one of them.
TEST_F(TwoViewCellTest, ABlockedLiftIsPlannedAroundWithTheObjectInTheHand) {
  const CollisionChecker& transit = cell->transit->checker();
  lib::Isometry3 X_WB = lib::Isometry3::Identity();
  X_WB.translation() = lib::Vector3(0.45, 0.18, 0.1325);
  const CollisionObject box = CollisionObject::box("target", X_WB, {0.04, 0.20, 0.075});  // z 0.095..0.17
  lib::Isometry3 X_WP = lib::Isometry3::Identity();
  X_WP.translation() = lib::Vector3(0.45, 0.24, 0.20);
  const CollisionObject plate = CollisionObject::box("plate", X_WP, {0.12, 0.16, 0.02});  // y 0.16..0.32
  lib::Isometry3 X_WTable = lib::Isometry3::Identity();
  X_WTable.translation() = lib::Vector3(0.45, 0.0, 0.08);
  auto lift_checker = CollisionChecker::create(ur5->robot, ur5->model, OctreeObstacles{});
  ASSERT_TRUE(lift_checker.ok());
  ASSERT_TRUE(lift_checker->add_object(CollisionObject::box("table", X_WTable, {0.5, 0.8, 0.02})).ok());
  ASSERT_TRUE(lift_checker->add_object(plate).ok());
  const GraspApproach blocked{.pre_grasp_distances_m = {0.10}, .lift_height_m = 0.12};
  GraspMotionViews views = cell->views();
  views.segment_step_m = 0.02;
  // The premise: with the hand empty the straight lift is free.
  views.lift.checker = &*lift_checker;
  auto empty_hand = find_grasp_goals(ur5->robot, views, cell->start, cell->X_WT, blocked);
  ASSERT_TRUE(empty_hand.ok()) << empty_hand.status().to_string();
  EXPECT_TRUE(empty_hand->goals.front().lift_goals.empty());

  auto held = AttachedBody::held_by_tool(ur5->robot, box, cell->X_WT, touch_links(ur5->model, kToolLink));
  ASSERT_TRUE(held.ok());
  ASSERT_TRUE(lift_checker->attach(*held).ok());
  auto refused = find_grasp_goals(ur5->robot, views, cell->start, cell->X_WT, blocked);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("no free lift: attached 'target'"), std::string_view::npos)
      << refused.status().to_string();

  GraspApproach around = blocked;
  around.plan_blocked_lift = true;
  auto goals = find_grasp_goals(ur5->robot, views, cell->start, cell->X_WT, around);
  ASSERT_TRUE(goals.ok()) << goals.status().to_string();
  for (const GraspGoal& g : goals->goals) {
    ASSERT_FALSE(g.lift_goals.empty());
    EXPECT_TRUE(g.lift == g.lift_goals.front());
    EXPECT_NE(g.straight_lift_contact.find("'plate'"), std::string::npos) << g.straight_lift_contact;
    for (const JointVector& l : g.lift_goals) EXPECT_TRUE(lift_checker->is_valid(l));
  }
  auto transit_planner =
      Planner::create(ur5->robot.limits(), [&](const JointVector& q) { return transit.is_valid(q); });
  ASSERT_TRUE(transit_planner.ok());
  auto motion = plan_to_grasp_goals(**transit_planner, *goals, cell->start, {.time_limit_s = 2.0});
  ASSERT_TRUE(motion.ok()) << motion.status().to_string();
  ASSERT_FALSE(motion->lift_goals.empty());

  PlannerConfig config;
  config.sweep_radius_m = lift_checker->sweep_radius_m();
  auto lift_planner = Planner::create(
      ur5->robot.limits(), [&](const JointVector& q) { return lift_checker->is_valid(q); }, config);
  ASSERT_TRUE(lift_planner.ok());
  auto lift = plan_lift(**lift_planner, *motion, {.time_limit_s = 5.0});
  ASSERT_TRUE(lift.ok()) << lift.status().to_string();
  EXPECT_FALSE(lift->direct) << "the straight segment to a lift goal meets the plate";
  EXPECT_TRUE(lift->path.front() == motion->grasp);
  EXPECT_TRUE(std::any_of(motion->lift_goals.begin(), motion->lift_goals.end(),
                          [&](const JointVector& l) { return l == lift->path.back(); }));
  const double step_m = config.sweep_radius_m.norm() * config.motion_resolution_rad;
  for (std::size_t i = 0; i + 1 < lift->path.size(); ++i) {
    EXPECT_TRUE(segment_free(*lift_checker, lift->path[i], lift->path[i + 1], step_m)) << "segment " << i;
  }
  const auto tool_W = [&](const JointVector& q) { return ur5->robot.X_WB() * ur5->robot.forward_kinematics(q); };
  EXPECT_LT((tool_W(lift->path.back()).translation() - (cell->X_WT.translation() + lib::Vector3(0, 0, 0.12))).norm(),
            1e-6);

  // Without lift goals plan_lift is a caller error; a planner that gives up (here: out of
  // time) fails naming what blocks the straight lift.
  GraspMotion no_goals = *motion;
  no_goals.lift_goals.clear();
  EXPECT_EQ(plan_lift(**lift_planner, no_goals).status().code(), lib::ErrorCode::kInvalidArgument);
  auto timed_out = plan_lift(**lift_planner, *motion, {.time_limit_s = 1e-4, .try_direct = false});
  if (!timed_out.ok()) {
    EXPECT_NE(timed_out.status().message().find("lift: the straight lift collides (attached 'target' against a "
                                                "static obstacle 'plate')"),
              std::string_view::npos)
        << timed_out.status().to_string();
  }
}

}  // namespace
}  // namespace cgrasp::motion
