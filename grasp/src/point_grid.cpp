#include "cgrasp/grasp/point_grid.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <limits>

namespace cgrasp::grasp {

CellHash::CellHash(std::size_t max_cells)
    : max_cells_(std::max<std::size_t>(max_cells, 1)) {
  table_size_ = std::bit_ceil(2 * max_cells_);
  slots_ = std::make_unique<Slot[]>(table_size_);
  mask_ = table_size_ - 1;
  limit_ = max_cells_;
}

void CellHash::reset(std::size_t expected_cells) noexcept {
  if (++generation_ == 0) {  // after 2^32 - 1 resets: clear once, so that no old slot matches
    for (std::size_t i = 0; i < table_size_; ++i) slots_[i].generation = 0;
    generation_ = 1;
  }
  size_ = 0;
  limit_ = std::clamp<std::size_t>(expected_cells, 1, max_cells_);
  mask_ = std::min(table_size_, std::bit_ceil(2 * limit_)) - 1;  // load factor <= 1/2
}

std::int32_t CellHash::find_or_insert(std::uint64_t key) noexcept {
  for (std::size_t s = home(key);; s = (s + 1) & mask_) {
    Slot& slot = slots_[s];
    if (slot.generation != generation_) {
      if (size_ == limit_) return -1;
      slot = Slot{key, static_cast<std::int32_t>(size_), generation_};
      return static_cast<std::int32_t>(size_++);
    }
    if (slot.key == key) return slot.value;
  }
}

PointGrid::PointGrid(std::size_t max_points)
    : hash_(max_points),
      // Entries are indexed by 32 bits (dense_written_).
      dense_capacity_(
          std::min<std::size_t>(kDenseCellsPerPoint * max_points, std::numeric_limits<std::uint32_t>::max())),
      dense_(std::make_unique<std::int32_t[]>(std::max<std::size_t>(dense_capacity_, 1))),
      dense_written_(std::make_unique<std::uint32_t[]>(std::max<std::size_t>(max_points, 1))),
      cell_ijk_(std::make_unique<Eigen::Vector3i[]>(std::max<std::size_t>(max_points, 1))),
      point_cell_(std::make_unique<std::uint32_t[]>(std::max<std::size_t>(max_points, 1))),
      cell_start_(std::make_unique<std::uint32_t[]>(max_points + 2)),
      sorted_(std::make_unique<std::uint32_t[]>(std::max<std::size_t>(max_points, 1))),
      sorted_points_(std::make_unique<Eigen::Vector3f[]>(std::max<std::size_t>(max_points, 1))),
      max_points_(max_points) {
  std::fill(dense_.get(), dense_.get() + dense_capacity_, -1);
}

namespace {
lib::Status grid_timeout() {
  return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired while indexing points");
}
}  // namespace

lib::Status PointGrid::build(std::span<const Eigen::Vector3f> points, float cell_m, lib::Deadline deadline) noexcept {
  points_ = {};
  dense_active_ = false;
  // The dense table holds -1 outside the entries the last build wrote: clearing those costs
  // one store per cell, where filling the box (up to kDenseCellsPerPoint * max_points entries,
  // megabytes for a frame's points above the table) cost more than the clustering itself.
  for (std::size_t c = 0; c < dense_written_count_; ++c) dense_[dense_written_[c]] = -1;
  dense_written_count_ = 0;
  if (points.size() > max_points_) {
    hash_.reset(0);
    return lib::make_error(lib::ErrorCode::kCapacityExceeded, "point grid: %zu points > capacity %zu",
                           points.size(), max_points_);
  }
  hash_.reset(points.size());  // cells <= points
  inv_cell_ = 1.f / cell_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if ((i & 1023) == 1023 && deadline.expired()) return grid_timeout();
    Eigen::Vector3i ijk;
    if (!voxel_of(points[i], inv_cell_, ijk)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "point grid: point %zu is not finite or too far", i);
    }
    const std::size_t before = hash_.size();
    point_cell_[i] = static_cast<std::uint32_t>(hash_.find_or_insert(pack_voxel(ijk)));  // cells <= points
    if (hash_.size() != before) cell_ijk_[point_cell_[i]] = ijk;
  }
  if (deadline.expired()) return grid_timeout();
  const std::size_t cells = hash_.size();
  std::fill(cell_start_.get(), cell_start_.get() + cells + 1, 0u);
  for (std::size_t i = 0; i < points.size(); ++i) ++cell_start_[point_cell_[i] + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  if (deadline.expired()) return grid_timeout();
  // Counting sort: fill each cell's range, then shift the starts back.
  for (std::size_t i = 0; i < points.size(); ++i) sorted_[cell_start_[point_cell_[i]]++] = static_cast<std::uint32_t>(i);
  for (std::size_t c = cells; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
  cell_start_[0] = 0;
  for (std::size_t s = 0; s < points.size(); ++s) sorted_points_[s] = points[sorted_[s]];
  if (deadline.expired()) return grid_timeout();
  // The dense table, when the occupied box is small enough.
  if (cells > 0) {
    Eigen::Vector3i lo = cell_ijk_[0], hi = cell_ijk_[0];
    for (std::size_t c = 1; c < cells; ++c) {
      lo = lo.cwiseMin(cell_ijk_[c]);
      hi = hi.cwiseMax(cell_ijk_[c]);
    }
    const Eigen::Vector3i size = hi - lo + Eigen::Vector3i::Ones();
    const std::size_t box = static_cast<std::size_t>(size.x()) * static_cast<std::size_t>(size.y()) *
                            static_cast<std::size_t>(size.z());
    if (box <= dense_capacity_) {
      for (std::size_t c = 0; c < cells; ++c) {
        const Eigen::Vector3i d = cell_ijk_[c] - lo;
        const std::size_t entry =
            (static_cast<std::size_t>(d.x()) * static_cast<std::size_t>(size.y()) + static_cast<std::size_t>(d.y())) *
                static_cast<std::size_t>(size.z()) +
            static_cast<std::size_t>(d.z());
        dense_[entry] = static_cast<std::int32_t>(c);
        dense_written_[c] = static_cast<std::uint32_t>(entry);  // entry < box <= dense_capacity_ < 2^32
      }
      dense_written_count_ = cells;
      dense_lo_ = lo;
      dense_size_ = size;
      dense_active_ = true;
    }
  }
  points_ = points;
  return lib::Status::ok_status();
}

VoxelFilter::VoxelFilter(std::size_t max_voxels)
    : hash_(max_voxels),
      sum_(std::make_unique<Eigen::Vector3f[]>(std::max<std::size_t>(max_voxels, 1))),
      count_(std::make_unique<std::uint32_t[]>(std::max<std::size_t>(max_voxels, 1))),
      recent_key_(std::make_unique<std::uint64_t[]>(kRecent)),
      recent_cell_(std::make_unique<std::int32_t[]>(kRecent)) {}

lib::Result<std::size_t> VoxelFilter::filter(std::span<const Eigen::Vector3f> in, float voxel_m,
                                             std::span<Eigen::Vector3f> out, lib::Deadline deadline) noexcept {
  hash_.reset(in.size());  // voxels <= points
  std::fill(recent_key_.get(), recent_key_.get() + kRecent, kNoKey);
  const float inv = 1.f / voxel_m;
  std::uint64_t last_key = kNoKey;
  std::int32_t last_cell = -1;
  // Blocks of kBlock points: the keys first, then the cells. Consecutive points of an organized
  // cloud mostly share a voxel (a 4 mm voxel spans about three Xtion pixels at 0.8 m), and a
  // voxel comes back on the next rows, a few hundred voxels later: the last cell and a small
  // direct-mapped table of recent cells answer most points without probing the hash table,
  // whose slots miss the cache on a full frame; a key not among the recent ones has its slot
  // prefetched kAhead points early.
  constexpr std::size_t kBlock = 1024, kAhead = 64;
  std::array<std::uint64_t, kBlock> keys;
  for (std::size_t begin = 0; begin < in.size(); begin += kBlock) {
    if (begin > 0 && deadline.expired()) {
      return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired during voxel down-sampling");
    }
    const std::size_t count = std::min(kBlock, in.size() - begin);
    // voxel_of() and pack_voxel() without a branch per point: floor as a truncation corrected
    // by one where it rounded up (exact below kVoxelLimit), a coordinate out of range replaced
    // by 0 before the conversion and reported after the block.
    const Eigen::Vector3f* block = in.data() + begin;
    int out_of_range = 0;
    for (std::size_t j = 0; j < count; ++j) {
      const float sx = block[j].x() * inv, sy = block[j].y() * inv, sz = block[j].z() * inv;
      const int bad = (std::fabs(sx) < kVoxelLimit ? 0 : 1) | (std::fabs(sy) < kVoxelLimit ? 0 : 1) |
                      (std::fabs(sz) < kVoxelLimit ? 0 : 1);
      out_of_range |= bad;
      const float cx = bad == 0 ? sx : 0.f, cy = bad == 0 ? sy : 0.f, cz = bad == 0 ? sz : 0.f;
      const int tx = static_cast<int>(cx), ty = static_cast<int>(cy), tz = static_cast<int>(cz);
      const std::int64_t ix = tx - (cx < static_cast<float>(tx) ? 1 : 0);
      const std::int64_t iy = ty - (cy < static_cast<float>(ty) ? 1 : 0);
      const std::int64_t iz = tz - (cz < static_cast<float>(tz) ? 1 : 0);
      keys[j] = (static_cast<std::uint64_t>(ix + kVoxelOffset) << 42) |
                (static_cast<std::uint64_t>(iy + kVoxelOffset) << 21) | static_cast<std::uint64_t>(iz + kVoxelOffset);
    }
    if (out_of_range != 0) {
      for (std::size_t j = 0; j < count; ++j) {
        Eigen::Vector3i ijk;
        if (!voxel_of(block[j], inv, ijk)) {
          return lib::make_error(lib::ErrorCode::kInvalidArgument, "voxel filter: point %zu is not finite or too far",
                                 begin + j);
        }
      }
    }
    for (std::size_t j = 0; j < count; ++j) {
      if (j + kAhead < count) {
        const std::uint64_t ahead = keys[j + kAhead];
        if (ahead != keys[j + kAhead - 1] && recent_key_[recent_slot(ahead)] != ahead) {
          __builtin_prefetch(hash_.slot_address(ahead));
        }
      }
      const std::uint64_t key = keys[j];
      if (key != last_key) {
        const std::size_t r = recent_slot(key);
        if (recent_key_[r] == key) {
          last_cell = recent_cell_[r];
        } else {
          const std::size_t before = hash_.size();
          last_cell = hash_.find_or_insert(key);
          if (last_cell < 0 || static_cast<std::size_t>(last_cell) >= out.size()) {
            return lib::make_error(lib::ErrorCode::kCapacityExceeded,
                                   "voxel filter: more than %zu occupied voxels of %.4f m", std::min(hash_.max_cells(), out.size()),
                                   static_cast<double>(voxel_m));
          }
          if (hash_.size() != before) {
            sum_[last_cell] = Eigen::Vector3f::Zero();
            count_[last_cell] = 0;
          }
          recent_key_[r] = key;
          recent_cell_[r] = last_cell;
        }
        last_key = key;
      }
      sum_[last_cell] += in[begin + j];
      ++count_[last_cell];
    }
  }
  if (deadline.expired()) {
    return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired during voxel down-sampling");
  }
  for (std::size_t c = 0; c < hash_.size(); ++c) out[c] = sum_[c] / static_cast<float>(count_[c]);
  return hash_.size();
}

}  // namespace cgrasp::grasp
