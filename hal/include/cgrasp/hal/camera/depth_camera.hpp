// DepthCamera: the interface every depth source (simulated Xtion, PCD replay, OpenNI2 Xtion)
// implements, and CameraFrame, the fixed-capacity buffer it fills.
//
// Frames: points are in the camera's optical frame C (z forward, x right, y down), metres.
// An organized frame has width x height points in row-major order with NaN for holes; an
// unorganized one has height == 1. X_WC is the camera pose in the world when the source
// knows it (simulation, a fixed calibrated mount), else absent.
// Real-time safety: read() writes into a frame whose capacity was reserved at init and
// makes no heap allocation (PCD replay decodes at configure(), not at read()).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "cgrasp/hal/lifecycle.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/status.hpp"

namespace cgrasp::hal {

// Pinhole intrinsics; defaults are the Asus Xtion PRO Live's 640x480 depth stream.
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 570.3;
  double fy = 570.3;
  double cx = 319.5;
  double cy = 239.5;
  double min_range_m = 0.5;
  double max_range_m = 3.5;
};

// kInvalidArgument unless sizes and focal lengths are positive, the principal point lies in
// the image and 0 < min_range_m < max_range_m, all finite.
[[nodiscard]] lib::Status validate(const CameraIntrinsics& k) noexcept;

// The points of one 640x480 frame (the Xtion's depth image, CameraIntrinsics' default).
inline constexpr std::size_t kVgaFramePoints = std::size_t{640} * 480;

struct CameraFrame {
  // Reserves capacity for max_points; the only allocation a frame makes.
  explicit CameraFrame(std::size_t max_points = kVgaFramePoints) { points_C.reserve(max_points); }

  std::vector<Eigen::Vector3f> points_C;  // size() == width * height; never grows past capacity
  int width = 0;
  int height = 0;
  std::uint64_t sequence = 0;
  std::int64_t timestamp_ns = 0;             // steady clock at capture
  lib::Vector3 p_CV = lib::Vector3::Zero();  // sensor viewpoint in C (origin for a real camera)
  std::optional<lib::Isometry3> X_WC;

  [[nodiscard]] bool organized() const noexcept { return height > 1; }
  [[nodiscard]] std::size_t capacity() const noexcept { return points_C.capacity(); }
};

class DepthCamera {
 public:
  DepthCamera() = default;
  DepthCamera(const DepthCamera&) = delete;
  DepthCamera& operator=(const DepthCamera&) = delete;
  virtual ~DepthCamera() = default;

  // Opens the device or file and sizes buffers. kNotFound / kUnavailable when absent.
  [[nodiscard]] virtual lib::Status configure() = 0;
  // Fills frame (capacity reserved by the caller at init). kCapacityExceeded if it cannot hold
  // the source's frame; kUnavailable when the stream ended or the device stopped.
  [[nodiscard]] virtual lib::Status read(CameraFrame& frame) = 0;
  [[nodiscard]] virtual CameraIntrinsics intrinsics() const = 0;
  [[nodiscard]] virtual LifecycleState state() const = 0;
  [[nodiscard]] virtual std::string_view name() const = 0;
};

}  // namespace cgrasp::hal
