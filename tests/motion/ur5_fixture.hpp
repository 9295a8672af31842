// The UR5 of motion/robots/ur5.yaml as the collision tests load it: its kinematics and its
// collision bodies. Aborts when the shipped file does not load (every test below needs it).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <utility>

#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::motion::test {

struct Ur5 {
  RobotModel robot;
  CollisionModel model;
};

inline Ur5 load_ur5() {
  const std::filesystem::path file = std::filesystem::path(CGRASP_MOTION_ROBOTS_DIR) / "ur5.yaml";
  auto robot = RobotModel::from_yaml(file);
  auto model = CollisionModel::from_yaml(file);
  if (!robot.ok() || !model.ok()) std::abort();
  return {std::move(robot).value(), std::move(model).value()};
}

}  // namespace cgrasp::motion::test
