#include "cgrasp/pipeline/sim_cell_config.hpp"

#include <array>
#include <numbers>
#include <string>
#include <utility>

#include "cgrasp/lib/config.hpp"
#include "cgrasp/lib/input_file.hpp"

namespace cgrasp::pipeline {
namespace {

// A UR joint turns +-2 pi; angles of the cell lie within one turn either way.
constexpr double kTwoPi = 2.0 * std::numbers::pi;

using lib::Status;

std::filesystem::path resolve(const std::filesystem::path& base_dir, const std::string& relative) {
  const std::filesystem::path p(relative);
  return p.is_absolute() ? p : (base_dir / p).lexically_normal();
}

}  // namespace

lib::Result<SimCellConfig> load_sim_cell_config(const std::filesystem::path& file) {
  CGRASP_ASSIGN_OR_RETURN(const std::string text, lib::read_input_file(file, lib::kMaxYamlBytes, "YAML config"));
  return parse_sim_cell_config(text, file.string(), file.parent_path());
}

lib::Result<SimCellConfig> parse_sim_cell_config(std::string_view yaml, std::string_view source_name,
                                                 const std::filesystem::path& base_dir) {
  auto reader = lib::ConfigReader::from_string(yaml, source_name);
  if (!reader.ok()) return reader.status();
  const std::filesystem::path& dir = base_dir;
  SimCellConfig c;
  std::string robot_file, grasp_file, gripper_file, planner = c.planner.planner;
  lib::Vector3 base_xyz = lib::Vector3::Zero();
  double base_yaw_rad = 0.0;
  std::array<double, 6> home{};
  Status nested;
  reader->required("robot_file", robot_file)
      .required("grasp_config_file", grasp_file)
      .required("gripper_file", gripper_file)
      .optional_in("robot_base_xyz_m", base_xyz, -100.0, 100.0)
      .optional_in("robot_base_yaw_rad", base_yaw_rad, -kTwoPi, kTwoPi)
      .required_in("home_q_rad", home, -kTwoPi, kTwoPi)
      .optional("control_rate_hz", c.control_rate_hz)
      .check(c.control_rate_hz == 125.0 || c.control_rate_hz == 500.0, "control_rate_hz", "must be 125 or 500")
      .optional_in("rtde_timeout_cycles", c.rtde_timeout_cycles, 1, 1000)
      .optional_in("cloud_target_W", c.cloud_target_W, -100.0, 100.0)
      .section(
          "camera_mount",
          [&](lib::ConfigReader& s) {
            SimCellConfig::CameraMount mount;
            s.required_in("target_W", mount.target_W, -100.0, 100.0)
                .optional_in("distance_m", mount.distance_m, 0.05, 20.0)
                .optional_in("elevation_rad", mount.elevation_rad, -kTwoPi, kTwoPi)
                .optional_in("azimuth_rad", mount.azimuth_rad, -kTwoPi, kTwoPi);
            c.camera_mount = mount;
          },
          false)
      .list(
          "collision_objects",
          [&](lib::ConfigReader& s, std::size_t k) {
            s.check(k < kMaxCellCollisionObjects, "name", "more collision objects than the cell's cap (256)");
            if (s.failed()) return;
            motion::CollisionObject object;
            motion::read_collision_object(s, object, dir);
            for (const motion::CollisionObject& other : c.collision_objects) {
              s.check(other.name != object.name, "name", "names another collision object already");
            }
            if (!s.failed()) c.collision_objects.push_back(std::move(object));
          },
          false)
      .optional("camera_seed", c.camera_seed)
      .section(
          "planner",
          [&](lib::ConfigReader& s) {
            s.optional("name", planner)
                .optional_in("motion_resolution_rad", c.planner.motion_resolution_rad, 1e-4, 1.0)
                .optional_in("max_states", c.planner.max_states, std::size_t{1}, std::size_t{1} << 26)
                .optional_in("parallel_searches", c.planner.parallel_searches, 1, motion::kMaxParallelSearches);
          },
          false)
      .section("world", [&](lib::ConfigReader& s) { nested = world::read_world_config(s, c.world); })
      .section("pick", [&](lib::ConfigReader& s) {
        if (nested.ok()) nested = read_pick_config(s, c.pick);
      });
  CGRASP_RETURN_IF_ERROR(reader->finish());
  CGRASP_RETURN_IF_ERROR(nested);
  c.robot_file = resolve(dir, robot_file);
  c.grasp_config_file = resolve(dir, grasp_file);
  c.gripper_file = resolve(dir, gripper_file);
  c.planner.planner = planner;
  c.X_WB = Eigen::Translation3d(base_xyz) * Eigen::AngleAxisd(base_yaw_rad, lib::Vector3::UnitZ());
  for (int i = 0; i < 6; ++i) c.home_q_rad[i] = home[static_cast<std::size_t>(i)];
  return c;
}

}  // namespace cgrasp::pipeline
