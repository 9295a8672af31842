#include "cgrasp/grasp/point_grid.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <limits>

namespace cgrasp::grasp {

CellHash::CellHash(std::size_t max_cells) : max_cells_(std::max<std::size_t>(max_cells, 1)) {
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

// VoxelFilter::sum()'s steps over one block of points, on the block's coordinates copied into
// arrays of x, y and z so that these loops vectorize: each is called once and inlined.
constexpr std::size_t kVoxelBlock = 512;

struct CropCounts {
  std::int32_t finite = 0, kept = 0;
};

// keep_flag[j] = 1 for a finite point inside the box and range, without a branch per point (the
// NaN holes and box edges of a frame would mispredict). x - x == 0 only for a finite x; an
// ordered comparison fails for NaN, so the box test of a finite point is the same as
// !(x < lo || x > hi).
inline CropCounts crop_block(const std::array<float, kVoxelBlock>& xs, const std::array<float, kVoxelBlock>& ys,
                             const std::array<float, kVoxelBlock>& zs, std::size_t count, const VoxelCrop& box,
                             std::array<std::int32_t, kVoxelBlock>& keep_flag) noexcept {
  const float lx = box.lo_F.x(), ly = box.lo_F.y(), lz = box.lo_F.z();
  const float hx = box.hi_F.x(), hy = box.hi_F.y(), hz = box.hi_F.z();
  const float cx = box.p_F.x(), cy = box.p_F.y(), cz = box.p_F.z();
  const float r_min2 = box.r_min2, r_max2 = box.r_max2;
  CropCounts counts;
  for (std::size_t j = 0; j < count; ++j) {
    const float x = xs[j], y = ys[j], z = zs[j];
    const std::int32_t is_finite = (x - x == 0.f) & (y - y == 0.f) & (z - z == 0.f);
    const std::int32_t in_box = (x >= lx) & (x <= hx) & (y >= ly) & (y <= hy) & (z >= lz) & (z <= hz);
    const float dx = x - cx, dy = y - cy, dz = z - cz;
    const float r2 = dx * dx + dy * dy + dz * dz;  // summed as squaredNorm() sums
    const std::int32_t in_range = (r2 >= r_min2) & (r2 <= r_max2);
    keep_flag[j] = is_finite & in_box & in_range;
    counts.finite += is_finite;
    counts.kept += keep_flag[j];
  }
  return counts;
}

// The block's voxel keys: voxel_of() and pack_voxel() without a branch, floor as a truncation
// corrected by one where it rounded up (exact below kVoxelLimit), a coordinate out of range
// replaced by 0 before the conversion. Nonzero when a kept point was out of range.
inline std::int32_t voxel_keys_of_block(const std::array<float, kVoxelBlock>& xs,
                                        const std::array<float, kVoxelBlock>& ys,
                                        const std::array<float, kVoxelBlock>& zs, std::size_t count, float inv,
                                        const std::array<std::int32_t, kVoxelBlock>& keep_flag,
                                        std::array<std::uint64_t, kVoxelBlock>& keys) noexcept {
  std::array<std::uint32_t, kVoxelBlock> ux, uy, uz;  // voxel coordinates + kVoxelOffset
  std::int32_t out_of_range = 0;
  constexpr auto kOffset = static_cast<std::int32_t>(kVoxelOffset);
  for (std::size_t j = 0; j < count; ++j) {
    const float sx = xs[j] * inv, sy = ys[j] * inv, sz = zs[j] * inv;
    const std::int32_t bad = (std::fabs(sx) < kVoxelLimit ? 0 : 1) | (std::fabs(sy) < kVoxelLimit ? 0 : 1) |
                             (std::fabs(sz) < kVoxelLimit ? 0 : 1);
    out_of_range |= bad & keep_flag[j];
    const float cx = bad == 0 ? sx : 0.f, cy = bad == 0 ? sy : 0.f, cz = bad == 0 ? sz : 0.f;
    const std::int32_t tx = static_cast<std::int32_t>(cx), ty = static_cast<std::int32_t>(cy),
                       tz = static_cast<std::int32_t>(cz);
    // ix + kVoxelOffset lies in [0, 2^21): unsigned 32-bit halves of the key.
    ux[j] = static_cast<std::uint32_t>(tx - (cx < static_cast<float>(tx) ? 1 : 0) + kOffset);
    uy[j] = static_cast<std::uint32_t>(ty - (cy < static_cast<float>(ty) ? 1 : 0) + kOffset);
    uz[j] = static_cast<std::uint32_t>(tz - (cz < static_cast<float>(tz) ? 1 : 0) + kOffset);
  }
  for (std::size_t j = 0; j < count; ++j) {
    keys[j] = (static_cast<std::uint64_t>(ux[j]) << 42) | (static_cast<std::uint64_t>(uy[j]) << 21) |
              static_cast<std::uint64_t>(uz[j]);
  }
  return out_of_range;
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
    return lib::make_error(lib::ErrorCode::kCapacityExceeded, "point grid: %zu points > capacity %zu", points.size(),
                           max_points_);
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
  for (std::size_t i = 0; i < points.size(); ++i)
    sorted_[cell_start_[point_cell_[i]]++] = static_cast<std::uint32_t>(i);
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
    const std::size_t box =
        static_cast<std::size_t>(size.x()) * static_cast<std::size_t>(size.y()) * static_cast<std::size_t>(size.z());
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
  CGRASP_RETURN_IF_ERROR(sum(in, voxel_m, nullptr, deadline).status());
  return centroids(out);
}

// About 110 lines: the block loop keeps the probe of the cell table inline, with the last
// cell's sums held in registers across a run of its points (run_x..run_count, flush); as a
// helper it would take that state and five members by reference in the hottest loop of the
// grasp stage. The per-block crop and key passes are the helpers above.
lib::Result<VoxelSums> VoxelFilter::sum(std::span<const Eigen::Vector3f> in, float voxel_m, const VoxelCrop* crop,
                                        lib::Deadline deadline) noexcept {
  hash_.reset(in.size());  // voxels <= points
  voxel_m_ = voxel_m;
  const auto fail = [&](lib::Status status) {
    clear();
    return status;
  };
  std::fill(recent_key_.get(), recent_key_.get() + kRecent, kNoKey);
  const float inv = 1.f / voxel_m;
  const VoxelCrop all{};
  const VoxelCrop& box = crop != nullptr ? *crop : all;
  const bool cropping = crop != nullptr;
  VoxelSums sums;
  std::uint64_t last_key = kNoKey;
  std::int32_t last_cell = -1;
  // The last cell's sums, held in registers while a run of its points comes in.
  float run_x = 0.f, run_y = 0.f, run_z = 0.f;
  std::uint32_t run_count = 0;
  const auto flush = [&] {
    if (last_cell < 0) return;
    sum_[last_cell] = Eigen::Vector3f(run_x, run_y, run_z);
    count_[last_cell] = run_count;
  };
  // Blocks of kBlock points: the crop and the keys first, then the cells of the kept points.
  // Consecutive points of an organized cloud mostly share a voxel (a 4 mm voxel spans about
  // three Xtion pixels at 0.8 m), and a voxel comes back on the next rows, a few hundred voxels
  // later: the last cell and a small direct-mapped table of recent cells answer most points
  // without probing the hash table, whose slots miss the cache on a full frame; a key not among
  // the recent ones has its slot prefetched kAhead points early. The cloud is read once (no
  // cropped copy of it is written), and a block's arrays (18 kB) stay in L1.
  constexpr std::size_t kBlock = kVoxelBlock, kAhead = 64;
  std::array<std::uint64_t, kBlock> keys;
  std::array<std::int32_t, kBlock> keep_flag;  // 1: the point is kept
  std::array<float, kBlock> xs, ys, zs;
  for (std::size_t begin = 0; begin < in.size(); begin += kBlock) {
    if (begin > 0 && deadline.expired()) {
      return fail(
          lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired during voxel down-sampling"));
    }
    const std::size_t count = std::min(kBlock, in.size() - begin);
    // A coordinate out of range is reported after the block when its point is kept.
    const Eigen::Vector3f* block = in.data() + begin;
    for (std::size_t j = 0; j < count; ++j) {
      xs[j] = block[j].x();
      ys[j] = block[j].y();
      zs[j] = block[j].z();
    }
    CropCounts crop_counts;
    if (cropping) {
      crop_counts = crop_block(xs, ys, zs, count, box, keep_flag);
    } else {
      std::fill(keep_flag.begin(), keep_flag.begin() + static_cast<std::ptrdiff_t>(count), 1);
      crop_counts.kept = static_cast<std::int32_t>(count);
    }
    sums.finite += static_cast<std::size_t>(crop_counts.finite);
    sums.kept += static_cast<std::size_t>(crop_counts.kept);
    const std::int32_t out_of_range = voxel_keys_of_block(xs, ys, zs, count, inv, keep_flag, keys);
    if (out_of_range != 0) {
      for (std::size_t j = 0; j < count; ++j) {
        Eigen::Vector3i ijk;
        if (keep_flag[j] != 0 && !voxel_of(block[j], inv, ijk)) {
          return fail(lib::make_error(lib::ErrorCode::kInvalidArgument,
                                      "voxel filter: point %zu is not finite or too far", begin + j));
        }
      }
    }
    // The block's first kAhead keys had no prefetch from the loop below.
    for (std::size_t j = 0; j < std::min(kAhead, count); ++j) __builtin_prefetch(hash_.slot_address(keys[j]));
    for (std::size_t j = 0; j < count; ++j) {
      if (keep_flag[j] == 0) continue;  // a frame's holes and the box's outside come in runs
      // Unconditional: a test for a new key mispredicted more than the prefetches of cached
      // slots cost.
      if (j + kAhead < count) __builtin_prefetch(hash_.slot_address(keys[j + kAhead]));
      const std::uint64_t key = keys[j];
      if (key != last_key) {
        flush();
        const std::size_t r = recent_slot(key);
        if (recent_key_[r] == key) {
          last_cell = recent_cell_[r];
        } else {
          const std::size_t before = hash_.size();
          last_cell = hash_.find_or_insert(key);
          if (last_cell < 0) {
            return fail(lib::make_error(lib::ErrorCode::kCapacityExceeded,
                                        "voxel filter: more than %zu occupied voxels of %.4f m", hash_.max_cells(),
                                        static_cast<double>(voxel_m)));
          }
          if (hash_.size() != before) {
            sum_[last_cell] = Eigen::Vector3f::Zero();
            count_[last_cell] = 0;
          }
          recent_key_[r] = key;
          recent_cell_[r] = last_cell;
        }
        last_key = key;
        run_x = sum_[last_cell].x();
        run_y = sum_[last_cell].y();
        run_z = sum_[last_cell].z();
        run_count = count_[last_cell];
      }
      // Added in the order sum_[last_cell] += p adds them.
      run_x += xs[j];
      run_y += ys[j];
      run_z += zs[j];
      ++run_count;
    }
  }
  flush();
  if (deadline.expired()) {
    return fail(
        lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired during voxel down-sampling"));
  }
  return sums;
}

lib::Result<std::size_t> VoxelFilter::centroids(std::span<Eigen::Vector3f> out) const noexcept {
  if (hash_.size() > out.size()) {
    return lib::make_error(lib::ErrorCode::kCapacityExceeded, "voxel filter: more than %zu occupied voxels of %.4f m",
                           out.size(), static_cast<double>(voxel_m_));
  }
  for (std::size_t c = 0; c < hash_.size(); ++c) out[c] = sum_[c] / static_cast<float>(count_[c]);
  return hash_.size();
}

}  // namespace cgrasp::grasp
