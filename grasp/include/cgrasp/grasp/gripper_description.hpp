// GripperDescription: an under-actuated gripper seen as the C-shape of Lei, Meijer and Wisse,
// "Fast C-shape grasping for unknown objects", IEEE AIM 2017, section III.A.
//
// Geometry, in the C-shape frame G (see c_shape.hpp): a tube along x_G of width w, inner
// radius r1, outer radius r2, open toward +z_G (the approach direction). Behind it, what the
// paper does not model: the hand body, a box from z_G = -body_front_m back to
// z_G = -(r2 + body_length_m), half-width body_half_width_m along y_G and half-depth
// body_half_depth_m along x_G (length or half-width 0 disables it), and the wrist, a cylinder
// about the approach axis of radius wrist_radius_m from z_G = -wrist_front_m back to
// -wrist_back_m (radius 0 disables it). Both should cover what the arm's own collision model
// puts there, or the motion planner rejects the grasps the search returns.
// Units: metres. Loading is an init-time activity (allocates, reads a file).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "cgrasp/lib/result.hpp"

namespace cgrasp::lib {
class ConfigReader;
}

namespace cgrasp::grasp {

// Defaults: grasp/grippers/lacquey_fetch.yaml (estimated values, see that file).
struct GripperDescription {
  std::string name = "lacquey_fetch";
  std::string source = "estimate (built-in default, as grasp/grippers/lacquey_fetch.yaml)";
  double r1_m = 0.055;                // inner radius of the C: half the widest opening
  double r2_m = 0.080;                // outer radius of the C: inner radius plus finger thickness
  double width_m = 0.035;             // w: extent of the fingers along the C-shape axis x_G
  double max_opening_m = 0.110;       // widest object the hand closes on (<= 2 r1)
  double min_object_width_m = 0.010;  // narrower than this, the fingers do not hold it
  double body_length_m = 0.10;        // hand body behind the palm: back face at -(r2 + length)
  double body_half_width_m = 0.045;   // half-width of that body along y_G
  double body_half_depth_m = 0.0175;  // half-depth along x_G (YAML default: w / 2, the finger slab)
  double body_front_m = 0.0;          // its front face at z_G = -body_front_m
  double wrist_radius_m = 0.0;        // wrist cylinder about the approach axis (0: none)
  double wrist_front_m = 0.0;         // from z_G = -wrist_front_m
  double wrist_back_m = 0.0;          // to z_G = -wrist_back_m
};

// kInvalidArgument naming the field unless 0 < r1 < r2, w > 0, 0 < min width < max opening
// <= 2 r1, body and wrist sizes >= 0, body_front_m < r2 + body_length_m, wrist_front_m <
// wrist_back_m (when the wrist has a radius), all finite.
[[nodiscard]] lib::Status validate(const GripperDescription& g) noexcept;

// Reads the keys of a gripper description (name, source, c_shape: {r1_m, r2_m, width_m},
// limits: {max_opening_m, min_object_width_m}, body: {length_m, half_width_m, half_depth_m,
// front_m}, wrist: {radius_m, front_m, back_m}) and validates. body.half_depth_m defaults to
// w / 2, body.front_m to 0; without a wrist section there is no wrist.
[[nodiscard]] lib::Status read_gripper(lib::ConfigReader& reader, GripperDescription& out);

// A gripper description from a YAML file (grasp/grippers/*.yaml); errors name file and key.
[[nodiscard]] lib::Result<GripperDescription> load_gripper(const std::filesystem::path& file);
[[nodiscard]] lib::Result<GripperDescription> parse_gripper(std::string_view yaml, std::string_view source_name);

}  // namespace cgrasp::grasp
