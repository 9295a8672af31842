#include "cgrasp/lib/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace cgrasp::lib {
namespace {

struct Limits {
  double max_width_m = 0.0;
  std::uint32_t max_candidates = 0;
};
struct GripperSketch {
  std::string name;
  double r1_m = 0.0;
  double r2_m = 0.0;
  bool underactuated = false;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  Limits limits;
};

Status parse(ConfigReader& r, GripperSketch& g) {
  r.required("name", g.name)
      .required("r1_m", g.r1_m)
      .check(g.r1_m > 0.0, "r1_m", "must be > 0")
      .required("r2_m", g.r2_m)
      .check(g.r2_m > g.r1_m, "r2_m", "must be larger than r1_m")
      .optional("underactuated", g.underactuated)
      .optional("offset_m", g.offset_m)
      .section("limits", [&](ConfigReader& s) {
        s.required("max_width_m", g.limits.max_width_m).required("max_candidates", g.limits.max_candidates);
      });
  return r.finish();
}

Status parse_text(const std::string& text, GripperSketch& g) {
  auto r = ConfigReader::from_string(text, "gripper.yaml");
  if (!r.ok()) return r.status();
  return parse(*r, g);
}

const char* kGood = R"(name: fetch
r1_m: 0.05
r2_m: 0.09
underactuated: true
offset_m: [0, 0, 0.12]
limits:
  max_width_m: 0.12
  max_candidates: 4096
)";

TEST(Config, ReadsAWellFormedFile) {
  GripperSketch g;
  const Status s = parse_text(kGood, g);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(g.name, "fetch");
  EXPECT_DOUBLE_EQ(g.r1_m, 0.05);
  EXPECT_TRUE(g.underactuated);
  EXPECT_DOUBLE_EQ(g.offset_m.z(), 0.12);
  EXPECT_EQ(g.limits.max_candidates, 4096u);
}

TEST(Config, WrongTypeNamesFileKeyLineAndReason) {
  GripperSketch g;
  const Status s = parse_text("name: fetch\nr1_m: wide\nr2_m: 0.09\nlimits: {max_width_m: 1, max_candidates: 1}\n", g);
  EXPECT_EQ(s.code(), ErrorCode::kParseError);
  EXPECT_EQ(s.message(), "gripper.yaml:2:7: key 'r1_m': expected a number, got 'wide'");
}

TEST(Config, MissingKeyNamesFileAndKey) {
  GripperSketch g;
  const Status s = parse_text("name: fetch\nr1_m: 0.05\nr2_m: 0.09\nlimits:\n  max_width_m: 0.1\n", g);
  EXPECT_EQ(s.message(), "gripper.yaml: key 'limits.max_candidates': required key is missing");
}

TEST(Config, UnknownKeyNamesFileKeyAndKnownKeys) {
  GripperSketch g;
  const std::string text = std::string(kGood) + "r3_m: 0.2\n";
  const Status s = parse_text(text, g);
  EXPECT_EQ(s.code(), ErrorCode::kParseError);
  const std::string m(s.message());
  EXPECT_NE(m.find("gripper.yaml:9:1: key 'r3_m': unknown key"), std::string::npos) << m;
  EXPECT_NE(m.find("r1_m"), std::string::npos) << m;
}

TEST(Config, UnknownKeyInsideASection) {
  GripperSketch g;
  std::string text = kGood;
  text += "";
  text.replace(text.find("  max_candidates"), 0, "  speed: 3\n");
  const Status s = parse_text(text, g);
  EXPECT_NE(std::string(s.message()).find("key 'limits.speed': unknown key"), std::string::npos) << s.to_string();
}

TEST(Config, ValidationFailureNamesTheKey) {
  GripperSketch g;
  std::string text = kGood;
  text.replace(text.find("r1_m: 0.05"), 10, "r1_m: -1");
  const Status s = parse_text(text, g);
  EXPECT_EQ(s.message(), "gripper.yaml:2:7: key 'r1_m': must be > 0");
}

TEST(Config, NegativeUnsignedAndNonFiniteAreRejected) {
  GripperSketch g;
  std::string text = kGood;
  text.replace(text.find("4096"), 4, "-5");
  EXPECT_NE(std::string(parse_text(text, g).message()).find("non-negative"), std::string::npos);
  text = kGood;
  text.replace(text.find("0.09"), 4, ".nan");
  EXPECT_NE(std::string(parse_text(text, g).message()).find("key 'r2_m'"), std::string::npos);
}

TEST(Config, WrongLengthVector) {
  GripperSketch g;
  std::string text = kGood;
  text.replace(text.find("[0, 0, 0.12]"), 12, "[0, 0]");
  EXPECT_NE(std::string(parse_text(text, g).message()).find("expected a list of 3 numbers"), std::string::npos);
}

TEST(Config, BrokenYamlGivesLineAndColumn) {
  auto r = ConfigReader::from_string("name: [unclosed\n", "bad.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
  EXPECT_EQ(std::string(r.status().message()).rfind("bad.yaml:", 0), 0u) << r.status().to_string();
}

TEST(Config, MissingFileIsNotFoundAndRealFileIsNamed) {
  auto missing = ConfigReader::from_file("/nonexistent/gripper.yaml");
  EXPECT_EQ(missing.status().code(), ErrorCode::kNotFound);
  EXPECT_NE(std::string(missing.status().message()).find("/nonexistent/gripper.yaml"), std::string::npos);

  const auto path = std::filesystem::temp_directory_path() / "cgrasp_config_test.yaml";
  std::ofstream(path) << "name: fetch\nr1_m: 0.05\nr2_m: 0.01\nlimits: {max_width_m: 1, max_candidates: 1}\n";
  auto r = ConfigReader::from_file(path);
  ASSERT_TRUE(r.ok());
  GripperSketch g;
  const Status s = parse(*r, g);
  EXPECT_EQ(std::string(s.message()), path.string() + ":3:7: key 'r2_m': must be larger than r1_m");
  std::filesystem::remove(path);
}

TEST(Config, ListOfMaps) {
  auto r =
      ConfigReader::from_string("links:\n  - {name: a, radius_m: 0.1}\n  - {name: b, radius: 0.2}\n", "robot.yaml");
  ASSERT_TRUE(r.ok());
  std::vector<double> radii;
  r->list("links", [&](ConfigReader& link, std::size_t) {
    std::string name;
    double radius = 0;
    link.required("name", name).required("radius_m", radius);
    radii.push_back(radius);
  });
  const Status s = r->finish();
  EXPECT_NE(std::string(s.message()).find("key 'links[1].radius_m': required key is missing"), std::string::npos)
      << s.to_string();
}

TEST(Config, NumberOutsideItsRangeNamesFileLineKeyValueAndRange) {
  auto r = ConfigReader::from_string("r1_m: 2e19\n", "gripper.yaml");
  ASSERT_TRUE(r.ok());
  double r1_m = 0.05;
  r->required_in("r1_m", r1_m, 0.001, 1.0);
  EXPECT_EQ(r->finish().message(), "gripper.yaml:1:7: key 'r1_m': 2e19 is outside [0.001, 1]");
  EXPECT_DOUBLE_EQ(r1_m, 0.05);  // out is untouched on an error
}

TEST(Config, IntegerNear2To64IsOutsideItsRangeNotAnAllocation) {
  auto r = ConfigReader::from_string("max_points_per_frame: 18446744073709551615\n", "world.yaml");
  ASSERT_TRUE(r.ok());
  std::uint64_t max_points = 1;
  r->optional_in("max_points_per_frame", max_points, std::uint64_t{1}, std::uint64_t{10'000'000});
  EXPECT_EQ(r->finish().message(),
            "world.yaml:1:23: key 'max_points_per_frame': 18446744073709551615 is outside [1, 10000000]");
}

TEST(Config, ListElementOutsideItsRangeIsNamedByIndex) {
  auto r = ConfigReader::from_string("home_q_rad: [0, 1e300, 0]\n", "cell.yaml");
  ASSERT_TRUE(r.ok());
  std::array<double, 3> q{};
  r->required_in("home_q_rad", q, -6.3, 6.3);
  EXPECT_EQ(r->finish().message(), "cell.yaml:1:13: key 'home_q_rad': element 1: 1e300 is outside [-6.3, 6.3]");
  std::vector<double> v;
  auto r2 = ConfigReader::from_string("d: [0.1, -1]\n", "cell.yaml");
  r2->required_in("d", v, 0.0, 1.0);
  EXPECT_EQ(r2->finish().message(), "cell.yaml:1:4: key 'd': element 1: -1 is outside [0, 1]");
}

TEST(Config, NumberInsideItsRangeIsRead) {
  auto r = ConfigReader::from_string("n: 7\nx: 0.5\n", "a.yaml");
  int n = 0;
  double x = 0.0;
  r->required_in("n", n, 1, 10).required_in("x", x, 0.0, 1.0);
  ASSERT_TRUE(r->finish().ok());
  EXPECT_EQ(n, 7);
  EXPECT_DOUBLE_EQ(x, 0.5);
}

TEST(Config, DuplicateKeyNamesBothLines) {
  auto r = ConfigReader::from_string("name: a\nlimits:\n  w: 1\n  w: 2\n", "gripper.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
  EXPECT_EQ(r.status().message(), "gripper.yaml:4:3: key 'limits.w': given twice (lines 3 and 4)");
  auto top = ConfigReader::from_string("a: 1\nb: 2\na: 3\n", "x.yaml");
  ASSERT_FALSE(top.ok());
  EXPECT_EQ(top.status().message(), "x.yaml:3:1: key 'a': given twice (lines 1 and 3)");
  auto listed = ConfigReader::from_string("pick:\n  items:\n    - {n: 1}\n    - {n: 1, n: 2}\n", "cell.yaml");
  ASSERT_FALSE(listed.ok());
  EXPECT_EQ(listed.status().message(), "cell.yaml:4:14: key 'pick.items[1].n': given twice (lines 4 and 4)");
}

TEST(Config, SecondDocumentIsRefusedWhereItStarts) {
  auto r = ConfigReader::from_string("a: 1\n---\na: 2\n", "two.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
  EXPECT_EQ(r.status().message(), "two.yaml:2:1: a second YAML document starts here ('---'); the file must hold one");
}

// yaml-cpp reads a ',' at the document level as an endless stream of empty documents (found by
// fuzz_config_readers: it filled gigabytes before it was refused).
TEST(Config, CommaOutsideAFlowCollectionIsRefusedNotLoopedOn) {
  for (const char* text : {",", ",name: x\n", "a: 1\n...\n,\n"}) {
    auto r = ConfigReader::from_string(text, "comma.yaml");
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
    EXPECT_NE(std::string(r.status().message()).find("',' outside a flow collection"), std::string::npos)
        << r.status().to_string();
  }
  auto doc = load_one_yaml_document(",", "comma.yaml");
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().message(), "comma.yaml:1:1: ',' outside a flow collection ([...] or {...})");
  auto empty = load_one_yaml_document("", "empty.yaml");
  ASSERT_TRUE(empty.ok()) << empty.status().to_string();
  EXPECT_TRUE(empty->IsNull());
}

TEST(Config, NestingPastTheParsersDepthNamesTheCause) {
  const std::string text = "a: " + std::string(5000, '[') + std::string(5000, ']') + "\n";
  auto r = ConfigReader::from_string(text, "deep.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
  EXPECT_EQ(std::string(r.status().message()).rfind("deep.yaml:1:", 0), 0u) << r.status().to_string();
  EXPECT_NE(std::string(r.status().message()).find("nested too deeply for the YAML parser"), std::string::npos)
      << r.status().to_string();
}

TEST(Config, AliasBombIsRefusedByItsNodeCount) {
  // Ten levels of ten aliases each: 10^10 nodes once expanded.
  std::string text = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  // Appended piece by piece: GCC 12's -Wrestrict misfires on "literal" + std::string.
  for (int i = 1; i <= 10; ++i) {
    const std::string level = std::to_string(i);
    const std::string prev = std::string("*a").append(std::to_string(i - 1));
    text.append("a").append(level).append(": &a").append(level).append(" [");
    for (int k = 0; k < 10; ++k) text.append(prev).append(k < 9 ? ", " : "]\n");
  }
  auto r = ConfigReader::from_string(text, "bomb.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kCapacityExceeded);
  EXPECT_NE(std::string(r.status().message()).find("bomb.yaml: more than"), std::string::npos)
      << r.status().to_string();
}

TEST(Config, DevZeroIsNotARegularFile) {
  auto r = ConfigReader::from_file("/dev/zero");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kIoError);
  EXPECT_EQ(r.status().message(), "/dev/zero: not a regular file (YAML config)");
  auto dir = ConfigReader::from_file(std::filesystem::temp_directory_path());
  EXPECT_EQ(dir.status().code(), ErrorCode::kIoError);
}

TEST(Config, FileOverTheYamlCapIsRefusedBeforeItIsRead) {
  const auto path = std::filesystem::temp_directory_path() / "cgrasp_config_test_big.yaml";
  {
    std::ofstream out(path);
    out << "name: x\n";
    out << "# " << std::string(kMaxYamlBytes, 'x') << "\n";
  }
  auto r = ConfigReader::from_file(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::kCapacityExceeded);
  EXPECT_NE(std::string(r.status().message()).find("exceed the 1048576-byte limit (YAML config)"), std::string::npos)
      << r.status().to_string();
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cgrasp::lib
