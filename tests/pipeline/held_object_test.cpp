// The lift with the object in the hand (PickConfig::attach_target): a long box on the table, a
// plate over its far end that the empty hand's straight lift clears but the lifted box meets.
// With the box held the pick plans the lift around the plate, and plain FCL of the arm and the
// held box along the densely interpolated lift shows it clear, and a full pick streams that
// lift from where the arm stopped and still holds the box; with a plate that
// also covers the lifted pose there is no way around and the failure names the attached target;
// with attach_target off (the hand checked empty) it plans the lift through. A plate the camera
// sees (voxels of the map, no collision object) is planned around the same way: the held box
// meets the voxels the camera saw occupied, the empty hand's lift does not. The release stage
// leaves the box in the world where the lift ended; the bodies the box may touch come from the
// cell file (by default the tool link's), every name checked against the robot's bodies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"
#include "cgrasp/pipeline/sim_cell.hpp"
#include "cgrasp/pipeline/sim_cell_config.hpp"
#include "cgrasp/world/world_model.hpp"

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
  // A 12 cm lift: the lifted box's foot ends 1 cm above the thin plate below (top at 0.11 m).
  config->pick.lift_height_m = 0.12;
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

// The lift's trajectory interpolated so that no joint moves more than 1 mrad between states.
std::vector<motion::JointVector> dense(const motion::Trajectory& lift) {
  std::vector<motion::JointVector> out;
  for (std::size_t k = 0; k + 1 < lift.positions.size(); ++k) {
    const motion::JointVector& a = lift.positions[k];
    const motion::JointVector& b = lift.positions[k + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / 1e-3)));
    for (int i = 0; i < n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  }
  if (!lift.positions.empty()) out.push_back(lift.positions.back());
  return out;
}

// Whether a box of size_W centred at p_W (axis-aligned in W at the lift's start), carried by the
// tool rigidly from the lift's start, meets the plate at any of the states (FCL box-box).
bool carried_box_meets(const motion::RobotModel& robot, const std::vector<motion::JointVector>& states,
                       const lib::Isometry3& X_W_box0, const lib::Vector3& size_m,
                       const motion::CollisionObject& plate) {
  if (states.empty()) return false;
  const lib::Isometry3 X_WT0 = robot.X_WB() * robot.forward_kinematics(states.front());
  const fcl::Box<double> box(size_m);
  const fcl::Box<double> plate_shape(plate.size_m);
  for (const motion::JointVector& q : states) {
    const lib::Isometry3 X_WT = robot.X_WB() * robot.forward_kinematics(q);
    const lib::Isometry3 X_W_box = X_WT * X_WT0.inverse() * X_W_box0;
    fcl::CollisionResult<double> result;
    if (fcl::collide(&box, X_W_box, &plate_shape, plate.X_WO, fcl::CollisionRequest<double>(), result) > 0) return true;
  }
  return false;
}

// Whether the true box, carried by the tool along the lift (rigidly from the grasp), meets the
// plate anywhere on it (every trajectory sample).
bool true_box_meets(const motion::RobotModel& robot, const motion::Trajectory& lift,
                    const motion::CollisionObject& plate) {
  return carried_box_meets(robot, lift.positions, lib::Isometry3(Eigen::Translation3d(kBoxCentreW)), kBoxSizeW, plate);
}

bool names_the_target(const PickReport& report) {
  const auto names = [](const lib::Status& s) { return s.to_string().find("attached 'target'") != std::string::npos; };
  return names(report.outcome) || std::any_of(report.grasp_failures.begin(), report.grasp_failures.end(), names);
}

// The pick without a plate, and two plates over the box's end away from its grasp, from as
// near the grasp as that pick's empty-hand lift lets them (1 cm steps) to beyond the end,
// 0.03 m above the box top: 0.02 m thick (the lifted box clears it) and 0.08 m thick (the
// lifted box would stand in it).
struct Plates {
  PlannedPick free_pick;
  motion::CollisionObject thin;
  motion::CollisionObject thick;
};

Plates plates_over_the_far_end(const SimCellConfig& base, const motion::RobotModel& robot,
                               const motion::CollisionModel& model) {
  const PlannedPick free_pick = plan_pick(base);
  EXPECT_TRUE(free_pick.report.outcome.ok()) << free_pick.report.outcome.to_string();
  EXPECT_FALSE(free_pick.report.lift.empty());
  EXPECT_FALSE(free_pick.report.lift_planned);
  const double y_grasp = free_pick.X_WT_grasp.translation().y();
  const double side = y_grasp <= 0.0 ? 1.0 : -1.0;
  const double far_y = side * (0.5 * kBoxSizeW.y() + 0.03);
  const auto plate_from = [&](double near_y, double thickness_m) {
    lib::Isometry3 X_WP = lib::Isometry3::Identity();
    X_WP.translation() = lib::Vector3(0.5, 0.5 * (near_y + far_y), kBoxSizeW.z() + 0.03 + 0.5 * thickness_m);
    return motion::CollisionObject::box("plate", X_WP, {kBoxSizeW.x() + 0.04, std::abs(far_y - near_y), thickness_m});
  };
  const motion::JointPath& lift_path = free_pick.report.lift.positions;
  const auto empty_hand_clears = [&](const motion::CollisionObject& plate) {
    auto checker = motion::CollisionChecker::create(robot, model, motion::OctreeObstacles{});
    EXPECT_TRUE(checker.ok());
    EXPECT_TRUE(checker->add_object(plate).ok());
    return std::all_of(lift_path.begin(), lift_path.end(),
                       [&](const motion::JointVector& q) { return checker->check(q).free(); });
  };
  // The empty hand's lift clears the plate, which covers at least the box's last 2 cm.
  const auto plate_clear_of_the_hand = [&](double thickness_m) {
    double near_y = y_grasp;
    while (side * near_y < 0.5 * kBoxSizeW.y() - 0.02 && !empty_hand_clears(plate_from(near_y, thickness_m))) {
      near_y += side * 0.01;
    }
    EXPECT_LT(side * near_y, 0.5 * kBoxSizeW.y() - 0.02) << "the empty hand's lift leaves no room for the plate";
    return plate_from(near_y, thickness_m);
  };
  return {free_pick, plate_clear_of_the_hand(0.02), plate_clear_of_the_hand(0.08)};
}

TEST(HeldObject, TheLiftIsPlannedAroundWhatTheObjectInTheHandMeets) {
  const SimCellConfig base = test_config();
  auto robot = motion::RobotModel::from_yaml(base.robot_file);
  auto model = motion::CollisionModel::from_yaml(base.robot_file);
  ASSERT_TRUE(robot.ok() && model.ok());
  const Plates plates = plates_over_the_far_end(base, *robot, *model);
  const motion::CollisionObject& plate = plates.thin;
  ASSERT_TRUE(true_box_meets(*robot, plates.free_pick.report.lift, plate));
  std::printf("grasp at y %.3f m, plate from y %.3f to %.3f m\n", plates.free_pick.X_WT_grasp.translation().y(),
              plate.X_WO.translation().y() - 0.5 * plate.size_m.y(),
              plate.X_WO.translation().y() + 0.5 * plate.size_m.y());

  SimCellConfig with_plate = base;
  with_plate.collision_objects.push_back(plate);

  // The hand checked empty: a pick whose lift carries the box through the plate.
  SimCellConfig empty = with_plate;
  empty.pick.attach_target = false;
  const PlannedPick blind = plan_pick(empty);
  ASSERT_TRUE(blind.report.outcome.ok()) << blind.report.outcome.to_string();
  EXPECT_TRUE(true_box_meets(*robot, blind.report.lift, plate));

  // The box held: the lift goes around the plate.
  const PlannedPick held = plan_pick(with_plate);
  for (const lib::Status& s : held.report.grasp_failures) std::printf("  %s\n", s.to_string().c_str());
  ASSERT_TRUE(held.report.outcome.ok()) << held.report.outcome.to_string();
  ASSERT_TRUE(held.report.held_W.has_value());
  const lib::Vector3 held_min = held.report.held_W->X_WO.translation() - 0.5 * held.report.held_W->size_m;
  const lib::Vector3 held_max = held.report.held_W->X_WO.translation() + 0.5 * held.report.held_W->size_m;
  std::printf("held box %.3f %.3f %.3f .. %.3f %.3f %.3f\n", held_min.x(), held_min.y(), held_min.z(), held_max.x(),
              held_max.y(), held_max.z());
  std::printf("with the box held: lift %s, %zu samples, planned in %.3f s\n",
              held.report.lift_planned ? "planned around" : "straight", held.report.lift.size(),
              held.report.lift_plan_time_s);
  // Independent of the pick's checker: plain FCL of the arm against the plate, and of the held
  // box carried by the tool, at states no joint moves more than 1 mrad apart.
  const std::vector<motion::JointVector> states = dense(held.report.lift);
  auto plate_only = motion::CollisionChecker::create(*robot, *model, motion::OctreeObstacles{});
  ASSERT_TRUE(plate_only.ok());
  ASSERT_TRUE(plate_only->add_object(plate).ok());
  std::size_t arm_hits = 0;
  for (const motion::JointVector& q : states) arm_hits += plate_only->check_plain_fcl(q).free() ? 0 : 1;
  EXPECT_EQ(arm_hits, 0u) << "of " << states.size() << " states";
  EXPECT_FALSE(carried_box_meets(*robot, states, held.report.held_W->X_WO, held.report.held_W->size_m, plate))
      << "the held box meets the plate on the lift";
  // It ends the configured height above the grasp, the tool's orientation kept.
  const lib::Isometry3 X_WT_end = robot->X_WB() * robot->forward_kinematics(held.report.lift.positions.back());
  const lib::Isometry3 X_WT_lift = Eigen::Translation3d(0, 0, base.pick.lift_height_m) * held.X_WT_grasp;
  EXPECT_LT((X_WT_end.translation() - X_WT_lift.translation()).norm(), 1e-6);
  EXPECT_LT((X_WT_end.linear() - X_WT_lift.linear()).norm(), 1e-6);
  // A grasp whose straight lift is free needs no plan: this one's straight lift met the plate.
  EXPECT_TRUE(held.report.lift_planned);
}

TEST(HeldObject, APlannedLiftIsExecutedFromTheMeasuredJoints) {
  const SimCellConfig base = test_config();
  auto robot = motion::RobotModel::from_yaml(base.robot_file);
  auto model = motion::CollisionModel::from_yaml(base.robot_file);
  ASSERT_TRUE(robot.ok() && model.ok());
  SimCellConfig with_plate = base;
  with_plate.collision_objects.push_back(plates_over_the_far_end(base, *robot, *model).thin);
  CellInput input;
  input.object = long_box();
  auto cell = SimCell::create(with_plate, input);
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  const PickReport r = (*cell)->pipeline().run();
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  EXPECT_TRUE(r.lift_planned);
  ASSERT_TRUE(r.lift_execution.has_value());
  EXPECT_TRUE(r.gripper.object_detected) << "the gripper holds the box after the lift";
  // The lift stage streamed the planned path from where the arm stopped: it ends at the lifted pose.
  const lib::Isometry3 X_WT_end = robot->X_WB() * robot->forward_kinematics(r.lift.positions.back());
  EXPECT_LT((X_WT_end.translation() - (r.X_WT.translation() + lib::Vector3(0, 0, base.pick.lift_height_m))).norm(),
            1e-6);
}

TEST(HeldObject, NoWayAroundFailsNamingTheAttachedTarget) {
  const SimCellConfig base = test_config();
  auto robot = motion::RobotModel::from_yaml(base.robot_file);
  auto model = motion::CollisionModel::from_yaml(base.robot_file);
  ASSERT_TRUE(robot.ok() && model.ok());
  // An 8 cm plate: where the lift ends the box held would stand in it.
  SimCellConfig with_plate = base;
  with_plate.collision_objects.push_back(plates_over_the_far_end(base, *robot, *model).thick);
  const PlannedPick held = plan_pick(with_plate);
  std::printf("with the box held under an 8 cm plate: %s\n", held.report.outcome.to_string().c_str());
  for (const lib::Status& s : held.report.grasp_failures) std::printf("  %s\n", s.to_string().c_str());
  EXPECT_FALSE(held.report.outcome.ok());
  EXPECT_TRUE(names_the_target(held.report)) << held.report.outcome.to_string();
}

// The thin plate's top face and its face towards the camera (its -x side), as points in W at
// 5 mm: what a camera above the robot's side of the table sees of it.
std::vector<lib::Vector3> seen_faces_W(const motion::CollisionObject& plate) {
  const lib::Vector3 lo = plate.X_WO.translation() - 0.5 * plate.size_m;
  const lib::Vector3 hi = plate.X_WO.translation() + 0.5 * plate.size_m;
  std::vector<lib::Vector3> points;
  for (double y = lo.y(); y <= hi.y() + 1e-9; y += 0.005) {
    for (double x = lo.x(); x <= hi.x() + 1e-9; x += 0.005) points.emplace_back(x, y, hi.z());
    for (double z = lo.z(); z <= hi.z() + 1e-9; z += 0.005) points.emplace_back(lo.x(), y, z);
  }
  return points;
}

// A plan-only pick of the long box, with a plate the camera sees in a second frame (integrated
// after the first, before the grasp search: the box's points are those of the first frame, and
// the plate is no collision object). The cell stays alive for what the world then holds.
struct SensedPick {
  PlannedPick pick;
  std::unique_ptr<SimCell> cell;
};

SensedPick plan_pick_seeing(const SimCellConfig& config, const std::vector<lib::Vector3>& plate_W) {
  CellInput input;
  input.object = long_box();
  auto cell = SimCell::create(config, input);
  EXPECT_TRUE(cell.ok()) << cell.status().to_string();
  PickStageFunction sense = [&plate_W](PickContext& context, const lib::Budget&) {
    std::vector<Eigen::Vector3f> points_C;
    for (const lib::Vector3& p : plate_W) points_C.push_back((context.X_WC.inverse() * p).cast<float>());
    return context.parts.world->integrate(points_C, context.X_WC);
  };
  EXPECT_TRUE((*cell)->pipeline().insert_stage("grasp", {make_stage("sense_plate", sense), 1000.0}).ok());
  SensedPick out;
  out.pick.report = (*cell)->pipeline().run({}, {}, RunMode::kPlanOnly);
  out.pick.X_WT_grasp = out.pick.report.X_WT;
  out.cell = std::move(cell).value();
  return out;
}

// Whether a box carried by the tool rigidly from the first state meets an occupied cube of the
// view at any of the states (plain FCL, box against the view's octree).
bool carried_box_meets_view(const motion::RobotModel& robot, const std::vector<motion::JointVector>& states,
                            const motion::CollisionObject& box_W, const world::OctreeCollisionView& view) {
  if (states.empty() || view.empty()) return false;
  const lib::Isometry3 X_WT0 = robot.X_WB() * robot.forward_kinematics(states.front());
  const fcl::Box<double> box(box_W.size_m);
  for (const motion::JointVector& q : states) {
    const lib::Isometry3 X_WT = robot.X_WB() * robot.forward_kinematics(q);
    fcl::CollisionResult<double> result;
    if (fcl::collide(&box, X_WT * X_WT0.inverse() * box_W.X_WO, view.geometry.get(), lib::Isometry3::Identity(),
                     fcl::CollisionRequest<double>(), result) > 0) {
      return true;
    }
  }
  return false;
}

// The states at which the arm meets the approach view of the cell's map or the cell's
// collision objects (plain FCL).
std::size_t arm_hits_in_approach_view(const motion::RobotModel& robot, const motion::CollisionModel& model,
                                      const SimCell& cell, const SimCellConfig& config,
                                      const std::vector<motion::JointVector>& states) {
  auto arm = motion::CollisionChecker::create(
      robot, model,
      std::make_shared<const world::OctreeCollisionView>(cell.world().collision_view(world::TargetInView::kLeftOut)));
  EXPECT_TRUE(arm.ok());
  for (const motion::CollisionObject& object : config.collision_objects) EXPECT_TRUE(arm->add_object(object).ok());
  return static_cast<std::size_t>(std::count_if(
      states.begin(), states.end(), [&](const motion::JointVector& q) { return !arm->check_plain_fcl(q).free(); }));
}

TEST(HeldObject, ASensedObstacleBesideTheLiftedBoxIsPlannedAround) {
  const SimCellConfig base = test_config();
  auto robot = motion::RobotModel::from_yaml(base.robot_file);
  auto model = motion::CollisionModel::from_yaml(base.robot_file);
  ASSERT_TRUE(robot.ok() && model.ok());
  const Plates plates = plates_over_the_far_end(base, *robot, *model);
  // The thin plate one voxel further from the grasp: the empty hand's lift clears its voxels.
  motion::CollisionObject plate = plates.thin;
  const double away = plate.X_WO.translation().y() > plates.free_pick.X_WT_grasp.translation().y() ? 1.0 : -1.0;
  plate.X_WO.translation().y() += away * 0.5 * base.world.resolution_m;
  plate.size_m.y() -= base.world.resolution_m;
  const std::vector<lib::Vector3> plate_W = seen_faces_W(plate);

  // The box held: its lift goes around the plate's voxels, which plain FCL confirms along it.
  const SensedPick held = plan_pick_seeing(base, plate_W);
  for (const lib::Status& s : held.pick.report.grasp_failures) std::printf("  %s\n", s.to_string().c_str());
  ASSERT_TRUE(held.pick.report.outcome.ok()) << held.pick.report.outcome.to_string();
  EXPECT_TRUE(held.pick.report.lift_planned);
  std::printf("with a sensed plate and the box held: lift %s, %zu samples, planned in %.3f s\n",
              held.pick.report.lift_planned ? "planned around" : "straight", held.pick.report.lift.size(),
              held.pick.report.lift_plan_time_s);
  const std::vector<motion::JointVector> lift = dense(held.pick.report.lift);
  ASSERT_TRUE(held.pick.report.held_W.has_value());
  EXPECT_FALSE(carried_box_meets_view(*robot, lift, *held.pick.report.held_W,
                                      held.cell->world().collision_view(world::TargetInView::kLeftOutObservedOnly)))
      << "the held box meets the plate's voxels on the lift";

  // The hand checked empty: the straight lift, which carries that box through the plate's voxels.
  SimCellConfig empty = base;
  empty.pick.attach_target = false;
  const SensedPick blind = plan_pick_seeing(empty, plate_W);
  ASSERT_TRUE(blind.pick.report.outcome.ok()) << blind.pick.report.outcome.to_string();
  EXPECT_FALSE(blind.pick.report.lift_planned);
  const world::OctreeCollisionView observed =
      blind.cell->world().collision_view(world::TargetInView::kLeftOutObservedOnly);
  ASSERT_FALSE(observed.empty()) << "the plate's voxels are in the map";
  const std::vector<motion::JointVector> blind_lift = dense(blind.pick.report.lift);
  EXPECT_TRUE(carried_box_meets_view(*robot, blind_lift, *held.pick.report.held_W, observed));
  // ... and the empty hand's lift is clear of them, as the arm is on the held box's lift.
  EXPECT_EQ(arm_hits_in_approach_view(*robot, *model, *blind.cell, base, blind_lift), 0u);
  EXPECT_EQ(arm_hits_in_approach_view(*robot, *model, *held.cell, base, lift), 0u);
}

// The release stage with what it leaves behind, probed at its end: whether the lift checker
// still holds an attached body, and the verdict of the approach checker (the map with the
// target's voxels left out) with the arm back at the lift's first state.
class ProbedRelease final : public PickStage {
 public:
  std::size_t attached_after = 0;
  motion::CheckResult at_lift_start_before;
  motion::CheckResult at_lift_start_after;
  std::string at_lift_start_after_text;
  hal::JointState released_at;

  [[nodiscard]] std::string_view name() const noexcept override { return "release"; }
  [[nodiscard]] bool moves_hardware() const noexcept override { return true; }
  lib::Status run(PickContext& context, const lib::Budget& budget) override {
    const motion::JointVector& q0 = context.report.lift.positions.front();
    at_lift_start_before = context.planning.approach_checker->check(q0);
    CGRASP_RETURN_IF_ERROR(release_->run(context, budget));
    CGRASP_RETURN_IF_ERROR(context.parts.arm->read(released_at));
    attached_after = context.planning.lift_checker->attached_count();
    at_lift_start_after = context.planning.approach_checker->check(q0);
    at_lift_start_after_text = motion::describe(*context.planning.approach_checker, at_lift_start_after);
    return lib::Status::ok_status();
  }

 private:
  std::unique_ptr<PickStage> release_ = make_release_stage();
};

TEST(HeldObject, ReleaseLeavesTheTargetInTheWorldWhereTheLiftEnded) {
  SimCellConfig config = test_config();
  config.pick.release_after_lift = true;
  CellInput input;
  input.object = long_box();
  auto cell = SimCell::create(config, input);
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  auto probe = std::make_unique<ProbedRelease>();
  ProbedRelease& probed = *probe;
  ASSERT_TRUE((*cell)->pipeline().replace_stage("release", std::move(probe)).ok());
  const PickReport r = (*cell)->pipeline().run();
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  ASSERT_TRUE(r.held_W.has_value());
  ASSERT_TRUE(r.released_W.has_value());
  EXPECT_EQ(r.released_W->name, "target");
  EXPECT_FALSE(r.gripper.object_detected) << "the gripper opened";
  // Where the tool carried it: the box as held at the lift's first state, moved rigidly with
  // the tool to the joints the arm stopped at, about the lift height above where it stood.
  auto robot = motion::RobotModel::from_yaml(config.robot_file);
  ASSERT_TRUE(robot.ok());
  const lib::Isometry3 X_WT0 = robot->X_WB() * robot->forward_kinematics(r.lift.positions.front());
  const lib::Isometry3 X_WT1 = robot->X_WB() * robot->forward_kinematics(probed.released_at.q_rad);
  const lib::Isometry3 X_WO_expected = X_WT1 * X_WT0.inverse() * r.held_W->X_WO;
  EXPECT_LT((r.released_W->X_WO.translation() - X_WO_expected.translation()).norm(), 1e-9);
  EXPECT_LT((r.released_W->X_WO.linear() - X_WO_expected.linear()).norm(), 1e-9);
  EXPECT_NEAR(r.released_W->X_WO.translation().z() - r.held_W->X_WO.translation().z(), config.pick.lift_height_m,
              0.005);
  EXPECT_EQ(r.released_W->size_m, r.held_W->size_m);
  // No longer with the arm: nothing is attached, and with the arm back at the grasp the hand
  // meets the box where it was left, which it held there before.
  EXPECT_EQ(probed.attached_after, 0u);
  EXPECT_TRUE(probed.at_lift_start_before.free()) << "the approach checker at the grasp, before the release";
  EXPECT_EQ(probed.at_lift_start_after.verdict, motion::StateVerdict::kStaticObstacle);
  EXPECT_NE(probed.at_lift_start_after_text.find("'target'"), std::string::npos) << probed.at_lift_start_after_text;
  std::printf("after release, the arm at the grasp: %s\n", probed.at_lift_start_after_text.c_str());
}

// The shipped cell file with extra lines after its attach_target key (the pick section).
lib::Result<SimCellConfig> cell_with_pick_lines(const std::string& lines) {
  std::ifstream in(cell_file());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "  attach_target: true\n";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return lib::Status(lib::ErrorCode::kNotFound, "sim_cell.yaml has no attach_target");
  text.insert(at + key.size(), lines);
  return parse_sim_cell_config(text, "sim_cell.yaml", cell_file().parent_path());
}

TEST(HeldObject, HeldObjectContactsComeFromTheCellFileAndDefaultToTheToolLink) {
  // Left out: empty, the bodies on the tool link (what the other tests pick with).
  EXPECT_TRUE(test_config().pick.held_object_contacts.empty());
  auto listed = cell_with_pick_lines("  held_object_contacts: [fingers, gripper_body]\n");
  ASSERT_TRUE(listed.ok()) << listed.status().to_string();
  EXPECT_EQ(listed->pick.held_object_contacts, (std::vector<std::string>{"fingers", "gripper_body"}));
  auto none = cell_with_pick_lines("  held_object_contacts: []\n");
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().to_string().find("pick.held_object_contacts"), std::string::npos)
      << none.status().to_string();
  auto not_names = cell_with_pick_lines("  held_object_contacts: fingers\n");
  EXPECT_FALSE(not_names.ok());
}

TEST(HeldObject, AContactTheRobotHasNoBodyForIsRefusedAtCreateNamingKeyAndBody) {
  auto config = cell_with_pick_lines("  held_object_contacts: [fingers, thumb]\n");
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  CellInput input;
  input.object = long_box();
  auto cell = SimCell::create(*config, input);
  ASSERT_FALSE(cell.ok());
  EXPECT_EQ(cell.status().code(), lib::ErrorCode::kInvalidArgument);
  const std::string why = cell.status().to_string();
  EXPECT_NE(why.find("pick.held_object_contacts[1]"), std::string::npos) << why;
  EXPECT_NE(why.find("'thumb'"), std::string::npos) << why;
  std::printf("%s\n", why.c_str());
}

}  // namespace
}  // namespace cgrasp::pipeline
