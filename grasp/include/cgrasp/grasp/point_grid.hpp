// PointGrid: a uniform voxel grid over a point set for radius queries, and VoxelFilter, the
// voxel down-sampling of III.B and III.D.2. Both use CellHash, an open-addressing map from a
// voxel's integer coordinates to a dense cell index.
//
// Every buffer is sized at construction from a maximum point count; build() and filter()
// return kCapacityExceeded past it and never allocate. Points must be finite and within
// +-2^20 voxels of the origin (cropping guarantees both); others are kInvalidArgument.
// Thread safety: none.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>

#include "cgrasp/lib/result.hpp"
#include "cgrasp/lib/time.hpp"

namespace cgrasp::grasp {

class CellHash {
 public:
  explicit CellHash(std::size_t max_cells);
  // Empties the map and sizes its active table for up to min(expected_cells, max_cells) cells
  // (twice that many slots): a table sized for the 200k voxels of a full frame is 8 MB, and
  // every probe into it misses the cache, while a few thousand cells fit in L1/L2. Dense
  // indices follow insertion order whatever the table size, so results do not depend on it.
  // Emptying is one increment (a slot holds a cell only while it carries the current
  // generation), not a store into every slot used, each a cache miss on a full frame.
  void reset(std::size_t expected_cells) noexcept;
  // Slot of a key, for a prefetch ahead of find_or_insert().
  [[nodiscard]] const void* slot_address(std::uint64_t key) const noexcept { return &slots_[home(key)]; }
  // Dense index of the cell, inserted when new; -1 when min(expected_cells, max_cells) cells
  // are already in use.
  [[nodiscard]] std::int32_t find_or_insert(std::uint64_t key) noexcept;
  // Dense index, or -1 when absent (inline: radius queries call it for every cell they visit).
  [[nodiscard]] std::int32_t find(std::uint64_t key) const noexcept {
    for (std::size_t s = home(key);; s = (s + 1) & mask_) {
      const Slot& slot = slots_[s];
      if (slot.generation != generation_) return -1;
      if (slot.key == key) return slot.value;
    }
  }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t max_cells() const noexcept { return max_cells_; }

 private:
  struct Slot {
    std::uint64_t key = 0;
    std::int32_t value = -1;
    std::uint32_t generation = 0;  // the slot holds a cell when it equals generation_
  };
  [[nodiscard]] std::size_t home(std::uint64_t key) const noexcept {
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdULL;
    key ^= key >> 33;
    return static_cast<std::size_t>(key) & mask_;
  }
  std::unique_ptr<Slot[]> slots_;
  std::size_t table_size_ = 0;
  std::size_t mask_ = 0;
  std::size_t max_cells_ = 0;
  std::size_t limit_ = 0;  // cells allowed until the next reset()
  std::size_t size_ = 0;
  std::uint32_t generation_ = 1;
};

inline constexpr float kVoxelLimit = 1048000.f;  // voxel coordinates stay just under 2^20 in magnitude
inline constexpr std::int64_t kVoxelOffset = 1 << 20;

// Integer voxel coordinates packed into 63 bits; false when a coordinate is out of range.
[[nodiscard]] inline bool voxel_of(const Eigen::Vector3f& p, float inv_cell, Eigen::Vector3i& ijk) noexcept {
  const Eigen::Vector3f s = p * inv_cell;
  if (!(std::fabs(s.x()) < kVoxelLimit && std::fabs(s.y()) < kVoxelLimit && std::fabs(s.z()) < kVoxelLimit))
    return false;
  ijk = Eigen::Vector3i(static_cast<int>(std::floor(s.x())), static_cast<int>(std::floor(s.y())),
                        static_cast<int>(std::floor(s.z())));
  return true;
}
[[nodiscard]] inline std::uint64_t pack_voxel(const Eigen::Vector3i& ijk) noexcept {
  return (static_cast<std::uint64_t>(ijk.x() + kVoxelOffset) << 42) |
         (static_cast<std::uint64_t>(ijk.y() + kVoxelOffset) << 21) |
         static_cast<std::uint64_t>(ijk.z() + kVoxelOffset);
}

class PointGrid {
 public:
  // Sizes every buffer for max_points points, among them a dense cell table of
  // kDenseCellsPerPoint * max_points cells (4 bytes each, at most 2^32 - 1).
  explicit PointGrid(std::size_t max_points);
  static constexpr std::size_t kDenseCellsPerPoint = 8;

  // Indexes points (kept by reference until the next build) in cells of edge cell_m; kTimeout
  // once the deadline passes (checked every 1024 points and between passes; the grid is then
  // empty).
  [[nodiscard]] lib::Status build(std::span<const Eigen::Vector3f> points, float cell_m,
                                  lib::Deadline deadline = lib::Deadline::never()) noexcept;

  // Calls f(cell) for every occupied cell that meets the cube of half-side radius_m about q,
  // in a fixed order (x, then y, then z).
  template <typename F>
  void for_each_cell_near(const Eigen::Vector3f& q, float radius_m, F&& f) const noexcept {
    Eigen::Vector3i lo, hi;
    if (!voxel_of(q - Eigen::Vector3f::Constant(radius_m), inv_cell_, lo) ||
        !voxel_of(q + Eigen::Vector3f::Constant(radius_m), inv_cell_, hi)) {
      return;
    }
    if (dense_active_) {
      // The same cells in the same order, read from the dense table: cells outside the
      // occupied box are empty.
      lo = lo.cwiseMax(dense_lo_);
      hi = hi.cwiseMin(dense_lo_ + dense_size_ - Eigen::Vector3i::Ones());
      for (int i = lo.x(); i <= hi.x(); ++i) {
        for (int j = lo.y(); j <= hi.y(); ++j) {
          const std::int32_t* row =
              dense_.get() + (static_cast<std::size_t>(i - dense_lo_.x()) * static_cast<std::size_t>(dense_size_.y()) +
                              static_cast<std::size_t>(j - dense_lo_.y())) *
                                 static_cast<std::size_t>(dense_size_.z());
          for (int k = lo.z() - dense_lo_.z(); k <= hi.z() - dense_lo_.z(); ++k) {
            if (row[k] >= 0) f(static_cast<std::uint32_t>(row[k]));
          }
        }
      }
      return;
    }
    for (int i = lo.x(); i <= hi.x(); ++i) {
      for (int j = lo.y(); j <= hi.y(); ++j) {
        for (int k = lo.z(); k <= hi.z(); ++k) {
          const std::int32_t cell = hash_.find(pack_voxel(Eigen::Vector3i(i, j, k)));
          if (cell >= 0) f(static_cast<std::uint32_t>(cell));
        }
      }
    }
  }
  // The indices of the points in a cell, ascending.
  [[nodiscard]] std::span<const std::uint32_t> cell_points(std::uint32_t cell) const noexcept {
    return {sorted_.get() + cell_start_[cell], sorted_.get() + cell_start_[cell + 1]};
  }
  [[nodiscard]] std::uint32_t cell_of(std::uint32_t point) const noexcept { return point_cell_[point]; }
  [[nodiscard]] std::size_t cell_count() const noexcept { return hash_.size(); }
  // True when the last build() filled the dense cell table (queries then probe no hash).
  [[nodiscard]] bool dense_cells() const noexcept { return dense_active_; }
  [[nodiscard]] std::span<const Eigen::Vector3f> points() const noexcept { return points_; }

  // Calls f(index, squared_distance) for every point within radius_m of q.
  template <typename F>
  void for_each_within(const Eigen::Vector3f& q, float radius_m, F&& f) const noexcept {
    const float r2 = radius_m * radius_m;
    for_each_cell_near(q, radius_m, [&](std::uint32_t cell) {
      // The cell's points read from their copy in cell order (contiguous), not through the
      // indices: the same points, values and order.
      for (std::uint32_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
        const float d2 = (sorted_points_[s] - q).squaredNorm();
        if (d2 <= r2) f(sorted_[s], d2);
      }
    });
  }

  [[nodiscard]] std::size_t size() const noexcept { return points_.size(); }

 private:
  CellHash hash_;
  // Dense cell table over the box of occupied cells (x, then y, then z fastest), used by
  // for_each_cell_near() instead of hash probes when that box holds at most dense_capacity_
  // cells (an object cloud; not a full frame's spread-out points).
  std::size_t dense_capacity_ = 0;
  std::unique_ptr<std::int32_t[]> dense_;           // -1 but for the entries in dense_written_
  std::unique_ptr<std::uint32_t[]> dense_written_;  // the entries the last build() set, one per cell
  std::size_t dense_written_count_ = 0;
  bool dense_active_ = false;
  Eigen::Vector3i dense_lo_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i dense_size_ = Eigen::Vector3i::Zero();
  std::unique_ptr<Eigen::Vector3i[]> cell_ijk_;
  std::unique_ptr<std::uint32_t[]> point_cell_;
  std::unique_ptr<std::uint32_t[]> cell_start_;
  std::unique_ptr<std::uint32_t[]> sorted_;
  std::unique_ptr<Eigen::Vector3f[]> sorted_points_;  // points_[sorted_[s]]
  std::size_t max_points_;
  std::span<const Eigen::Vector3f> points_;
  float inv_cell_ = 1.f;
};

// What VoxelFilter::sum() keeps of a cloud: the finite points inside the box [lo_F, hi_F] whose
// squared distance from p_F lies in [r_min2, r_max2] (frame F of the points).
struct VoxelCrop {
  Eigen::Vector3f lo_F = Eigen::Vector3f::Zero(), hi_F = Eigen::Vector3f::Zero(), p_F = Eigen::Vector3f::Zero();
  float r_min2 = 0.f, r_max2 = 0.f;
};

// Points a sum() kept and found finite.
struct VoxelSums {
  std::size_t kept = 0, finite = 0;
};

// Voxel down-sampling: one point per occupied voxel, the centroid of the points in it. Voxels
// are numbered in the order of their first point; each sum adds the points in input order.
class VoxelFilter {
 public:
  explicit VoxelFilter(std::size_t max_voxels);
  // sum(in, voxel_m, nullptr, deadline), then centroids(out).
  [[nodiscard]] lib::Result<std::size_t> filter(std::span<const Eigen::Vector3f> in, float voxel_m,
                                                std::span<Eigen::Vector3f> out,
                                                lib::Deadline deadline = lib::Deadline::never()) noexcept;
  // Empties the voxels and adds to them the points of in that crop keeps (every point when crop
  // is null): a crop and the down-sampling in one walk over a cloud. kCapacityExceeded past
  // max_voxels occupied voxels; kInvalidArgument for a kept point out of voxel range (or any
  // non-finite point without a crop); kTimeout once the deadline passes (checked every 1024
  // points). After an error no voxel is left.
  [[nodiscard]] lib::Result<VoxelSums> sum(std::span<const Eigen::Vector3f> in, float voxel_m, const VoxelCrop* crop,
                                           lib::Deadline deadline = lib::Deadline::never()) noexcept;
  // Empties the voxels.
  void clear() noexcept { hash_.reset(0); }
  // Writes the centroid of each voxel of the last sum() into out and returns how many;
  // kCapacityExceeded when out is smaller.
  [[nodiscard]] lib::Result<std::size_t> centroids(std::span<Eigen::Vector3f> out) const noexcept;

 private:
  static constexpr std::size_t kRecent = 4096;                // recent voxels, direct-mapped
  static constexpr std::uint64_t kNoKey = ~std::uint64_t{0};  // pack_voxel() never sets bit 63
  [[nodiscard]] static std::size_t recent_slot(std::uint64_t key) noexcept {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 52);  // 12 bits
  }
  CellHash hash_;
  std::unique_ptr<Eigen::Vector3f[]> sum_;
  std::unique_ptr<std::uint32_t[]> count_;
  std::unique_ptr<std::uint64_t[]> recent_key_;
  std::unique_ptr<std::int32_t[]> recent_cell_;
  float voxel_m_ = 0.f;
};

}  // namespace cgrasp::grasp
