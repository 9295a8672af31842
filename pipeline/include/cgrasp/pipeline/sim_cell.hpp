// SimCell: the embedded default pick cell, all in one process and without hardware:
//   - a simulated Xtion rendering a scene of hal/camera (or a PCD file replayed), fixed in the
//     cell at the scene's default camera pose;
//   - a simulated UR5 controller serving RTDE and the script port on loopback (hal/sim), driven
//     by the real RTDE backend (hal/ur) and the cyclic executor (hal/control);
//   - the gripper's firmware node and its CANopen driver on the in-process virtual CAN bus
//     (firmware_bridge's co-simulation), paced in real time, with a candump-style log;
//   - the world model, the grasp planner and the robot model from their YAML files.
// It builds a PickPipeline over them. The cell file (pipeline/config/sim_cell.yaml) names
// the other files relative to its own folder.
//
// Frames: W is the cell (robot base at X_WB, table top z = 0 for the synthetic scenes). The
// simulated camera sits on the cell's fixed mount (camera_mount), or per scene without one.
// A replayed capture is placed by its own table (capture_placement.hpp): its support plane
// becomes the table top z = 0, its first object lands at cloud_target_W's x and y, and the
// camera follows, looking from the camera mount's azimuth (pi without a mount).
// Not real-time: building a cell starts threads and sockets.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cgrasp/hal/camera/sim_scene.hpp"
#include "cgrasp/pipeline/capture_placement.hpp"
#include "cgrasp/pipeline/pick_config.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/world/world_config.hpp"

namespace cgrasp::pipeline {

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
  world::WorldConfig world;
  motion::PlannerConfig planner;
  PickConfig pick;
  std::uint64_t camera_seed = 1;
};

// Reads the cell file; file keys are resolved against its folder. Errors name file and key.
[[nodiscard]] lib::Result<SimCellConfig> load_sim_cell_config(const std::filesystem::path& file);

// What the camera sees: a named synthetic scene, a random one of a kind, or a PCD file.
struct CellInput {
  std::string scene_name = "default";
  std::optional<hal::sim::ObjectKind> kind;  // with seed: make_scene(kind, seed)
  std::uint64_t seed = 1;
  std::optional<std::filesystem::path> cloud_file;
};

class SimCell {
 public:
  // Builds and starts everything. candump_file: where the CAN log goes (empty: none).
  static lib::Result<std::unique_ptr<SimCell>> create(const SimCellConfig& config, const CellInput& input,
                                                      const std::filesystem::path& candump_file = {});
  ~SimCell();
  SimCell(const SimCell&) = delete;
  SimCell& operator=(const SimCell&) = delete;

  [[nodiscard]] PickPipeline& pipeline() noexcept;
  // The RTDE arm backend (configured; its limit guard holds the robot description's limits).
  [[nodiscard]] hal::Arm& arm() noexcept;
  // The synthetic scene's ground truth; nullptr for a replayed cloud.
  [[nodiscard]] const hal::sim::Scene* scene() const noexcept;
  [[nodiscard]] const world::WorldModel& world() const noexcept;
  // The planner's buffers of the last pick (object, unseen and enveloped points in C).
  [[nodiscard]] const grasp::GraspPlanner& grasp_planner() const noexcept;
  [[nodiscard]] const hal::CameraFrame& frame() const noexcept;
  [[nodiscard]] const lib::Isometry3& X_WC() const noexcept;
  // How a replayed capture was placed (empty for a simulated scene).
  [[nodiscard]] const std::optional<CapturePlacement>& capture_placement() const noexcept;
  [[nodiscard]] const grasp::GripperDescription& gripper() const noexcept;
  // The width the simulated fingers meet: the true object's extent along the closing axis
  // between the fingers (synthetic scenes) or the grasp's own estimate (replayed clouds).
  [[nodiscard]] double simulated_object_width_m() const noexcept;

  // Faults, for tests of the pipeline's safe stops. Each arms for the next pick only.
  // The gripper node loses power when the grasp is chosen (before the close command).
  void cut_gripper_power_at_grasp() noexcept;
  // Every RTDE connection is dropped this long after the grasp is chosen (mid-approach).
  void drop_rtde_after_grasp(std::chrono::milliseconds delay) noexcept;

  struct Impl;

 private:
  explicit SimCell(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The true object's extent along the grasp's closing axis y_G, over the part of the object
// the fingers sweep (|x_G| <= half the hand's width, z_G within [-depth_m, depth_m]); 0 when
// the fingers meet nothing.
[[nodiscard]] double true_width_between_fingers(const hal::sim::Scene& scene, const lib::Isometry3& X_WG,
                                                double hand_width_m, double depth_m);

}  // namespace cgrasp::pipeline
