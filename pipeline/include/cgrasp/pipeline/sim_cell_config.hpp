// SimCellConfig: the pick cell's file (pipeline/config/sim_cell.yaml), which names the robot,
// grasp and gripper files relative to its own folder and holds the cell's world, planner and
// pick sections. Every number is read with its range (lib/config.hpp).
// Loading allocates (init time only).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/collision_object.hpp"
#include "cgrasp/motion/planner.hpp"
#include "cgrasp/pipeline/pick_config.hpp"
#include "cgrasp/world/world_config.hpp"

namespace cgrasp::pipeline {

// The most collision objects a cell file may list.
inline constexpr std::size_t kMaxCellCollisionObjects = 256;

struct SimCellConfig {
  std::filesystem::path robot_file;         // motion/robots/ur5.yaml
  std::filesystem::path grasp_config_file;  // grasp/config/grasp_default.yaml
  std::filesystem::path gripper_file;       // replaces the grasp config's gripper
  lib::Isometry3 X_WB = lib::Isometry3::Identity();
  lib::Vector6 home_q_rad = lib::Vector6::Zero();
  double control_rate_hz = 500.0;
  // Control periods without an RTDE sample before the link counts as lost (2 = UR's own
  // behaviour and the default; shared test machines with scheduling stalls need more).
  int rtde_timeout_cycles = 2;
  lib::Vector3 cloud_target_W{0.5, 0.0, 0.08};
  // The simulated Xtion's fixed mount, as hal::orbit_camera takes it: looking at target_W from
  // distance_m, at elevation_rad above the table and azimuth_rad about z. Absent: the camera
  // is placed per scene (hal::default_camera_pose: 0.8 m from the object, 45 deg, from -x).
  struct CameraMount {
    lib::Vector3 target_W = lib::Vector3::Zero();
    double distance_m = 0.8;
    double elevation_rad = 0.7853981633974483;
    double azimuth_rad = 3.141592653589793;
  };
  std::optional<CameraMount> camera_mount;
  // collision_objects: the cell's known solids in W (the table, fixtures), in the YAML form of
  // motion/collision_object.hpp (mesh files relative to the cell file's folder), at most
  // kMaxCellCollisionObjects, names unique. Every collision check of the pick tests them
  // exactly (PickParts::collision_objects).
  std::vector<motion::CollisionObject> collision_objects;
  world::WorldConfig world;
  motion::PlannerConfig planner;
  PickConfig pick;
  std::uint64_t camera_seed = 1;
};

// Reads the cell file; file keys are resolved against its folder. Errors name file and key.
[[nodiscard]] lib::Result<SimCellConfig> load_sim_cell_config(const std::filesystem::path& file);
// The same from the file's text (at most lib::kMaxYamlBytes when read from a file):
// source_name stands in for the file in messages, relative file keys resolve against base_dir.
[[nodiscard]] lib::Result<SimCellConfig> parse_sim_cell_config(std::string_view yaml, std::string_view source_name,
                                                               const std::filesystem::path& base_dir);

}  // namespace cgrasp::pipeline
