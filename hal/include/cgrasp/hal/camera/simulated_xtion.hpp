// SimulatedXtion: a DepthCamera that renders a sim::Scene as an Asus Xtion would see it, with
// the scene's ground truth kept at hand.
//
// Model: a pinhole camera (CameraIntrinsics, default 640x480, fx = fy = 570.3, cx = 319.5,
// cy = 239.5) casting one ray per pixel centre; the first surface along the ray at distance
// r gives depth z = r * (ray's z component). Depth noise is Gaussian along the ray with
// sigma_z = noise_coefficient_per_m * z^2 (1.425e-3 / m for the Xtion / Kinect-class sensors,
// Khoshelham and Elberink 2012, Nguyen et al. 2012); depths outside [min_range_m, max_range_m]
// and pixels that see nothing are NaN holes, as the device reports them.
//
// Frames: points are in C (optical: z forward, x right, y down), metres; frame.X_WC is set from
// the configured pose. Determinism: noise is Box-Muller over std::mt19937_64 seeded from
// config.seed; the
// k-th read() is the same for a given seed and configuration (rows are split across threads in
// fixed blocks, each with its own stream derived from seed and frame sequence).
// Real-time safety: read() makes no heap allocation (worker threads are started at configure()
// and woken per frame).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string_view>
#include <thread>
#include <vector>

#include "cgrasp/hal/camera/depth_camera.hpp"
#include "cgrasp/hal/camera/sim_scene.hpp"

namespace cgrasp::hal {

struct SimulatedXtionConfig {
  CameraIntrinsics intrinsics;
  lib::Isometry3 X_WC = lib::Isometry3::Identity();  // camera pose in W (must be rigid)
  double noise_coefficient_per_m = 1.425e-3;         // sigma_z = this * z^2; 0 renders exact depth
  std::uint64_t seed = 1;
  int threads = 2;  // 1 renders on the caller's thread; more start workers at configure()
};

// The pose of a camera at eye_W looking at target_W (optical z toward the target), with the
// image "up" (-y of C) as close to up_W as possible. kInvalidArgument when eye and target
// coincide, up_W is parallel to the view direction, or any input is not finite.
[[nodiscard]] lib::Result<lib::Isometry3> look_at(const lib::Vector3& eye_W, const lib::Vector3& target_W,
                                                  const lib::Vector3& up_W = lib::Vector3::UnitZ());

// A camera distance_m from target_W, elevation_rad above the horizontal plane, at azimuth_rad
// measured in W's xy plane from +x to the direction from target to camera (pi = the camera
// sits on the -x side of the target, i.e. between a robot at the origin and its table).
[[nodiscard]] lib::Result<lib::Isometry3> orbit_camera(const lib::Vector3& target_W, double distance_m,
                                                       double elevation_rad, double azimuth_rad);

// The camera pose the CLI and the pipeline use for a scene: 0.8 m from the object's centre,
// 45 degrees above the table, from the robot's side (azimuth pi).
[[nodiscard]] lib::Isometry3 default_camera_pose(const sim::Scene& scene);

class SimulatedXtion final : public DepthCamera {
 public:
  SimulatedXtion(sim::Scene scene, const SimulatedXtionConfig& config);
  ~SimulatedXtion() override;

  // Checks intrinsics, pose, noise and threads; starts workers.
  // kInvalidArgument on a bad configuration (then state() is kError).
  [[nodiscard]] lib::Status configure() override;
  // Renders the next frame. kFailedPrecondition before configure(); kCapacityExceeded when the
  // frame's capacity is below width * height.
  [[nodiscard]] lib::Status read(CameraFrame& frame) override;
  [[nodiscard]] CameraIntrinsics intrinsics() const override { return config_.intrinsics; }
  [[nodiscard]] LifecycleState state() const override { return state_; }
  [[nodiscard]] std::string_view name() const override { return "simulated_xtion"; }

  [[nodiscard]] const sim::Scene& scene() const noexcept { return scene_; }  // the ground truth
  [[nodiscard]] const SimulatedXtionConfig& config() const noexcept { return config_; }
  // Moves the camera (e.g. a wrist camera following the arm); takes effect at the next read().
  // kInvalidArgument when X_WC is not a rigid transform.
  [[nodiscard]] lib::Status set_pose(const lib::Isometry3& X_WC);

 private:
  // Pixels [u_begin, u_end) x [v_begin, v_end) may see the object; the others only the table.
  struct PixelRect {
    int u_begin = 0, u_end = 0, v_begin = 0, v_end = 0;
  };
  [[nodiscard]] PixelRect object_footprint() const noexcept;
  void render_rows(int row_begin, int row_end, std::uint64_t stream, Eigen::Vector3f* out) const;
  void render_blocks(std::uint64_t frame, Eigen::Vector3f* out);
  void worker_loop(std::uint64_t seen_generation);
  void stop_workers();

  sim::Scene scene_;
  SimulatedXtionConfig config_;
  LifecycleState state_ = LifecycleState::kUnconfigured;
  std::uint64_t sequence_ = 0;

  // Per-frame job handed to workers (row blocks are fixed, so output is thread-count stable).
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::uint64_t job_generation_ = 0;
  int jobs_pending_ = 0;
  bool quit_ = false;
  Eigen::Vector3f* job_out_ = nullptr;
  std::uint64_t job_frame_ = 0;
  std::atomic<int> next_block_{0};  // next row block to render in the current frame
  PixelRect footprint_;             // of the current frame, set before workers wake
};

}  // namespace cgrasp::hal
