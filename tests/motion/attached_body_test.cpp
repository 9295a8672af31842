// Attached bodies (attached_body.hpp) in the CollisionChecker: a body held by the tool moves
// with it in every check (against collision objects and the octree, the checker's or one of
// their own, which plain FCL checks alike), contact with the arm's
// bodies it may touch does not count and with any other does, detaching leaves it in the world
// where it is, and bad bodies are refused with their names.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cgrasp/lib/alloc_probe.hpp"
#include "cgrasp/motion/attached_body.hpp"
#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/world/octree_collision_view.hpp"
#include "cluttered_scene.hpp"
#include "ur5_fixture.hpp"

namespace cgrasp::motion {
namespace {

using test::load_ur5;
using test::Ur5;

// The tool over the table, pointing down (the sim cell's home).
const JointVector kHome = (JointVector() << 0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0).finished();

lib::Isometry3 tool_pose(const RobotModel& robot, const JointVector& q) {
  return robot.X_WB() * robot.forward_kinematics(q);
}

// The joints of the tool at kHome moved by d_W (nearest kHome).
JointVector moved_by(const RobotModel& robot, const lib::Vector3& d_W) {
  const lib::Isometry3 X_WT = Eigen::Translation3d(d_W) * tool_pose(robot, kHome);
  IkSolutions q;
  const int n = robot.inverse_kinematics(robot.X_WB().inverse() * X_WT, q, kHome);
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if ((q[i] - kHome).norm() < (q[best] - kHome).norm()) best = i;
  }
  EXPECT_GT(n, 0);
  return q[static_cast<std::size_t>(best)];
}

// A point at along_m along the tool's approach axis (below the tool at kHome) from the tool.
lib::Vector3 below_tool(const RobotModel& robot, double along_m) {
  return tool_pose(robot, kHome) * lib::Vector3(0.0, 0.0, along_m);
}

// The held shapes, posed in W with the tool at kHome: each reaches 0.055-0.085 m below the tool
// point (the box and the cylinder from 0.03 above it, where the fingers hold them).
std::vector<CollisionObject> held_shapes(const RobotModel& robot) {
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  X_WO.translation() = below_tool(robot, 0.03);
  lib::Isometry3 X_WO_ball = lib::Isometry3::Identity();
  X_WO_ball.translation() = below_tool(robot, 0.06);
  return {CollisionObject::box("held", X_WO, {0.04, 0.04, 0.12}), CollisionObject::cylinder("held", X_WO, 0.02, 0.12),
          CollisionObject::sphere("held", X_WO_ball.translation(), 0.03)};
}

// A plate beside the held shape's lower part at kHome (0.055 to 0.085 m below the tool, from
// 0.05 m along +x of W): the shape meets it once the tool moves 5 cm along x, the hand does not
// (its fingertips end 0.01 m below the tool point).
CollisionObject fixture(const RobotModel& robot) {
  lib::Isometry3 X_WO = lib::Isometry3::Identity();
  X_WO.translation() = below_tool(robot, 0.07) + lib::Vector3(0.08, 0.0, 0.0);
  return CollisionObject::box("fixture", X_WO, {0.06, 0.2, 0.03});
}

TEST(AttachedBody, MovesWithTheToolAgainstObjects) {
  const Ur5 ur5 = load_ur5();
  const JointVector q_moved = moved_by(ur5.robot, {0.05, 0.0, 0.0});
  for (const CollisionObject& shape : held_shapes(ur5.robot)) {
    SCOPED_TRACE(static_cast<int>(shape.shape));
    auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
    ASSERT_TRUE(checker.ok());
    ASSERT_TRUE(checker->add_object(fixture(ur5.robot)).ok());
    // The empty hand: free at both states.
    ASSERT_TRUE(checker->check(kHome).free());
    ASSERT_TRUE(checker->check(q_moved).free());
    auto held = AttachedBody::held_by_tool(ur5.robot, shape, tool_pose(ur5.robot, kHome), {"fingers"});
    ASSERT_TRUE(held.ok()) << held.status().to_string();
    ASSERT_TRUE(checker->attach(*held).ok());
    ASSERT_EQ(checker->attached_count(), 1u);
    EXPECT_TRUE(checker->check(kHome).free()) << describe(*checker, checker->check(kHome));
    const CheckResult why = checker->check(q_moved);
    EXPECT_EQ(why.verdict, StateVerdict::kStaticObstacle);
    EXPECT_EQ(why.attached, 0);
    EXPECT_EQ(why.body, -1);
    ASSERT_EQ(why.other, 0);
    EXPECT_EQ(describe(*checker, why), "attached 'held' against a static obstacle 'fixture'");
    EXPECT_FALSE(checker->is_valid(q_moved));
    // Free stretches are not certified with a body attached: the exact verdict only.
    EXPECT_EQ(checker->free_stretch(kHome, q_moved - kHome, 1.0), 0.0);
    EXPECT_EQ(checker->free_stretch(q_moved, q_moved - kHome, 1.0), -1.0);
  }
}

TEST(AttachedBody, MovesWithTheToolAgainstTheOctree) {
  const Ur5 ur5 = load_ur5();
  const JointVector q_moved = moved_by(ur5.robot, {0.05, 0.0, 0.0});
  // The fixture as the camera would map it: occupied 1 cm points on its surface, 2 cm voxels.
  const CollisionObject plate = fixture(ur5.robot);
  auto tree = std::make_shared<octomap::OcTree>(0.02);
  const lib::Vector3 c = plate.X_WO.translation();
  test::insert_box_surface(*tree, c - 0.5 * plate.size_m, c + 0.5 * plate.size_m, 0.01);
  const OctreeObstacles map = test::wrap(tree);
  for (const CollisionObject& shape : held_shapes(ur5.robot)) {
    SCOPED_TRACE(static_cast<int>(shape.shape));
    auto checker = CollisionChecker::create(ur5.robot, ur5.model, map);
    ASSERT_TRUE(checker.ok());
    ASSERT_TRUE(checker->check(q_moved).free()) << "the empty hand meets the voxels";
    auto held = AttachedBody::held_by_tool(ur5.robot, shape, tool_pose(ur5.robot, kHome), {"fingers"});
    ASSERT_TRUE(held.ok());
    ASSERT_TRUE(checker->attach(*held).ok());
    const CheckResult why = checker->check(q_moved);
    EXPECT_EQ(why.verdict, StateVerdict::kOctree);
    EXPECT_EQ(why.attached, 0);
    EXPECT_EQ(describe(*checker, why), "attached 'held' against the map");
    // Straight up from the plate's side: clear of the voxels.
    EXPECT_TRUE(checker->check(moved_by(ur5.robot, {0.0, 0.0, 0.15})).free());
    // Not tested against the map: free where it meets the voxels.
    held->check_octree = false;
    ASSERT_TRUE(checker->attach(*held).ok());
    EXPECT_TRUE(checker->check(q_moved).free());
  }
}

// Two maps of one scene as the pick's lift checker holds them: the planner's (the fixture's
// observed voxels, a block of never-observed shadow voxels on the other side of the held shape
// and a block 15 cm along W y from the tool point) and the attached bodies' (the observed fixture
// alone).
TEST(AttachedBody, AttachedBodiesMeetTheirOwnOctreeAndTheArmTheCheckers) {
  const Ur5 ur5 = load_ur5();
  const JointVector q_plus_x = moved_by(ur5.robot, {0.05, 0.0, 0.0});
  const JointVector q_minus_x = moved_by(ur5.robot, {-0.05, 0.0, 0.0});
  const JointVector q_side = moved_by(ur5.robot, {0.0, 0.15, 0.0});
  const CollisionObject plate = fixture(ur5.robot);
  const lib::Vector3 c = plate.X_WO.translation();
  const lib::Vector3 shadow_c = c - lib::Vector3(0.16, 0.0, 0.0);  // the plate mirrored about the tool
  const lib::Vector3 side_c = tool_pose(ur5.robot, kHome).translation() + lib::Vector3(0.0, 0.15, 0.0);
  auto planners = std::make_shared<octomap::OcTree>(0.02);
  test::insert_box_surface(*planners, c - 0.5 * plate.size_m, c + 0.5 * plate.size_m, 0.01);
  test::insert_box_surface(*planners, shadow_c - 0.5 * plate.size_m, shadow_c + 0.5 * plate.size_m, 0.01);
  test::insert_box_surface(*planners, side_c - lib::Vector3::Constant(0.03), side_c + lib::Vector3::Constant(0.03),
                           0.01);
  auto observed = std::make_shared<octomap::OcTree>(0.02);
  test::insert_box_surface(*observed, c - 0.5 * plate.size_m, c + 0.5 * plate.size_m, 0.01);
  const OctreeObstacles planner_map = test::wrap(planners);
  const OctreeObstacles observed_map = test::wrap(observed);

  const CollisionObject box = held_shapes(ur5.robot)[0];
  auto held = AttachedBody::held_by_tool(ur5.robot, box, tool_pose(ur5.robot, kHome), {"fingers"});
  ASSERT_TRUE(held.ok());
  // One map for all: the held box meets the shadow block too.
  auto one_map = CollisionChecker::create(ur5.robot, ur5.model, planner_map);
  ASSERT_TRUE(one_map.ok());
  ASSERT_TRUE(one_map->check(q_minus_x).free()) << describe(*one_map, one_map->check(q_minus_x));
  ASSERT_TRUE(one_map->attach(*held).ok());
  EXPECT_EQ(one_map->check(q_minus_x).verdict, StateVerdict::kOctree);
  EXPECT_TRUE(one_map->attached_octree_name().empty());

  auto checker = CollisionChecker::create(ur5.robot, ur5.model, planner_map);
  ASSERT_TRUE(checker.ok());
  ASSERT_TRUE(checker->attach(*held).ok());  // before the octree is set: it applies to it too
  ASSERT_TRUE(checker->set_attached_octree(observed_map, "observed voxels").ok());
  EXPECT_EQ(checker->attached_octree_name(), "observed voxels");
  EXPECT_TRUE(checker->check(kHome).free());
  // The observed fixture blocks the held box, and the reason names the attached bodies' map.
  const CheckResult plus_x = checker->check(q_plus_x);
  EXPECT_EQ(plus_x.verdict, StateVerdict::kOctree);
  EXPECT_EQ(plus_x.attached, 0);
  EXPECT_EQ(describe(*checker, plus_x), "attached 'held' against the map (observed voxels)");
  // The shadow block is not in it.
  EXPECT_TRUE(checker->check(q_minus_x).free()) << describe(*checker, checker->check(q_minus_x));
  // The arm's bodies still meet the planner's map: the hand in the block beside it.
  const CheckResult side = checker->check(q_side);
  EXPECT_EQ(side.verdict, StateVerdict::kOctree);
  EXPECT_EQ(side.attached, -1);
  ASSERT_GE(side.body, 0);
  EXPECT_EQ(describe(*checker, side).find("(observed voxels)"), std::string::npos) << describe(*checker, side);

  // Plain FCL answers the same question: the same verdicts at those states and along the
  // straight joint segments from kHome to them.
  for (const JointVector& q : {kHome, q_plus_x, q_minus_x, q_side}) {
    const CheckResult fast = checker->check(q);
    const CheckResult fcl = checker->check_plain_fcl(q);
    EXPECT_EQ(fast.verdict, fcl.verdict);
    EXPECT_EQ(fast.attached, fcl.attached);
    EXPECT_EQ(fast.body, fcl.body);
  }
  int fast_invalid = 0;
  int fcl_invalid = 0;
  for (const JointVector& q : {q_plus_x, q_minus_x, q_side}) {
    for (int i = 0; i <= 100; ++i) {
      const JointVector s = kHome + (q - kHome) * (i / 100.0);
      const bool fast = checker->is_valid(s);
      fast_invalid += fast ? 0 : 1;
      fcl_invalid += checker->is_valid_plain_fcl(s) ? 0 : 1;
      EXPECT_EQ(fast, checker->is_valid_plain_fcl(s)) << "step " << i << " towards " << q.transpose();
    }
  }
  EXPECT_GT(fast_invalid, 0);
  EXPECT_EQ(fast_invalid, fcl_invalid);
  // An empty view: attached bodies meet no octree at all (not the checker's).
  ASSERT_TRUE(checker->set_attached_octree(std::shared_ptr<const world::OctreeCollisionView>(), "nothing").ok());
  EXPECT_TRUE(checker->check(q_plus_x).free());
  EXPECT_TRUE(checker->is_valid_plain_fcl(q_plus_x));
  EXPECT_EQ(checker->check(q_side).verdict, StateVerdict::kOctree);
}

TEST(AttachedBody, TheAttachedBodiesOctreeIsRefusedWithoutANameOrGeometry) {
  const Ur5 ur5 = load_ur5();
  auto tree = std::make_shared<octomap::OcTree>(0.02);
  test::insert_box_surface(*tree, lib::Vector3(0.4, -0.1, 0.0), lib::Vector3(0.5, 0.1, 0.1), 0.01);
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  const lib::Status unnamed = checker->set_attached_octree(test::wrap(tree), "");
  EXPECT_EQ(unnamed.code(), lib::ErrorCode::kInvalidArgument);
  OctreeObstacles no_geometry = test::wrap(tree);
  no_geometry.geometry.reset();
  const lib::Status bare = checker->set_attached_octree(no_geometry, "observed voxels");
  EXPECT_EQ(bare.code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(bare.to_string().find("fcl::OcTree"), std::string::npos) << bare.to_string();
  EXPECT_TRUE(checker->attached_octree_name().empty()) << "a refused octree leaves the checker as it was";
}

TEST(AttachedBody, ChecksWithABodyAttachedMakeNoHeapAllocation) {
  const Ur5 ur5 = load_ur5();
  auto tree = std::make_shared<octomap::OcTree>(0.02);
  const CollisionObject plate = fixture(ur5.robot);
  const lib::Vector3 c = plate.X_WO.translation();
  test::insert_box_surface(*tree, c - 0.5 * plate.size_m, c + 0.5 * plate.size_m, 0.01);
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, test::wrap(tree));
  ASSERT_TRUE(checker.ok());
  ASSERT_TRUE(checker->add_object(plate).ok());
  for (const CollisionObject& shape : held_shapes(ur5.robot)) {
    CollisionObject named = shape;
    named.name += std::to_string(static_cast<int>(shape.shape));
    auto held = AttachedBody::held_by_tool(ur5.robot, named, tool_pose(ur5.robot, kHome), {"fingers"});
    ASSERT_TRUE(held.ok());
    ASSERT_TRUE(checker->attach(*held).ok());
  }
  ASSERT_EQ(checker->attached_count(), 3u);
  const JointVector q_moved = moved_by(ur5.robot, {0.05, 0.0, 0.0});
  int invalid = 0;
  lib::AllocationProbe probe;
  for (int i = 0; i <= 100; ++i) invalid += checker->is_valid(kHome + (q_moved - kHome) * (i / 100.0)) ? 0 : 1;
  EXPECT_EQ(probe.allocations(), 0u);
  EXPECT_GT(invalid, 0);
  EXPECT_LT(invalid, 101);
}

TEST(AttachedBody, AllowedContactsDoNotCountAndOthersDo) {
  const Ur5 ur5 = load_ur5();
  const CollisionObject box = held_shapes(ur5.robot)[0];  // reaches up between the fingers
  const lib::Isometry3 X_WT = tool_pose(ur5.robot, kHome);
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  auto untouchable = AttachedBody::held_by_tool(ur5.robot, box, X_WT, {});
  ASSERT_TRUE(untouchable.ok());
  ASSERT_TRUE(checker->attach(*untouchable).ok());
  const CheckResult why = checker->check(kHome);
  EXPECT_EQ(why.verdict, StateVerdict::kSelfCollision);
  EXPECT_EQ(why.attached, 0);
  ASSERT_GE(why.body, 0);
  EXPECT_EQ(ur5.model.bodies[static_cast<std::size_t>(why.body)].name, "fingers");
  EXPECT_EQ(describe(*checker, why), "attached 'held' in self-collision with fingers");
  // The same name again replaces it: with the fingers allowed the state is free.
  auto held = AttachedBody::held_by_tool(ur5.robot, box, X_WT, {"fingers"});
  ASSERT_TRUE(held.ok());
  ASSERT_TRUE(checker->attach(*held).ok());
  EXPECT_EQ(checker->attached_count(), 1u);
  EXPECT_TRUE(checker->check(kHome).free());
  // Grown into the gripper body (not allowed), it collides again.
  CollisionObject tall = box;
  tall.size_m.z() = 0.30;
  auto tall_held = AttachedBody::held_by_tool(ur5.robot, tall, X_WT, {"fingers"});
  ASSERT_TRUE(tall_held.ok());
  ASSERT_TRUE(checker->attach(*tall_held).ok());
  const CheckResult tall_why = checker->check(kHome);
  EXPECT_EQ(tall_why.verdict, StateVerdict::kSelfCollision);
  ASSERT_GE(tall_why.body, 0);
  EXPECT_NE(ur5.model.bodies[static_cast<std::size_t>(tall_why.body)].name, "fingers");
}

TEST(AttachedBody, TouchLinksAreTheBodiesOnTheLinkAndLetItTouchTheWholeHand) {
  const Ur5 ur5 = load_ur5();
  // ur5.yaml's tool link carries the wrist_3 capsule, the coupling, the gripper and its fingers.
  EXPECT_EQ(touch_links(ur5.model, kToolLink),
            (std::vector<std::string>{"wrist_3", "ft_coupling", "gripper_body", "fingers"}));
  EXPECT_EQ(touch_links(ur5.model, 1), std::vector<std::string>{"shoulder"});
  // A box grown up into the gripper body: with the fingers alone allowed it collides, with the
  // tool link's bodies it is free, and it still meets a body of another link.
  CollisionObject tall = held_shapes(ur5.robot)[0];
  tall.size_m.z() = 0.30;
  const lib::Isometry3 X_WT = tool_pose(ur5.robot, kHome);
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  auto fingers_only = AttachedBody::held_by_tool(ur5.robot, tall, X_WT, {"fingers"});
  ASSERT_TRUE(fingers_only.ok());
  ASSERT_TRUE(checker->attach(*fingers_only).ok());
  EXPECT_EQ(checker->check(kHome).verdict, StateVerdict::kSelfCollision);
  auto hand = AttachedBody::held_by_tool(ur5.robot, tall, X_WT, touch_links(ur5.model, kToolLink));
  ASSERT_TRUE(hand.ok());
  ASSERT_TRUE(checker->attach(*hand).ok());
  EXPECT_TRUE(checker->check(kHome).free()) << describe(*checker, checker->check(kHome));
  CollisionObject taller = tall;
  taller.size_m.z() = 0.80;  // up past the wrist to the forearm's links
  auto reaching = AttachedBody::held_by_tool(ur5.robot, taller, X_WT, touch_links(ur5.model, kToolLink));
  ASSERT_TRUE(reaching.ok());
  ASSERT_TRUE(checker->attach(*reaching).ok());
  const CheckResult why = checker->check(kHome);
  EXPECT_EQ(why.verdict, StateVerdict::kSelfCollision) << describe(*checker, why);
  ASSERT_GE(why.body, 0);
  EXPECT_NE(ur5.model.bodies[static_cast<std::size_t>(why.body)].link, kToolLink);
}

TEST(AttachedBody, DetachLeavesItInTheWorldWhereItIs) {
  const Ur5 ur5 = load_ur5();
  const CollisionObject box = held_shapes(ur5.robot)[0];
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  auto held = AttachedBody::held_by_tool(ur5.robot, box, tool_pose(ur5.robot, kHome), {"fingers"});
  ASSERT_TRUE(held.ok());
  ASSERT_TRUE(checker->attach(*held).ok());
  const JointVector q_moved = moved_by(ur5.robot, {0.05, 0.1, 0.05});
  ASSERT_TRUE(checker->check(q_moved).free());
  auto placed = checker->detach("held", q_moved);
  ASSERT_TRUE(placed.ok()) << placed.status().to_string();
  EXPECT_EQ(checker->attached_count(), 0u);
  ASSERT_EQ(checker->static_obstacle_count(), 1u);
  // Where the hand took it: moved with the tool by (0.05, 0.1, 0.05), orientation kept.
  const lib::Vector3 expected = box.X_WO.translation() + lib::Vector3(0.05, 0.1, 0.05);
  EXPECT_LT((placed->X_WO.translation() - expected).norm(), 1e-6);
  EXPECT_LT((checker->object(0).X_WO.matrix() - placed->X_WO.matrix()).norm(), 1e-12);
  // Now an obstacle of the world: the fingers still around it meet it, the hand moved away does not.
  const CheckResult why = checker->check(q_moved);
  EXPECT_EQ(why.verdict, StateVerdict::kStaticObstacle);
  EXPECT_EQ(why.attached, -1);
  EXPECT_EQ(describe(*checker, why), "fingers against a static obstacle 'held'");
  EXPECT_TRUE(checker->check(moved_by(ur5.robot, {0.05, 0.1, 0.25})).free());
  EXPECT_EQ(checker->detach("held", q_moved).status().code(), lib::ErrorCode::kNotFound);
}

TEST(AttachedBody, BadBodiesAreRefusedWithTheirNames) {
  const Ur5 ur5 = load_ur5();
  auto checker = CollisionChecker::create(ur5.robot, ur5.model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok());
  const CollisionObject box = held_shapes(ur5.robot)[0];
  auto good = AttachedBody::held_by_tool(ur5.robot, box, tool_pose(ur5.robot, kHome), {"fingers"});
  ASSERT_TRUE(good.ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    AttachedBody body;
    const char* expected;
  };
  std::vector<Case> cases;
  cases.push_back({*good, "link 7"});
  cases.back().body.link = 7;
  cases.push_back({*good, "finite, rigid"});
  cases.back().body.X_LO.translation().x() = nan;
  cases.push_back({*good, "finite, rigid"});
  cases.back().body.X_LO.linear() *= 2.0;
  cases.push_back({*good, "sizes"});
  cases.back().body.object.size_m.y() = 0.0;
  cases.push_back({*good, "'thumb'"});
  cases.back().body.allowed_contacts.push_back("thumb");
  for (const Case& c : cases) {
    const lib::Status s = checker->attach(c.body);
    EXPECT_EQ(s.code(), lib::ErrorCode::kInvalidArgument) << c.expected;
    EXPECT_NE(s.to_string().find(c.expected), std::string::npos) << s.to_string();
    EXPECT_NE(s.to_string().find("held"), std::string::npos) << s.to_string();
  }
  EXPECT_EQ(checker->attached_count(), 0u);
  lib::Isometry3 bad_tool = tool_pose(ur5.robot, kHome);
  bad_tool.translation().z() = nan;
  EXPECT_EQ(AttachedBody::held_by_tool(ur5.robot, box, bad_tool, {}).status().code(), lib::ErrorCode::kInvalidArgument);
  ASSERT_TRUE(checker->attach(*good).ok());
  EXPECT_EQ(checker->detach("held", JointVector::Constant(nan)).status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(checker->attached_count(), 1u);
}

}  // namespace
}  // namespace cgrasp::motion
