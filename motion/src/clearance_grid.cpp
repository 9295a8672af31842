#include "clearance_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <octomap/OcTree.h>

namespace cgrasp::motion::detail {
namespace {

constexpr int kTreeDepth = 16;  // octomap's key space
constexpr double kFar = 1e18;   // "no occupied cell" in squared cell units

// One line of the squared distance transform: d[q] = min_p (q - p)^2 + f[p] (the lower
// envelope of the parabolas rooted at every p). v, z: scratch of n and n + 1 entries.
void distance_transform_1d(const double* f, int n, double* d, int* v, double* z) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto meet = [&](int q, int p) {  // where the parabolas rooted at q and p cross
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
  };
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = meet(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = double(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

namespace {

// Calls line(at, len) for every line of a grid of size cells (x fastest) along axis, where
// at(t) is the line's t-th cell.
template <typename T, typename Line>
void for_each_line(std::vector<T>& grid, const Eigen::Vector3i& size, int axis, Line&& line) {
  const std::size_t nx = std::size_t(size.x()), ny = std::size_t(size.y());
  const std::size_t stride = axis == 0 ? 1 : axis == 1 ? nx : nx * ny;
  const int na = axis == 0 ? size.y() : size.x();
  const int nb = axis == 2 ? size.y() : size.z();
  for (int b = 0; b < nb; ++b) {
    for (int a = 0; a < na; ++a) {
      const std::size_t base = axis == 0   ? (std::size_t(b) * ny + std::size_t(a)) * nx
                               : axis == 1 ? std::size_t(b) * ny * nx + std::size_t(a)
                                           : std::size_t(b) * nx + std::size_t(a);
      line([&grid, base, stride](int t) -> T& { return grid[base + std::size_t(t) * stride]; }, size[axis]);
    }
  }
}

// Dilates by one cell along each axis (a 3x3x3 box): centre distances to the dilated set are
// cube-to-cube distances to the occupied set.
void dilate_by_one_cell(std::vector<std::uint8_t>& occupied, const Eigen::Vector3i& size) {
  std::vector<std::uint8_t> line(static_cast<std::size_t>(size.maxCoeff()));
  for (int axis = 0; axis < 3; ++axis) {
    for_each_line(occupied, size, axis, [&line](const auto& at, int len) {
      for (int t = 0; t < len; ++t) line[std::size_t(t)] = at(t);
      for (int t = 0; t < len; ++t) {
        const bool v =
            line[std::size_t(t)] || (t > 0 && line[std::size_t(t) - 1]) || (t + 1 < len && line[std::size_t(t) + 1]);
        at(t) = v ? 1 : 0;
      }
    });
  }
}

// Squared distance in cells from every cell centre to the nearest set cell (kFar when none),
// one 1-D transform per axis.
std::vector<double> squared_cell_distances(const std::vector<std::uint8_t>& occupied, const Eigen::Vector3i& size) {
  std::vector<double> sq(occupied.size());
  for (std::size_t i = 0; i < occupied.size(); ++i) sq[i] = occupied[i] ? 0.0 : kFar;
  const auto longest = static_cast<std::size_t>(size.maxCoeff());
  std::vector<double> f(longest), d(longest), zs(longest + 1);
  std::vector<int> v(longest);
  for (int axis = 0; axis < 3; ++axis) {
    for_each_line(sq, size, axis, [&](const auto& at, int len) {
      for (int t = 0; t < len; ++t) f[std::size_t(t)] = at(t);
      distance_transform_1d(f.data(), len, d.data(), v.data(), zs.data());
      for (int t = 0; t < len; ++t) at(t) = std::min(d[std::size_t(t)], kFar);
    });
  }
  return sq;
}

}  // namespace

bool ClearanceGrid::choose_cells(double leaf_m, const lib::Vector3& occupied_lo, const lib::Vector3& occupied_hi,
                                 double min_cell_m, double margin_m, std::size_t max_cells, int& level) {
  level = 0;  // cell = leaf x 2^level
  while (level < kTreeDepth - 1 && leaf_m * double(1 << level) < min_cell_m) ++level;
  for (;; ++level) {
    if (level >= kTreeDepth - 1) return false;
    cell_m_ = leaf_m * double(1 << level);
    origin_ = ((occupied_lo.array() - margin_m) / cell_m_).floor().cast<int>();
    const Eigen::Vector3i hi = ((occupied_hi.array() + margin_m) / cell_m_).floor().cast<int>();
    size_ = hi - origin_ + Eigen::Vector3i::Ones();
    if (double(size_.x()) * size_.y() * size_.z() <= double(max_cells)) break;
  }
  inv_cell_ = 1.0 / cell_m_;
  for (int k = 0; k < 3; ++k) {
    origin_d_[k] = double(origin_[k]);
    size_d_[k] = double(size_[k]);
  }
  occupied_lo_ = occupied_lo;
  occupied_hi_ = occupied_hi;
  return true;
}

bool ClearanceGrid::mark_occupied(const octomap::OcTree& tree, float occupied_log_odds, int level,
                                  std::vector<std::uint8_t>& occupied) const {
  const auto nx = std::size_t(size_.x()), ny = std::size_t(size_.y());
  // Every tree node at the cell depth (inner nodes hold the max of their children) or a pruned
  // leaf above it, at or above the occupancy threshold.
  const int depth = kTreeDepth - level;
  for (auto it = tree.begin_leafs(static_cast<unsigned>(depth)); it != tree.end_leafs(); ++it) {
    if (it->getLogOdds() < occupied_log_odds) continue;
    const double h = 0.5 * it.getSize();
    const lib::Vector3 c(it.getX(), it.getY(), it.getZ());
    // The node is aligned with the cells: shrink by a quarter cell to pick exactly its cells.
    const Eigen::Vector3i lo = ((c.array() - h + 0.25 * cell_m_) * inv_cell_).floor().cast<int>() - origin_.array();
    const Eigen::Vector3i hi = ((c.array() + h - 0.25 * cell_m_) * inv_cell_).floor().cast<int>() - origin_.array();
    if ((lo.array() < 0).any() || (hi.array() >= size_.array()).any()) return false;
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x)
          occupied[(std::size_t(z) * ny + std::size_t(y)) * nx + std::size_t(x)] = 1;
      }
    }
  }
  return true;
}

bool ClearanceGrid::build(const octomap::OcTree& tree, float occupied_log_odds, const lib::Vector3& occupied_lo,
                          const lib::Vector3& occupied_hi, double min_cell_m, double margin_m, std::size_t max_cells) {
  dist_q_.clear();
  if (!(occupied_lo.array() <= occupied_hi.array()).all() || !(min_cell_m > 0.0) || !(margin_m >= 0.0)) return false;
  int level = 0;
  if (!choose_cells(tree.getResolution(), occupied_lo, occupied_hi, min_cell_m, margin_m, max_cells, level))
    return false;
  const std::size_t n = std::size_t(size_.x()) * std::size_t(size_.y()) * std::size_t(size_.z());
  std::vector<std::uint8_t> occupied(n, 0);
  // An occupied node outside the stated bounds: no bound can be trusted, the grid stays empty.
  if (!mark_occupied(tree, occupied_log_odds, level, occupied)) return false;
  dilate_by_one_cell(occupied, size_);
  const std::vector<double> sq = squared_cell_distances(occupied, size_);
  quantum_m_ = cell_m_ / 8.0;
  dist_q_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // In eighths of a cell: sqrt(sq) x 8, rounded down (the factor keeps a rounding error in the
    // division from lifting it to the next quantum).
    const double quanta = sq[i] >= kFar ? 255.0 : std::floor(std::sqrt(sq[i]) * 8.0 * (1.0 - 1e-12));
    dist_q_[i] = static_cast<std::uint8_t>(std::min(255.0, quanta));
  }
  return true;
}

double ClearanceGrid::outside_bound_m(const lib::Vector3& p) const noexcept {
  // Outside the grid: the distance to the box that holds every occupied leaf.
  const lib::Vector3 gap = (occupied_lo_ - p).cwiseMax(p - occupied_hi_).cwiseMax(0.0);
  return gap.norm();
}

double ClearanceGrid::segment_bound_m(const lib::Vector3& a, const lib::Vector3& b, double enough_m) const noexcept {
  const double length = (b - a).norm();
  double v = point_bound_m(a);
  if (!(length > 0.0)) return v;
  const lib::Vector3 dir = (b - a) / length;
  double s = 0.0;
  double best = std::numeric_limits<double>::infinity();
  while (s < length) {
    const double next = std::min(length, s + std::max(cell_m_, v - enough_m));
    const double j = next - s;
    const double v_next = next >= length ? point_bound_m(b) : point_bound_m(a + dir * next);
    best = std::min(best, std::max(v - j, 0.5 * (v + v_next - j)));
    if (best <= 0.0) return best;
    s = next;
    v = v_next;
  }
  return best;
}

}  // namespace cgrasp::motion::detail
