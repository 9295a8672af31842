// The MotionBenchMaker problem generator on a small family the test writes (a table and a can
// in front of the shipped UR5 model): its problems read back through our MBM reader, their
// starts and goals are free under the runner's checker, the goals reach the sampled targets and
// those lie within the query's tolerances of the query pose, the scene varies within the
// variation's ranges, a seed gives the same files, and malformed configs are refused naming the
// file and the key.
#include "cgrasp/motion/mbm_generator.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "cgrasp/motion/mbm_benchmark.hpp"

namespace cgrasp::motion {
namespace {

const std::filesystem::path kRobots = CGRASP_MOTION_ROBOTS_DIR;

constexpr const char* kProblems = R"(robot_description: package://motion_bench_maker/configs/robots/arm.yaml
ompl_config: package://motion_bench_maker/configs/ompl/ompl.yaml
scene: package://motion_bench_maker/configs/scenes/cell/scene.yaml
queries: package://motion_bench_maker/configs/scenes/cell/queries.yaml
variation: package://motion_bench_maker/configs/scenes/cell/variation.yaml
sensors: package://motion_bench_maker/configs/scenes/cell/sensors.yaml
planning_group: manipulator
samples: 6
base_offset:
  position: [0, 0, -0.05]
  orientation: [0, 0, 0, 1]
ee_offset:
  position: [0, 0, 0.01]
  orientation: [0, 0, 0, 1]
)";

constexpr const char* kRobot = R"(urdf: package://somewhere/arm.urdf
robot_state:
  joint_state:
    name: [finger_joint, shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
    position: [0.25, 0, -1.5707, 0, -1.5707, 0, 0]
)";

constexpr const char* kScene = R"(world:
  collision_objects:
    - header:
        frame_id: base_link
      id: table
      primitives:
        - type: box
          dimensions: [0.6, 0.8, 0.04]
      primitive_poses:
        - position: [0.5, 0, -0.02]
          orientation: [0, 0, 0, 1]
    - header:
        frame_id: base_link
      id: can
      primitives:
        - type: cylinder
          dimensions: [0.12, 0.03]
      primitive_poses:
        - position: [0.5, 0, 0.06]
          orientation: [0, 0, 0, 1]
)";

constexpr const char* kVariation = R"(- names: ["World"]
  position: [0.05, 0.05, 0.02]
  orientation: [0, 0, 0.3]
  type: "uniform"
- names: ["can"]
  position: [0.04, 0.06, 0]
  orientation: [0, 0, 1.0]
  type: "uniform"
)";

constexpr const char* kQueries = R"(goal_queries:
  - objects: ["can"]
    tag: "Above"
    offset:
      position: [0, 0, 0.3]
      orientation: [1, 0, 0, 0]
      position_tol: [0.02, 0.01, 0.004]
      orientation_tol: [0.02, 0.01, 0.03]
    attached: "False"
)";

constexpr const char* kStartQueries = R"(start_queries:
  - objects: ["table"]
    tag: "High"
    offset:
      position: [-0.1, 0.1, 0.5]
      orientation: [1, 0, 0, 0]
      position_tol: [0.01, 0.01, 0.01]
      orientation_tol: [0.01, 0.01, 0.01]
    attached: "False"
)";

struct Files {
  std::map<std::string, std::string> text = {{"problems/cell_ur5.yaml", kProblems},
                                             {"robots/arm.yaml", kRobot},
                                             {"scenes/cell/scene.yaml", kScene},
                                             {"scenes/cell/variation.yaml", kVariation},
                                             {"scenes/cell/queries.yaml", kQueries}};
  // Replaces `from` (which must be there) in file by `to`.
  bool edit(const std::string& file, const std::string& from, const std::string& to) {
    std::string& t = text.at(file);
    const std::size_t at = t.find(from);
    if (at == std::string::npos) return false;
    t.replace(at, from.size(), to);
    return true;
  }
};

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class MbmGeneratorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("cgrasp_mbm_generator_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    auto robot = RobotModel::from_yaml(kRobots / "ur5.yaml");
    ASSERT_TRUE(robot.ok()) << robot.status().to_string();
    robot_.emplace(*robot);
    auto model = CollisionModel::from_yaml(kRobots / "ur5.yaml");
    ASSERT_TRUE(model.ok()) << model.status().to_string();
    model_ = *model;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const Files& files, const std::string& name = "configs") const {
    const std::filesystem::path root = dir_ / name;
    for (const auto& [file, text] : files.text) {
      std::filesystem::create_directories((root / file).parent_path());
      std::ofstream(root / file) << text;
    }
    return root;
  }

  lib::Result<MbmFamilyConfig> load(const Files& files) const {
    return load_mbm_family_config(write(files), "cell_ur5", robot().X_WB());
  }

  // Generates n problems with seed into dir_/out and returns them.
  std::vector<MbmGeneratedProblem> generate(const Files& files, std::uint64_t seed, int n, const std::string& out) {
    std::vector<MbmGeneratedProblem> problems;
    auto family = load(files);
    EXPECT_TRUE(family.ok()) << family.status().to_string();
    if (!family.ok()) return problems;
    MbmGeneratorOptions options;
    options.seed = seed;
    auto generator = MbmGenerator::create(robot(), model_, *family, options);
    EXPECT_TRUE(generator.ok()) << generator.status().to_string();
    if (!generator.ok()) return problems;
    std::filesystem::create_directories(dir_ / out);
    for (int i = 1; i <= n; ++i) {
      auto p = generator->next();
      EXPECT_TRUE(p.ok()) << p.status().to_string();
      if (!p.ok()) break;
      EXPECT_TRUE(write_mbm_problem(dir_ / out, i, *p, generator->family(), "ur5").ok());
      problems.push_back(std::move(*p));
    }
    return problems;
  }

  void expect_refused(const Files& files, lib::ErrorCode code, const std::string& file, const std::string& key) {
    const auto family = load(files);
    ASSERT_FALSE(family.ok()) << "accepted a config with a bad " << key;
    EXPECT_EQ(family.status().code(), code) << family.status().to_string();
    EXPECT_NE(family.status().message().find(file), std::string::npos) << family.status().to_string();
    EXPECT_NE(family.status().message().find("key '" + key + "'"), std::string::npos) << family.status().to_string();
  }

  [[nodiscard]] const RobotModel& robot() const { return *robot_; }

  std::filesystem::path dir_;
  std::optional<RobotModel> robot_;
  CollisionModel model_;
};

// X Y Z Euler angles of R (R = Rx(a) Ry(b) Rz(c)), for small rotations.
lib::Vector3 euler_xyz(const lib::Matrix3& R) {
  return {std::atan2(-R(1, 2), R(2, 2)), std::asin(std::clamp(R(0, 2), -1.0, 1.0)), std::atan2(-R(0, 1), R(0, 0))};
}

TEST_F(MbmGeneratorTest, ProblemsReadBackFreeAndReachTheQueryWithinTolerance) {
  const Files files;
  const auto generated = generate(files, 11, 6, "out");
  ASSERT_EQ(generated.size(), 6u);
  auto problems = load_mbm_family(dir_ / "out");
  ASSERT_TRUE(problems.ok()) << problems.status().to_string();
  ASSERT_EQ(problems->size(), 6u);
  const CollisionModel open = with_open_fingers(model_);
  const lib::Isometry3 X_TE = lib::Isometry3(Eigen::Translation3d(0, 0, 0.01));
  for (std::size_t i = 0; i < problems->size(); ++i) {
    const MbmProblem& p = (*problems)[i];
    const MbmGeneratedProblem& g = generated[i];
    SCOPED_TRACE(p.name);
    // The default state's arm joints start every problem; the goal is the generated one.
    EXPECT_TRUE(p.request.start_rad.isApprox((JointVector() << 0, -1.5707, 0, -1.5707, 0, 0).finished()));
    EXPECT_EQ(p.request.goal_rad, g.goal_rad);
    ASSERT_EQ(p.scene.primitives.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_TRUE(p.scene.primitives[k].X_WP.isApprox(g.scene.primitives[k].X_WP, 1e-12));
      EXPECT_EQ(p.scene.primitives[k].size_m, g.scene.primitives[k].size_m);
    }
    auto checker = exact_checker(robot(), open, p.scene);
    ASSERT_TRUE(checker.ok()) << checker.status().to_string();
    EXPECT_TRUE(checker->check(p.request.start_rad).free());
    EXPECT_TRUE(checker->check(p.request.goal_rad).free()) << describe(*checker, checker->check(p.request.goal_rad));
    // The goal reaches the sampled target, which lies in the query's box (edges 0.02, 0.01,
    // 0.004 m along W) and X Y Z angles (0.02, 0.01, 0.03 rad) around the query pose.
    const lib::Isometry3 X_WT = robot().X_WB() * robot().forward_kinematics(p.request.goal_rad);
    EXPECT_LT((X_WT.translation() - g.X_WT_goal.translation()).norm(), 1e-9);
    EXPECT_TRUE(X_WT.linear().isApprox(g.X_WT_goal.linear(), 1e-9));
    lib::Isometry3 X_SQ = lib::Isometry3::Identity();
    X_SQ.translation() = lib::Vector3(0, 0, 0.3);
    X_SQ.linear() = lib::Quaternion(0, 1, 0, 0).toRotationMatrix();
    const lib::Isometry3 X_WQ = p.scene.primitives[1].X_WP * X_SQ * X_TE.inverse();
    const lib::Vector3 dp = X_WT.translation() - X_WQ.translation();
    EXPECT_LE(std::abs(dp.x()), 0.01 + 1e-12);
    EXPECT_LE(std::abs(dp.y()), 0.005 + 1e-12);
    EXPECT_LE(std::abs(dp.z()), 0.002 + 1e-12);
    const lib::Vector3 angles = euler_xyz(X_WQ.linear().transpose() * X_WT.linear());
    EXPECT_LE(std::abs(angles.x()), 0.02 + 1e-9);
    EXPECT_LE(std::abs(angles.y()), 0.01 + 1e-9);
    EXPECT_LE(std::abs(angles.z()), 0.03 + 1e-9);
    EXPECT_EQ(g.goal_query, "can_Above");
  }
}

// The table moves only with the World draw (+-0.05, 0.05, 0.02 m, yaw +-0.3 rad after the
// base offset); the can also with its own, in its frame (+-0.04, 0.06 m, yaw +-1).
TEST_F(MbmGeneratorTest, SceneVariesWithinTheVariationRanges) {
  const auto generated = generate(Files{}, 5, 40, "vary");
  ASSERT_EQ(generated.size(), 40u);
  double max_can_y = 0.0;
  for (const MbmGeneratedProblem& g : generated) {
    const lib::Isometry3 X_WB = robot().X_WB();
    const lib::Isometry3 X_off(Eigen::Translation3d(0, 0, -0.05));
    // V_W = X_WO X_FO^-1 ... with the table's nominal object frame at the base: X_WO = V_W X_off X_WB.
    const lib::Isometry3 V_W = g.objects[0].X_WO * (X_off * X_WB).inverse();
    EXPECT_LE(std::abs(V_W.translation().x()), 0.05);
    EXPECT_LE(std::abs(V_W.translation().y()), 0.05);
    EXPECT_LE(std::abs(V_W.translation().z()), 0.02);
    EXPECT_LE(std::abs(euler_xyz(V_W.linear()).z()), 0.3 + 1e-12);
    EXPECT_LT(std::abs(euler_xyz(V_W.linear()).x()) + std::abs(euler_xyz(V_W.linear()).y()), 1e-12);
    // The can's draw in its own frame S (nominal at (0.5, 0, 0.06) in the table's frame).
    const lib::Isometry3 X_WS_nominal = V_W * X_off * X_WB * lib::Isometry3(Eigen::Translation3d(0.5, 0, 0.06));
    const lib::Isometry3 V = X_WS_nominal.inverse() * g.objects[1].X_WS();
    EXPECT_LE(std::abs(V.translation().x()), 0.04 + 1e-12);
    EXPECT_LE(std::abs(V.translation().y()), 0.06 + 1e-12);
    EXPECT_LT(std::abs(V.translation().z()), 1e-12);
    EXPECT_LE(std::abs(euler_xyz(V.linear()).z()), 1.0 + 1e-12);
    max_can_y = std::max(max_can_y, std::abs(V.translation().y()));
  }
  EXPECT_GT(max_can_y, 0.03) << "the can's variation hardly moved it in 40 draws";
}

TEST_F(MbmGeneratorTest, StartQueryStartsAtItsIkSolution) {
  Files files;
  files.text["scenes/cell/queries.yaml"] = std::string(kStartQueries) + kQueries;
  const auto generated = generate(files, 2, 4, "start");
  ASSERT_EQ(generated.size(), 4u);
  auto problems = load_mbm_family(dir_ / "start");
  ASSERT_TRUE(problems.ok()) << problems.status().to_string();
  for (std::size_t i = 0; i < generated.size(); ++i) {
    EXPECT_EQ(generated[i].start_query, "table_High");
    const lib::Isometry3 X_WT = robot().X_WB() * robot().forward_kinematics((*problems)[i].request.start_rad);
    const lib::Vector3 p_WQ = generated[i].scene.primitives[0].X_WP * lib::Vector3(-0.1, 0.1, 0.5) -
                              generated[i].scene.primitives[0].X_WP.linear() * lib::Vector3(0, 0, -0.01);
    EXPECT_LE((X_WT.translation() - p_WQ).cwiseAbs().maxCoeff(), 0.005 + 1e-9);
  }
}

TEST_F(MbmGeneratorTest, SameSeedWritesTheSameFiles) {
  const Files files;
  ASSERT_EQ(generate(files, 42, 3, "a").size(), 3u);
  ASSERT_EQ(generate(files, 42, 3, "b").size(), 3u);
  ASSERT_EQ(generate(files, 43, 3, "c").size(), 3u);
  for (const char* file : {"scene0001.yaml", "request0001.yaml", "scene0003.yaml", "request0003.yaml"}) {
    const std::string a = read(dir_ / "a" / file);
    ASSERT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, read(dir_ / "b" / file)) << file;
  }
  EXPECT_NE(read(dir_ / "a" / "scene0001.yaml"), read(dir_ / "c" / "scene0001.yaml"));
}

TEST_F(MbmGeneratorTest, MalformedConfigsAreRefusedNamingFileAndKey) {
  const std::string problems = "problems/cell_ur5.yaml";
  const std::string scene = "scenes/cell/scene.yaml";
  const std::string variation = "scenes/cell/variation.yaml";
  const std::string queries = "scenes/cell/queries.yaml";
  struct Case {
    std::string file, from, to, key;
    lib::ErrorCode code = lib::ErrorCode::kParseError;
  };
  const std::vector<Case> cases = {
      {problems, "samples: 6", "sample: 6", "sample"},
      {problems, "samples: 6", "samples: 0", "samples"},
      {problems, "planning_group: manipulator\n", "", "planning_group"},
      {problems, "configs/scenes/cell/scene.yaml", "configs/scenes/cell/scene.urdf", "scene",
       lib::ErrorCode::kInvalidArgument},
      {problems, "scene: package://motion_bench_maker", "scene: package://elsewhere", "scene"},
      {problems, "position: [0, 0, 0.01]", "position: [0, 0]", "ee_offset.position"},
      {"robots/arm.yaml", "elbow_joint, ", "", "robot_state.joint_state.position"},
      {scene, "dimensions: [0.12, 0.03]", "dimensions: [-0.12, 0.03]",
       "world.collision_objects[1].primitives[0].dimensions[0]"},
      {scene, "type: cylinder", "type: cone", "world.collision_objects[1].primitives[0].type"},
      {scene, "frame_id: base_link\n      id: can", "frame_id: camera\n      id: can",
       "world.collision_objects[1].header.frame_id"},
      {variation, "type: \"uniform\"\n-", "type: \"triangular\"\n-", "[0].type"},
      {variation, "names: [\"can\"]", "names: [\"mug\"]", "[1].names[0]"},
      {variation, "orientation: [0, 0, 1.0]", "orientation: [0, 0, -1.0]", "[1].orientation[2]"},
      {queries, "objects: [\"can\"]", "objects: [\"mug\"]", "goal_queries[0].objects[0]"},
      {queries, "orientation: [1, 0, 0, 0]", "orientation: [1, 0, 0, 0.2]", "goal_queries[0].offset.orientation"},
      {queries, "position_tol: [0.02, 0.01, 0.004]", "position_tol: [0.02, 0.01, 4]",
       "goal_queries[0].offset.position_tol[2]"},
      {queries, "attached: \"False\"", "attached: \"True\"", "goal_queries[0].attached",
       lib::ErrorCode::kInvalidArgument},
      {queries, "    tag: \"Above\"", "    tag: \"Above\"\n    weight: 2", "goal_queries[0].weight"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file + ": " + c.to);
    Files files;
    ASSERT_TRUE(files.edit(c.file, c.from, c.to));
    expect_refused(files, c.code, c.file, c.key);
  }
}

}  // namespace
}  // namespace cgrasp::motion
