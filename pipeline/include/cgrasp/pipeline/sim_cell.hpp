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
#include <span>
#include <string>
#include <vector>

#include "cgrasp/hal/camera/sim_scene.hpp"
#include "cgrasp/pipeline/capture_placement.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/sim_cell_config.hpp"

namespace cgrasp::pipeline {

// What the camera sees: a named synthetic scene, a random one of a kind, a random clutter of
// several objects, or a PCD file.
struct CellInput {
  std::string scene_name = "default";
  std::optional<hal::sim::ObjectKind> kind;  // with seed: make_scene(kind, seed)
  // With seed: make_clutter_scene(seed, *clutter); not together with kind.
  std::optional<hal::sim::ClutterRandomization> clutter;
  // One object of this truth on the default table (hal::sim::build_scene); alone only.
  std::optional<hal::sim::ObjectTruth> object;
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
  // The width the simulated fingers meet: the true objects' extent along the closing axis
  // between the fingers (synthetic scenes) or the grasp's own estimate (replayed clouds).
  [[nodiscard]] double simulated_object_width_m() const noexcept;
  // What the fingers of the last chosen grasp meet in a synthetic scene (contact_between_fingers):
  // the object they hold (index in scene()->objects(), -1 for none or a replayed cloud) and
  // how many objects lie between them.
  [[nodiscard]] int held_object() const noexcept;
  [[nodiscard]] std::size_t objects_between_fingers() const noexcept;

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

// What simulated fingers closing at X_WG meet, judged on the true objects' surface samples
// (surfaces_W[i]: object i's, in W): the region they sweep is |x_G| <= half the hand's width
// and |y_G|, |z_G| <= depth_m.
struct FingerContact {
  double width_m = 0.0;         // extent along y_G of every swept sample (0: the fingers meet nothing)
  int object = -1;              // of the objects met, the one with a sample nearest the grasp centre
  std::size_t objects_met = 0;  // objects with samples in the swept region
};
[[nodiscard]] FingerContact contact_between_fingers(std::span<const std::vector<Eigen::Vector3f>> surfaces_W,
                                                    const lib::Isometry3& X_WG, double hand_width_m, double depth_m);

}  // namespace cgrasp::pipeline
