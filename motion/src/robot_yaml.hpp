// Internal: reads a whole robot YAML (kinematics + collision) once, so every key of the file is
// validated whichever part a caller asks for. Init time only (allocates).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cgrasp/lib/config.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::motion::detail {

struct RobotYaml {
  RobotModel::Description robot;
  bool has_collision = false;
  std::vector<CollisionBody> bodies;
  int min_link_gap = 2;
  std::vector<std::pair<std::string, std::string>> allowed_pairs;
  double padding_m = 0.0;
};

lib::Result<RobotYaml> read_robot_yaml(const std::filesystem::path& file);
// The same from a parsed document (ConfigReader::from_string for text).
lib::Result<RobotYaml> read_robot_yaml(lib::ConfigReader& reader);

// X from a URDF-style xyz + rpy (fixed axes: R = Rz(yaw) Ry(pitch) Rx(roll)).
lib::Isometry3 pose_from_xyz_rpy(const lib::Vector3& xyz, const lib::Vector3& rpy) noexcept;

}  // namespace cgrasp::motion::detail
