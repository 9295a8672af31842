// The pick controller's own cell, assembled from cgrasp's parts (README.md):
//   runtime (cgrasp::cgrasp)  the world model, the grasp planner, the robot and collision
//                             models, the motion planner, the UR arm over RTDE with the cyclic
//                             executor, the CANopen gripper driver on a CAN bus, the pick
//                             pipeline and its stages;
//   stand-ins                 the simulated Xtion rendering a synthetic scene (camera_sim), the
//                             gripper's firmware node on the in-process virtual CAN bus
//                             (gripper_sim), and `cgrasp ur sim`, a separate process, as the
//                             UR controller the arm connects to.
// On a robot the stand-ins give way to the real camera (hal::OpenNi2Xtion), a SocketCAN bus
// (hal::can::SocketCanBus) and the controller's address; nothing else changes.
//
// Frames: W is the cell, the robot base at X_WB, table top z = 0. Units: SI, names say which.
// Not real-time: building the cell connects to the arm and boots the gripper.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "cgrasp/hal/ur/ur_rtde_arm.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/planner.hpp"
#include "cgrasp/pipeline/pick_config.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/world/world_config.hpp"

namespace pick_controller {

struct PickCellConfig {
  std::filesystem::path robot_file;
  std::filesystem::path grasp_config_file;
  std::filesystem::path gripper_file;
  cgrasp::lib::Isometry3 X_WB = cgrasp::lib::Isometry3::Identity();
  // The arm: address and ports of the UR controller, its control rate (125 or 500 Hz).
  std::string arm_address = "127.0.0.1";
  std::uint16_t rtde_port = 30004;
  std::uint16_t script_port = 30002;
  double control_rate_hz = 125.0;
  int rtde_timeout_cycles = 2;
  // The gripper: its CANopen node id and the heartbeat the driver asks of it (the driver is
  // stepped every pick.gripper_step_us).
  std::uint8_t gripper_node_id = 16;
  std::uint16_t gripper_heartbeat_ms = 50;
  // The camera stand-in: the scene it renders and its mount (hal::orbit_camera's arguments).
  std::string scene = "default";
  std::uint64_t camera_seed = 1;
  cgrasp::lib::Vector3 camera_target_W = cgrasp::lib::Vector3::Zero();
  double camera_distance_m = 0.9;
  double camera_elevation_rad = 0.7853981633974483;
  double camera_azimuth_rad = 3.141592653589793;
  cgrasp::world::WorldConfig world;
  cgrasp::motion::PlannerConfig planner;
  cgrasp::pipeline::PickConfig pick;
};

// Reads the cell file (pick_controller.yaml) through cgrasp's ConfigReader; its file keys
// are resolved against data_dir. Errors name the file, the key and the reason.
[[nodiscard]] cgrasp::lib::Result<PickCellConfig> load_pick_cell_config(const std::filesystem::path& file,
                                                                        const std::filesystem::path& data_dir);

class PickCell {
 public:
  // Loads the models, connects the arm (RTDE, then the servo program at each motion), boots
  // the gripper (CANopen until its driver reports ready) and builds the pipeline.
  static cgrasp::lib::Result<std::unique_ptr<PickCell>> create(const PickCellConfig& config);
  ~PickCell();
  PickCell(const PickCell&) = delete;
  PickCell& operator=(const PickCell&) = delete;

  [[nodiscard]] cgrasp::pipeline::PickPipeline& pipeline() noexcept;
  [[nodiscard]] const cgrasp::hal::ur::UrRtdeArm& arm() const noexcept;

  struct Parts;

 private:
  explicit PickCell(std::unique_ptr<Parts> parts);
  std::unique_ptr<Parts> parts_;
};

}  // namespace pick_controller
