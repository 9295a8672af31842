#include "cgrasp/hal/camera/openni2_xtion.hpp"

#include <OpenNI.h>

#include <chrono>
#include <cmath>
#include <limits>

namespace cgrasp::hal {
namespace {

lib::Status oni_error(lib::ErrorCode code, const char* what) {
  return lib::make_error(code, "openni2_xtion: %s: %s", what, openni::OpenNI::getExtendedError());
}

}  // namespace

struct OpenNi2Xtion::Device {
  bool initialized = false;
  openni::Device device;
  openni::VideoStream depth;
  bool started = false;

  ~Device() {
    if (started) depth.stop();
    if (depth.isValid()) depth.destroy();
    if (device.isValid()) device.close();
    if (initialized) openni::OpenNI::shutdown();
  }
};

bool openni2_available() noexcept { return true; }

OpenNi2Xtion::OpenNi2Xtion(OpenNi2XtionConfig config) : config_(std::move(config)) {}
OpenNi2Xtion::~OpenNi2Xtion() = default;

lib::Status OpenNi2Xtion::configure() {
  device_.reset();
  state_ = LifecycleState::kError;
  if (config_.width <= 0 || config_.height <= 0 || config_.fps <= 0 || config_.read_timeout_ms < 0) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "openni2_xtion: width, height, fps must be > 0");
  }
  auto dev = std::make_unique<Device>();
  if (openni::OpenNI::initialize() != openni::STATUS_OK) return oni_error(lib::ErrorCode::kUnavailable, "initialize");
  dev->initialized = true;
  // Enumerate first: opening ANY_DEVICE with nothing attached is an error anyway, and this
  // gives the clear message.
  openni::Array<openni::DeviceInfo> devices;
  openni::OpenNI::enumerateDevices(&devices);
  if (devices.getSize() == 0) {
    return lib::Status(lib::ErrorCode::kUnavailable, "openni2_xtion: no Xtion found (OpenNI2 lists no device)");
  }
  const char* uri = config_.device_uri.empty() ? openni::ANY_DEVICE : config_.device_uri.c_str();
  if (dev->device.open(uri) != openni::STATUS_OK) return oni_error(lib::ErrorCode::kUnavailable, "open device");
  if (dev->depth.create(dev->device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    return oni_error(lib::ErrorCode::kUnavailable, "create depth stream");
  }
  const openni::SensorInfo& info = dev->depth.getSensorInfo();
  const openni::Array<openni::VideoMode>& modes = info.getSupportedVideoModes();
  int chosen = -1;
  for (int i = 0; i < modes.getSize(); ++i) {
    if (modes[i].getResolutionX() == config_.width && modes[i].getResolutionY() == config_.height &&
        modes[i].getFps() == config_.fps && modes[i].getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_1_MM) {
      chosen = i;
    }
  }
  if (chosen < 0) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "openni2_xtion: no %dx%d@%d depth mode in 1 mm format",
                           config_.width, config_.height, config_.fps);
  }
  if (dev->depth.setVideoMode(modes[chosen]) != openni::STATUS_OK)
    return oni_error(lib::ErrorCode::kUnavailable, "set mode");
  dev->depth.setMirroringEnabled(false);
  if (dev->depth.start() != openni::STATUS_OK) return oni_error(lib::ErrorCode::kUnavailable, "start depth stream");
  dev->started = true;
  intrinsics_ = CameraIntrinsics{};
  intrinsics_.width = config_.width;
  intrinsics_.height = config_.height;
  intrinsics_.fx = config_.width / (2.0 * std::tan(0.5 * dev->depth.getHorizontalFieldOfView()));
  intrinsics_.fy = config_.height / (2.0 * std::tan(0.5 * dev->depth.getVerticalFieldOfView()));
  intrinsics_.cx = 0.5 * (config_.width - 1);
  intrinsics_.cy = 0.5 * (config_.height - 1);
  CGRASP_RETURN_IF_ERROR(validate(intrinsics_));
  device_ = std::move(dev);
  sequence_ = 0;
  state_ = LifecycleState::kActive;
  return lib::Status::ok_status();
}

lib::Status OpenNi2Xtion::read(CameraFrame& frame) {
  if (state_ != LifecycleState::kActive || !device_) {
    return lib::Status(lib::ErrorCode::kFailedPrecondition, "openni2_xtion: read() before a successful configure()");
  }
  const std::size_t n = static_cast<std::size_t>(intrinsics_.width) * static_cast<std::size_t>(intrinsics_.height);
  if (frame.capacity() < n) {
    return lib::make_error(lib::ErrorCode::kCapacityExceeded, "openni2_xtion: frame holds %zu points, needs %zu",
                           frame.capacity(), n);
  }
  openni::VideoStream* streams[] = {&device_->depth};
  int ready = -1;
  if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, config_.read_timeout_ms) != openni::STATUS_OK) {
    return lib::make_error(lib::ErrorCode::kTimeout, "openni2_xtion: no depth frame within %d ms",
                           config_.read_timeout_ms);
  }
  openni::VideoFrameRef depth;
  if (device_->depth.readFrame(&depth) != openni::STATUS_OK || !depth.isValid()) {
    state_ = LifecycleState::kError;
    return oni_error(lib::ErrorCode::kUnavailable, "read depth frame");
  }
  if (depth.getWidth() != intrinsics_.width || depth.getHeight() != intrinsics_.height) {
    return lib::make_error(lib::ErrorCode::kInternal, "openni2_xtion: frame is %dx%d, mode is %dx%d", depth.getWidth(),
                           depth.getHeight(), intrinsics_.width, intrinsics_.height);
  }
  frame.points_C.resize(n);  // within capacity: no allocation
  const auto* row_bytes = static_cast<const std::uint8_t*>(depth.getData());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const CameraIntrinsics& k = intrinsics_;
  for (int v = 0; v < k.height; ++v) {
    const auto* row =
        reinterpret_cast<const openni::DepthPixel*>(row_bytes + static_cast<std::size_t>(v) * depth.getStrideInBytes());
    for (int u = 0; u < k.width; ++u) {
      Eigen::Vector3f& p = frame.points_C[static_cast<std::size_t>(v) * k.width + u];
      const double z = 1e-3 * row[u];
      if (row[u] == 0 || z < k.min_range_m || z > k.max_range_m) {
        p.setConstant(nan);
        continue;
      }
      p = Eigen::Vector3f(static_cast<float>((u - k.cx) * z / k.fx), static_cast<float>((v - k.cy) * z / k.fy),
                          static_cast<float>(z));
    }
  }
  frame.width = k.width;
  frame.height = k.height;
  frame.sequence = sequence_++;
  frame.timestamp_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  frame.p_CV = lib::Vector3::Zero();
  frame.X_WC = config_.X_WC;
  return lib::Status::ok_status();
}

}  // namespace cgrasp::hal
