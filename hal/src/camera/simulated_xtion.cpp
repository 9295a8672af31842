#include "cgrasp/hal/camera/simulated_xtion.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

namespace cgrasp::hal {
namespace {

// Rows per noise stream: blocks are the unit of work for the threads and of determinism.
constexpr int kRowsPerBlock = 16;

std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Standard normal samples by the Box-Muller transform, two per 64-bit draw of the engine:
// exact in distribution up to the 2^-32 resolution of the uniforms (tails to about 6.6
// sigma), and several times cheaper than std::normal_distribution's polar method here.
class GaussianPairs {
 public:
  explicit GaussianPairs(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const std::uint64_t bits = rng_();
    const double u1 = (static_cast<double>(bits >> 32) + 0.5) * 0x1p-32;  // (0, 1): log is finite
    const double u2 = static_cast<double>(bits & 0xFFFFFFFFull) * 0x1p-32;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(angle);
    has_spare_ = true;
    return r * std::cos(angle);
  }

 private:
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

lib::Status check_rigid(const lib::Isometry3& X, const char* what) {
  auto r = lib::rigid_transform_from_matrix(X.matrix());
  if (!r.ok()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "%s: %.*s", what,
                           static_cast<int>(r.status().message().size()), r.status().message().data());
  }
  return lib::Status::ok_status();
}

}  // namespace

lib::Result<lib::Isometry3> look_at(const lib::Vector3& eye_W, const lib::Vector3& target_W, const lib::Vector3& up_W) {
  if (!eye_W.allFinite() || !target_W.allFinite() || !up_W.allFinite()) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "look_at: eye, target and up must be finite");
  }
  const lib::Vector3 view = target_W - eye_W;
  if (view.norm() < 1e-9) return lib::Status(lib::ErrorCode::kInvalidArgument, "look_at: eye and target coincide");
  const lib::Vector3 z = view.normalized();
  const lib::Vector3 right = z.cross(up_W);
  if (right.norm() < 1e-9) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "look_at: up is parallel to the view direction");
  }
  const lib::Vector3 x = right.normalized();
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = z.cross(x);  // image down
  X_WC.linear().col(2) = z;
  X_WC.translation() = eye_W;
  return X_WC;
}

lib::Result<lib::Isometry3> orbit_camera(const lib::Vector3& target_W, double distance_m, double elevation_rad,
                                         double azimuth_rad) {
  if (!(distance_m > 0.0) || !std::isfinite(distance_m) || !std::isfinite(elevation_rad) ||
      !std::isfinite(azimuth_rad)) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "orbit_camera: distance must be > 0 and angles finite");
  }
  const lib::Vector3 towards_camera(std::cos(elevation_rad) * std::cos(azimuth_rad),
                                    std::cos(elevation_rad) * std::sin(azimuth_rad), std::sin(elevation_rad));
  return look_at(target_W + distance_m * towards_camera, target_W);
}

lib::Isometry3 default_camera_pose(const sim::Scene& scene) {
  // Cannot fail: finite target, positive distance, 45 degrees is not vertical.
  return orbit_camera(scene.object_bounds_W().center(), 0.8, std::numbers::pi / 4, std::numbers::pi).value();
}

SimulatedXtion::SimulatedXtion(sim::Scene scene, const SimulatedXtionConfig& config)
    : scene_(std::move(scene)), config_(config) {}

SimulatedXtion::~SimulatedXtion() { stop_workers(); }

void SimulatedXtion::stop_workers() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
  workers_.clear();
  quit_ = false;
}

lib::Status SimulatedXtion::configure() {
  stop_workers();
  state_ = LifecycleState::kError;
  CGRASP_RETURN_IF_ERROR(validate(config_.intrinsics));
  CGRASP_RETURN_IF_ERROR(check_rigid(config_.X_WC, "simulated_xtion X_WC"));
  if (!(config_.noise_coefficient_per_m >= 0.0) || !std::isfinite(config_.noise_coefficient_per_m)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "noise coefficient %g must be finite and >= 0",
                           config_.noise_coefficient_per_m);
  }
  if (config_.threads < 1 || config_.threads > 64) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "threads %d must be 1..64", config_.threads);
  }
  // Workers start having "seen" the current generation, so they wait for the next job.
  for (int i = 1; i < config_.threads; ++i) workers_.emplace_back([this, g = job_generation_] { worker_loop(g); });
  sequence_ = 0;
  state_ = LifecycleState::kActive;
  return lib::Status::ok_status();
}

lib::Status SimulatedXtion::set_pose(const lib::Isometry3& X_WC) {
  CGRASP_RETURN_IF_ERROR(check_rigid(X_WC, "simulated_xtion set_pose"));
  config_.X_WC = X_WC;
  return lib::Status::ok_status();
}

SimulatedXtion::PixelRect SimulatedXtion::object_footprint() const noexcept {
  const CameraIntrinsics& k = config_.intrinsics;
  const PixelRect full{0, k.width, 0, k.height};
  const lib::Isometry3 X_CW = config_.X_WC.inverse();
  double u_lo = std::numeric_limits<double>::infinity(), v_lo = u_lo, u_hi = -u_lo, v_hi = -u_lo;
  const sim::Aabb& box = scene_.object_bounds_W();
  for (int c = 0; c < 8; ++c) {
    const lib::Vector3 p_C = X_CW * box.corner(static_cast<sim::Aabb::CornerType>(c));
    if (p_C.z() < 1e-6) return full;  // the box reaches behind the camera: no projection
    const double u = k.fx * p_C.x() / p_C.z() + k.cx;
    const double v = k.fy * p_C.y() / p_C.z() + k.cy;
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  // The box's projection contains the object's; one pixel of margin absorbs rounding.
  const auto clamp_to = [](double x, int hi) { return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(hi))); };
  return {clamp_to(std::floor(u_lo) - 1, k.width), clamp_to(std::ceil(u_hi) + 2, k.width),
          clamp_to(std::floor(v_lo) - 1, k.height), clamp_to(std::ceil(v_hi) + 2, k.height)};
}

void SimulatedXtion::render_blocks(std::uint64_t frame, Eigen::Vector3f* out) {
  const int height = config_.intrinsics.height;
  for (int b = next_block_.fetch_add(1); b * kRowsPerBlock < height; b = next_block_.fetch_add(1)) {
    render_rows(b * kRowsPerBlock, std::min(height, (b + 1) * kRowsPerBlock),
                splitmix64(config_.seed ^ splitmix64(frame * 4096 + static_cast<std::uint64_t>(b))), out);
  }
}

void SimulatedXtion::render_rows(int row_begin, int row_end, std::uint64_t stream, Eigen::Vector3f* out) const {
  const CameraIntrinsics& k = config_.intrinsics;
  const lib::Matrix3 R_WC = config_.X_WC.linear();
  const lib::Vector3 eye_W = config_.X_WC.translation();
  const double sigma_per_z2 = config_.noise_coefficient_per_m;
  // A ray can reach max_range_m in depth plus a few sigma of noise; cast a little past it.
  const double max_ray_m = k.max_range_m * 1.5;
  GaussianPairs gauss(stream);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = row_begin; v < row_end; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      // Computed per pixel in double: cheaper than loading a table, exact to rounding.
      const lib::Vector3 d_C = lib::Vector3((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).normalized();
      const lib::Vector3 d_W = R_WC * d_C;
      const bool may_see_object =
          v >= footprint_.v_begin && v < footprint_.v_end && u >= footprint_.u_begin && u < footprint_.u_end;
      const sim::RayHit hit = scene_.cast_ray(eye_W, d_W, d_W.cwiseInverse(), max_ray_m / d_C.z(), may_see_object);
      Eigen::Vector3f& p = out[i];
      if (!hit.hit()) {
        p.setConstant(nan);
        continue;
      }
      double z = hit.distance_m * d_C.z();
      if (sigma_per_z2 > 0.0) z += sigma_per_z2 * z * z * gauss();
      if (z < k.min_range_m || z > k.max_range_m) {
        p.setConstant(nan);
        continue;
      }
      p = (d_C * (z / d_C.z())).cast<float>();
    }
  }
}

void SimulatedXtion::worker_loop(std::uint64_t seen) {
  for (;;) {
    Eigen::Vector3f* out = nullptr;
    std::uint64_t frame = 0;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || job_generation_ != seen; });
      if (quit_) return;
      seen = job_generation_;
      out = job_out_;
      frame = job_frame_;
    }
    render_blocks(frame, out);
    {
      std::lock_guard lock(mutex_);
      --jobs_pending_;
    }
    done_.notify_one();
  }
}

lib::Status SimulatedXtion::read(CameraFrame& frame) {
  if (state_ != LifecycleState::kActive) {
    return lib::Status(lib::ErrorCode::kFailedPrecondition, "simulated_xtion: read() before a successful configure()");
  }
  const CameraIntrinsics& k = config_.intrinsics;
  const std::size_t n = static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height);
  if (frame.capacity() < n) {
    return lib::make_error(lib::ErrorCode::kCapacityExceeded, "simulated_xtion: frame holds %zu points, needs %zu",
                           frame.capacity(), n);
  }
  frame.points_C.resize(n);  // within capacity: no allocation
  const std::uint64_t this_frame = sequence_++;
  Eigen::Vector3f* out = frame.points_C.data();
  next_block_.store(0);
  footprint_ = object_footprint();
  if (!workers_.empty()) {
    {
      std::lock_guard lock(mutex_);
      job_out_ = out;
      job_frame_ = this_frame;
      jobs_pending_ = static_cast<int>(workers_.size());
      ++job_generation_;
    }
    wake_.notify_all();
  }
  render_blocks(this_frame, out);
  if (!workers_.empty()) {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return jobs_pending_ == 0; });
  }
  frame.width = k.width;
  frame.height = k.height;
  frame.sequence = this_frame;
  frame.timestamp_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  frame.p_CV = lib::Vector3::Zero();
  frame.X_WC = config_.X_WC;
  return lib::Status::ok_status();
}

}  // namespace cgrasp::hal
