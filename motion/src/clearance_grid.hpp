// Internal: lower bounds on the distance from a point, or a segment, to the occupied cubes of
// an octree, from a Euclidean distance transform on a grid of cells aligned with the octree's
// own cubes (cell_m = the leaf size times a power of two, so an occupied leaf lies inside one
// cell or a pruned leaf covers whole cells).
//
// Value of a cell A: the exact distance between the cube A and the nearest cube B that holds
// an occupied leaf: cell_m sqrt(sum_i max(|A_i - B_i| - 1, 0)^2), the squared distance
// transform (Felzenszwalb and Huttenlocher, "Distance transforms of sampled functions", 2012)
// of the occupied cells dilated by one cell (the minimum over B's 3x3x3 neighbours of the
// centre distance is that cube-to-cube distance). Any point of A is at least that far from
// every occupied leaf; stored rounded down to an eighth of a cell, capped at 255 eighths. Points outside the grid
// (which covers the occupied bounds grown by the margin) get their distance to the occupied bounds. Build: init time,
// allocates; queries are const, thread-safe and allocation-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "cgrasp/lib/frames.hpp"

namespace octomap {
class OcTree;
}

namespace cgrasp::motion::detail {

class ClearanceGrid {
 public:
  // Cells of the smallest leaf x 2^k >= min_cell_m whose grid over occupied_lo..hi grown by
  // margin_m has at most max_cells cells. False (grid left empty) when the bounds are empty or
  // an occupied leaf lies outside them.
  bool build(const octomap::OcTree& tree, float occupied_log_odds, const lib::Vector3& occupied_lo,
             const lib::Vector3& occupied_hi, double min_cell_m, double margin_m, std::size_t max_cells);

  [[nodiscard]] bool empty() const noexcept { return dist_q_.empty(); }
  [[nodiscard]] double cell_m() const noexcept { return cell_m_; }
  [[nodiscard]] std::size_t cells() const noexcept { return dist_q_.size(); }

  // A lower bound on the distance from p to the nearest occupied leaf (0 when p may touch one).
  [[nodiscard]] double point_bound_m(const lib::Vector3& p) const noexcept {
    // Cell coordinates in doubles first: a far point must not overflow an int cast.
    const double fx = p.x() * inv_cell_ - origin_d_[0];
    const double fy = p.y() * inv_cell_ - origin_d_[1];
    const double fz = p.z() * inv_cell_ - origin_d_[2];
    if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0 && fx < size_d_[0] && fy < size_d_[1] && fz < size_d_[2])) {
      return outside_bound_m(p);
    }
    const auto x = static_cast<std::size_t>(fx);  // truncation = floor for x >= 0
    const auto y = static_cast<std::size_t>(fy);
    const auto z = static_cast<std::size_t>(fz);
    return quantum_m_ *
           dist_q_[(z * static_cast<std::size_t>(size_.y()) + y) * static_cast<std::size_t>(size_.x()) + x];
  }
  // A lower bound on the distance from the segment a-b to the nearest occupied leaf, by sphere
  // tracing: from a sample with bound v the next lies j = max(one cell, v - enough_m) further
  // (the distance is 1-Lipschitz, so every point of that stretch is at least
  // max(v - j, (v + v_next - j) / 2) away); the result is the least of these stretch bounds.
  // Always a lower bound; enough_m only sets how far it may jump (a bound above enough_m is
  // not needed by the caller). May be <= 0 (no certificate).
  [[nodiscard]] double segment_bound_m(const lib::Vector3& a, const lib::Vector3& b,
                                       double enough_m = std::numeric_limits<double>::infinity()) const noexcept;

 private:
  // build()'s steps: the cell size (leaf x 2^level) and the grid's extent; the cells of the
  // occupied nodes (false when one lies outside the grid).
  bool choose_cells(double leaf_m, const lib::Vector3& occupied_lo, const lib::Vector3& occupied_hi, double min_cell_m,
                    double margin_m, std::size_t max_cells, int& level);
  bool mark_occupied(const octomap::OcTree& tree, float occupied_log_odds, int level,
                     std::vector<std::uint8_t>& occupied) const;
  // Per cell the bound in quanta of cell_m / 8, rounded down, at most 255 (63.75 cm at 2 cm
  // cells): one byte a cell keeps the grid in cache.
  std::vector<std::uint8_t> dist_q_;
  double quantum_m_ = 0.0;
  Eigen::Vector3i origin_ = Eigen::Vector3i::Zero();  // cell index of dist_q_[0]
  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  [[nodiscard]] double outside_bound_m(const lib::Vector3& p) const noexcept;
  double origin_d_[3] = {0.0, 0.0, 0.0};
  double size_d_[3] = {0.0, 0.0, 0.0};
  double cell_m_ = 0.0;
  double inv_cell_ = 0.0;
  lib::Vector3 occupied_lo_ = lib::Vector3::Zero();
  lib::Vector3 occupied_hi_ = lib::Vector3::Zero();
};

}  // namespace cgrasp::motion::detail
