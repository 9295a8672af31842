// Runs the built `cgrasp` tool as a user would and checks what the issues promise of it: a
// typed error kind and its exit code for bad input (apps/cgrasp/cli_output.cpp), one JSON
// document on stdout with --json, the error on stderr, and no crash.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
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
    dir_ = fs::temp_directory_path() /
           ("cgrasp_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The tool with `args` (already shell-quoted where needed); a signal counts as exit 128+n.
  ToolRun run(const std::string& args) const {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string command =
        std::string(CGRASP_TOOL_LAUNCHER) + "'" + CGRASP_TOOL + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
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
  const fs::path file = write("truncated.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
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

TEST_F(CgraspCli, NanCameraPositionIsAnInvalidArgument) {
  std::string points;
  for (int i = 0; i < 200; ++i) points += std::to_string(0.001 * i) + " 0.01 0.8\n";
  const fs::path file = write_pcd("line.pcd", points, 200);
  const ToolRun r = run("grasp '" + file.string() + "' --camera nan 0 0 --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  expect_json_error(r, "invalid_argument");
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
  EXPECT_NE(nlohmann::json::parse(r.out, nullptr, false).value("error", "").find("--camera"), std::string::npos) << r.out;
  const ToolRun given = run("grasp '" + can.string() + "' --camera 0 0 -0.5 --budget-ms 20000 --json");
  EXPECT_EQ(given.exit_code, 0) << given.err;
}

TEST_F(CgraspCli, GrabWithoutAnXtionSaysSoQuickly) {
  const ToolRun r = run("camera grab --json");
  EXPECT_EQ(r.exit_code, 10) << r.err;  // unavailable: no device, or a build without OpenNI2
  expect_json_error(r, "unavailable");
}

}  // namespace
