#include "cgrasp/grasp/gripper_description.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cgrasp/grasp/grasp_config.hpp"

namespace cgrasp::grasp {
namespace {

const std::filesystem::path kGrippers = std::filesystem::path(CGRASP_SOURCE_DIR) / "grasp" / "grippers";

TEST(GripperDescription, ShippedFilesLoad) {
  auto fetch = load_gripper(kGrippers / "lacquey_fetch.yaml");
  ASSERT_TRUE(fetch.ok()) << fetch.status().to_string();
  EXPECT_EQ(fetch->name, "lacquey_fetch");
  // The built-in default is the same hand.
  const GripperDescription d;
  EXPECT_EQ(fetch->r1_m, d.r1_m);
  EXPECT_EQ(fetch->r2_m, d.r2_m);
  EXPECT_EQ(fetch->width_m, d.width_m);
  EXPECT_EQ(fetch->max_opening_m, d.max_opening_m);
  EXPECT_EQ(fetch->body_length_m, d.body_length_m);
  EXPECT_EQ(fetch->body_half_depth_m, d.body_half_depth_m);
  EXPECT_EQ(fetch->wrist_radius_m, 0.0);
  auto robotiq = load_gripper(kGrippers / "robotiq_2f85.yaml");
  ASSERT_TRUE(robotiq.ok()) << robotiq.status().to_string();
  EXPECT_DOUBLE_EQ(robotiq->max_opening_m, 0.085);
  // The arm's gripper body (motion/robots/ur5.yaml): 0.04-0.14 m behind the tool point,
  // 130 mm along the closing axis; the wrist 45 mm to 0.295 m behind it. Along x_G the pick
  // cell's file takes the arm's 30 mm finger box, the full-body file the 70 mm gripper body.
  auto full = load_gripper(kGrippers / "robotiq_2f85_full_body.yaml");
  ASSERT_TRUE(full.ok()) << full.status().to_string();
  for (const GripperDescription* g : {&*robotiq, &*full}) {
    EXPECT_DOUBLE_EQ(g->body_front_m, 0.04);
    EXPECT_NEAR(g->r2_m + g->body_length_m, 0.14, 1e-12);
    EXPECT_DOUBLE_EQ(g->body_half_width_m, 0.065);
    EXPECT_DOUBLE_EQ(g->wrist_radius_m, 0.045);
    EXPECT_DOUBLE_EQ(g->wrist_back_m, 0.295);
  }
  EXPECT_DOUBLE_EQ(robotiq->body_half_depth_m, 0.015);
  EXPECT_DOUBLE_EQ(full->body_half_depth_m, 0.035);
}

TEST(GripperDescription, BodyAndWristKeys) {
  const char* base = "name: x\nc_shape: {r1_m: 0.05, r2_m: 0.07, width_m: 0.02}\nlimits: {max_opening_m: 0.08}\n";
  // Without half_depth_m the body is as thick as the fingers; without a wrist section, none.
  auto plain = parse_gripper(std::string(base) + "body: {length_m: 0.1, half_width_m: 0.04}\n", "g.yaml");
  ASSERT_TRUE(plain.ok()) << plain.status().to_string();
  EXPECT_DOUBLE_EQ(plain->body_half_depth_m, 0.01);
  EXPECT_DOUBLE_EQ(plain->body_front_m, 0.0);
  EXPECT_DOUBLE_EQ(plain->wrist_radius_m, 0.0);
  auto full = parse_gripper(std::string(base) +
                                "body: {length_m: 0.1, half_width_m: 0.06, half_depth_m: 0.03, front_m: 0.03}\n"
                                "wrist: {radius_m: 0.04, front_m: 0.1, back_m: 0.3}\n",
                            "g.yaml");
  ASSERT_TRUE(full.ok()) << full.status().to_string();
  EXPECT_DOUBLE_EQ(full->body_half_depth_m, 0.03);
  EXPECT_DOUBLE_EQ(full->body_front_m, 0.03);
  EXPECT_DOUBLE_EQ(full->wrist_front_m, 0.1);
  auto inverted = parse_gripper(std::string(base) + "wrist: {radius_m: 0.04, front_m: 0.3, back_m: 0.1}\n", "g.yaml");
  EXPECT_EQ(inverted.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(inverted.status().message().find("wrist"), std::string_view::npos);
  auto partial = parse_gripper(std::string(base) + "wrist: {radius_m: 0.04}\n", "g.yaml");
  EXPECT_NE(partial.status().message().find("front_m"), std::string_view::npos);
  auto negative =
      parse_gripper(std::string(base) + "body: {length_m: 0.1, half_width_m: 0.04, half_depth_m: -0.01}\n", "g.yaml");
  EXPECT_EQ(negative.status().code(), lib::ErrorCode::kParseError);  // refused where it is read, with its range
  EXPECT_NE(negative.status().message().find("key 'body.half_depth_m': -0.01 is outside [0, 1]"),
            std::string_view::npos)
      << negative.status().message();
}

TEST(GripperDescription, ErrorsNameTheProblem) {
  auto bad = parse_gripper("name: x\nc_shape: {r1_m: 0.05, r2_m: 0.04, width_m: 0.02}\nlimits: {max_opening_m: 0.08}\n",
                           "g.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("r2_m"), std::string_view::npos);
  auto wide = parse_gripper("name: x\nc_shape: {r1_m: 0.05, r2_m: 0.07, width_m: 0.02}\nlimits: {max_opening_m: 0.2}\n",
                            "g.yaml");
  EXPECT_EQ(wide.status().code(), lib::ErrorCode::kInvalidArgument);
  auto missing = parse_gripper("name: x\nc_shape: {r1_m: 0.05, r2_m: 0.07}\nlimits: {max_opening_m: 0.08}\n", "g.yaml");
  EXPECT_NE(missing.status().message().find("width_m"), std::string_view::npos);
  EXPECT_EQ(load_gripper("/nonexistent/gripper.yaml").status().code(), lib::ErrorCode::kNotFound);
}

TEST(GraspConfig, DefaultFileLoadsAndValidates) {
  auto c = load_grasp_config(std::filesystem::path(CGRASP_SOURCE_DIR) / "grasp" / "config" / "grasp_default.yaml");
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  EXPECT_EQ(c->gripper.name, "lacquey_fetch");
  EXPECT_EQ(c->sigma_preference, SigmaPreference::kLargest);
  EXPECT_TRUE(validate(GraspConfig{}).ok());
  GraspConfig bad;
  bad.normal_k = 1;
  EXPECT_EQ(validate(bad).code(), lib::ErrorCode::kInvalidArgument);
  auto parsed = parse_grasp_config("gripper_file: lacquey_fetch.yaml\nsearch: {sigma_preference: biggest}\n", "c.yaml",
                                   kGrippers);
  EXPECT_NE(parsed.status().message().find("sigma_preference"), std::string_view::npos);
  EXPECT_EQ(c->max_ranked_grasps, 8);
  auto ranked =
      parse_grasp_config("gripper_file: lacquey_fetch.yaml\nsearch: {max_ranked_grasps: 3}\n", "c.yaml", kGrippers);
  ASSERT_TRUE(ranked.ok()) << ranked.status().to_string();
  EXPECT_EQ(ranked->max_ranked_grasps, 3);
  auto zero =
      parse_grasp_config("gripper_file: lacquey_fetch.yaml\nsearch: {max_ranked_grasps: 0}\n", "c.yaml", kGrippers);
  EXPECT_NE(zero.status().message().find("max_ranked_grasps"), std::string_view::npos);
}

}  // namespace
}  // namespace cgrasp::grasp
