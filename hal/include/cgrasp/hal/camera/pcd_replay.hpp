// PcdReplay: a DepthCamera that plays PCD files as frames, one file per frame, in order.
//
// Frames: points are given as the files store them (the capture's own frame, which for a
// single-view capture is the camera's); frame.p_CV is the translation of the file's VIEWPOINT
// (the sensor origin in that frame) and frame.X_WC is config.X_WC when set (a calibrated fixed
// mount), else empty. With config.X_CF (the file's frame F is not the sensor's: a cloud in a
// robot's frame, or one whose VIEWPOINT is not its sensor) the points are given in C, X_CF * p,
// and p_CV is C's origin. Organized files give organized frames (NaN holes kept).
// Real-time safety: every file is decoded at configure(); read() copies into the caller's
// frame without allocation.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "cgrasp/hal/camera/depth_camera.hpp"
#include "cgrasp/hal/camera/pcd_file.hpp"

namespace cgrasp::hal {

struct PcdReplayConfig {
  std::vector<std::filesystem::path> files;  // played in this order
  bool loop = false;                         // false: read() after the last file is kUnavailable
  std::optional<lib::Isometry3> X_WC;        // camera pose in W for every frame, when known
  CameraIntrinsics intrinsics;               // reported by intrinsics(); width/height from the first file
  std::optional<lib::Isometry3> X_CF;        // the files' frame in the camera's, when not the same
};

class PcdReplay final : public DepthCamera {
 public:
  explicit PcdReplay(PcdReplayConfig config);

  // Loads every file. kInvalidArgument for no files or a non-rigid X_WC; load_pcd's errors
  // (kNotFound, kParseError, kIoError) name the failing file. On error state() is kError.
  [[nodiscard]] lib::Status configure() override;
  // The next file's points. kFailedPrecondition before configure(); kCapacityExceeded when the
  // frame cannot hold the cloud (the position in the stream is kept); kUnavailable at the end
  // of a non-looping stream.
  [[nodiscard]] lib::Status read(CameraFrame& frame) override;
  [[nodiscard]] CameraIntrinsics intrinsics() const override;
  [[nodiscard]] LifecycleState state() const override { return state_; }
  [[nodiscard]] std::string_view name() const override { return "pcd_replay"; }

  [[nodiscard]] std::size_t frame_count() const noexcept { return clouds_.size(); }
  // The decoded clouds, for callers that want colour or the full viewpoint (valid after configure()).
  [[nodiscard]] const std::vector<PcdCloud>& clouds() const noexcept { return clouds_; }
  // The largest cloud, to size CameraFrame capacity at init.
  [[nodiscard]] std::size_t max_points() const noexcept;

 private:
  PcdReplayConfig config_;
  LifecycleState state_ = LifecycleState::kUnconfigured;
  std::vector<PcdCloud> clouds_;
  std::size_t next_ = 0;
  std::uint64_t sequence_ = 0;
};

}  // namespace cgrasp::hal
