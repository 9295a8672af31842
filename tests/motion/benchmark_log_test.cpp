// Reading OMPL benchmark logs back: a round trip through run_comparison's own log, a log with
// every section of the format (blocks, enums, progress data, approximate and unsolved runs)
// and its plots, MoveIt's property names, merging per scene, and typed errors naming the line
// of a malformed log.
#include "cgrasp/motion/benchmark_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "cgrasp/motion/benchmark_plots.hpp"

// LeakSanitizer's built-in suppressions of this binary: fontconfig, which cairo asks for the
// plots' font, keeps a few hundred bytes of its configuration until exit (Debian's library,
// not cgrasp's code; tests/sanitizers/lsan_suppressions.txt covers OMPL's the same way).
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }

namespace cgrasp::motion {
namespace {

namespace fs = std::filesystem;

const fs::path kRobots = CGRASP_MOTION_ROBOTS_DIR;

// A folder of this test process (ctest runs tests of the release and ASan builds at once).
class BenchmarkLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cgrasp_benchmark_log_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = dir_ / name;
    std::ofstream(file) << text;
    return file;
  }

  fs::path dir_;
};

// 1-based number of the first line that contains `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// OMPL's layout with every section; "1 planners" inside the setup block must not count.
const std::string kLog = R"(OMPL version 1.5.2
Experiment narrow
1 experiment properties
note = written by the test
Running on testhost
Starting at 2026-12-13T04:22:34.000000
<<<|
Properties of the state space 'RealVectorSpace0'
1 planners
|>>>
<<<|
CPU(s): 2
|>>>
42 is the random seed
3 seconds per run
4096 MB per run
3 runs per planner
1.5 seconds spent to collect the data
1 enum type
status|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|Approximate solution|Exact solution|Crash|Unknown status
2 planners
geometric_BiTRRT
2 common properties
range = 1.00776
temp_change_factor = 0.1
5 properties for each run
approximate solution BOOLEAN
simplified solution length REAL
solution length REAL
solved BOOLEAN
time REAL
3 runs
0; 6.5; 17.25; 1; 0.0125; 
; ; ; 0; 3.01; 
1; 9; 20; 1; 3.02; 
.
geometric_SST
0 common properties
4 properties for each run
solution length REAL
solved BOOLEAN
status ENUM
time REAL
2 runs
12.5; 1; 6; 0.5; 
; 0; 5; inf; 
2 progress properties for each run
best cost REAL
iterations INTEGER
2 runs
0.1,1,;0.2,2,;
0.1,1,;
.
)";

TEST_F(BenchmarkLogTest, ReadsEverySectionOfTheFormat) {
  const fs::path file = write("every.log", kLog);
  auto r = read_benchmark_log(file);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->scene, "narrow");
  EXPECT_EQ(r->log_file, file);
  ASSERT_EQ(r->planners.size(), 2u);

  const PlannerRuns& bitrrt = r->planners[0];
  EXPECT_EQ(bitrrt.planner, "BiTRRT");  // without OMPL's "geometric_"
  // Run 3 is approximate: solved and approximate both set is not an exact solution.
  EXPECT_EQ(bitrrt.solved, (std::vector<bool>{true, false, false}));
  EXPECT_EQ(bitrrt.time_s, (std::vector<double>{0.0125, 3.01, 3.02}));
  EXPECT_EQ(bitrrt.length_rad, std::vector<double>{17.25});
  EXPECT_EQ(bitrrt.simplified_length_rad, std::vector<double>{6.5});
  EXPECT_NEAR(bitrrt.solved_percent(), 100.0 / 3.0, 1e-12);

  const PlannerRuns& sst = r->planners[1];
  EXPECT_EQ(sst.planner, "SST");
  EXPECT_EQ(sst.solved, (std::vector<bool>{true, false}));
  ASSERT_EQ(sst.time_s.size(), 2u);
  EXPECT_EQ(sst.time_s[0], 0.5);
  EXPECT_TRUE(std::isinf(sst.time_s[1]));  // OMPL prints inf; it stays a number
  EXPECT_EQ(sst.length_rad, std::vector<double>{12.5});
  EXPECT_TRUE(sst.simplified_length_rad.empty());  // no such property in its log
}

// The plots of a log read back, with its inf time and a planner without a simplified length.
TEST_F(BenchmarkLogTest, PlotsALogReadBack) {
  auto r = read_benchmark_log(write("every.log", kLog));
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const lib::Status plots = write_comparison_plots(*r, dir_);
  ASSERT_TRUE(plots.ok()) << plots.to_string();
  for (const char* kind : {"solved", "time", "length"}) {
    const fs::path png = dir_ / (std::string("narrow_") + kind + ".png");
    std::ifstream in(png, std::ios::binary);
    std::string magic(8, '\0');
    in.read(magic.data(), 8);
    EXPECT_EQ(magic, "\x89PNG\r\n\x1a\n") << png;
    EXPECT_GT(fs::file_size(png), 1000u) << png;
  }
}

TEST_F(BenchmarkLogTest, ReadsMoveItPropertyNamesAndBooleans) {
  const std::string log = R"(MoveIt version 1.1.11
Experiment pick_shelf
Running on testhost
Starting at 2026-12-13T04:22:34
<<<|
Motion plan request:
|>>>
<<<|
|>>>
5 seconds per run
2.5 seconds spent to collect the data
1 planners
ompl_RRTConnect
0 common properties
4 properties for each run
path_plan_length REAL
path_simplify_length REAL
solved BOOLEAN
time REAL
2 runs
8.5; 4.25; true; 0.25; 
; ; false; 5; 
.
)";
  auto r = read_benchmark_log(write("moveit.log", log));
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->scene, "pick_shelf");
  ASSERT_EQ(r->planners.size(), 1u);
  EXPECT_EQ(r->planners[0].planner, "ompl_RRTConnect");
  EXPECT_EQ(r->planners[0].solved, (std::vector<bool>{true, false}));
  EXPECT_EQ(r->planners[0].time_s, (std::vector<double>{0.25, 5.0}));
  EXPECT_EQ(r->planners[0].length_rad, std::vector<double>{8.5});
  EXPECT_EQ(r->planners[0].simplified_length_rad, std::vector<double>{4.25});
}

// The log OMPL itself writes for run_comparison gives back the runs run_comparison returned.
TEST_F(BenchmarkLogTest, RoundTripThroughRunComparison) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto robot = RobotModel::from_yaml(kRobots / "ur5.yaml");
  auto model = CollisionModel::from_yaml(kRobots / "ur5.yaml");
  ASSERT_TRUE(robot.ok() && model.ok());
  auto scene = make_comparison_scene("long", *robot, *model, 0.02);
  ASSERT_TRUE(scene.ok()) << scene.status().to_string();
  ComparisonConfig config;
  // SST finds no exact solution of the long sweep within 0.2 s (0 of 30 in 3 s in the
  // comparison): its runs are approximate ones, which the log marks unsolved.
  config.planners = {"BiTRRT", "RRTConnect", "SST"};
  config.runs = 3;
  config.time_limit_s = 0.2;
  config.plain_fcl_baseline = false;
  auto ran = run_comparison(*scene, *robot, config, dir_);
  ASSERT_TRUE(ran.ok()) << ran.status().to_string();
  ASSERT_EQ(ran->planners.size(), 3u);

  auto read = read_benchmark_log(ran->log_file);
  ASSERT_TRUE(read.ok()) << read.status().to_string();
  EXPECT_EQ(read->scene, "long");
  ASSERT_EQ(read->planners.size(), ran->planners.size());
  std::size_t solved_runs = 0;
  for (std::size_t i = 0; i < ran->planners.size(); ++i) {
    const PlannerRuns& a = ran->planners[i];
    const PlannerRuns& b = read->planners[i];
    SCOPED_TRACE(a.planner);
    EXPECT_EQ(b.planner, a.planner);
    EXPECT_EQ(b.solved, a.solved);
    ASSERT_EQ(b.time_s.size(), 3u);
    // Both sides parse the same printed strings (Benchmark's recorded run properties), so the
    // values are equal, not only within the 6 digits OMPL prints.
    EXPECT_EQ(b.time_s, a.time_s);
    EXPECT_EQ(b.length_rad, a.length_rad);
    EXPECT_EQ(b.simplified_length_rad, a.simplified_length_rad);
    for (const double t : b.time_s) EXPECT_GT(t, 0.0);
    solved_runs += static_cast<std::size_t>(std::count(b.solved.begin(), b.solved.end(), true));
  }
  EXPECT_GT(solved_runs, 0u) << "neither BiTRRT nor RRTConnect solved the long sweep in 0.2 s";
  EXPECT_EQ(read->planners[2].planner, "SST");
  EXPECT_EQ(std::count(read->planners[2].solved.begin(), read->planners[2].solved.end(), true), 0);
}

ComparisonResult experiment(const std::string& scene, std::initializer_list<const char*> planners) {
  ComparisonResult r;
  r.scene = scene;
  r.log_file = scene + ".log";
  for (const char* p : planners) {
    PlannerRuns runs;
    runs.planner = p;
    runs.time_s = {0.001};
    r.planners.push_back(runs);
  }
  return r;
}

std::vector<std::string> names(const ComparisonResult& r) {
  std::vector<std::string> out;
  for (const PlannerRuns& p : r.planners) out.push_back(p.planner);
  return out;
}

// The isolated comparison's logs: one per planner and scene, the baseline's experiment named
// "<scene>_plainFCL"; an experiment that only looks like a suffix stays a scene of its own.
TEST_F(BenchmarkLogTest, MergesLogsPerSceneWithBaselineSuffixes) {
  const auto scenes =
      merge_benchmark_logs({experiment("narrow", {"BiTRRT"}), experiment("long", {"BiTRRT"}),
                            experiment("narrow_plainFCL", {"BiTRRT"}), experiment("narrow", {"RRTConnect", "EST"}),
                            experiment("table_pick", {"RRT"}), experiment("long_plainFCL", {"BiTRRT"})});
  ASSERT_EQ(scenes.size(), 3u);
  EXPECT_EQ(scenes[0].scene, "narrow");
  EXPECT_EQ(names(scenes[0]), (std::vector<std::string>{"BiTRRT", "BiTRRT_plainFCL", "RRTConnect", "EST"}));
  EXPECT_EQ(scenes[0].log_file, "narrow.log");
  EXPECT_EQ(scenes[1].scene, "long");
  EXPECT_EQ(names(scenes[1]), (std::vector<std::string>{"BiTRRT", "BiTRRT_plainFCL"}));
  EXPECT_EQ(scenes[2].scene, "table_pick");  // no "table" experiment among the logs
  EXPECT_EQ(names(scenes[2]), std::vector<std::string>{"RRT"});
  EXPECT_EQ(scenes[0].planners[1].time_s, std::vector<double>{0.001});  // runs move along
}

TEST_F(BenchmarkLogTest, MissingFileIsNotFound) {
  auto r = read_benchmark_log(dir_ / "no_such.log");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), lib::ErrorCode::kNotFound);
  EXPECT_NE(r.status().message().find("no_such.log"), std::string_view::npos);
}

// A malformed log: kParseError naming the file and the line where it goes wrong.
struct Malformed {
  const char* what;
  std::string text;
  int line;
  const char* says;
};

TEST_F(BenchmarkLogTest, MalformedLogsNameTheLine) {
  const std::string cut = kLog.substr(0, kLog.find("1; 9; 20"));
  const int last_line = static_cast<int>(std::count(cut.begin(), cut.end(), '\n'));
  const Malformed cases[] = {
      {"truncated in the runs", cut, last_line, "truncated"},
      {"run count too large", replaced(kLog, "3 runs\n", "4 runs\n"), line_of(kLog, ".\ngeometric_SST"), "run 4 of 4"},
      {"run count too small", replaced(kLog, "3 runs\n", "2 runs\n"), line_of(kLog, "1; 9; 20"), "expected '.'"},
      {"planner count too small", replaced(kLog, "2 planners", "1 planners"), line_of(kLog, "geometric_SST"),
       "planner count too small"},
      {"planner count too large", replaced(kLog, "2 planners", "3 planners"), line_of(kLog, "0.1,1,;\n.") + 1,
       "planner 3 of 3"},
      {"not a number", replaced(kLog, "3.01", "fast"), line_of(kLog, "3.01"),
       "'fast' is not a REAL value of 'time REAL'"},
      {"time NaN", replaced(kLog, "3.01", "nan"), line_of(kLog, "3.01"),
       "run 2: time 'nan' is not a duration (>= 0 s)"},
      {"time negative", replaced(kLog, "3.01", "-3.01"), line_of(kLog, "3.01"), "time '-3.01' is not a duration"},
      {"not a boolean", replaced(kLog, "0; 6.5", "2; 6.5"), line_of(kLog, "0; 6.5"), "approximate solution BOOLEAN"},
      {"a value short", replaced(kLog, "0; 6.5; 17.25; 1; 0.0125; ", "0; 6.5; 17.25; 1; "), line_of(kLog, "0; 6.5"),
       "has 4 values, expected 5"},
      {"count not a number", replaced(kLog, "2 runs\n12.5", "two runs\n12.5"), line_of(kLog, "2 runs\n12.5"),
       "expected 'N runs'"},
      {"no time property", replaced(kLog, "time REAL\n3 runs", "iterations INTEGER\n3 runs"),
       line_of(kLog, "5 properties for each run"), "no 'time REAL'"},
      {"no experiment line", replaced(kLog, "Experiment narrow\n", ""), line_of(kLog, "2 planners") - 1,
       "no 'Experiment NAME'"},
      {"unterminated block", kLog.substr(0, kLog.find("|>>>")), line_of(kLog, "|>>>") - 1, "no '|>>>'"},
  };
  for (const Malformed& c : cases) {
    SCOPED_TRACE(c.what);
    const fs::path file = write("bad.log", c.text);
    auto r = read_benchmark_log(file);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), lib::ErrorCode::kParseError);
    const std::string message(r.status().message());
    EXPECT_EQ(message.rfind(file.string() + ":" + std::to_string(c.line) + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << message;
  }
}

TEST(PlotFileStem, KeepsPlainNamesAndTurnsPathsIntoOneFileName) {
  EXPECT_EQ(plot_file_stem("narrow"), "narrow");
  EXPECT_EQ(plot_file_stem("table_pick-2.v1"), "table_pick-2.v1");
  EXPECT_EQ(plot_file_stem("../../x"), "_._.__x");  // never two dots in a row
  EXPECT_EQ(plot_file_stem("/etc/cron.d/evil"), "_etc_cron.d_evil");
  EXPECT_EQ(plot_file_stem(".hidden"), "_hidden");
  EXPECT_EQ(plot_file_stem(""), "scene");
  EXPECT_EQ(plot_file_stem(std::string(300, 'a')).size(), 96u);
}

// An experiment name that is a path (absolute or with ..) still plots inside --out.
TEST_F(BenchmarkLogTest, PlotOfAnExperimentNamedLikeAPathStaysInsideTheOutputFolder) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  for (const std::string& name : {std::string("../escaped"), (dir_ / "absolute").string()}) {
    auto r = read_benchmark_log(write("path.log", replaced(kLog, "Experiment narrow", "Experiment " + name)));
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    EXPECT_EQ(r->scene, name);
    const lib::Status plots = write_comparison_plots(*r, out);
    ASSERT_TRUE(plots.ok()) << plots.to_string();
    EXPECT_TRUE(fs::exists(out / (plot_file_stem(name) + "_solved.png"))) << plot_file_stem(name);
  }
  EXPECT_FALSE(fs::exists(dir_ / "escaped_solved.png"));
  EXPECT_FALSE(fs::exists(dir_ / "absolute_solved.png"));
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir_)) files += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 7u) << "path.log and 2 x 3 plots in out/";
}

TEST(BenchmarkLogFile, DevZeroIsNotARegularFile) {
  auto r = read_benchmark_log("/dev/zero");
  ASSERT_EQ(r.status().code(), lib::ErrorCode::kIoError);
  EXPECT_EQ(r.status().message(), "/dev/zero: not a regular file (OMPL benchmark log)");
}

}  // namespace
}  // namespace cgrasp::motion
