// End-to-end picks on the embedded default cell: simulated Xtion, simulated UR5 over loopback
// RTDE, gripper firmware node over the virtual CAN bus. Each pick runs the arm in real time
// (a few seconds).
#include "cgrasp/pipeline/pick_pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/pipeline/sim_cell.hpp"
#include "cgrasp/pipeline/true_obstacle_check.hpp"
#include "test_data.hpp"

namespace cgrasp::pipeline {
namespace {

std::filesystem::path cell_file() { return std::filesystem::path(CGRASP_SOURCE_DIR) / "pipeline/config/sim_cell.yaml"; }

// The cell file with its compute budgets relaxed: these tests check behaviour, and the machines
// running them are shared (the budgets' speed is measured by tests/bench/pipeline).
lib::Result<SimCellConfig> test_config() {
  auto config = load_sim_cell_config(cell_file());
  if (!config.ok()) return config;
  StageBudgetsMs& b = config->pick.budgets_ms;
  for (double* budget : {&b.perceive, &b.integrate, &b.grasp, &b.plan, &b.parameterise}) *budget *= 20.0;
  // The spec's 2 cycles (16 ms at 125 Hz, the cell file's value) would call the link lost
  // whenever the shared test machine stalls this process for longer than that, which CI's
  // parallel ctest and the sanitizer builds do; these tests check the pick, not the link's
  // timing. 25 cycles (200 ms) still ends a dropped link at once: the socket's EOF is seen
  // without waiting for the timeout (RtdeDropDuringTheApproachStopsThePick). The two-cycle
  // detection itself is tested in tests/hal/ur.
  config->rtde_timeout_cycles = 25;
  return config;
}

constexpr std::uint64_t kClutterSeed = 2004;

TEST(PickPipeline, DefaultCellDetectsRtdeLossWithinTwoCycles) {
  // The shipped cell keeps the spec value; only tests and benchmarks on shared machines relax it.
  auto config = load_sim_cell_config(cell_file());
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  EXPECT_EQ(config->rtde_timeout_cycles, 2);
  EXPECT_EQ(config->control_rate_hz, 125.0);
}

// The cell's arm refuses what the robot description's limits refuse: a step
// whose acceleration lies between the description's 3.14 rad/s^2 and hal's generic 15 rad/s^2
// is refused before it is sent, one within the description is accepted.
TEST(PickPipeline, TheArmsGuardHoldsTheRobotDescriptionsLimits) {
  auto config = test_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  auto robot = motion::RobotModel::from_yaml(config->robot_file);
  ASSERT_TRUE(robot.ok());
  hal::Arm& arm = (*cell)->arm();
  EXPECT_TRUE(lib::check_same_limits(arm.limits(), robot->limits()).ok());
  const double a_max = robot->limits().acceleration_max_rad_s2[0];
  ASSERT_LT(a_max, lib::JointLimits::ur5().acceleration_max_rad_s2[0]);
  ASSERT_TRUE(arm.activate().ok());
  hal::JointState state;
  ASSERT_TRUE(arm.read(state).ok());
  const double dt = arm.period_s();
  // From rest, a first step of a dt^2 asks for acceleration a (guard: finite differences).
  hal::JointTarget target;
  target.q_rad = state.q_rad;
  target.q_rad[0] += 2.0 * a_max * dt * dt;
  const lib::Status refused = arm.write(target);
  EXPECT_EQ(refused.code(), lib::ErrorCode::kOutOfRange) << refused.to_string();
  EXPECT_NE(refused.message().find("acceleration"), std::string_view::npos) << refused.to_string();
  target.q_rad = state.q_rad;
  target.q_rad[0] += 0.5 * a_max * dt * dt;
  ASSERT_TRUE(arm.read(state).ok());
  EXPECT_TRUE(arm.write(target).ok());
  EXPECT_TRUE(arm.deactivate().ok());
}

const StageRecord* find_stage(const PickReport& r, const std::string& name) {
  for (const StageRecord& s : r.stages) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

TEST(PickPipeline, DefaultSceneIsPickedAndTheGripperHoldsTheObject) {
  auto config = test_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  const PickReport r = (*cell)->pipeline().run();
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  ASSERT_EQ(r.stages.size(), 8u);
  for (const StageRecord& s : r.stages) EXPECT_NE(s.outcome, StageOutcome::kFailed) << s.name;
  EXPECT_TRUE(r.gripper.object_detected);
  EXPECT_GT(r.gripper.width_m, 0.0);
  EXPECT_NEAR(r.gripper.width_m, (*cell)->simulated_object_width_m(), 0.005);
  ASSERT_TRUE(r.grasp.has_value());
  // The tool reached the grasp: the arm's final pose is the lift pose, above the grasp.
  ASSERT_FALSE(r.lift.empty());
  EXPECT_GT(r.octree_bytes, 0u);
  EXPECT_GT(r.path_length_rad, 0.0);
}

// Picks that end with the gripper holding the object, and the rank of the grasp reached.
void expect_picked(const SimCellConfig& config, const CellInput& input, const std::string& what) {
  auto cell = SimCell::create(config, input);
  ASSERT_TRUE(cell.ok()) << what << ": " << cell.status().to_string();
  const PickReport r = (*cell)->pipeline().run();
  EXPECT_TRUE(r.outcome.ok()) << what << ": " << r.outcome.to_string();
  EXPECT_TRUE(r.gripper.object_detected) << what;
  EXPECT_GE(r.grasp_rank, 0) << what;
  EXPECT_LT(static_cast<std::size_t>(r.grasp_rank), r.grasps_ranked) << what;
  EXPECT_EQ(r.grasps_tried, static_cast<std::size_t>(r.grasp_rank) + 1) << what;  // tried in rank order
}

// Other synthetic kinds (short: each pick moves the arm in real time).
TEST(PickPipeline, OtherSyntheticScenesArePicked) {
  auto config = test_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  for (const char* name : {"bottle", "drill", "wine_glass"}) {
    CellInput input;
    input.scene_name = name;
    expect_picked(*config, input, name);
  }
}

// Every shared real capture, placed by its own table (capture_placement.hpp). The floor is
// issue 13's target, 80% (15 of the 18), one below what the pick reaches (16: a loaded machine
// loses the odd RTDE sample); docs/pipeline.md lists the failures.
constexpr double kMinPickedFraction = 0.8;

// The shared real captures (clouds/*.pcd of the data folder), in name order.
std::vector<std::filesystem::path> shared_captures() {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(test::data_dir() / "clouds", ec)) {
    if (e.path().extension() == ".pcd") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(PickPipeline, RealCapturesArePlacedByTheirTableAndPicked) {
  const std::vector<std::filesystem::path> files = shared_captures();
  if (files.empty()) GTEST_SKIP() << "no clouds/*.pcd under " << test::data_dir() << " (set CGRASP_DATA_DIR)";
  auto config = test_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  std::size_t picked = 0;
  for (const auto& file : files) {
    CellInput input;
    input.cloud_file = file;
    auto cell = SimCell::create(*config, input);
    if (!cell.ok()) {
      std::printf("%-42s not placed: %s\n", file.filename().c_str(), cell.status().to_string().c_str());
      continue;
    }
    ASSERT_TRUE((*cell)->capture_placement().has_value());
    const PickReport r = (*cell)->pipeline().run();
    const bool ok = r.outcome.ok() && r.gripper.object_detected;
    picked += ok;
    std::printf("%-42s %s\n", file.filename().c_str(), ok ? "picked" : r.outcome.to_string().substr(0, 150).c_str());
  }
  std::printf("%zu of %zu captures picked\n", picked, files.size());
  EXPECT_GE(static_cast<double>(picked), kMinPickedFraction * static_cast<double>(files.size()));
}

// The box the hand holds on the lift starts 5 mm above the support the object stands on, the
// cell's table, for every shared capture, whether it was placed by a table of its own (whose
// points near the table the map leaves out) or stood by its lowest point on the cell's table
// (pcl__milk_color has no table in view). Dry runs: the lift's check is in the plan stage.
TEST(PickPipeline, TheHeldBoxOfEveryCaptureStartsAboveTheCellTable) {
  const std::vector<std::filesystem::path> files = shared_captures();
  if (files.empty()) GTEST_SKIP() << "no clouds/*.pcd under " << test::data_dir() << " (set CGRASP_DATA_DIR)";
  auto config = test_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  const auto table = std::find_if(config->collision_objects.begin(), config->collision_objects.end(),
                                  [](const motion::CollisionObject& o) { return o.name == "table"; });
  ASSERT_NE(table, config->collision_objects.end()) << "the cell file names its table 'table'";
  const double table_top_z = table->world_bounds_W().max().z();
  std::size_t held = 0, without_table = 0;
  for (const auto& file : files) {
    CellInput input;
    input.cloud_file = file;
    auto cell = SimCell::create(*config, input);
    if (!cell.ok()) continue;  // not placed: RealCapturesArePlacedByTheirTableAndPicked names them
    const PickReport r = (*cell)->pipeline().run({}, {}, RunMode::kPlanOnly);
    if (!r.held_W.has_value()) continue;
    ++held;
    const double bottom_z = r.held_W->X_WO.translation().z() - 0.5 * r.held_W->size_m.z();
    EXPECT_GE(bottom_z, table_top_z + 0.005 - 1e-9) << file.filename();
    if (!(*cell)->capture_placement()->has_table) {
      ++without_table;
      EXPECT_TRUE(r.outcome.ok()) << file.filename() << ": " << r.outcome.to_string();
    }
  }
  std::printf("%zu captures held a box, %zu of them placed without a table of their own\n", held, without_table);
  EXPECT_GE(held, files.size() / 2);
  const bool has_milk = std::any_of(
      files.begin(), files.end(), [](const std::filesystem::path& f) { return f.filename() == "pcl__milk_color.pcd"; });
  if (has_milk) {
    EXPECT_GE(without_table, 1u) << "pcl__milk_color is placed without a table";
  }
}

// A dry run: the transit (start to pre-grasp) is free with the object and its shadow as
// obstacles; only the approach (the last segment) and the lift use the view without them.
TEST(PickPipeline, TransitAvoidsTheObjectAndOnlyTheApproachEntersIt) {
  auto config = test_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  config->pick.free_stretches = true;  // the option the cell file leaves off, exercised here
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  const PickReport r = (*cell)->pipeline().run({}, {}, RunMode::kPlanOnly);
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  ASSERT_EQ(r.stages.size(), 5u);  // perceive .. parameterise: the arm did not move
  EXPECT_FALSE(r.approach_execution.has_value());
  ASSERT_GE(r.path.size(), 3u);
  auto robot = motion::RobotModel::from_yaml(config->robot_file);
  ASSERT_TRUE(robot.ok());
  robot->set_base_mount(config->X_WB);
  auto model = motion::CollisionModel::from_yaml(config->robot_file);
  ASSERT_TRUE(model.ok());
  const world::WorldModel& world = (*cell)->world();
  auto transit = motion::CollisionChecker::create(
      *robot, *model,
      std::make_shared<const world::OctreeCollisionView>(world.collision_view(world::TargetInView::kObstacle)));
  auto approach = motion::CollisionChecker::create(
      *robot, *model,
      std::make_shared<const world::OctreeCollisionView>(world.collision_view(world::TargetInView::kLeftOut)));
  ASSERT_TRUE(transit.ok() && approach.ok());
  // Densely, 200 states per segment: every transit state free of the object, the grasp state
  // (inside the object's box) free only without it.
  for (std::size_t i = 0; i + 2 < r.path.size(); ++i) {
    for (int k = 0; k <= 200; ++k) {
      const motion::JointVector q = r.path[i] + (r.path[i + 1] - r.path[i]) * (k / 200.0);
      ASSERT_TRUE(transit->is_valid(q)) << "transit segment " << i << " at " << k / 200.0;
    }
  }
  EXPECT_TRUE(approach->is_valid(r.path.back()));
  EXPECT_FALSE(transit->is_valid(r.path.back()));  // the fingers around the object
  EXPECT_GT(r.pregrasp_distance_m, 0.0);
  // The planner certified free stretches from the transit view's clearance grid
  // (pick.free_stretches), and its path still passes the dense check above.
  EXPECT_TRUE(r.clearance_built);
  EXPECT_GT(r.clearance_ms, 0.0);
  EXPECT_GT(r.stretch_checks, 0u);
}

// A clutter scene end to end: seed 2004 holds a bottle, a wine glass, a box and a mug (the
// bench's clutter seeds start at 2000; this one picks the wine glass). The fingers close on exactly one of them, the
// gripper holds it after the lift, and judged against the scene's truth the transit met no object and the approach and
// lift only the one held, while the grasp state does hold it (the check sees what the fingers enclose).
TEST(PickPipeline, ClutterScenePicksOneOfItsObjectsWithoutMeetingTheOthers) {
  auto config = test_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  CellInput input;
  input.clutter = hal::sim::ClutterRandomization{};
  input.seed = kClutterSeed;
  auto cell = SimCell::create(*config, input);
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  const hal::sim::Scene* scene = (*cell)->scene();
  ASSERT_NE(scene, nullptr);
  ASSERT_GE(scene->objects().size(), 3u);
  const PickReport r = (*cell)->pipeline().run();
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  EXPECT_TRUE(r.gripper.object_detected);
  EXPECT_GE(r.objects_found, 3u);
  const int held = (*cell)->held_object();
  ASSERT_GE(held, 0);
  ASSERT_LT(static_cast<std::size_t>(held), scene->objects().size());
  EXPECT_EQ((*cell)->objects_between_fingers(), 1u);
  EXPECT_NEAR(r.gripper.width_m, (*cell)->simulated_object_width_m(), 0.005);

  auto robot = motion::RobotModel::from_yaml(config->robot_file);
  auto model = motion::CollisionModel::from_yaml(config->robot_file);
  ASSERT_TRUE(robot.ok() && model.ok());
  robot->set_base_mount(config->X_WB);
  const TrueObstacleCheck check(*scene, *robot, *model);
  ASSERT_GE(r.path.size(), 3u);
  const motion::JointPath transit(r.path.begin(), r.path.end() - 1);
  const auto transit_hit = check.first_hit(transit, -1);
  EXPECT_FALSE(transit_hit.has_value()) << transit_hit->body << " in object " << transit_hit->object;
  const motion::JointPath approach_and_lift = {r.path[r.path.size() - 2], r.path.back(), r.lift.positions.back()};
  const auto other_hit = check.first_hit(approach_and_lift, held);
  EXPECT_FALSE(other_hit.has_value()) << other_hit->body << " in object " << other_hit->object;
  const auto at_grasp = check.first_hit({r.path.back()}, -1);
  ASSERT_TRUE(at_grasp.has_value());
  EXPECT_EQ(at_grasp->object, static_cast<std::size_t>(held));
}

TEST(PickPipeline, BadClutterRangesAreTypedErrorsOfTheCell) {
  auto config = test_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  CellInput input;
  input.clutter = hal::sim::ClutterRandomization{};
  input.clutter->object_count_max = 2;  // below the minimum of 3
  auto reversed = SimCell::create(*config, input);
  ASSERT_FALSE(reversed.ok());
  EXPECT_EQ(reversed.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(reversed.status().message().find("count"), std::string_view::npos) << reversed.status().to_string();
  input.clutter = hal::sim::ClutterRandomization{};
  input.clutter->objects.y_max_m = 5.0;  // off the table
  EXPECT_EQ(SimCell::create(*config, input).status().code(), lib::ErrorCode::kInvalidArgument);
  input.clutter = hal::sim::ClutterRandomization{};
  input.kind = hal::sim::ObjectKind::kMug;  // one kind and a clutter at once
  EXPECT_EQ(SimCell::create(*config, input).status().code(), lib::ErrorCode::kInvalidArgument);
}

TEST(PickPipeline, SilentGripperAbortsTheCloseStageSafely) {
  auto config = test_config();
  ASSERT_TRUE(config.ok());
  config->pick.budgets_ms.close = 1500.0;
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  (*cell)->cut_gripper_power_at_grasp();
  const PickReport r = (*cell)->pipeline().run();
  EXPECT_FALSE(r.outcome.ok());
  const StageRecord* close = find_stage(r, "close");
  ASSERT_NE(close, nullptr);
  EXPECT_EQ(close->outcome, StageOutcome::kFailed) << close->status.to_string();
  const StageRecord* lift = find_stage(r, "lift");
  ASSERT_NE(lift, nullptr);
  EXPECT_EQ(lift->outcome, StageOutcome::kSkipped);
  EXPECT_FALSE(r.gripper.object_detected);
}

TEST(PickPipeline, StageOverItsBudgetIsReportedAndAbortsUnderAbortPolicy) {
  auto config = test_config();
  ASSERT_TRUE(config.ok());
  config->pick.overrun_policy = OverrunPolicy::kAbort;
  config->pick.budgets_ms.perceive = 1e-3;  // no camera renders a frame in a microsecond
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  const PickReport r = (*cell)->pipeline().run();
  EXPECT_EQ(r.outcome.code(), lib::ErrorCode::kTimeout);
  ASSERT_FALSE(r.stages.empty());
  EXPECT_EQ(r.stages[0].outcome, StageOutcome::kOverBudget);
  EXPECT_EQ(r.stages.back().outcome, StageOutcome::kSkipped);
  EXPECT_FALSE(r.approach_execution.has_value());  // the arm never moved
}

TEST(PickPipeline, RtdeDropDuringTheApproachStopsThePick) {
  auto config = test_config();
  ASSERT_TRUE(config.ok());
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  (*cell)->drop_rtde_after_grasp(std::chrono::milliseconds(300));
  const PickReport r = (*cell)->pipeline().run();
  const StageRecord* execute = find_stage(r, "execute");
  ASSERT_NE(execute, nullptr);
  EXPECT_EQ(execute->outcome, StageOutcome::kFailed);
  EXPECT_EQ(execute->status.code(), lib::ErrorCode::kUnavailable) << execute->status.to_string();
  ASSERT_TRUE(r.approach_execution.has_value());
  EXPECT_LT(r.approach_execution->points_streamed, r.approach.size());
  EXPECT_EQ(find_stage(r, "close")->outcome, StageOutcome::kSkipped);
}

TEST(PickPipeline, BadCellFileNamesFileAndKey) {
  const auto path = std::filesystem::temp_directory_path() / "cgrasp_bad_cell.yaml";
  {
    std::ofstream out(path);
    out << "robot_file: x.yaml\ngrasp_config_file: y.yaml\ngripper_file: z.yaml\nhome_q_rad: [0, 0, 0]\n";
  }
  auto config = load_sim_cell_config(path);
  ASSERT_FALSE(config.ok());
  EXPECT_NE(std::string(config.status().message()).find("home_q_rad"), std::string::npos)
      << config.status().to_string();
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cgrasp::pipeline
