// FlatNearestNeighbors: exact nearest neighbours of a tree's motions in joint space, by a scan
// of their coordinates packed one array a joint, compared by squared Euclidean distance. It replaces OMPL's GNAT in
// BiTRRT and RRTConnect (PlannerConfig::nearest_neighbors): with the trees of a few thousand nodes these planners
// grow, GNAT's per-node calls of the state space's virtual distance cost more than a scan the compiler vectorises. The
// metric must be RealVectorStateSpace's Euclidean distance (the planner's space); T is a planner's Motion* whose public
// `state` holds a RealVectorStateSpace state. Not thread-safe (as GNATNoThreadSafety). Per-request code: allocates as
// the tree grows.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include "cgrasp/motion/joint_types.hpp"

namespace cgrasp::motion {

// Packed joint coordinates of n nodes, axes[j][i] = joint j of node i.
using PackedAxes = std::array<const double*, kNumJoints>;
// The index of the node nearest to q (the first of equals); n > 0. Built for AVX2 and plain
// x86-64, the one the CPU runs chosen at load time.
[[nodiscard]] std::size_t nearest_packed(const PackedAxes& axes, std::size_t n, const double* q) noexcept;
// sums[i] = squared distance of node i to q, for i < sums.size() (= n).
void squared_distances_packed(const PackedAxes& axes, const double* q, std::span<double> sums) noexcept;

template <typename T>
class FlatNearestNeighbors final : public ompl::NearestNeighbors<T> {
 public:
  [[nodiscard]] bool reportsSortedResults() const override { return true; }
  void clear() override {
    nodes_.clear();
    for (std::vector<double>& axis : axes_) axis.clear();
  }
  void add(const T& data) override {
    nodes_.push_back(data);
    const double* v = values(data);
    for (int j = 0; j < kNumJoints; ++j) axes_[static_cast<std::size_t>(j)].push_back(v[j]);
  }
  bool remove(const T& data) override {
    const auto it = std::find(nodes_.begin(), nodes_.end(), data);
    if (it == nodes_.end()) return false;
    const auto i = static_cast<std::size_t>(it - nodes_.begin());
    nodes_[i] = nodes_.back();
    nodes_.pop_back();
    for (std::vector<double>& axis : axes_) {
      axis[i] = axis.back();
      axis.pop_back();
    }
    return true;
  }
  [[nodiscard]] T nearest(const T& data) const override {
    // OMPL's structures throw on an empty set; the planners never ask one.
    if (nodes_.empty()) throw ompl::Exception("FlatNearestNeighbors: nearest of an empty set");
    return nodes_[nearest_packed(packed(), nodes_.size(), values(data))];
  }
  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    std::vector<std::pair<double, std::size_t>> ranked =
        ranked_within(values(data), std::numeric_limits<double>::infinity());
    const std::size_t n = std::min(k, ranked.size());
    std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(n), ranked.end());
    nbh.clear();
    for (std::size_t i = 0; i < n; ++i) nbh.push_back(nodes_[ranked[i].second]);
  }
  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    std::vector<std::pair<double, std::size_t>> ranked = ranked_within(values(data), radius * radius);
    std::sort(ranked.begin(), ranked.end());
    nbh.clear();
    for (const auto& r : ranked) nbh.push_back(nodes_[r.second]);
  }
  [[nodiscard]] std::size_t size() const override { return nodes_.size(); }
  void list(std::vector<T>& data) const override { data = nodes_; }

 private:
  static const double* values(const T& data) {
    return data->state->template as<ompl::base::RealVectorStateSpace::StateType>()->values;
  }
  [[nodiscard]] PackedAxes packed() const noexcept {
    PackedAxes axes{};
    for (std::size_t j = 0; j < axes.size(); ++j) axes[j] = axes_[j].data();
    return axes;
  }
  [[nodiscard]] std::vector<std::pair<double, std::size_t>> ranked_within(const double* q, double max_sq) const {
    std::vector<double> d(nodes_.size());
    squared_distances_packed(packed(), q, d);
    std::vector<std::pair<double, std::size_t>> ranked;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d[i] <= max_sq) ranked.emplace_back(d[i], i);
    }
    return ranked;
  }

  std::vector<T> nodes_;
  std::array<std::vector<double>, kNumJoints> axes_;  // joint j of every node, in nodes_' order
};

}  // namespace cgrasp::motion
