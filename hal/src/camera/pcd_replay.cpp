#include "cgrasp/hal/camera/pcd_replay.hpp"

#include <algorithm>
#include <chrono>

namespace cgrasp::hal {

PcdReplay::PcdReplay(PcdReplayConfig config) : config_(std::move(config)) {}

lib::Status PcdReplay::configure() {
  state_ = LifecycleState::kError;
  clouds_.clear();
  next_ = 0;
  sequence_ = 0;
  if (config_.files.empty()) return lib::Status(lib::ErrorCode::kInvalidArgument, "pcd_replay: no files to play");
  if (config_.X_WC) {
    auto rigid = lib::rigid_transform_from_matrix(config_.X_WC->matrix());
    if (!rigid.ok()) return lib::Status(lib::ErrorCode::kInvalidArgument, "pcd_replay: X_WC is not a rigid transform");
  }
  if (config_.X_CF && !lib::rigid_transform_from_matrix(config_.X_CF->matrix()).ok()) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "pcd_replay: X_CF is not a rigid transform");
  }
  clouds_.reserve(config_.files.size());
  for (const auto& file : config_.files) {
    auto cloud = load_pcd(file);
    if (!cloud.ok()) {
      clouds_.clear();
      return cloud.status();
    }
    clouds_.push_back(std::move(cloud).value());
  }
  state_ = LifecycleState::kActive;
  return lib::Status::ok_status();
}

lib::Status PcdReplay::read(CameraFrame& frame) {
  if (state_ != LifecycleState::kActive) {
    return lib::Status(lib::ErrorCode::kFailedPrecondition, "pcd_replay: read() before a successful configure()");
  }
  if (next_ == clouds_.size()) {
    if (!config_.loop) {
      return lib::make_error(lib::ErrorCode::kUnavailable, "pcd_replay: end of stream after %zu frames",
                             clouds_.size());
    }
    next_ = 0;
  }
  const PcdCloud& cloud = clouds_[next_];
  if (frame.capacity() < cloud.points.size()) {
    return lib::make_error(lib::ErrorCode::kCapacityExceeded, "pcd_replay: frame holds %zu points, file %zu has %zu",
                           frame.capacity(), next_, cloud.points.size());
  }
  frame.points_C.assign(cloud.points.begin(), cloud.points.end());  // within capacity: no allocation
  if (config_.X_CF) {
    const Eigen::Isometry3f X_CF = config_.X_CF->cast<float>();
    for (Eigen::Vector3f& p : frame.points_C) p = X_CF * p;  // NaN holes stay NaN
  }
  frame.width = cloud.width;
  frame.height = cloud.height;
  frame.sequence = sequence_++;
  frame.timestamp_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  frame.p_CV = config_.X_CF ? lib::Vector3::Zero() : lib::Vector3(cloud.viewpoint.translation());
  frame.X_WC = config_.X_WC;
  ++next_;
  return lib::Status::ok_status();
}

CameraIntrinsics PcdReplay::intrinsics() const {
  CameraIntrinsics k = config_.intrinsics;
  if (!clouds_.empty()) {
    k.width = clouds_.front().width;
    k.height = clouds_.front().height;
  }
  return k;
}

std::size_t PcdReplay::max_points() const noexcept {
  std::size_t n = 0;
  for (const PcdCloud& c : clouds_) n = std::max(n, c.points.size());
  return n;
}

}  // namespace cgrasp::hal
