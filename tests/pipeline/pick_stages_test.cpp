// The pick as a list of stages: one stage alone against fake parts, and the default cell's
// pipeline with its perceive stage replaced and a stage inserted.
#include "cgrasp/pipeline/pick_stages.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/sim_cell.hpp"
#include "test_data.hpp"

namespace cgrasp::pipeline {
namespace {

using namespace std::chrono_literals;

// A gripper that finishes closing after closing_steps steps of step_gripper, then reports
// what the test sets: an object between the fingers, none, or a fault.
class FakeGripper final : public hal::Gripper {
 public:
  int closing_steps = 3;
  bool object_present = true;
  bool fault_while_closing = false;
  int steps = 0;
  bool closed = false;

  lib::Status configure() override { return lib::Status::ok_status(); }
  lib::Status activate() override { return lib::Status::ok_status(); }
  lib::Status deactivate() override { return lib::Status::ok_status(); }
  [[nodiscard]] hal::LifecycleState state() const noexcept override { return hal::LifecycleState::kActive; }
  lib::Status open() noexcept override { return lib::Status::ok_status(); }
  lib::Status close(double) noexcept override {
    closed = true;
    return lib::Status::ok_status();
  }
  lib::Status move(double) noexcept override { return lib::Status::ok_status(); }
  lib::Status process(std::uint32_t) noexcept override {
    ++steps;
    return lib::Status::ok_status();
  }
  [[nodiscard]] hal::GripperStatus status() const noexcept override {
    hal::GripperStatus s;
    s.feedback_available = true;
    s.ready = true;
    s.fault = closed && fault_while_closing;
    s.motion_done = closed && steps >= closing_steps;
    s.object_detected = s.motion_done && object_present;
    return s;
  }
};

// The close stage alone, on a context that holds only what it reads (the config, the gripper
// and its step function).
struct CloseStageFixture {
  PickConfig config;
  FakeGripper gripper;
  PickParts parts;
  PickPlanningState planning;
  PickReport report;
  PickContext context{config, parts, planning, report};

  CloseStageFixture() {
    parts.gripper = &gripper;
    parts.step_gripper = [this](std::uint32_t dt_us) { return gripper.process(dt_us); };
  }
  lib::Status run_close(lib::Nanoseconds budget) { return make_close_stage()->run(context, lib::Budget(budget)); }
};

TEST(PickStages, CloseStageSucceedsWhenTheGripperHoldsTheObject) {
  CloseStageFixture f;
  const lib::Status s = f.run_close(1s);
  EXPECT_TRUE(s.ok()) << s.to_string();
  EXPECT_TRUE(f.gripper.closed);
  EXPECT_EQ(f.gripper.steps, f.gripper.closing_steps);
}

TEST(PickStages, CloseStageFailsWhenTheGripperClosesOnNothing) {
  CloseStageFixture f;
  f.gripper.object_present = false;
  EXPECT_EQ(f.run_close(1s).code(), lib::ErrorCode::kNoSolution);
}

TEST(PickStages, CloseStageStopsOnAGripperFault) {
  CloseStageFixture f;
  f.gripper.fault_while_closing = true;
  EXPECT_EQ(f.run_close(1s).code(), lib::ErrorCode::kDeviceFault);
  EXPECT_EQ(f.gripper.steps, 1);
}

TEST(PickStages, CloseStageTimesOutWhenTheGripperNeverFinishes) {
  CloseStageFixture f;
  f.gripper.closing_steps = 1 << 30;
  EXPECT_EQ(f.run_close(20ms).code(), lib::ErrorCode::kTimeout);
  EXPECT_GT(f.gripper.steps, 0);
}

TEST(PickStages, DefaultListIsTheEightStagesWithTheConfiguredBudgets) {
  PickConfig config;
  config.budgets_ms.plan = 123.0;
  const std::vector<PickStageSlot> stages = default_pick_stages(config);
  const std::vector<std::string> expected = {"perceive",     "integrate", "grasp", "plan",
                                             "parameterise", "execute",   "close", "lift"};
  ASSERT_EQ(stages.size(), expected.size());
  for (std::size_t i = 0; i < stages.size(); ++i) {
    EXPECT_EQ(stages[i].stage->name(), expected[i]);
    // Only execute, close and lift move the arm or the gripper (a plan-only run stops before them).
    EXPECT_EQ(stages[i].stage->moves_hardware(), i >= 5) << expected[i];
  }
  EXPECT_EQ(stages[3].budget_ms, 123.0);
  // With the release after the lift, it ends the list with its own budget.
  config.release_after_lift = true;
  config.budgets_ms.release = 456.0;
  const std::vector<PickStageSlot> releasing = default_pick_stages(config);
  ASSERT_EQ(releasing.size(), expected.size() + 1);
  EXPECT_EQ(releasing.back().stage->name(), "release");
  EXPECT_TRUE(releasing.back().stage->moves_hardware());
  EXPECT_EQ(releasing.back().budget_ms, 456.0);
}

lib::Result<SimCellConfig> plan_only_config() {
  auto config = load_sim_cell_config(std::filesystem::path(CGRASP_SOURCE_DIR) / "pipeline/config/sim_cell.yaml");
  if (!config.ok()) return config;
  StageBudgetsMs& b = config->pick.budgets_ms;
  // Behaviour, not speed, on a shared machine (tests/bench/pipeline measures the budgets).
  for (double* budget : {&b.perceive, &b.integrate, &b.grasp, &b.plan, &b.parameterise}) *budget *= 20.0;
  config->rtde_timeout_cycles = 25;
  return config;
}

// A controller's own camera path in place of perceive (here: the cell's camera read by the
// user's code, its pose from the cell's mount), and a check of its own inserted before plan.
TEST(PickStages, ReplacedPerceiveAndAnInsertedStageRunInOrder) {
  auto config = plan_only_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  PickPipeline& pipeline = (*cell)->pipeline();

  int own_perceive_runs = 0;
  ASSERT_TRUE(pipeline
                  .replace_stage("perceive", make_stage("perceive",
                                                        [&](PickContext& c, const lib::Budget&) -> lib::Status {
                                                          ++own_perceive_runs;
                                                          CGRASP_RETURN_IF_ERROR(c.parts.camera->read(*c.parts.frame));
                                                          c.report.frame_points = c.parts.frame->points_C.size();
                                                          c.X_WC = c.parts.frame->X_WC ? *c.parts.frame->X_WC
                                                                                       : *c.parts.X_WC;
                                                          return c.parts.arm->read(c.arm_state);
                                                        }))
                  .ok());
  std::size_t candidates_seen = 0;
  ASSERT_TRUE(pipeline
                  .insert_stage("plan", {make_stage("check_candidates",
                                                    [&](PickContext& c, const lib::Budget&) -> lib::Status {
                                                      candidates_seen = c.candidates.size();
                                                      if (c.candidates.empty()) {
                                                        return lib::Status(lib::ErrorCode::kNoSolution, "no grasp");
                                                      }
                                                      return lib::Status::ok_status();
                                                    }),
                                         50.0})
                  .ok());
  EXPECT_EQ(pipeline.replace_stage("no_such_stage", make_stage("x", {})).code(), lib::ErrorCode::kNotFound);

  const PickReport report = pipeline.run({}, {}, RunMode::kPlanOnly);
  ASSERT_TRUE(report.outcome.ok()) << report.outcome.to_string();
  EXPECT_EQ(own_perceive_runs, 1);
  EXPECT_GT(report.frame_points, 0u);
  EXPECT_GT(candidates_seen, 0u);
  EXPECT_EQ(candidates_seen, report.grasps_ranked);
  std::vector<std::string> names;
  for (const StageRecord& r : report.stages) names.push_back(r.name);
  const std::vector<std::string> expected = {"perceive",         "integrate", "grasp",
                                             "check_candidates", "plan",      "parameterise"};
  EXPECT_EQ(names, expected);
  EXPECT_FALSE(report.approach.empty());
}

// A stage that fails stops the pick: the stages after it are recorded as skipped and the
// report's outcome is its Status.
TEST(PickStages, AFailingReplacementStopsTheLaterStages) {
  auto config = plan_only_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  PickPipeline& pipeline = (*cell)->pipeline();
  ASSERT_TRUE(pipeline
                  .replace_stage("perceive", make_stage("perceive",
                                                        [](PickContext&, const lib::Budget&) {
                                                          return lib::Status(lib::ErrorCode::kUnavailable,
                                                                             "no camera on this cell");
                                                        }))
                  .ok());
  const PickReport report = pipeline.run({}, {}, RunMode::kPlanOnly);
  EXPECT_EQ(report.outcome.code(), lib::ErrorCode::kUnavailable);
  ASSERT_EQ(report.stages.size(), 5u);
  EXPECT_EQ(report.stages[0].outcome, StageOutcome::kFailed);
  for (std::size_t i = 1; i < report.stages.size(); ++i) {
    EXPECT_EQ(report.stages[i].outcome, StageOutcome::kSkipped) << report.stages[i].name;
  }
}

// The grasp stage hands the plan stage only grasps the arm reaches: each candidate comes with
// goals whose pre-grasp is free in the transit view and whose grasp and lift are free in the
// approach view, found from the arm's joints at the frame.
TEST(PickStages, GraspCandidatesComeWithTheirReachableGoals) {
  auto config = plan_only_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  PickPipeline& pipeline = (*cell)->pipeline();
  std::size_t goals_checked = 0;
  ASSERT_TRUE(pipeline
                  .insert_stage("plan", {make_stage("check_goals",
                                                    [&](PickContext& c, const lib::Budget&) -> lib::Status {
                                                      EXPECT_EQ(c.candidate_goals.size(), c.candidates.size());
                                                      for (std::size_t k = 0; k < c.candidate_goals.size(); ++k) {
                                                        const CandidateGoals& g = c.candidate_goals[k];
                                                        EXPECT_TRUE(g.X_FG.isApprox(c.candidates[k].X_FG));
                                                        EXPECT_TRUE(g.q_start == c.arm_state.q_rad);
                                                        EXPECT_FALSE(g.goals.goals.empty());
                                                        for (const motion::GraspGoal& goal : g.goals.goals) {
                                                          EXPECT_TRUE(c.planning.checker->is_valid(goal.pre_grasp));
                                                          EXPECT_TRUE(
                                                              c.planning.approach_checker->is_valid(goal.grasp));
                                                          EXPECT_TRUE(c.planning.approach_checker->is_valid(goal.lift));
                                                          ++goals_checked;
                                                        }
                                                      }
                                                      return lib::Status::ok_status();
                                                    }),
                                         50.0})
                  .ok());
  const PickReport report = pipeline.run({}, {}, RunMode::kPlanOnly);
  ASSERT_TRUE(report.outcome.ok()) << report.outcome.to_string();
  EXPECT_GT(goals_checked, 0u);
  EXPECT_EQ(report.grasp_rank, 0);  // the best reachable grasp is planned to first
}

// A pre-grasp distance beyond the arm's reach makes every grasp unreachable: the grasp stage
// fails with the reason (the plan stage never runs), and counts what it dropped.
TEST(PickStages, UnreachableGraspsAreDroppedInTheGraspStageWithTheirReason) {
  auto config = plan_only_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  config->pick.pregrasp_distances_m = {2.0};
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  const PickReport report = (*cell)->pipeline().run({}, {}, RunMode::kPlanOnly);
  ASSERT_FALSE(report.outcome.ok());
  EXPECT_EQ(report.outcome.code(), lib::ErrorCode::kNoSolution) << report.outcome.to_string();
  EXPECT_NE(report.outcome.message().find("arm reaches"), std::string_view::npos) << report.outcome.to_string();
  EXPECT_NE(report.outcome.message().find("unreachable"), std::string_view::npos) << report.outcome.to_string();
  ASSERT_GE(report.stages.size(), 4u);
  EXPECT_EQ(report.stages[2].name, "grasp");
  EXPECT_EQ(report.stages[2].outcome, StageOutcome::kFailed);
  EXPECT_EQ(report.stages[3].outcome, StageOutcome::kSkipped);
  EXPECT_GT(report.grasps_unreachable, 0u);
  EXPECT_EQ(report.grasp_failures.size(), report.grasps_unreachable);
  EXPECT_EQ(report.grasps_tried, 0u);
}

// A stage before plan that moves every candidate of the first object 5 m away, out of the
// arm's reach; the later objects' candidates are left as the grasp stage gives them.
PickStageSlot out_of_reach_first_object(int& runs) {
  return {make_stage("out_of_reach",
                     [&runs](PickContext& c, const lib::Budget&) {
                       ++runs;
                       for (grasp::Grasp& g : c.candidates) g.X_FG.translation() += lib::Vector3(5.0, 5.0, 5.0);
                       return lib::Status::ok_status();
                     }),
          50.0};
}

// With one object on the table, a pick whose grasps are all out of reach fails with that
// object's reason: no other object is left to try.
TEST(PickStages, WithOneObjectUnreachableGraspsEndThePick) {
  auto config = plan_only_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  auto cell = SimCell::create(*config, CellInput{});
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  PickPipeline& pipeline = (*cell)->pipeline();
  int runs = 0;
  ASSERT_TRUE(pipeline.insert_stage("plan", out_of_reach_first_object(runs)).ok());
  const PickReport report = pipeline.run({}, {}, RunMode::kPlanOnly);
  EXPECT_FALSE(report.outcome.ok());
  EXPECT_EQ(runs, 1);
  EXPECT_EQ(report.objects_found, 1u);
  EXPECT_EQ(report.objects_tried, 1u);
  EXPECT_EQ(report.grasps_tried, report.grasps_ranked);
  EXPECT_EQ(report.grasp_rank, -1);
  EXPECT_EQ(report.outcome.message().find("objects"), std::string_view::npos) << report.outcome.to_string();
}

// A real capture with several objects: when none of the first object's grasps is reachable,
// the plan stage goes on to the next objects of the grasp search's order.
TEST(PickStages, UnreachableGraspsMoveThePickToTheNextObject) {
  const std::filesystem::path capture = test::data_dir() / "clouds/mosd__learn33.pcd";
  if (!std::filesystem::exists(capture)) GTEST_SKIP() << "no " << capture << " (set CGRASP_DATA_DIR)";
  auto config = plan_only_config();
  ASSERT_TRUE(config.ok()) << config.status().to_string();
  CellInput input;
  input.cloud_file = capture;
  auto cell = SimCell::create(*config, input);
  ASSERT_TRUE(cell.ok()) << cell.status().to_string();
  PickPipeline& pipeline = (*cell)->pipeline();
  int runs = 0;
  ASSERT_TRUE(pipeline.insert_stage("plan", out_of_reach_first_object(runs)).ok());
  const PickReport report = pipeline.run({}, {}, RunMode::kPlanOnly);
  EXPECT_EQ(runs, 1);
  ASSERT_GE(report.objects_found, 2u);
  EXPECT_GE(report.objects_tried, 2u) << report.outcome.to_string();
  ASSERT_TRUE(report.grasp.has_value());
  EXPECT_GE(report.grasp->object_index, 1u);  // the report's grasp is a later object's
  if (report.outcome.ok()) {
    EXPECT_GE(report.grasp_rank, 0);
    EXPECT_FALSE(report.approach.empty());
  } else {
    EXPECT_NE(report.outcome.message().find("objects"), std::string_view::npos) << report.outcome.to_string();
  }
}

}  // namespace
}  // namespace cgrasp::pipeline
