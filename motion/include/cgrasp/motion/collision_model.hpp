// CollisionModel: the arm and gripper as FCL primitives (capsules and boxes) fixed to the link
// frames L0..L6 of RobotModel, and the self-collision pairs.
//
// Frames: Li link frame (robot_model.hpp), S the shape frame. A capsule is FCL's: axis along
// S's z, centred on S's origin, total length length_m + 2 radius_m. A box is centred on S.
// Self-collision pairs are every pair of bodies whose links differ by at least min_link_gap
// (neighbours touch at their joint), minus the allowed pairs named in the description.
// Loading allocates (init time); the model is immutable afterwards and shared read-only.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::motion {

struct CollisionBody {
  enum class Shape { kCapsule, kBox };
  std::string name;
  int link = 0;  // 0..6
  Shape shape = Shape::kCapsule;
  lib::Isometry3 X_LS = lib::Isometry3::Identity();  // shape frame in the link frame
  double radius_m = 0.0;                             // capsule
  double length_m = 0.0;                             // capsule: segment length (without caps)
  lib::Vector3 size_m = lib::Vector3::Zero();        // box: full edge lengths
  bool check_world = true;                           // false: self-collision only (e.g. the base bolted to the table)

  // A capsule around the segment p_a..p_b (in the link frame).
  static CollisionBody capsule(std::string name, int link, const lib::Vector3& p_a_L, const lib::Vector3& p_b_L,
                               double radius_m);
  static CollisionBody box(std::string name, int link, const lib::Isometry3& X_LS, const lib::Vector3& size_m);
};

struct CollisionModel {
  std::vector<CollisionBody> bodies;
  std::vector<std::pair<int, int>> self_pairs;  // indices into bodies, i < j
  // Added to every body's size for the world and self checks (a safety margin, metres).
  double padding_m = 0.0;

  // Builds self_pairs from bodies, min_link_gap and the allowed pairs (body names).
  // kInvalidArgument for an unknown name, a link outside 0..6 or a non-positive size.
  static lib::Result<CollisionModel> create(std::vector<CollisionBody> bodies, int min_link_gap,
                                            const std::vector<std::pair<std::string, std::string>>& allowed_pairs,
                                            double padding_m);

  // The `collision:` section of a robot YAML (motion/robots/ur5.yaml):
  //   collision: { padding_m, min_link_gap, bodies: [ {name, link, check_world?,
  //     capsule: {a_m: [x,y,z], b_m: [x,y,z], radius_m}} | {name, link,
  //     box: {size_m: [x,y,z], xyz_m: [..], rpy_rad: [..]}} ], allowed_pairs: [{a, b}] }
  static lib::Result<CollisionModel> from_yaml(const std::filesystem::path& file);

  // Index of the body of that name, or -1.
  [[nodiscard]] int find(std::string_view name) const noexcept;
};

}  // namespace cgrasp::motion
