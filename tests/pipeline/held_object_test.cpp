// The lift with the object in the hand (PickConfig::attach_target): a long box on the table, a
// plate over its far end that the empty hand's straight lift clears but the lifted box meets.
// The pick must plan a lift that keeps the true box clear of the plate or fail naming the
// attached target; with attach_target off (the hand checked empty) it plans the lift through.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/sim_cell.hpp"
#include "cgrasp/pipeline/sim_cell_config.hpp"

namespace cgrasp::pipeline {
namespace {

std::filesystem::path cell_file() { return std::filesystem::path(CGRASP_SOURCE_DIR) / "pipeline/config/sim_cell.yaml"; }

// The cell file with its compute budgets relaxed (shared machines; speed is the bench's).
SimCellConfig test_config() {
  auto config = load_sim_cell_config(cell_file());
  EXPECT_TRUE(config.ok()) << config.status().to_string();
  StageBudgetsMs& b = config->pick.budgets_ms;
  for (double* budget : {&b.perceive, &b.integrate, &b.grasp, &b.plan, &b.parameterise}) *budget *= 20.0;
  config->rtde_timeout_cycles = 25;
  return *config;
}

// A box 0.16 m long along W's y, 0.05 m wide, 0.06 m high, standing at (0.5, 0) on the table.
hal::sim::ObjectTruth long_box() {
  hal::sim::ObjectTruth truth;
  truth.kind = hal::sim::ObjectKind::kBox;
  truth.depth_m = 0.16;
  truth.width_m = 0.05;
  truth.height_m = 0.06;
  truth.X_WO = Eigen::Translation3d(0.5, 0.0, 0.0) * Eigen::AngleAxisd(0.5 * std::numbers::pi, lib::Vector3::UnitZ());
  return truth;
}
const lib::Vector3 kBoxCentreW(0.5, 0.0, 0.03);
const lib::Vector3 kBoxSizeW(0.05, 0.16, 0.06);

struct PlannedPick {
  PickReport report;
  lib::Isometry3 X_WT_grasp = lib::Isometry3::Identity();
};

PlannedPick plan_pick(const SimCellConfig& config) {
  hal::sim::ObjectTruth truth = long_box();
  CellInput input;
  input.object = truth;
  auto cell = SimCell::create(config, input);
  EXPECT_TRUE(cell.ok()) << cell.status().to_string();
  PlannedPick out;
  out.report = (*cell)->pipeline().run({}, {}, RunMode::kPlanOnly);
  out.X_WT_grasp = out.report.X_WT;
  return out;
}

// Whether the true box, carried by the tool along the lift (rigidly from the grasp), meets the
// plate anywhere on it (FCL box-box, every trajectory sample).
bool true_box_meets(const motion::RobotModel& robot, const motion::Trajectory& lift,
                    const motion::CollisionObject& plate) {
  if (lift.empty()) return false;
  const lib::Isometry3 X_WT0 = robot.X_WB() * robot.forward_kinematics(lift.positions.front());
  const lib::Isometry3 X_WB0 = lib::Isometry3(Eigen::Translation3d(kBoxCentreW));
  const fcl::Box<double> box(kBoxSizeW);
  const fcl::Box<double> plate_shape(plate.size_m);
  for (const motion::JointVector& q : lift.positions) {
    const lib::Isometry3 X_WT = robot.X_WB() * robot.forward_kinematics(q);
    const lib::Isometry3 X_W_box = X_WT * X_WT0.inverse() * X_WB0;
    fcl::CollisionResult<double> result;
    if (fcl::collide(&box, X_W_box, &plate_shape, plate.X_WO, fcl::CollisionRequest<double>(), result) > 0) return true;
  }
  return false;
}

bool names_the_target(const PickReport& report) {
  const auto names = [](const lib::Status& s) { return s.to_string().find("attached 'target'") != std::string::npos; };
  return names(report.outcome) || std::any_of(report.grasp_failures.begin(), report.grasp_failures.end(), names);
}

TEST(HeldObject, TheLiftIsCheckedWithTheObjectInTheHand) {
  const SimCellConfig base = test_config();
  auto robot = motion::RobotModel::from_yaml(base.robot_file);
  auto model = motion::CollisionModel::from_yaml(base.robot_file);
  ASSERT_TRUE(robot.ok() && model.ok());

  // Without the plate: where the pick grasps the box.
  const PlannedPick free_pick = plan_pick(base);
  ASSERT_TRUE(free_pick.report.outcome.ok()) << free_pick.report.outcome.to_string();
  ASSERT_FALSE(free_pick.report.lift.empty());
  // The plate over the box's end away from the grasp, 0.02 m above the box top, 0.02 m thick,
  // from as near the grasp as the empty hand's lift lets it (1 cm steps) to beyond the end.
  const double y_grasp = free_pick.X_WT_grasp.translation().y();
  const double side = y_grasp <= 0.0 ? 1.0 : -1.0;
  const double far_y = side * (0.5 * kBoxSizeW.y() + 0.03);
  const auto plate_from = [&](double near_y) {
    lib::Isometry3 X_WP = lib::Isometry3::Identity();
    X_WP.translation() = lib::Vector3(0.5, 0.5 * (near_y + far_y), kBoxSizeW.z() + 0.03);
    return motion::CollisionObject::box("plate", X_WP, {kBoxSizeW.x() + 0.04, std::abs(far_y - near_y), 0.02});
  };
  const motion::JointPath& lift_path = free_pick.report.lift.positions;
  const auto empty_hand_clears = [&](const motion::CollisionObject& plate) {
    auto checker = motion::CollisionChecker::create(*robot, *model, motion::OctreeObstacles{});
    EXPECT_TRUE(checker.ok());
    EXPECT_TRUE(checker->add_object(plate).ok());
    return std::all_of(lift_path.begin(), lift_path.end(),
                       [&](const motion::JointVector& q) { return checker->check(q).free(); });
  };
  // The premise: along that lift the empty hand clears the plate and the box held does not
  // (at least 2 cm of the box lies under the plate).
  double near_y = y_grasp;
  while (side * near_y < 0.5 * kBoxSizeW.y() - 0.02 && !empty_hand_clears(plate_from(near_y))) near_y += side * 0.01;
  ASSERT_LT(side * near_y, 0.5 * kBoxSizeW.y() - 0.02) << "the empty hand's lift leaves no room for the plate";
  const motion::CollisionObject plate = plate_from(near_y);
  ASSERT_TRUE(true_box_meets(*robot, free_pick.report.lift, plate));
  std::printf("grasp at y %.3f m, plate from y %.3f to %.3f m\n", y_grasp, near_y, far_y);

  SimCellConfig with_plate = base;
  with_plate.collision_objects.push_back(plate);

  // The hand checked empty: a pick whose lift carries the box through the plate.
  SimCellConfig empty = with_plate;
  empty.pick.attach_target = false;
  const PlannedPick blind = plan_pick(empty);
  ASSERT_TRUE(blind.report.outcome.ok()) << blind.report.outcome.to_string();
  EXPECT_TRUE(true_box_meets(*robot, blind.report.lift, plate));

  // The box held: no lift through the plate; a failure names the attached target.
  const PlannedPick held = plan_pick(with_plate);
  if (held.report.outcome.ok()) {
    EXPECT_FALSE(true_box_meets(*robot, held.report.lift, plate))
        << "the planned lift carries the box through the plate";
  } else {
    EXPECT_TRUE(names_the_target(held.report)) << held.report.outcome.to_string();
  }
  std::printf("with the box held: %s\n",
              held.report.outcome.ok() ? "planned" : held.report.outcome.to_string().c_str());
  for (const lib::Status& s : held.report.grasp_failures) std::printf("  %s\n", s.to_string().c_str());
}

TEST(HeldObject, AContactTheRobotHasNoBodyForIsRefusedAtCreate) {
  SimCellConfig config = test_config();
  config.pick.held_object_contacts = {"fingers", "thumb"};
  CellInput input;
  input.object = long_box();
  auto cell = SimCell::create(config, input);
  ASSERT_FALSE(cell.ok());
  EXPECT_EQ(cell.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(cell.status().to_string().find("'thumb'"), std::string::npos) << cell.status().to_string();
}

}  // namespace
}  // namespace cgrasp::pipeline
