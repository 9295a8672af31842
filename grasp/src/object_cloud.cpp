#include "cgrasp/grasp/object_cloud.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "cgrasp/grasp/scatter_sum.hpp"
#include "cgrasp/lib/invariant.hpp"

namespace cgrasp::grasp {

namespace {
// Points between deadline checks: a few tens of microseconds of work, so a stage stops well
// within 1 ms of CPU after the deadline.
constexpr std::size_t kDeadlineStride = 2048;
constexpr std::size_t kScoreSample = 2000;  // RANSAC scores hypotheses on this many points

std::uint64_t next(std::uint64_t& s) noexcept {  // xorshift64*
  s ^= s >> 12;
  s ^= s << 25;
  s ^= s >> 27;
  return s * 0x2545F4914F6CDD1DULL;
}

lib::Status timeout(const char* stage) {
  return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired during %s", stage);
}

// find_plane()'s steps.

// Every stride-th point copied into arrays of x, y and z, so that the scoring loop vectorizes;
// the number of samples.
std::size_t copy_score_sample(std::span<const Eigen::Vector3f> points, std::size_t stride, float* x, float* y,
                              float* z) noexcept {
  std::size_t samples = 0;
  for (std::size_t i = 0; i < points.size(); i += stride, ++samples) {
    x[samples] = points[i].x();
    y[samples] = points[i].y();
    z[samples] = points[i].z();
  }
  return samples;
}

struct PlaneHypothesis {
  std::size_t score = 0;  // sample points within the band
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  float d = 0.f;
};

// RANSAC: planes through three random points, the one with most sample points within band.
PlaneHypothesis best_ransac_plane(std::span<const Eigen::Vector3f> points, const float* sx, const float* sy,
                                  const float* sz, std::size_t samples, float band, int iterations, std::uint64_t& rng,
                                  lib::Deadline deadline) noexcept {
  const std::size_t n = points.size();
  PlaneHypothesis best;
  for (int it = 0; it < iterations && !deadline.expired(); ++it) {
    const Eigen::Vector3f& a = points[next(rng) % n];
    const Eigen::Vector3f& b = points[next(rng) % n];
    const Eigen::Vector3f& c = points[next(rng) % n];
    Eigen::Vector3f normal = (b - a).cross(c - a);
    const float len = normal.norm();
    if (!(len > 1e-9f)) continue;
    normal /= len;
    const float d = -normal.dot(a);
    const float nx = normal.x(), ny = normal.y(), nz = normal.z();  // summed as Eigen's dot() sums
    unsigned score = 0;
#pragma omp simd reduction(+ : score)
    for (std::size_t k = 0; k < samples; ++k)
      score += std::fabs(nx * sx[k] + (ny * sy[k] + nz * sz[k]) + d) <= band ? 1u : 0u;
    if (score > best.score) {
      best.score = score;
      best.n = normal;
      best.d = d;
    }
  }
  return best;
}

// The indices of the points within band of the hypothesis (written to inlier, whose capacity is
// at least the point count), their count, and their mean summed into mean.
std::size_t band_inliers(std::span<const Eigen::Vector3f> points, const PlaneHypothesis& plane, float band,
                         std::uint32_t* inlier, Eigen::Vector3d& mean) noexcept {
  std::size_t count = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    inlier[count] = static_cast<std::uint32_t>(i);
    const bool in_band = std::fabs(plane.n.dot(points[i]) + plane.d) <= band;
    if (in_band) mean += points[i].cast<double>();
    count += static_cast<std::size_t>(in_band);
  }
  return count;
}

struct PlaneFit {
  Eigen::Vector3f normal, short_axis, long_axis;  // the inliers' principal axes, smallest first
  float d = 0.f;
};

// Least-squares plane of the inliers about their mean.
PlaneFit fit_plane(std::span<const Eigen::Vector3f> points, const std::uint32_t* inlier, std::size_t count,
                   const Eigen::Vector3d& mean) noexcept {
  ScatterSum scatter;
  for (std::size_t k = 0; k < count; ++k) scatter.add(points[inlier[k]].cast<double>() - mean);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(scatter.matrix());
  PlaneFit fit;
  fit.normal = es.eigenvectors().col(0).cast<float>().normalized();
  fit.short_axis = es.eigenvectors().col(1).cast<float>();
  fit.long_axis = es.eigenvectors().col(2).cast<float>();
  fit.d = -fit.normal.dot(mean.cast<float>());
  return fit;
}

struct PlaneBand {
  Eigen::Vector2f lo, hi;  // the inliers' box in plane coordinates (long, short axis)
  std::size_t inliers = 0, above = 0, below = 0;
};

// The fitted plane's inliers in plane coordinates (written to uv, whose capacity is at least
// the point count), and the points beyond its band on either side.
PlaneBand plane_band(std::span<const Eigen::Vector3f> points, const PlaneFit& fit, float band,
                     Eigen::Vector2f* uv) noexcept {
  PlaneBand out;
  out.lo = Eigen::Vector2f::Constant(std::numeric_limits<float>::max());
  out.hi = -out.lo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float dist = fit.normal.dot(points[i]) + fit.d;
    out.above += static_cast<std::size_t>(dist > band);
    out.below += static_cast<std::size_t>(dist < -band);
    if (std::fabs(dist) <= band) {
      const Eigen::Vector2f s(fit.long_axis.dot(points[i]), fit.short_axis.dot(points[i]));
      out.lo = out.lo.cwiseMin(s);
      out.hi = out.hi.cwiseMax(s);
      uv[out.inliers++] = s;
    }
  }
  return out;
}
}  // namespace

ObjectCloud::ObjectCloud(const GraspConfig& config)
    : config_(config),
      remaining_(config.max_scene_voxels),
      object_(config.max_object_points),
      neighbours_(config.max_neighbour_points),
      clusters_(config.max_clusters),
      moments_(config.max_clusters),
      label_cluster_(config.max_scene_voxels),
      labels_(config.max_scene_voxels),
      queue_(config.max_scene_voxels),
      plane_uv_(config.max_scene_voxels),
      free_in_cell_(config.max_scene_voxels),
      planes_(kMaxPlanes),
      patch_cells_(kPatchGridSide * kPatchGridSide),
      patch_stack_(kPatchGridSide * kPatchGridSide),
      // n / max(1, n / kScoreSample) points: below 2 kScoreSample for every n.
      sample_x_(2 * kScoreSample),
      sample_y_(2 * kScoreSample),
      sample_z_(2 * kScoreSample),
      voxels_(config.max_scene_voxels),
      grid_(config.max_scene_voxels) {}

lib::Result<std::size_t> ObjectCloud::crop(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& p_camera,
                                           lib::Deadline deadline) noexcept {
  remaining_.clear();
  finite_ = 0;
  if (points.size() > config_.max_input_points) {
    voxels_.clear();  // downsample() then finds none
    return lib::make_error(lib::ErrorCode::kCapacityExceeded, "cloud of %zu points exceeds max_input_points %zu",
                           points.size(), config_.max_input_points);
  }
  VoxelCrop box;
  box.lo_F = config_.workspace_min_F.cast<float>();
  box.hi_F = config_.workspace_max_F.cast<float>();
  box.p_F = p_camera;
  box.r_min2 = static_cast<float>(config_.min_range_m * config_.min_range_m);
  box.r_max2 = static_cast<float>(config_.max_range_m * config_.max_range_m);
  CGRASP_ASSIGN_OR_RETURN(const VoxelSums sums,
                          voxels_.sum(points, static_cast<float>(config_.voxel_m), &box, deadline));
  finite_ = sums.finite;
  if (finite_ == 0)
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "cloud has no finite point (%zu NaN)", points.size());
  if (sums.kept == 0) {
    return lib::make_error(lib::ErrorCode::kNotFound, "none of %zu finite points is inside the workspace box and range",
                           finite_);
  }
  return sums.kept;
}

lib::Result<std::size_t> ObjectCloud::downsample() noexcept {
  CGRASP_RETURN_IF_ERROR(remaining_.resize(remaining_.capacity()));
  auto n = voxels_.centroids(remaining_.span());
  if (!n.ok()) {
    remaining_.clear();
    return n.status();
  }
  CGRASP_RETURN_IF_ERROR(remaining_.resize(*n));
  return *n;
}

bool ObjectCloud::find_plane(const Eigen::Vector3f& p_camera, bool orient_by_camera, lib::Deadline deadline,
                             Plane& out) noexcept {
  const std::size_t n = remaining_.size();
  if (n < 3 || n < static_cast<std::size_t>(config_.min_cluster_points)) return false;
  const std::span<const Eigen::Vector3f> points(remaining_.data(), n);
  const float band = static_cast<float>(config_.plane_distance_m);
  // Hypotheses are scored on a sample of fewer than 2 kScoreSample points (see the constructor).
  const std::size_t stride = std::max<std::size_t>(1, n / kScoreSample);
  const std::size_t samples = copy_score_sample(points, stride, sample_x_.data(), sample_y_.data(), sample_z_.data());
  const PlaneHypothesis best = best_ransac_plane(points, sample_x_.data(), sample_y_.data(), sample_z_.data(), samples,
                                                 band, config_.plane_iterations, rng_, deadline);
  if (best.score < 3 || deadline.expired()) return false;  // remove_planes reports the timeout
  // Least-squares refit on every inlier, then the plane's extent in its short direction. The
  // inliers' indices are kept for the covariance, and each refit inlier's coordinates in the
  // plane for its patches: two passes over every point instead of four.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::uint32_t* inlier = queue_.data();  // capacity max_scene_voxels >= n
  const std::size_t count = band_inliers(points, best, band, inlier, mean);
  if (static_cast<double>(count) < config_.plane_min_inlier_fraction * static_cast<double>(n)) return false;
  if (deadline.expired()) return false;
  mean /= static_cast<double>(count);
  const PlaneFit fit = fit_plane(points, inlier, count, mean);
  if (deadline.expired()) return false;
  // The side holding more points beyond the band is up when the camera cannot tell.
  Eigen::Vector2f* uv = plane_uv_.data();  // capacity max_scene_voxels >= n
  const PlaneBand plane = plane_band(points, fit, band, uv);
  const float min_extent = static_cast<float>(config_.plane_min_extent_m);
  if (!(plane.hi.y() - plane.lo.y() >= min_extent)) return false;
  // The band of a plane through several objects' faces (tops of equal height, bottoms) spans
  // the table without being a surface: only one connected patch that wide is a table or wall.
  if (!(largest_patch_extent_m({uv, plane.inliers}, plane.lo, plane.hi) >= min_extent)) return false;
  out.n_F = fit.normal;
  out.d = fit.d;
  out.inliers = static_cast<std::uint32_t>(plane.inliers);
  bool flip = out.signed_distance(p_camera) < 0.f;
  // A camera in the plane tells no side (the planner reports a measured one there).
  if (!orient_by_camera || std::fabs(out.signed_distance(p_camera)) < static_cast<float>(config_.min_camera_height_m)) {
    flip = plane.below > plane.above;
  }
  if (flip) {
    out.n_F = -out.n_F;
    out.d = -out.d;
  }
  return true;
}

float ObjectCloud::largest_patch_extent_m(std::span<const Eigen::Vector2f> uv, const Eigen::Vector2f& lo,
                                          const Eigen::Vector2f& hi) noexcept {
  // Cells of the cluster tolerance (coarser when the plane is wider than kPatchGridSide of them).
  const float span = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const float cell =
      std::max(static_cast<float>(config_.cluster_tolerance_m), span / static_cast<float>(kPatchGridSide - 1));
  const auto cells_along = [&](float extent) {
    return std::min<std::size_t>(kPatchGridSide, static_cast<std::size_t>(extent / cell) + 1);
  };
  const std::size_t nu = cells_along(hi.x() - lo.x()), nv = cells_along(hi.y() - lo.y());
  std::int32_t* grid = patch_cells_.data();  // 0 empty, -1 inliers not yet in a patch, 1 taken
  std::fill(grid, grid + nu * nv, 0);
  const auto index = [&](float u, float v) {
    const std::size_t iu = std::min(nu - 1, static_cast<std::size_t>(std::max(0.f, (u - lo.x()) / cell)));
    const std::size_t iv = std::min(nv - 1, static_cast<std::size_t>(std::max(0.f, (v - lo.y()) / cell)));
    return iu * nv + iv;
  };
  for (const Eigen::Vector2f& s : uv) grid[index(s.x(), s.y())] = -1;
  // Flood fill over the 8 neighbours of each cell; a patch's extent is its cell span.
  float best = 0.f;
  std::uint32_t* stack = patch_stack_.data();  // each cell is pushed once
  for (std::size_t start = 0; start < nu * nv; ++start) {
    if (grid[start] != -1) continue;
    std::size_t top = 0;
    stack[top++] = static_cast<std::uint32_t>(start);
    grid[start] = 1;
    std::size_t u_min = nu, u_max = 0, v_min = nv, v_max = 0;
    while (top > 0) {
      const std::size_t c = stack[--top];
      const std::size_t cu = c / nv, cv = c % nv;
      u_min = std::min(u_min, cu);
      u_max = std::max(u_max, cu);
      v_min = std::min(v_min, cv);
      v_max = std::max(v_max, cv);
      for (std::size_t u = cu > 0 ? cu - 1 : 0; u <= std::min(nu - 1, cu + 1); ++u) {
        for (std::size_t v = cv > 0 ? cv - 1 : 0; v <= std::min(nv - 1, cv + 1); ++v) {
          if (grid[u * nv + v] != -1) continue;
          grid[u * nv + v] = 1;
          stack[top++] = static_cast<std::uint32_t>(u * nv + v);
        }
      }
    }
    const float extent = cell * static_cast<float>(std::min(u_max - u_min, v_max - v_min) + 1);
    best = std::max(best, extent);
  }
  return best;
}

lib::Result<int> ObjectCloud::remove_planes(const Eigen::Vector3f& p_camera, bool orient_by_camera,
                                            lib::Deadline deadline) noexcept {
  planes_.clear();
  rng_ = config_.seed * 0x9E3779B97F4A7C15ULL + 1;
  const float band = static_cast<float>(config_.plane_distance_m);
  for (int k = 0; k < std::min(config_.max_planes, kMaxPlanes); ++k) {
    if (deadline.expired()) return timeout("table removal");
    Plane plane;
    const bool found = find_plane(p_camera, orient_by_camera, deadline, plane);
    if (deadline.expired()) return timeout("table removal");  // also when the deadline cut the fit
    if (!found) break;
    CGRASP_INVARIANT(planes_.push_back(plane).ok(), "at most kMaxPlanes planes are searched");
    std::size_t kept = 0;
    for (std::size_t i = 0; i < remaining_.size(); ++i) {
      if ((i % kDeadlineStride) == 0 && i > 0 && deadline.expired()) return timeout("table removal");
      if (plane.signed_distance(remaining_[i]) > band) remaining_[kept++] = remaining_[i];
    }
    CGRASP_RETURN_IF_ERROR(remaining_.resize(kept));
  }
  if (remaining_.empty()) {
    return lib::make_error(lib::ErrorCode::kNotFound, "nothing is left above the %zu removed plane(s)", planes_.size());
  }
  return static_cast<int>(planes_.size());
}

float ObjectCloud::view_cone_resultant(const Eigen::Vector3f& p) const noexcept {
  const std::size_t n = remaining_.size();
  const std::size_t stride = std::max<std::size_t>(1, n / kScoreSample);
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; i += stride) {
    const Eigen::Vector3f d = remaining_[i] - p;
    const float len = d.norm();
    if (!(len > 1e-6f)) continue;
    sum += d / len;
    ++count;
  }
  return count == 0 ? 0.f : sum.norm() / static_cast<float>(count);
}

Eigen::Vector3f ObjectCloud::remaining_centroid() const noexcept {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : remaining_) sum += p.cast<double>();
  return remaining_.empty() ? Eigen::Vector3f::Zero()
                            : Eigen::Vector3f((sum / static_cast<double>(remaining_.size())).cast<float>());
}

std::size_t ObjectCloud::grow(std::uint32_t seed, std::int32_t label, lib::Deadline deadline) noexcept {
  const float tol = static_cast<float>(config_.cluster_tolerance_m);
  const float tol2 = tol * tol;
  std::uint32_t* queue = queue_.data();  // each point enters once: capacity n suffices
  std::size_t tail = 0;
  queue[tail++] = seed;
  labels_[seed] = label;
  --free_in_cell_[grid_.cell_of(seed)];
  // Checked every 64 points grown: a large cluster takes milliseconds.
  for (std::size_t head = 0; head < tail; ++head) {
    if ((head & 63) == 63 && deadline.expired()) return 0;
    const Eigen::Vector3f q = remaining_[queue[head]];
    grid_.for_each_cell_near(q, tol, [&](std::uint32_t cell) {
      if (free_in_cell_[cell] == 0) return;
      for (const std::uint32_t j : grid_.cell_points(cell)) {
        if (labels_[j] >= 0 || !((remaining_[j] - q).squaredNorm() <= tol2)) continue;
        labels_[j] = label;
        queue[tail++] = j;
        --free_in_cell_[cell];
      }
    });
  }
  return tail;
}

bool ObjectCloud::summarize_clusters(lib::Deadline deadline) noexcept {
  // Each pass visits every point once for all clusters (their moments side by side), adding a
  // cluster's points in index order as a pass per cluster would.
  const std::size_t n = remaining_.size();
  std::fill(label_cluster_.begin(), label_cluster_.end(), -1);
  CGRASP_INVARIANT(moments_.resize(clusters_.size()).ok(), "moments_ holds max_clusters, as clusters_");
  for (std::size_t k = 0; k < clusters_.size(); ++k) {
    label_cluster_[static_cast<std::size_t>(clusters_[k].label)] = static_cast<std::int32_t>(k);
    ClusterMoments& m = moments_[k];
    m.sum = Eigen::Vector3d::Zero();
    m.lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    m.hi = -m.lo;
    m.scatter = ScatterSum{};
    m.a_lo = m.lo;
    m.a_hi = m.hi;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t k = label_cluster_[static_cast<std::size_t>(labels_[i])];
    if (k < 0) continue;
    ClusterMoments& m = moments_[static_cast<std::size_t>(k)];
    m.sum += remaining_[i].cast<double>();
    m.lo = m.lo.cwiseMin(remaining_[i]);
    m.hi = m.hi.cwiseMax(remaining_[i]);
  }
  if (deadline.expired()) return false;
  for (std::size_t k = 0; k < clusters_.size(); ++k)
    moments_[k].mean = moments_[k].sum / static_cast<double>(clusters_[k].points);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t k = label_cluster_[static_cast<std::size_t>(labels_[i])];
    if (k < 0) continue;
    ClusterMoments& m = moments_[static_cast<std::size_t>(k)];
    m.scatter.add(remaining_[i].cast<double>() - m.mean);
  }
  if (deadline.expired()) return false;
  for (std::size_t k = 0; k < clusters_.size(); ++k) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(moments_[k].scatter.matrix());
    moments_[k].axes = es.eigenvectors().cast<float>();
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t k = label_cluster_[static_cast<std::size_t>(labels_[i])];
    if (k < 0) continue;
    ClusterMoments& m = moments_[static_cast<std::size_t>(k)];
    const Eigen::Vector3f s = m.axes.transpose() * remaining_[i];
    m.a_lo = m.a_lo.cwiseMin(s);
    m.a_hi = m.a_hi.cwiseMax(s);
  }
  if (deadline.expired()) return false;
  for (std::size_t k = 0; k < clusters_.size(); ++k) {
    const ClusterMoments& m = moments_[k];
    Cluster& c = clusters_[k];
    const Eigen::Vector3f e = m.a_hi - m.a_lo;  // eigenvalues ascend: the largest extent is last
    c.centroid_F = m.mean.cast<float>();
    c.min_F = m.lo;
    c.max_F = m.hi;
    c.extents_m = Eigen::Vector3f(e(2), e(1), e(0));
    c.fits_hand = c.extents_m(1) <= static_cast<float>(config_.gripper.max_opening_m);
  }
  return true;
}

lib::Result<std::size_t> ObjectCloud::cluster(lib::Deadline deadline) noexcept {
  clusters_.clear();
  object_.clear();
  neighbours_.clear();
  const std::size_t n = remaining_.size();
  CGRASP_RETURN_IF_ERROR(grid_.build(remaining_.span(), static_cast<float>(config_.cluster_tolerance_m), deadline));
  CGRASP_RETURN_IF_ERROR(labels_.resize(n));
  std::fill(labels_.begin(), labels_.end(), -1);
  // Points of each grid cell not yet in a cluster: a cell whose points are all taken is
  // skipped without a distance test (in a dense cluster most neighbour cells soon are). The
  // clusters are the same as a test of every neighbour's distance gives.
  CGRASP_RETURN_IF_ERROR(free_in_cell_.resize(grid_.cell_count()));
  for (std::size_t c = 0; c < grid_.cell_count(); ++c) {
    free_in_cell_[c] = static_cast<std::uint32_t>(grid_.cell_points(static_cast<std::uint32_t>(c)).size());
  }
  std::size_t largest = 0;
  std::int32_t label = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (labels_[i] >= 0) continue;
    if (deadline.expired()) return timeout("clustering");
    const std::size_t size = grow(static_cast<std::uint32_t>(i), label, deadline);
    if (size == 0) return timeout("clustering");
    largest = std::max(largest, size);
    if (size >= static_cast<std::size_t>(config_.min_cluster_points)) {
      Cluster c;
      c.label = label;
      c.points = static_cast<std::uint32_t>(size);
      if (!clusters_.push_back(c).ok()) {
        return lib::make_error(lib::ErrorCode::kCapacityExceeded,
                               "more than max_clusters %zu clusters of %d or more points", clusters_.capacity(),
                               config_.min_cluster_points);
      }
    }
    ++label;
  }
  if (clusters_.empty()) {
    return lib::make_error(lib::ErrorCode::kNotFound,
                           "no object cluster of at least %d points (largest %zu of %zu left)",
                           config_.min_cluster_points, largest, n);
  }
  CGRASP_RETURN_IF_ERROR(label_cluster_.resize(static_cast<std::size_t>(label)));
  if (deadline.expired() || !summarize_clusters(deadline)) return timeout("clustering");
  // The order a search tries them in: those the hand can open around first, then the better
  // observed; equal ones keep the order found (stable, so runs repeat).
  // Insertion sort: stable and allocation-free (std::stable_sort takes a buffer) over at most
  // max_clusters entries.
  const auto before = [](const Cluster& a, const Cluster& b) {
    if (a.fits_hand != b.fits_hand) return a.fits_hand;
    return a.points > b.points;
  };
  for (std::size_t i = 1; i < clusters_.size(); ++i) {
    const Cluster c = clusters_[i];
    std::size_t j = i;
    for (; j > 0 && before(c, clusters_[j - 1]); --j) clusters_[j] = clusters_[j - 1];
    clusters_[j] = c;
  }
  return clusters_.size();
}

std::size_t ObjectCloud::nearest_cluster(const Eigen::Vector3f& target) const noexcept {
  std::size_t best = 0;
  float best_d2 = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < remaining_.size(); ++i) {
    const float d2 = (remaining_[i] - target).squaredNorm();
    if (!(d2 < best_d2)) continue;
    for (std::size_t k = 0; k < clusters_.size(); ++k) {
      if (clusters_[k].label != labels_[i]) continue;
      best_d2 = d2;
      best = k;
      break;
    }
  }
  return best;
}

lib::Result<std::span<const Eigen::Vector3f>> ObjectCloud::select(std::size_t k) noexcept {
  object_.clear();
  if (k >= clusters_.size()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "object %zu of %zu does not exist", k, clusters_.size());
  }
  const Cluster& c = clusters_[k];
  if (c.points > object_.capacity()) {
    return lib::make_error(lib::ErrorCode::kCapacityExceeded,
                           "object cluster of %u points exceeds max_object_points %zu", c.points, object_.capacity());
  }
  CGRASP_RETURN_IF_ERROR(object_.resize(c.points));
  std::size_t kept = 0;
  for (std::size_t i = 0; i < remaining_.size(); ++i) {
    if (labels_[i] == c.label) object_[kept++] = remaining_[i];
  }
  return std::span<const Eigen::Vector3f>(object_.span());
}

lib::Result<std::span<const Eigen::Vector3f>> ObjectCloud::gather_neighbours(std::size_t k, float reach_m) noexcept {
  neighbours_.clear();
  if (k >= clusters_.size()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "object %zu of %zu does not exist", k, clusters_.size());
  }
  const Cluster& c = clusters_[k];
  const Eigen::Vector3f lo = c.min_F.array() - reach_m, hi = c.max_F.array() + reach_m;
  for (std::size_t i = 0; i < remaining_.size(); ++i) {
    const Eigen::Vector3f& p = remaining_[i];
    if (labels_[i] == c.label || (p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
    if (!neighbours_.push_back(p).ok()) {
      return lib::make_error(lib::ErrorCode::kCapacityExceeded,
                             "more than max_neighbour_points %zu points of other objects within %.3f m of object %zu",
                             neighbours_.capacity(), static_cast<double>(reach_m), k);
    }
  }
  return std::span<const Eigen::Vector3f>(neighbours_.span());
}

}  // namespace cgrasp::grasp
