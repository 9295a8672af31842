#include "cgrasp/grasp/unseen_part.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cgrasp/lib/invariant.hpp"

namespace cgrasp::grasp {

namespace {
lib::Status timeout() {
  return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired during the unseen part");
}
}  // namespace

UnseenPart::UnseenPart(const GraspConfig& config)
    : config_(config),
      image_(std::make_unique<std::int32_t[]>(static_cast<std::size_t>(config.max_boundary_image_px) *
                                              static_cast<std::size_t>(config.max_boundary_image_px))),
      image_range_(std::make_unique<float[]>(static_cast<std::size_t>(config.max_boundary_image_px) *
                                             static_cast<std::size_t>(config.max_boundary_image_px))),
      boundary_(config.max_object_points),
      points_(config.max_unseen_points) {}

lib::Status UnseenPart::generate(std::span<const Eigen::Vector3f> object, const Eigen::Vector3f& p_camera_F,
                                 lib::Deadline deadline) noexcept {
  points_.clear();
  boundary_.clear();
  if (object.empty()) return lib::Status::ok_status();
  if (object.size() > boundary_.capacity()) {
    return lib::make_error(lib::ErrorCode::kCapacityExceeded, "unseen part: %zu object points > capacity %zu",
                           object.size(), boundary_.capacity());
  }
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : object) centroid += p;
  centroid /= static_cast<float>(object.size());
  const float range = (centroid - p_camera_F).norm();
  if (!(range > 1e-6f)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "unseen part: the camera sits at the object's centroid");
  }
  // Image plane facing the centroid: forward f, right r, up u.
  const Eigen::Vector3f f = (centroid - p_camera_F) / range;
  const Eigen::Vector3f helper = std::fabs(f.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  const Eigen::Vector3f r = f.cross(helper).normalized();
  const Eigen::Vector3f u = f.cross(r);
  float umin = std::numeric_limits<float>::max(), umax = -umin, vmin = umin, vmax = -umin;
  std::size_t in_front = 0;
  for (const auto& p : object) {
    const Eigen::Vector3f d = p - p_camera_F;
    const float depth = d.dot(f);
    if (depth <= 1e-6f) continue;
    ++in_front;
    const float pu = d.dot(r) / depth, pv = d.dot(u) / depth;
    umin = std::min(umin, pu), umax = std::max(umax, pu);
    vmin = std::min(vmin, pv), vmax = std::max(vmax, pv);
  }
  if (deadline.expired()) return timeout();
  if (in_front == 0) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "unseen part: no object point in front of the camera");
  }
  const int max_px = config_.max_boundary_image_px - 2;  // one empty pixel of margin each side
  float step = static_cast<float>(config_.boundary_pixel_scale * config_.voxel_m) / range;
  step =
      std::max({step, (umax - umin) / static_cast<float>(max_px - 1), (vmax - vmin) / static_cast<float>(max_px - 1)});
  const int w = static_cast<int>((umax - umin) / step) + 3, h = static_cast<int>((vmax - vmin) / step) + 3;
  std::fill(image_.get(), image_.get() + static_cast<std::size_t>(w) * h, -1);
  for (std::size_t i = 0; i < object.size(); ++i) {
    const Eigen::Vector3f d = object[i] - p_camera_F;
    const float depth = d.dot(f);
    if (depth <= 1e-6f) continue;
    const int px = 1 + std::clamp(static_cast<int>((d.dot(r) / depth - umin) / step), 0, w - 3);
    const int py = 1 + std::clamp(static_cast<int>((d.dot(u) / depth - vmin) / step), 0, h - 3);
    const std::size_t cell = static_cast<std::size_t>(py) * w + px;
    const float dist = d.norm();
    if (image_[cell] < 0 || dist > image_range_[cell]) {
      image_[cell] = static_cast<std::int32_t>(i);
      image_range_[cell] = dist;
    }
  }
  const float depth_m = static_cast<float>(config_.unseen_depth_m), step_m = static_cast<float>(config_.unseen_step_m);
  const int samples = std::max(1, static_cast<int>(depth_m / step_m));
  Eigen::Vector3f* out = points_.data();  // filled by index after a capacity check per ray
  std::size_t count = 0;
  for (int py = 1; py < h - 1; ++py) {
    if (deadline.expired()) return timeout();
    for (int px = 1; px < w - 1; ++px) {
      const std::int32_t idx = image_[static_cast<std::size_t>(py) * w + px];
      if (idx < 0) continue;
      const bool edge = image_[static_cast<std::size_t>(py) * w + px - 1] < 0 ||
                        image_[static_cast<std::size_t>(py) * w + px + 1] < 0 ||
                        image_[static_cast<std::size_t>(py - 1) * w + px] < 0 ||
                        image_[static_cast<std::size_t>(py + 1) * w + px] < 0;
      if (!edge) continue;
      CGRASP_INVARIANT(boundary_.push_back(static_cast<std::uint32_t>(idx)).ok(),
                       "buffers are sized for every point at construction");  // one per pixel <= object size
      if (count + static_cast<std::size_t>(samples) > points_.capacity()) {
        return lib::make_error(lib::ErrorCode::kCapacityExceeded,
                               "unseen part: rays need more than max_unseen_points = %zu points", points_.capacity());
      }
      const Eigen::Vector3f& p = object[static_cast<std::size_t>(idx)];
      const Eigen::Vector3f ray = (p - p_camera_F).normalized();
      for (int s = 1; s <= samples; ++s) out[count++] = p + ray * (step_m * static_cast<float>(s));
      CGRASP_INVARIANT(points_.resize(count).ok(), "buffers are sized for every point at construction");
    }
  }
  return lib::Status::ok_status();
}

}  // namespace cgrasp::grasp
