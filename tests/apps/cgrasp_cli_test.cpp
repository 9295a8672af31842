// Runs the built `cgrasp` tool as a user would and checks what the issues promise of it: a
// typed error kind and its exit code for bad input (apps/cgrasp/cli_output.cpp), one JSON
// document on stdout with --json, the error on stderr, and no crash.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>

#include "test_data.hpp"

namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class CgraspCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cgrasp_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The tool with `args` (already shell-quoted where needed); a signal counts as exit 128+n.
  ToolRun run(const std::string& args) const {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string command = std::string(CGRASP_TOOL_LAUNCHER) + "'" + CGRASP_TOOL + "' " + args + " >'" +
                                out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(command.c_str());
    ToolRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path file = dir_ / name;
    std::ofstream(file, std::ios::binary) << bytes;
    return file;
  }

  // An ASCII PCD of the given points (x y z per line).
  fs::path write_pcd(const std::string& name, const std::string& points, int count) const {
    std::ostringstream pcd;
    pcd << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << count
        << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << count << "\nDATA ascii\n"
        << points;
    return write(name, pcd.str());
  }

  // The --json document of an error: status names the kind, error says why.
  static void expect_json_error(const ToolRun& r, const std::string& kind) {
    const auto doc = nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
    ASSERT_FALSE(doc.is_discarded()) << "stdout is not one JSON document:\n" << r.out;
    EXPECT_EQ(doc.value("status", ""), kind) << r.out;
    EXPECT_FALSE(doc.value("error", "").empty()) << r.out;
    EXPECT_NE(r.err.find("error"), std::string::npos) << "stderr: " << r.err;
  }

  fs::path dir_;
};

TEST_F(CgraspCli, VersionAndHelpSucceed) {
  const ToolRun version = run("--version");
  EXPECT_EQ(version.exit_code, 0) << version.err;
  EXPECT_FALSE(version.out.empty());
  const ToolRun help = run("--help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* command : {"grasp", "world", "plan", "pick", "camera", "ur", "gripper"}) {
    EXPECT_NE(help.out.find(command), std::string::npos) << command << " missing from --help";
  }
}

TEST_F(CgraspCli, UnknownOptionIsAUsageError) {
  const ToolRun r = run("grasp --no-such-option");
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

TEST_F(CgraspCli, MissingPcdIsNotFound) {
  const ToolRun r = run("grasp '" + (dir_ / "absent.pcd").string() + "' --json");
  EXPECT_EQ(r.exit_code, 7) << r.err;
  expect_json_error(r, "not_found");
}

TEST_F(CgraspCli, TruncatedPcdIsAParseError) {
  const fs::path file = write("truncated.pcd",
                              "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                              "COUNT 1 1 1\nWIDTH 100\nHEIGHT 1\nPOINTS 100\nDATA binary\n\x01\x02\x03");
  for (const std::string command : {"grasp", "world integrate", "camera info"}) {
    const ToolRun r = run(command + " '" + file.string() + "' --json");
    EXPECT_EQ(r.exit_code, 9) << command << ": " << r.err;
    expect_json_error(r, "parse_error");
  }
}

TEST_F(CgraspCli, EmptyAndAllNanCloudsAreInvalidArguments) {
  const fs::path empty = write_pcd("empty.pcd", "", 0);
  const fs::path nan = write_pcd("nan.pcd", "nan nan nan\nnan nan nan\nnan nan nan\n", 3);
  for (const fs::path& file : {empty, nan}) {
    const ToolRun r = run("grasp '" + file.string() + "' --json");
    EXPECT_EQ(r.exit_code, 3) << file << ": " << r.err;
    expect_json_error(r, "invalid_argument");
  }
}

// The command line checks --camera's numbers before the search sees them (a usage error).
TEST_F(CgraspCli, NanCameraPositionIsAUsageError) {
  std::string points;
  for (int i = 0; i < 200; ++i) points += std::to_string(0.001 * i) + " 0.01 0.8\n";
  const fs::path file = write_pcd("line.pcd", points, 200);
  const ToolRun r = run("grasp '" + file.string() + "' --camera nan 0 0 --json");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--camera: 'nan' is not a finite number"), std::string::npos) << r.err;
}

// A real Xtion cloud: one JSON document with the grasp, per-stage wall times and the CPU total.
TEST_F(CgraspCli, GraspOnARealCloudPrintsTheGraspAndItsTimes) {
  CGRASP_REQUIRE_DATA(mug, "clouds/gpd__table_mug.pcd");
  const ToolRun r = run("grasp '" + mug.string() + "' --budget-ms 10000 --json");  // qemu/ASan are slow
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  ASSERT_FALSE(doc.is_discarded()) << "stdout is not one JSON document:\n" << r.out;
  EXPECT_EQ(doc.value("status", ""), "ok");
  EXPECT_EQ(doc["grasp"]["position_m"].size(), 3U);
  EXPECT_GT(doc["grasp"].value("width_m", 0.0), 0.0);
  EXPECT_GT(doc["points"].value("object", 0), 0);
  const auto& t = doc["timing_ms"];
  EXPECT_GT(t.value("total", 0.0), 0.0);
  EXPECT_GE(t.value("total", 0.0), t.value("search", -1.0));
  EXPECT_GT(t.value("total_cpu", 0.0), 0.0);
}

TEST_F(CgraspCli, GraspListsEveryObjectAndReplacesAViewpointThatIsNoSensor) {
  CGRASP_REQUIRE_DATA(table, "clouds/rosi__table.pcd");  // a work-cell frame: the origin lies among the boxes
  const ToolRun r = run("grasp '" + table.string() + "' --budget-ms 20000 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  ASSERT_FALSE(doc.is_discarded()) << r.out;
  EXPECT_EQ(doc["viewpoint"].value("source", ""), "estimated");
  EXPECT_FALSE(doc["viewpoint"].value("why_not_sensor", "").empty());
  EXPECT_NE(r.err.find("estimated sensor"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--camera"), std::string::npos) << r.err;
  const auto& objects = doc["objects"];
  ASSERT_GE(objects.size(), 2u);
  ASSERT_LT(doc.value("object_index", 999u), objects.size());
  EXPECT_TRUE(objects[doc.value("object_index", 0u)].contains("grasp"));
  for (const auto& o : objects) {
    EXPECT_EQ(o["centroid_m"].size(), 3u);
    EXPECT_GT(o.value("points", 0), 0);
    EXPECT_TRUE(o.contains("grasp") || !o.value("reason", "").empty()) << o.dump();
  }
}

TEST_F(CgraspCli, AClosedCloudWithoutTableOrSensorNamesTheCameraFlag) {
  CGRASP_REQUIRE_DATA(can, "clouds/gpd__krylon.pcd");  // a closed surface sample, VIEWPOINT inside it
  const ToolRun r = run("grasp '" + can.string() + "' --json");
  expect_json_error(r, "invalid_argument");
  EXPECT_NE(nlohmann::json::parse(r.out, nullptr, false).value("error", "").find("--camera"), std::string::npos)
      << r.out;
  const ToolRun given = run("grasp '" + can.string() + "' --camera 0 0 -0.5 --budget-ms 20000 --json");
  EXPECT_EQ(given.exit_code, 0) << given.err;
}

TEST_F(CgraspCli, CameraRenderClutterWritesEveryObjectsTruth) {
  const fs::path pcd = dir_ / "clutter.pcd";
  const ToolRun r = run("camera render --kind clutter --seed 2003 --out '" + pcd.string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(doc.is_discarded()) << r.out;
  EXPECT_EQ(doc["scene"]["kind"], "clutter");
  const auto& objects = doc["scene"]["objects"];
  ASSERT_TRUE(objects.is_array());
  EXPECT_GE(objects.size(), 3u);
  EXPECT_LE(objects.size(), 6u);
  for (const auto& o : objects) EXPECT_GT(o["height_m"].get<double>(), 0.0) << o.dump();
  EXPECT_GT(doc["points"]["finite"].get<int>(), 1000);
  EXPECT_TRUE(fs::exists(pcd));
  const ToolRun bad = run("camera render --kind cluter --json");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.out.find("or clutter"), std::string::npos) << bad.out;
}

TEST_F(CgraspCli, GrabWithoutAnXtionSaysSoQuickly) {
  const ToolRun r = run("camera grab --json");
  EXPECT_EQ(r.exit_code, 10) << r.err;  // unavailable: no device, or a build without OpenNI2
  expect_json_error(r, "unavailable");
}

// Hostile input (issue 16): each case a clear error naming its input and cause, no crash.

// A usage error (exit 2) whose stderr holds every one of `needles`.
void expect_usage_error(const ToolRun& r, std::initializer_list<const char*> needles) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const char* needle : needles) EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " not in: " << r.err;
}

// A typed error with its exit code whose stderr holds `needle`.
void expect_error(const ToolRun& r, int exit_code, const std::string& needle) {
  EXPECT_EQ(r.exit_code, exit_code) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " not in: " << r.err;
}

TEST_F(CgraspCli, UnknownSubcommandIsNamedAsSuch) {
  expect_usage_error(run("grap"), {"unknown subcommand 'grap' of 'cgrasp'", "grasp"});
  expect_usage_error(run("world integrat x.pcd"), {"unknown subcommand 'integrat' of 'world'", "integrate"});
}

// A case of tests/apps/hostile_inputs.py: with a required argument also missing, the unknown
// option is named (CLI11 alone names only the missing argument).
TEST_F(CgraspCli, UnknownOptionIsNamedBeforeAMissingArgument) {
  expect_usage_error(run("grasp --no-such-option"), {"unknown option '--no-such-option' of 'grasp'"});
  expect_usage_error(run("plan mbm --bogus=3"), {"unknown option '--bogus' of 'mbm'"});
  expect_usage_error(run("world integrate --resolution -1"), {"--resolution: '-1' is outside [0.001, 1]"});
}

TEST_F(CgraspCli, PlanMbmNamesAMissingFamilyAndTheRobotItLooksForBesideIt) {
  expect_error(run("plan mbm /no/such/family"), 7, "/no/such/family: no such directory (a MotionBenchMaker family");
  const fs::path family = dir_ / "family";
  fs::create_directories(family);
  expect_error(run("plan mbm '" + family.string() + "'"), 7,
               (dir_ / "ur5_robotiq85.urdf").string() + ": no such file (URDF) (the robot beside the family");
}

TEST_F(CgraspCli, WorldIntegrateResolutionMinusOneOrNanIsRefused) {
  const fs::path file = write_pcd("p.pcd", "0 0 1\n", 1);
  expect_usage_error(run("world integrate '" + file.string() + "' --resolution -1"),
                     {"--resolution: '-1' is outside [0.001, 1]"});
  expect_usage_error(run("world integrate '" + file.string() + "' --resolution nan"),
                     {"--resolution: 'nan' is not a finite number"});
}

TEST_F(CgraspCli, GripperCloseObjectWidthAndTimeoutOutOfRangeAreRefused) {
  for (const char* width : {"-1", "1e30"}) {
    expect_usage_error(run(std::string("gripper close --bus virtual --object-width ") + width),
                       {"--object-width: '", "' is outside [0, 1]"});
  }
  expect_usage_error(run("gripper close --bus virtual --object-width nan"),
                     {"--object-width: 'nan' is not a finite number"});
  for (const char* timeout : {"-1", "0"}) {
    expect_usage_error(run(std::string("gripper close --bus virtual --timeout-s ") + timeout),
                       {"--timeout-s: '", "' is outside [0.01, 3600]"});
  }
  expect_usage_error(run("gripper close --bus virtual --timeout-s nan"), {"--timeout-s: 'nan' is not a finite number"});
}

TEST_F(CgraspCli, UrSimDurationMinusOneOrNanIsRefusedNotForever) {
  expect_usage_error(run("ur sim --duration -1"), {"--duration: '-1' is outside [0, 10000000]"});
  expect_usage_error(run("ur sim --duration nan"), {"--duration: 'nan' is not a finite number"});
}

TEST_F(CgraspCli, GraspBudget1e13MsIsRefusedNotOverflowed) {
  const fs::path file = write_pcd("p.pcd", "0 0 1\n", 1);
  expect_usage_error(run("grasp '" + file.string() + "' --budget-ms 1e13"),
                     {"--budget-ms: '1e13' is outside [0.001, 3600000]"});
}

TEST_F(CgraspCli, PlanFrom1e999IsOutOfRangeNotNotANumber) {
  const ToolRun r = run("plan --from 1e999,0,0,0,0,0 --to 0,0,0,0,0,0");
  expect_error(r, 3, "--from: '1e999' is out of a double's range");
  expect_error(run("plan --from 1e300,0,0,0,0,0 --to 0,0,0,0,0,0"), 3, "--from: '1e300' is outside [-12.566");
}

TEST_F(CgraspCli, MaxPointsPerFrameNear2To64IsAConfigErrorNotAnAbort) {
  const fs::path file = write_pcd("p.pcd", "0 0 1\n", 1);
  for (const char* key : {"max_points_per_frame", "max_robot_shapes"}) {
    const fs::path config = write("world.yaml", std::string(key) + ": 18446744073709551615\n");
    const ToolRun r = run("world integrate '" + file.string() + "' --config '" + config.string() + "'");
    expect_error(r, 9, "world.yaml:1:");
    EXPECT_NE(r.err.find(std::string("key '") + key + "': 18446744073709551615 is outside ["), std::string::npos)
        << r.err;
  }
}

TEST_F(CgraspCli, PickCellWorldSectionMaxPointsNear2To64IsAConfigError) {
  const fs::path cell =
      write("cell.yaml",
            "robot_file: r.yaml\ngrasp_config_file: g.yaml\ngripper_file: h.yaml\n"
            "home_q_rad: [0, 0, 0, 0, 0, 0]\nworld:\n  max_points_per_frame: 18446744073709551615\npick: {}\n");
  expect_error(run("pick --config '" + cell.string() + "'"), 9,
               "cell.yaml:6:25: key 'world.max_points_per_frame': 18446744073709551615 is outside [1, 4194304]");
}

TEST_F(CgraspCli, PickCellHomeQ1e300IsRefusedWhereItIsRead) {
  const fs::path cell = write("cell.yaml",
                              "robot_file: r.yaml\ngrasp_config_file: g.yaml\ngripper_file: h.yaml\n"
                              "home_q_rad: [1e300, 0, 0, 0, 0, 0]\nworld: {}\npick: {}\n");
  expect_error(run("pick --config '" + cell.string() + "'"), 9,
               "cell.yaml:4:13: key 'home_q_rad': element 0: 1e300 is outside [-6.28318531, 6.28318531]");
}

TEST_F(CgraspCli, PickCellRobotFileDevZeroIsNotARegularFile) {
  const std::string src = CGRASP_SOURCE_DIR;
  const fs::path cell = write("cell.yaml", "robot_file: /dev/zero\ngrasp_config_file: " + src +
                                               "/grasp/config/grasp_default.yaml\n"
                                               "gripper_file: " +
                                               src +
                                               "/grasp/grippers/robotiq_2f85.yaml\n"
                                               "home_q_rad: [0, 0, 0, 0, 0, 0]\nworld: {}\npick: {}\n");
  expect_error(run("pick --config '" + cell.string() + "'"), 8, "/dev/zero: not a regular file (YAML config)");
}

TEST_F(CgraspCli, GraspGripperDevZeroIsNotARegularFile) {
  const fs::path file = write_pcd("p.pcd", "0 0 1\n", 1);
  expect_error(run("grasp '" + file.string() + "' --gripper /dev/zero"), 8,
               "/dev/zero: not a regular file (YAML config)");
}

TEST_F(CgraspCli, PlanPlotDevZeroIsNotARegularFile) {
  expect_error(run("plan plot /dev/zero --out '" + (dir_ / "plots").string() + "'"), 8,
               "/dev/zero: not a regular file (OMPL benchmark log)");
}

TEST_F(CgraspCli, GripperR1Around2e19IsRefusedNotAnInfiniteGrasp) {
  const std::string src = CGRASP_SOURCE_DIR;
  std::ifstream in(src + "/grasp/grippers/robotiq_2f85.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("r1_m: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "r1_m: 2e19");
  const fs::path gripper = write("gripper.yaml", text);
  const fs::path file = write_pcd("p.pcd", "0 0 1\n", 1);
  expect_error(run("grasp '" + file.string() + "' --gripper '" + gripper.string() + "'"), 9,
               "key 'c_shape.r1_m': 2e19 is outside [0.001, 1]");
}

TEST_F(CgraspCli, TinyVoxelIsNamedNotAPointTooFar) {
  const std::string src = CGRASP_SOURCE_DIR;
  const fs::path file = write_pcd("p.pcd", "0 0 1\n", 1);
  for (const char* key : {"voxel_m: 0.004", "candidate_voxel_m: 0.010"}) {
    std::ifstream in(src + "/grasp/config/grasp_default.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    const std::string name = std::string(key).substr(0, std::string(key).find(':'));
    text.replace(at, std::string(key).size(), name + ": 1e-9");
    const std::size_t g = text.find("gripper_file: ");
    text.replace(g, text.find('\n', g) - g, "gripper_file: " + src + "/grasp/grippers/robotiq_2f85.yaml");
    const fs::path config = write("grasp.yaml", text);
    expect_error(run("grasp '" + file.string() + "' --config '" + config.string() + "'"), 9,
                 name + "': 1e-9 is outside [0.0001, ");
  }
}

TEST_F(CgraspCli, DuplicatedYamlKeyNamesBothLines) {
  const fs::path gripper = write("gripper.yaml", "name: a\nsource: b\nname: c\n");
  const fs::path file = write_pcd("p.pcd", "0 0 1\n", 1);
  expect_error(run("grasp '" + file.string() + "' --gripper '" + gripper.string() + "'"), 9,
               "gripper.yaml:3:1: key 'name': given twice (lines 1 and 3)");
}

TEST_F(CgraspCli, InfinitePointsAreCountedApartFromNan) {
  const fs::path file = write_pcd("p.pcd", "0 0 1\ninf 0 1\n0 -inf 1\nnan nan nan\n", 4);
  const ToolRun r = run("world integrate '" + file.string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  ASSERT_FALSE(doc.is_discarded()) << r.out;
  EXPECT_EQ(doc["frames"][0].value("nan", -1), 1) << r.out;
  EXPECT_EQ(doc["frames"][0].value("infinite", -1), 2) << r.out;
}

TEST_F(CgraspCli, CloudOf1e30CoordinatesIsNamedNotTheOctree) {
  const fs::path file = write_pcd("far.pcd", "1e30 1e30 1e30\n1e30 1e30 1.1e30\n", 2);
  const ToolRun r = run("pick --cloud '" + file.string() + "'");
  expect_error(r, 3, "far.pcd: the cloud's centroid (1e+30, 1e+30, 1.05e+30) m lies beyond 100 m of its camera");
  EXPECT_EQ(r.err.find("octree"), std::string::npos) << r.err;
}

}  // namespace
