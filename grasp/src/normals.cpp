#include "cgrasp/grasp/normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cgrasp/grasp/scatter_sum.hpp"

namespace cgrasp::grasp {

namespace {
Eigen::Vector3f nan_vector() noexcept { return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()); }
}  // namespace

Eigen::Vector3f estimate_normal(std::span<const Eigen::Vector3f> neighbours_F, const Eigen::Vector3f& p_F,
                                const Eigen::Vector3f& viewpoint_F) noexcept {
  if (neighbours_F.size() < 3) return nan_vector();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : neighbours_F) mean += q.cast<double>();
  mean /= static_cast<double>(neighbours_F.size());
  ScatterSum scatter;
  for (const auto& q : neighbours_F) scatter.add(q.cast<double>() - mean);
  const Eigen::Matrix3d cov = scatter.matrix() / static_cast<double>(neighbours_F.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Eigen::Vector3d ev = es.eigenvalues();
  // Collinear (or coincident) neighbours: the two smallest eigenvalues vanish together.
  if (!(ev(2) > 0.0) || !(ev(1) > 1e-6 * ev(2))) return nan_vector();
  Eigen::Vector3f n = es.eigenvectors().col(0).cast<float>().normalized();
  if (n.dot(viewpoint_F - p_F) < 0.f) n = -n;
  return n;
}

Eigen::Vector3f principal_axis(std::span<const Eigen::Vector3f> points_F, const Eigen::Vector3f& n_F) noexcept {
  const Eigen::Vector3f helper = std::fabs(n_F.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  Eigen::Vector3f a = n_F.cross(helper).normalized();
  const Eigen::Vector3f b = n_F.cross(a);
  if (points_F.size() < 2) return a;
  double mu_a = 0, mu_b = 0;
  for (const auto& p : points_F) mu_a += a.dot(p), mu_b += b.dot(p);
  mu_a /= static_cast<double>(points_F.size());
  mu_b /= static_cast<double>(points_F.size());
  double saa = 0, sab = 0, sbb = 0;
  for (const auto& p : points_F) {
    const double da = a.dot(p) - mu_a, db = b.dot(p) - mu_b;
    saa += da * da, sab += da * db, sbb += db * db;
  }
  // Major axis of the 2x2 covariance [[saa, sab], [sab, sbb]].
  const double angle = 0.5 * std::atan2(2.0 * sab, saa - sbb);
  return (a * static_cast<float>(std::cos(angle)) + b * static_cast<float>(std::sin(angle))).normalized();
}

Normals::Normals(const GraspConfig& config)
    : config_(config),
      normals_(config.max_object_points),
      centroids_(config.max_object_points),
      candidates_(config.max_candidates),
      state_(config.max_object_points),
      voxels_(config.max_object_points) {}

Eigen::Vector3f Normals::normal_at(std::size_t i) const noexcept {
  const std::span<const Eigen::Vector3f> object = object_;
  const PointGrid& grid = *grid_;
  const int k = config_.normal_k;
  std::array<std::uint32_t, kMaxNormalK> best_idx{};
  std::array<float, kMaxNormalK> best_d2{};
  std::array<Eigen::Vector3f, kMaxNormalK> nb;
  int found = 0;
  grid.for_each_within(object[i], static_cast<float>(config_.normal_radius_m), [&](std::uint32_t j, float d2) {
    // Insertion into the k best, sorted by distance.
    if (found == k && d2 >= best_d2[k - 1]) return;
    int pos = found < k ? found++ : k - 1;
    while (pos > 0 && best_d2[pos - 1] > d2) {
      best_d2[pos] = best_d2[pos - 1];
      best_idx[pos] = best_idx[pos - 1];
      --pos;
    }
    best_d2[pos] = d2;
    best_idx[pos] = j;
  });
  for (int m = 0; m < found; ++m) nb[m] = object[best_idx[m]];
  return estimate_normal(std::span<const Eigen::Vector3f>(nb.data(), found), object[i], camera_);
}

const Eigen::Vector3f& Normals::normal(std::uint32_t i) noexcept {
  if (state_[i] == 1) {
    normals_[i] = normal_at(i);
    state_[i] = 2;
  }
  return normals_[i];
}

lib::Result<std::span<const std::uint32_t>> Normals::candidates(std::span<const Eigen::Vector3f> object_F,
                                                                const PointGrid& grid,
                                                                const Eigen::Vector3f& p_camera_F,
                                                                lib::Deadline deadline) noexcept {
  candidates_.clear();
  normals_.clear();
  object_ = object_F;
  grid_ = &grid;
  camera_ = p_camera_F;
  CGRASP_RETURN_IF_ERROR(normals_.resize(object_F.size()));
  std::fill(normals_.begin(), normals_.end(), nan_vector());
  CGRASP_RETURN_IF_ERROR(centroids_.resize(centroids_.capacity()));
  CGRASP_ASSIGN_OR_RETURN(
      const std::size_t voxels,
      voxels_.filter(object_F, static_cast<float>(config_.candidate_voxel_m), centroids_.span(), deadline));
  CGRASP_RETURN_IF_ERROR(state_.resize(object_F.size()));
  std::fill(state_.begin(), state_.end(), std::uint8_t{0});
  const float search = static_cast<float>(config_.candidate_voxel_m) * 1.7320508f;  // voxel diagonal
  for (std::size_t v = 0; v < voxels; ++v) {
    if ((v & 31) == 31 && deadline.expired()) {  // 32 voxels: a few microseconds
      return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired during the normals");
    }
    std::uint32_t nearest = 0;
    float best = std::numeric_limits<float>::max();
    grid.for_each_within(centroids_[v], search, [&](std::uint32_t j, float d2) {
      if (d2 < best) best = d2, nearest = j;
    });
    if (best == std::numeric_limits<float>::max() || state_[nearest] != 0) continue;
    state_[nearest] = 1;
    if (!candidates_.push_back(nearest).ok()) {
      return lib::make_error(lib::ErrorCode::kCapacityExceeded,
                             "more than max_candidates = %zu down-sampled normals; raise it or candidate_voxel_m",
                             candidates_.capacity());
    }
  }
  return std::span<const std::uint32_t>(candidates_.span());
}

}  // namespace cgrasp::grasp
