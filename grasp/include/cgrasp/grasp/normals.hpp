// Normals of the object cloud (Lei, Meijer, Wisse 2017, III.D) and the local principal axis
// that starts the C-shape's rotation around a normal (III.E).
//
// III.D.1: for a point, the covariance of its k nearest neighbours (within normal_radius_m);
// the eigenvector of the smallest eigenvalue is the normal, flipped so that n . (p_c - p) > 0
// (toward the camera p_c). Fewer than 3 neighbours, or a degenerate neighbourhood: NaN normal.
// III.D.2: the object cloud is voxel down-sampled at candidate_voxel_m; each voxel centroid is
// replaced by its nearest object point, whose normal becomes a candidate approach. Only those
// points' normals are ever used, and the search stops at the first normals that give a grasp,
// so a normal is computed when the search first asks for it (the same values as a dense pass
// over every point, without its cost: docs/benchmarks.md).
// Frames: everything in the cloud frame F.
// Real-time safety: buffers sized in the constructor; no heap allocation after it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "cgrasp/grasp/grasp_config.hpp"
#include "cgrasp/grasp/point_grid.hpp"
#include "cgrasp/lib/fixed_vector.hpp"

namespace cgrasp::grasp {

// The unit normal of the plane fitted to neighbours (least squares), oriented toward
// viewpoint_F as seen from p_F; NaN when fewer than 3 points or the points are collinear.
[[nodiscard]] Eigen::Vector3f estimate_normal(std::span<const Eigen::Vector3f> neighbours_F, const Eigen::Vector3f& p_F,
                                              const Eigen::Vector3f& viewpoint_F) noexcept;

// The direction of largest spread of points projected on the plane normal to n (unit, at
// right angles to n; any such direction when the spread is isotropic or empty).
[[nodiscard]] Eigen::Vector3f principal_axis(std::span<const Eigen::Vector3f> points_F,
                                             const Eigen::Vector3f& n_F) noexcept;

class Normals {
 public:
  explicit Normals(const GraspConfig& config);

  // III.D.2: indices of the candidate points (each once), in voxel order; grid must index
  // object_F (any cell size). object_F and grid are kept by reference until the next call.
  // kTimeout once the deadline passes (checked every 1024 points of the voxel filter and every
  // 32 voxels).
  [[nodiscard]] lib::Result<std::span<const std::uint32_t>> candidates(
      std::span<const Eigen::Vector3f> object_F, const PointGrid& grid, const Eigen::Vector3f& p_camera_F,
      lib::Deadline deadline = lib::Deadline::never()) noexcept;

  // III.D.1 at candidate i (an index candidates() returned), computed on the first call: the
  // unit normal toward the camera, NaN when the neighbourhood is degenerate. Tens of
  // microseconds at most; no allocation.
  [[nodiscard]] const Eigen::Vector3f& normal(std::uint32_t i) noexcept;

  // Normals of the object points: those computed by normal() since candidates(), NaN at every
  // other point.
  [[nodiscard]] std::span<const Eigen::Vector3f> normals() const noexcept { return normals_.span(); }

 private:
  // III.D.1 at object point i.
  [[nodiscard]] Eigen::Vector3f normal_at(std::size_t i) const noexcept;

  const GraspConfig config_;
  lib::FixedVector<Eigen::Vector3f> normals_;
  lib::FixedVector<Eigen::Vector3f> centroids_;
  lib::FixedVector<std::uint32_t> candidates_;
  lib::FixedVector<std::uint8_t> state_;  // per point: 0 no candidate, 1 candidate, 2 its normal computed
  VoxelFilter voxels_;
  std::span<const Eigen::Vector3f> object_;  // of the last candidates()
  const PointGrid* grid_ = nullptr;
  Eigen::Vector3f camera_ = Eigen::Vector3f::Zero();
};

}  // namespace cgrasp::grasp
