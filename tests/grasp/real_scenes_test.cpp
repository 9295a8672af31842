// The grasp search on every real capture in the shared data folder (clouds/*.pcd), judged
// against the full-resolution cloud and, where the file has them, its per-point object labels
// (grasp_judge.hpp). The clouds are taken as the tool takes them: the PCD VIEWPOINT as a
// possibly wrong sensor position, every object on the table a candidate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/hal/camera/pcd_file.hpp"
#include "grasp_judge.hpp"
#include "test_data.hpp"

namespace cgrasp::grasp {
namespace {

std::vector<std::filesystem::path> real_clouds() {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path dir = test::data_dir() / "clouds";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".pcd") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The floor is the target, 90%, which the search reaches (17 of the 18 shared captures, 12 of
// the 12 labelled): a regression fails it. docs/grasp.md says why the one capture fails.
constexpr double kMinHeldFraction = 0.9;
constexpr double kMinLabelledHeldFraction = 0.9;

TEST(RealScenes, RealCapturesGetGraspsThatEncloseOneObject) {
  const std::vector<std::filesystem::path> files = real_clouds();
  if (files.empty()) GTEST_SKIP() << "no clouds/*.pcd under " << test::data_dir() << " (set CGRASP_DATA_DIR)";
  std::size_t held = 0, labelled = 0, labelled_held = 0;
  for (const auto& file : files) {
    auto cloud = hal::load_pcd(file);
    ASSERT_TRUE(cloud.ok()) << cloud.status().to_string();
    GraspConfig config;
    config.max_input_points = std::max(config.max_input_points, cloud->points.size());
    auto planner = GraspPlanner::create(config);
    ASSERT_TRUE(planner.ok());
    GraspInput in;
    in.points_F = cloud->points;
    in.width = cloud->organized() ? cloud->width : 0;
    in.height = cloud->organized() ? cloud->height : 1;
    in.p_camera_F = cloud->viewpoint.translation();
    in.camera_is_measured = false;
    auto r = (*planner)->plan(in, lib::Deadline::never());
    std::string verdict;
    bool ok = false;
    if (!r.ok()) {
      verdict = "no grasp: " + r.status().to_string();
    } else {
      const test::GraspVerdict v = test::judge_grasp(r->grasp, config.gripper, cloud->points, cloud->labels);
      ok = v.holds;
      verdict = v.holds ? "holds" + (v.object_id >= 2 ? " object " + std::to_string(v.object_id) : std::string())
                        : "fails: " + v.reason;
    }
    const bool has_labels = !cloud->labels.empty();
    held += ok ? 1 : 0;
    labelled += has_labels ? 1 : 0;
    labelled_held += (has_labels && ok) ? 1 : 0;
    std::printf("%-44s %s%s %zu objects  %s\n", file.filename().c_str(), has_labels ? "labelled " : "         ",
                (*planner)->last().viewpoint.estimated ? "estimated view" : "given view    ",
                (*planner)->last().objects.size(), verdict.c_str());
  }
  std::printf("%zu of %zu captures hold (%zu of %zu labelled)\n", held, files.size(), labelled_held, labelled);
  EXPECT_GE(static_cast<double>(held), kMinHeldFraction * static_cast<double>(files.size()));
  if (labelled > 0) {
    EXPECT_GE(static_cast<double>(labelled_held), kMinLabelledHeldFraction * static_cast<double>(labelled));
  }
}

}  // namespace
}  // namespace cgrasp::grasp
