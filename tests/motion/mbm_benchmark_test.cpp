// The MotionBenchMaker runner against the real UR5 families: MoveIt accepted every start and
// goal of the dataset with the robot's meshes, so our model may call them colliding only with
// a reason it names. Invalid problems are split into what the voxels' growth blocks and what
// the robot model blocks (exact_checker), the bookshelf goals that the former forearm
// capsule cut off are planned, and the plans against the exact objects (motions checked in
// batches) are free at every step by the single-state check and by plain FCL.
#include "cgrasp/motion/mbm_benchmark.hpp"

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "test_data.hpp"

namespace cgrasp::motion {
namespace {

const std::filesystem::path kRobots = CGRASP_MOTION_ROBOTS_DIR;

struct Mbm {
  RobotModel robot;
  CollisionModel model;  // ur5.yaml with the open fingers the runner uses
};

std::optional<Mbm> load(const std::filesystem::path& urdf) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto robot = RobotModel::from_urdf(urdf, "base_link", "tool0");
  auto model = CollisionModel::from_yaml(kRobots / "ur5.yaml");
  if (!robot.ok() || !model.ok()) return std::nullopt;
  return Mbm{*robot, with_open_fingers(*model)};
}

std::string number(const MbmProblem& p) { return p.name.substr(p.name.size() - 4); }

// Each family parsed once for all tests (200 YAML files take long under ASan).
const std::vector<MbmProblem>* family(const std::filesystem::path& folder) {
  static std::map<std::filesystem::path, std::vector<MbmProblem>> loaded;
  if (const auto it = loaded.find(folder); it != loaded.end()) return &it->second;
  auto problems = load_mbm_family(folder);
  if (!problems.ok()) return nullptr;
  return &loaded.emplace(folder, std::move(*problems)).first->second;
}

// No start or goal of either family is in self-collision under our model, except three
// bookshelf goals where wrist 3's capsule (0.045 m) meets the forearm tube's (0.04 m) at core
// distances of 0.076-0.083 m (the meshes' housings are 0.0376 m each: 0.075 m).
TEST(MbmBenchmark, DatasetStatesAreFreeOfSelfCollision) {
  CGRASP_REQUIRE_DATA(urdf, "mbm_ur5/ur5_robotiq85.urdf");
  CGRASP_REQUIRE_DATA(table, "mbm_ur5/table_pick_ur5");
  CGRASP_REQUIRE_DATA(shelf, "mbm_ur5/bookshelf_small_ur5");
  const auto mbm = load(urdf);
  ASSERT_TRUE(mbm.has_value());
  auto checker = CollisionChecker::create(mbm->robot, mbm->model, OctreeObstacles{});
  ASSERT_TRUE(checker.ok()) << checker.status().to_string();
  const std::set<std::string> known = {"bookshelf_small_ur5/0015", "bookshelf_small_ur5/0022",
                                       "bookshelf_small_ur5/0042"};
  std::size_t states = 0;
  for (const auto& folder : {table, shelf}) {
    const std::vector<MbmProblem>* problems = family(folder);
    ASSERT_NE(problems, nullptr);
    for (const MbmProblem& p : *problems) {
      for (const JointVector& q : {p.request.start_rad, p.request.goal_rad}) {
        ++states;
        const CheckResult r = checker->check(q);
        if (r.free()) continue;
        EXPECT_EQ(r.verdict, StateVerdict::kSelfCollision) << p.name;
        EXPECT_TRUE(known.count(p.name) == 1)
            << p.name << ": " << to_string(r.verdict) << " " << mbm->model.bodies[static_cast<std::size_t>(r.body)].name
            << " - " << (r.other >= 0 ? mbm->model.bodies[static_cast<std::size_t>(r.other)].name : "");
      }
    }
  }
  EXPECT_EQ(states, 400u);
}

// Table_pick's invalid problems (1 cm voxels) are the voxels' doing: each is free against the
// primitives themselves, and the runner's reason says so. (The first 8 found: the bench counts
// all of them; octrees are slow to build under ASan.)
TEST(MbmBenchmark, InvalidProblemsNameVoxelsOrModel) {
  CGRASP_REQUIRE_DATA(urdf, "mbm_ur5/ur5_robotiq85.urdf");
  CGRASP_REQUIRE_DATA(table, "mbm_ur5/table_pick_ur5");
  const auto mbm = load(urdf);
  ASSERT_TRUE(mbm.has_value());
  const std::vector<MbmProblem>* problems = family(table);
  ASSERT_NE(problems, nullptr);
  MbmRunConfig config;
  config.open_fingers = false;  // mbm->model has them already
  config.voxel = true;
  config.scene.voxel_m = 0.01;
  config.scene.clearance_cell_m = 0.0;  // validity only: no clearance grid
  auto runner = MbmRunner::create(mbm->robot, mbm->model, config);
  ASSERT_TRUE(runner.ok()) << runner.status().to_string();
  std::size_t invalid = 0;
  for (const MbmProblem& p : *problems) {
    if (invalid == 8) break;
    auto scene = PlanningScene::create(mbm->robot, mbm->model, p.scene.primitives, config.scene);
    ASSERT_TRUE(scene.ok());
    if ((*scene)->checker().is_valid(p.request.start_rad) && (*scene)->checker().is_valid(p.request.goal_rad)) {
      continue;
    }
    ++invalid;
    auto exact = exact_checker(mbm->robot, mbm->model, p.scene);
    ASSERT_TRUE(exact.ok());
    EXPECT_TRUE(exact->is_valid(p.request.start_rad) && exact->is_valid(p.request.goal_rad)) << p.name;
    if (invalid > 2) continue;
    auto outcome = (*runner)->run(p);
    ASSERT_TRUE(outcome.ok());
    EXPECT_FALSE(outcome->valid) << p.name;
    EXPECT_FALSE(outcome->invalid_exact) << p.name;
    EXPECT_NE(outcome->invalid_reason.find("voxel growth"), std::string::npos) << outcome->invalid_reason;
  }
  EXPECT_EQ(invalid, 8u);  // at 1 cm the finger pads sit within a voxel of the objects (41 of 100)
}

// With the primitives as exact collision objects (the runner's default) every table_pick start
// and goal is free, and the only bookshelf problems refused are the three goals our capsules
// put in self-collision, named so by the runner.
TEST(MbmBenchmark, ExactObjectsRefuseOnlyTheModelsOwnCollisions) {
  CGRASP_REQUIRE_DATA(urdf, "mbm_ur5/ur5_robotiq85.urdf");
  CGRASP_REQUIRE_DATA(table, "mbm_ur5/table_pick_ur5");
  CGRASP_REQUIRE_DATA(shelf, "mbm_ur5/bookshelf_small_ur5");
  const auto mbm = load(urdf);
  ASSERT_TRUE(mbm.has_value());
  MbmRunConfig config;
  config.open_fingers = false;
  auto runner = MbmRunner::create(mbm->robot, mbm->model, config);
  ASSERT_TRUE(runner.ok());
  std::set<std::string> refused;
  for (const auto& folder : {table, shelf}) {
    const std::vector<MbmProblem>* problems = family(folder);
    ASSERT_NE(problems, nullptr);
    for (const MbmProblem& p : *problems) {
      auto exact = exact_checker(mbm->robot, mbm->model, p.scene);
      ASSERT_TRUE(exact.ok());
      if (exact->is_valid(p.request.start_rad) && exact->is_valid(p.request.goal_rad)) continue;
      refused.insert(p.name);
      auto outcome = (*runner)->run(p);
      ASSERT_TRUE(outcome.ok());
      EXPECT_FALSE(outcome->valid) << p.name;
      EXPECT_TRUE(outcome->invalid_exact) << p.name;
      EXPECT_EQ(outcome->invalid_reason, "goal: in self-collision (forearm_tube - wrist_3)") << p.name;
    }
  }
  const std::set<std::string> expected = {"bookshelf_small_ur5/0015", "bookshelf_small_ur5/0022",
                                          "bookshelf_small_ur5/0042"};
  EXPECT_EQ(refused, expected);
}

// The six bookshelf problems no planner solved with the single 0.05 m forearm capsule (their
// goals lie beyond wrist 2 passing over the forearm) are planned now.
TEST(MbmBenchmark, BookshelfGoalsBeyondTheForearmArePlanned) {
  CGRASP_REQUIRE_DATA(urdf, "mbm_ur5/ur5_robotiq85.urdf");
  CGRASP_REQUIRE_DATA(shelf, "mbm_ur5/bookshelf_small_ur5");
  const auto mbm = load(urdf);
  ASSERT_TRUE(mbm.has_value());
  const std::vector<MbmProblem>* problems = family(shelf);
  ASSERT_NE(problems, nullptr);
  MbmRunConfig config;
  config.open_fingers = false;
  config.voxel = true;
  config.scene.voxel_m = 0.01;
  config.plan.time_limit_s = 20.0;  // typically milliseconds; generous for ASan and a loaded machine
  auto runner = MbmRunner::create(mbm->robot, mbm->model, config);
  ASSERT_TRUE(runner.ok());
  const std::set<std::string> wanted = {"0026", "0033", "0040", "0072", "0082", "0090"};
  std::size_t planned = 0;
  for (const MbmProblem& p : *problems) {
    if (wanted.count(number(p)) == 0) continue;
    auto outcome = (*runner)->run(p);
    ASSERT_TRUE(outcome.ok());
    ASSERT_TRUE(outcome->valid) << p.name << ": " << outcome->invalid_reason;
    EXPECT_TRUE(outcome->status.ok()) << p.name << ": " << outcome->status.to_string();
    ++planned;
  }
  EXPECT_EQ(planned, wanted.size());
}

// The batch motion checks (MbmRunConfig::batch_segments) decide what the planner keeps; every
// step of every returned path (the steps the planner's validator takes: the sweep's, at the
// motion resolution) is checked again by the single-state check and by plain FCL.
TEST(MbmBenchmark, ExactPlansAreFreeAtEveryStep) {
  CGRASP_REQUIRE_DATA(urdf, "mbm_ur5/ur5_robotiq85.urdf");
  CGRASP_REQUIRE_DATA(root, "mbm_ur5");
  const auto mbm = load(urdf);
  ASSERT_TRUE(mbm.has_value());
  MbmRunConfig config;
  ASSERT_FALSE(config.voxel);
  ASSERT_TRUE(config.batch_segments);
  config.plan.time_limit_s = 20.0;  // typically milliseconds; generous for ASan and a loaded machine
  auto runner = MbmRunner::create(mbm->robot, mbm->model, config);
  ASSERT_TRUE(runner.ok()) << runner.status().to_string();
  auto bare = CollisionChecker::create(mbm->robot, mbm->model, OctreeObstacles{});
  ASSERT_TRUE(bare.ok());
  const JointVector r = bare->sweep_radius_m();
  std::size_t paths = 0;
  std::size_t states = 0;
  for (const char* name : {"table_pick_ur5", "bookshelf_small_ur5"}) {
    const std::vector<MbmProblem>* problems = family(root / name);
    ASSERT_NE(problems, nullptr);
    for (std::size_t k = 0; k < 12; ++k) {
      const MbmProblem& p = (*problems)[k];
      auto outcome = (*runner)->run(p);
      ASSERT_TRUE(outcome.ok());
      if (!outcome->valid) continue;
      ASSERT_TRUE(outcome->status.ok()) << p.name << ": " << outcome->status.to_string();
      ASSERT_GE(outcome->path.size(), 2u);
      auto exact = exact_checker(mbm->robot, mbm->model, p.scene);
      ASSERT_TRUE(exact.ok());
      for (std::size_t w = 0; w + 1 < outcome->path.size(); ++w) {
        const JointVector& a = outcome->path[w];
        const JointVector& b = outcome->path[w + 1];
        const double moved_m = r.dot((b - a).cwiseAbs());
        const int steps =
            std::max(1, static_cast<int>(std::ceil(moved_m / (r.norm() * config.planner.motion_resolution_rad))));
        for (int i = 0; i <= steps; ++i) {
          const JointVector q = segment_step(a, b, i, steps);
          ASSERT_TRUE(exact->is_valid(q)) << p.name << ", segment " << w << ", step " << i << " of " << steps;
          ASSERT_TRUE(exact->is_valid_plain_fcl(q)) << p.name << ", segment " << w << ", step " << i;
          ++states;
        }
      }
      ++paths;
    }
  }
  EXPECT_GE(paths, 20u);
  EXPECT_GT(states, 20u * paths);
}

}  // namespace
}  // namespace cgrasp::motion
