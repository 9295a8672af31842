// ObjectCloud: the point clouds of the objects on a table (Lei, Meijer, Wisse 2017, III.B).
//
// Stages, each callable (and timed) on its own, in this order:
//   crop()          finite points inside the workspace box (frame F) and range from the camera,
//                   summed into the voxels of a voxel grid as they are found (one walk over
//                   the cloud, no cropped copy of it);
//   downsample()    the voxel grid's points: one centroid per voxel;
//   remove_planes() up to max_planes RANSAC planes, each accepted as a table (or wall) only if
//                   one connected patch of its inliers is wide enough (plane_min_extent_m in
//                   its narrower direction; coplanar faces of separate objects are not a
//                   table) and it holds enough points; then only points on its upper side,
//                   beyond the inlier band, stay. "Upper" is the camera's side when the camera is measured, else the
//                   side that holds more of the points beyond the band (objects stand on a
//                   table). No plane is not an error: the cloud is taken as already segmented
//                   (a single-object capture);
//   cluster()       every Euclidean cluster of what is left; those of min_cluster_points or
//                   more are the objects (clusters()), in the order a grasp search should try
//                   them: objects narrower than the hand opens in some visible direction first,
//                   then the better observed (more points) first. Smaller clusters stay
//                   obstacles;
//   select()        one object's points (object());
//   gather_neighbours() every other point above the planes within a distance of the object
//                   (other objects, their small fragments): what the hand must also avoid.
// Frames: everything is in the cloud frame F; p_camera_F is the sensor position in F.
// Real-time safety: all buffers are sized in the constructor from GraspConfig capacities;
// the stages make no heap allocation. RANSAC is seeded from the config (repeatable).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>

#include "cgrasp/grasp/grasp_config.hpp"
#include "cgrasp/grasp/point_grid.hpp"
#include "cgrasp/grasp/scatter_sum.hpp"
#include "cgrasp/lib/fixed_vector.hpp"
#include "cgrasp/lib/time.hpp"

namespace cgrasp::grasp {

// n . p + d = 0 with |n| = 1 and the camera on the positive side.
struct Plane {
  Eigen::Vector3f n_F = Eigen::Vector3f::UnitZ();
  float d = 0.f;
  std::uint32_t inliers = 0;
  [[nodiscard]] float signed_distance(const Eigen::Vector3f& p_F) const noexcept { return n_F.dot(p_F) + d; }
};

inline constexpr int kMaxPlanes = 4;

// One object above the support plane(s): a Euclidean cluster of min_cluster_points or more.
struct Cluster {
  std::int32_t label = -1;  // ObjectCloud's label of its points
  std::uint32_t points = 0;
  Eigen::Vector3f centroid_F = Eigen::Vector3f::Zero();
  Eigen::Vector3f min_F = Eigen::Vector3f::Zero();  // axis-aligned bounds in F
  Eigen::Vector3f max_F = Eigen::Vector3f::Zero();
  Eigen::Vector3f extents_m = Eigen::Vector3f::Zero();  // along its principal axes, largest first
  bool fits_hand = false;                               // extents_m(1) <= the gripper's max opening
};

class ObjectCloud {
 public:
  explicit ObjectCloud(const GraspConfig& config);

  // The number of points kept. kCapacityExceeded past max_input_points or when they occupy
  // more than max_scene_voxels voxels; kInvalidArgument when no point is finite; kNotFound
  // when no finite point lies in the workspace; kTimeout past the deadline.
  [[nodiscard]] lib::Result<std::size_t> crop(std::span<const Eigen::Vector3f> points_F,
                                              const Eigen::Vector3f& p_camera_F, lib::Deadline deadline) noexcept;
  // The number of voxels (0 after a crop() that failed); their centroids are remaining().
  [[nodiscard]] lib::Result<std::size_t> downsample() noexcept;
  // The number of planes removed; kNotFound when nothing is left above them. orient_by_camera:
  // each plane's upper side is p_camera_F's (a measured sensor), else the side holding more
  // points.
  [[nodiscard]] lib::Result<int> remove_planes(const Eigen::Vector3f& p_camera_F, bool orient_by_camera,
                                               lib::Deadline deadline) noexcept;
  // Mean of the unit directions from p_F to (a sample of) the points left: near 1 when they
  // lie in one view cone, as a camera sees them; near 0 when p_F is surrounded by them.
  [[nodiscard]] float view_cone_resultant(const Eigen::Vector3f& p_F) const noexcept;
  // Centroid of the points left (after remove_planes: those above the planes).
  [[nodiscard]] Eigen::Vector3f remaining_centroid() const noexcept;
  // The number of objects (clusters()); kNotFound when no cluster has min_cluster_points,
  // kCapacityExceeded past max_clusters.
  [[nodiscard]] lib::Result<std::size_t> cluster(lib::Deadline deadline) noexcept;
  // The index in clusters() of the object holding the point nearest to target_F.
  [[nodiscard]] std::size_t nearest_cluster(const Eigen::Vector3f& target_F) const noexcept;
  // Object k's points (object()); kCapacityExceeded past max_object_points.
  [[nodiscard]] lib::Result<std::span<const Eigen::Vector3f>> select(std::size_t k) noexcept;
  // The points not in object k within reach_m of its bounds (neighbours());
  // kCapacityExceeded past max_neighbour_points.
  [[nodiscard]] lib::Result<std::span<const Eigen::Vector3f>> gather_neighbours(std::size_t k, float reach_m) noexcept;

  [[nodiscard]] std::span<const Plane> planes() const noexcept { return {planes_.data(), planes_.size()}; }
  [[nodiscard]] std::span<const Cluster> clusters() const noexcept { return clusters_.span(); }
  [[nodiscard]] std::span<const Eigen::Vector3f> object() const noexcept { return object_.span(); }
  [[nodiscard]] std::span<const Eigen::Vector3f> neighbours() const noexcept { return neighbours_.span(); }
  [[nodiscard]] std::size_t finite_points() const noexcept { return finite_; }
  // The voxel centroids left above the planes and, after cluster(), each one's label (that of
  // a Cluster, or of a smaller cluster that is no object).
  [[nodiscard]] std::span<const Eigen::Vector3f> remaining() const noexcept { return remaining_.span(); }
  [[nodiscard]] std::span<const std::int32_t> labels() const noexcept { return labels_.span(); }

 private:
  // One RANSAC plane over remaining_; false when none qualifies as a table.
  bool find_plane(const Eigen::Vector3f& p_camera_F, bool orient_by_camera, lib::Deadline deadline,
                  Plane& out) noexcept;
  // The extent, in its narrower direction, of the widest connected patch of a plane's inliers
  // (uv: their coordinates along its long and short axes, within lo, hi), on a grid of
  // cluster_tolerance_m cells, coarser for a plane wider than kPatchGridSide cells.
  float largest_patch_extent_m(std::span<const Eigen::Vector2f> uv, const Eigen::Vector2f& lo,
                               const Eigen::Vector2f& hi) noexcept;
  // Grows the cluster of seed with label into queue_; its size, 0 once the deadline passed.
  std::size_t grow(std::uint32_t seed, std::int32_t label, lib::Deadline deadline) noexcept;
  // Each cluster's centroid, bounds, principal extents and fits_hand; false once the deadline
  // passed.
  bool summarize_clusters(lib::Deadline deadline) noexcept;

  const GraspConfig config_;
  lib::FixedVector<Eigen::Vector3f> remaining_;
  lib::FixedVector<Eigen::Vector3f> object_;
  lib::FixedVector<Eigen::Vector3f> neighbours_;
  lib::FixedVector<Cluster> clusters_;
  struct ClusterMoments {  // summarize_clusters()' sums of one cluster
    Eigen::Vector3d sum, mean;
    Eigen::Vector3f lo, hi, a_lo, a_hi;
    ScatterSum scatter;
    Eigen::Matrix3f axes;  // the principal axes as columns
  };
  lib::FixedVector<ClusterMoments> moments_;
  lib::FixedVector<std::int32_t> label_cluster_;  // a label's index in clusters_, -1 for none
  lib::FixedVector<std::int32_t> labels_;
  lib::FixedVector<std::uint32_t> queue_;         // clustering's queue; find_plane()'s inlier indices
  lib::FixedVector<Eigen::Vector2f> plane_uv_;    // find_plane(): the refit inliers in plane coordinates
  lib::FixedVector<std::uint32_t> free_in_cell_;  // clustering: points of a grid cell not yet labelled
  lib::FixedVector<Plane> planes_;
  static constexpr std::size_t kPatchGridSide = 256;
  lib::FixedVector<std::int32_t> patch_cells_;  // largest_patch_extent_m's grid and flood-fill stack
  lib::FixedVector<std::uint32_t> patch_stack_;
  lib::FixedVector<float> sample_x_, sample_y_, sample_z_;  // RANSAC's scoring sample
  VoxelFilter voxels_;
  PointGrid grid_;
  std::size_t finite_ = 0;
  std::uint64_t rng_ = 1;
};

}  // namespace cgrasp::grasp
