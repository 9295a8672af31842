#include "cgrasp/hal/camera/pcd_file.hpp"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include "test_data.hpp"

namespace cgrasp::hal {
namespace {

namespace fs = std::filesystem;
using lib::ErrorCode;

class PcdFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cgrasp_pcd_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  static std::string read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path dir_;
};

std::size_t finite_count(const PcdCloud& c) {
  std::size_t n = 0;
  for (const auto& p : c.points) n += p.allFinite() ? 1 : 0;
  return n;
}

TEST_F(PcdFileTest, BinaryRoundTripKeepsPointsColoursNaNAndViewpoint) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<Eigen::Vector3f> pts(6 * 4);
  std::vector<std::uint32_t> rgb(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i] = {u(rng), u(rng), u(rng)};
    rgb[i] = static_cast<std::uint32_t>(rng()) & 0xFFFFFFu;
  }
  pts[5] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  lib::Isometry3 vp = lib::Isometry3::Identity();
  vp.linear() = Eigen::AngleAxisd(0.7, lib::Vector3(0, 1, 1).normalized()).toRotationMatrix();
  vp.translation() = lib::Vector3(0.1, -0.2, 1.5);
  const fs::path file = dir_ / "round.pcd";
  ASSERT_TRUE(save_pcd(file, pts, rgb, 6, 4, vp).ok());

  auto loaded = load_pcd(file);
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  EXPECT_EQ(loaded->width, 6);
  EXPECT_EQ(loaded->height, 4);
  EXPECT_TRUE(loaded->organized());
  ASSERT_EQ(loaded->points.size(), pts.size());
  ASSERT_EQ(loaded->rgb.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == 5) {
      EXPECT_TRUE(std::isnan(loaded->points[i].x()));
      continue;
    }
    EXPECT_EQ(loaded->points[i], pts[i]) << i;
    EXPECT_EQ(loaded->rgb[i], rgb[i]) << i;
  }
  EXPECT_TRUE(loaded->viewpoint.isApprox(vp, 1e-7));

  // PCL itself reads what we write (the format pcl_viewer uses).
  pcl::PointCloud<pcl::PointXYZRGB> pcl_cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(file.string(), pcl_cloud), 0);
  ASSERT_EQ(pcl_cloud.size(), pts.size());
  EXPECT_EQ(pcl_cloud.width, 6u);
  EXPECT_FLOAT_EQ(pcl_cloud[3].x, pts[3].x());
  EXPECT_EQ(pcl_cloud[3].rgb == pcl_cloud[3].rgb, true);
  EXPECT_EQ(static_cast<std::uint32_t>(pcl_cloud[3].r) << 16 | static_cast<std::uint32_t>(pcl_cloud[3].g) << 8 |
                pcl_cloud[3].b,
            rgb[3]);
  EXPECT_NEAR(pcl_cloud.sensor_origin_.z(), 1.5f, 1e-6f);
}

TEST_F(PcdFileTest, UnorganizedWithoutColour) {
  const std::vector<Eigen::Vector3f> pts = {{1, 2, 3}, {4, 5, 6}};
  const fs::path file = dir_ / "plain.pcd";
  ASSERT_TRUE(save_pcd(file, pts, {}).ok());
  auto loaded = load_pcd(file);
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  EXPECT_EQ(loaded->width, 2);
  EXPECT_EQ(loaded->height, 1);
  EXPECT_TRUE(loaded->rgb.empty());
  EXPECT_EQ(loaded->points[1], Eigen::Vector3f(4, 5, 6));
}

TEST_F(PcdFileTest, SaveRejectsMismatchedSizes) {
  const std::vector<Eigen::Vector3f> pts(6, Eigen::Vector3f::Zero());
  const std::vector<std::uint32_t> rgb(5, 0u);
  EXPECT_EQ(save_pcd(dir_ / "a.pcd", pts, {}, 4, 2).code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(save_pcd(dir_ / "b.pcd", pts, rgb).code(), ErrorCode::kInvalidArgument);
  EXPECT_EQ(save_pcd(dir_ / "no_such_dir" / "c.pcd", pts, {}).code(), ErrorCode::kIoError);
}

TEST_F(PcdFileTest, AsciiWithPaddingFieldsNanAndFloatPackedRgb) {
  const float packed = std::bit_cast<float>(std::uint32_t{0x00102030});
  char line[64];
  std::snprintf(line, sizeof(line), "%.9g", static_cast<double>(packed));
  const fs::path file = write("ascii.pcd",
                              "# comment\nVERSION 0.7\nFIELDS x y z _ rgb\nSIZE 4 4 4 1 4\nTYPE F F F U F\n"
                              "COUNT 1 1 1 4 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 1 2 3 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                              "0.5 -1 2 0 0 0 0 " +
                                  std::string(line) + "\nnan nan nan 0 0 0 0 0\n");
  auto loaded = load_pcd(file);
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  EXPECT_EQ(loaded->points[0], Eigen::Vector3f(0.5f, -1.0f, 2.0f));
  EXPECT_TRUE(std::isnan(loaded->points[1].z()));
  EXPECT_EQ(loaded->rgb[0], 0x102030u);
  EXPECT_EQ(loaded->viewpoint.translation(), lib::Vector3(1, 2, 3));
}

TEST_F(PcdFileTest, IntegerLabelsAreReadInAsciiAndBinaryAndAFloatLabelIsRefused) {
  const fs::path ascii = write("labels.pcd",
                               "VERSION 0.7\nFIELDS label x y z\nSIZE 4 4 4 4\nTYPE U F F F\nCOUNT 1 1 1 1\nWIDTH 2\n"
                               "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n21 0 0 1\n3 1 0 1\n");
  auto a = load_pcd(ascii);
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  ASSERT_EQ(a->labels.size(), 2u);
  EXPECT_EQ(a->labels[0], 21u);
  EXPECT_EQ(a->labels[1], 3u);
  EXPECT_EQ(a->points[1], Eigen::Vector3f(1.f, 0.f, 1.f));
  // binary, a 2-byte label after x y z
  std::string bin =
      "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 2\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA binary\n";
  const float xyz[3] = {0.25f, 0.5f, 0.75f};
  const std::uint16_t label = 34;
  bin.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  bin.append(reinterpret_cast<const char*>(&label), sizeof label);
  auto b = load_pcd(write("labels_bin.pcd", bin));
  ASSERT_TRUE(b.ok()) << b.status().to_string();
  ASSERT_EQ(b->labels.size(), 1u);
  EXPECT_EQ(b->labels[0], 34u);
  EXPECT_TRUE(load_pcd(write("plain.pcd",
                             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
                             "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n0 0 1\n"))
                  ->labels.empty());
  auto f = load_pcd(write("float_label.pcd",
                          "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                          "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n0 0 1 2\n"));
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().code(), ErrorCode::kParseError);
  EXPECT_NE(f.status().message().find("label"), std::string_view::npos);
}

TEST_F(PcdFileTest, MissingFileIsNotFound) {
  auto r = load_pcd(dir_ / "absent.pcd");
  EXPECT_EQ(r.status().code(), ErrorCode::kNotFound);
}

TEST_F(PcdFileTest, BadFilesAreParseErrorsNamingTheFault) {
  struct Case {
    std::string name, bytes, expect;
  };
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const std::vector<Case> cases = {
      {"empty.pcd", "", "empty file"},
      {"text.pcd", "hello world\nthis is not a cloud\n", "not a PCD"},
      {"garbage.pcd", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), "not a PCD"},
      {"nodata.pcd", head + "WIDTH 1\nHEIGHT 1\nPOINTS 1\n", "no DATA"},
      {"noxyz.pcd", "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n", "no x field"},
      {"sizes.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n", "different numbers"},
      {"points.pcd", head + "WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n", "POINTS 3"},
      {"datakind.pcd", head + "WIDTH 1\nHEIGHT 1\nDATA zip\n", "expected ascii"},
      {"ascii_short.pcd", head + "WIDTH 3\nHEIGHT 1\nDATA ascii\n1.5 2.5 3.5\n4.5 5.5 6.5\n",
       "truncated ascii data: 2 of 3"},
      {"ascii_tiny_data.pcd", head + "WIDTH 268435455\nHEIGHT 1\nDATA ascii\n1 2 3\n",
       "truncated ascii data: 268435455 points declared, 6 bytes"},
      {"ascii_short_line.pcd", head + "WIDTH 3\nHEIGHT 1\nDATA ascii\n1.5 2.5 3.5\n4.5 5.5 6.5\n7.5 8.5",
       "data line 11 (point 2) has 2 values, FIELDS and COUNT declare 3"},
      {"ascii_long_line.pcd", head + "WIDTH 2\nHEIGHT 1\nDATA ascii\n1 2 3 4\n5 6\n", "has 4 values"},
      {"ascii_extra_line.pcd", head + "WIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n\n4 5 6\n",
       "data line 11 (point 1): more data than the 1 points declared"},
      {"ascii_u4_negative.pcd",
       "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3 -1\n",
       "bad value '-1' for field rgb (U4)"},
      {"ascii_u1_256.pcd",
       "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 1\nTYPE F F F U\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3 256\n",
       "bad value '256' for field label (U1)"},
      {"ascii_bad.pcd", head + "WIDTH 1\nHEIGHT 1\nDATA ascii\n1 two 3\n", "bad value 'two'"},
      {"viewpoint.pcd", head + "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 0 0 0 0\nDATA ascii\n1 2 3\n", "not of unit norm"},
      {"viewpoint_1e-8.pcd", head + "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1e-8 0 0 0\nDATA ascii\n1 2 3\n",
       "not of unit norm"},
      {"viewpoint_1e300.pcd", head + "WIDTH 1\nHEIGHT 1\nVIEWPOINT 1e300 0 0 1 0 0 0\nDATA ascii\n1 2 3\n",
       "(VIEWPOINT): position tx ty tz lies beyond 1000 m"},
      {"huge.pcd", head + "WIDTH 100000000\nHEIGHT 100000\nDATA binary\n", "too large"},
      {"bin_short.pcd", head + "WIDTH 4\nHEIGHT 1\nDATA binary\n" + std::string(20, '\0'), "truncated binary"},
      {"bin_trailing.pcd", head + "WIDTH 1\nHEIGHT 1\nDATA binary\n" + std::string(12 + 4096, '\0'),
       "4096 bytes after the 1 points declared (12 bytes of binary data)"},
  };
  for (const Case& c : cases) {
    auto r = load_pcd(write(c.name, c.bytes));
    ASSERT_FALSE(r.ok()) << c.name;
    EXPECT_EQ(r.status().code(), ErrorCode::kParseError) << c.name << ": " << r.status().to_string();
    EXPECT_NE(r.status().message().find(c.name), std::string_view::npos) << r.status().to_string();
    EXPECT_NE(r.status().message().find(c.expect), std::string_view::npos)
        << c.name << " expected '" << c.expect << "' in " << r.status().to_string();
  }
}

// Cuts a real binary_compressed file at many lengths and flips bytes of its LZF stream: every
// variant is a kParseError or (for a flipped literal byte) a cloud of the declared size.
TEST_F(PcdFileTest, TruncatedAndCorruptCompressedFilesNeverCrash) {
  CGRASP_REQUIRE_DATA(source, "clouds/pcl__milk_color.pcd");
  const std::string bytes = read_all(source);
  const std::size_t data_at = bytes.find("DATA binary_compressed\n") + 23;
  std::uint32_t packed_size = 0;
  std::memcpy(&packed_size, bytes.data() + data_at, 4);
  const std::size_t data_end = data_at + 8 + packed_size;
  ASSERT_LE(data_end, bytes.size());
  for (std::size_t cut :
       {std::size_t{10}, data_at - 3, data_at, data_at + 4, data_at + 8, data_at + 100, data_end / 2, data_end - 1}) {
    auto r = load_pcd(write("cut.pcd", bytes.substr(0, cut)));
    ASSERT_FALSE(r.ok()) << "cut at " << cut;
    EXPECT_EQ(r.status().code(), ErrorCode::kParseError) << r.status().to_string();
  }
  // PCL pads the file to a whole page; a page or more past the data is refused.
  ASSERT_TRUE(load_pcd(write("padded.pcd", bytes.substr(0, data_end) + std::string(4095, '\0'))).ok());
  auto trailing = load_pcd(write("trailing.pcd", bytes.substr(0, data_end) + std::string(4096, '\0')));
  ASSERT_FALSE(trailing.ok());
  EXPECT_NE(trailing.status().message().find("4096 bytes after the " + std::to_string(packed_size) +
                                             " bytes of binary_compressed data"),
            std::string_view::npos)
      << trailing.status().to_string();
  std::mt19937_64 rng(3);
  int rejected = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::string corrupt = bytes;
    for (int k = 0; k < 8; ++k) {
      corrupt[data_at + 8 + rng() % (bytes.size() - data_at - 8)] = static_cast<char>(rng());
    }
    auto r = load_pcd(write("flip.pcd", corrupt));
    if (!r.ok()) {
      EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
      ++rejected;
    } else {
      EXPECT_EQ(r->points.size(), 13704u);
    }
  }
  EXPECT_GT(rejected, 0) << "random corruption of an LZF stream should be detected at least once in 40 trials";
}

TEST_F(PcdFileTest, TruncatedBinaryFileIsAParseError) {
  std::vector<Eigen::Vector3f> pts(1000, Eigen::Vector3f(1, 2, 3));
  const fs::path file = dir_ / "full.pcd";
  ASSERT_TRUE(save_pcd(file, pts, std::vector<std::uint32_t>(1000, 0xff00ffu)).ok());
  const std::string bytes = read_all(file);
  for (std::size_t cut : {bytes.size() - 1, bytes.size() - 16, bytes.size() / 2}) {
    auto r = load_pcd(write("cut.pcd", bytes.substr(0, cut)));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), ErrorCode::kParseError);
    EXPECT_NE(r.status().message().find("truncated binary"), std::string_view::npos) << r.status().to_string();
  }
}

struct RealCloud {
  const char* file;
  int width, height;
  std::size_t min_finite, max_finite;
  bool colour;
};

// Sizes from ../shared/data/MANIFEST.md ("about" figures checked to +-2%).
const RealCloud kRealClouds[] = {
    {"clouds/pcl__table_scene_mug_stereo_textured.pcd", 640, 480, 204000, 214000, true},
    {"clouds/pcl__milk_cartoon_all_small_clorox.pcd", 640, 480, 236000, 246000, true},
    {"clouds/pcl__milk_color.pcd", 13704, 1, 13704, 13704, true},
    {"clouds/gpd__table_mug.pcd", 104444, 1, 104444, 104444, false},
    {"clouds/gpd__krylon.pcd", 4467, 1, 4467, 4467, true},
    {"clouds/rosi__table.pcd", 23239, 1, 23239, 23239, true},
};

TEST(PcdRealClouds, EveryCloudLoadsWithTheManifestSizeAndMatchesPcl) {
  for (const RealCloud& rc : kRealClouds) {
    SCOPED_TRACE(rc.file);
    CGRASP_REQUIRE_DATA(file, rc.file);
    auto loaded = load_pcd(file);
    ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
    EXPECT_EQ(loaded->width, rc.width);
    EXPECT_EQ(loaded->height, rc.height);
    EXPECT_EQ(loaded->points.size(), static_cast<std::size_t>(rc.width) * rc.height);
    EXPECT_EQ(loaded->rgb.empty(), !rc.colour);
    const std::size_t finite = finite_count(*loaded);
    EXPECT_GE(finite, rc.min_finite);
    EXPECT_LE(finite, rc.max_finite);

    // Same numbers as PCL's own reader, point for point.
    pcl::PointCloud<pcl::PointXYZ> reference;
    ASSERT_EQ(pcl::io::loadPCDFile(file.string(), reference), 0);
    ASSERT_EQ(reference.size(), loaded->points.size());
    for (std::size_t i = 0; i < reference.size(); i += 97) {
      const auto& a = reference[i];
      const auto& b = loaded->points[i];
      if (!std::isfinite(a.x)) {
        EXPECT_FALSE(std::isfinite(b.x()));
      } else {
        EXPECT_EQ(a.x, b.x());
        EXPECT_EQ(a.y, b.y());
        EXPECT_EQ(a.z, b.z());
      }
    }
  }
}

TEST(PcdRealClouds, ViewpointOfTheStereoMugIsHalfTurnAboutX) {
  CGRASP_REQUIRE_DATA(file, "clouds/pcl__table_scene_mug_stereo_textured.pcd");
  auto loaded = load_pcd(file);
  ASSERT_TRUE(loaded.ok());
  const lib::Matrix3 expected = Eigen::AngleAxisd(M_PI, lib::Vector3::UnitX()).toRotationMatrix();
  EXPECT_TRUE(loaded->viewpoint.linear().isApprox(expected, 1e-9));
}

}  // namespace
}  // namespace cgrasp::hal
