// FlatNearestNeighbors: exact nearest neighbours of a tree's motions in joint space, by a scan
// of their coordinates kept side by side (kNumJoints doubles a node) and compared by squared
// Euclidean distance. It replaces OMPL's GNAT in BiTRRT and RRTConnect (PlannerConfig::
// nearest_neighbors): with the trees of a few thousand nodes these planners grow, GNAT's
// per-node calls of the state space's virtual distance cost more than a scan the compiler
// vectorises. The metric must be RealVectorStateSpace's Euclidean distance (the planner's
// space); T is a planner's Motion* whose public `state` holds a RealVectorStateSpace state.
// Not thread-safe (as GNATNoThreadSafety). Per-request code: allocates as the tree grows.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include "cgrasp/motion/joint_types.hpp"

namespace cgrasp::motion {

template <typename T>
class FlatNearestNeighbors final : public ompl::NearestNeighbors<T> {
 public:
  [[nodiscard]] bool reportsSortedResults() const override { return true; }
  void clear() override {
    nodes_.clear();
    coords_.clear();
  }
  void add(const T& data) override {
    nodes_.push_back(data);
    const double* v = values(data);
    coords_.insert(coords_.end(), v, v + kNumJoints);
  }
  bool remove(const T& data) override {
    const auto it = std::find(nodes_.begin(), nodes_.end(), data);
    if (it == nodes_.end()) return false;
    const auto i = static_cast<std::size_t>(it - nodes_.begin());
    const std::size_t last = nodes_.size() - 1;
    nodes_[i] = nodes_[last];
    std::copy_n(coords_.begin() + static_cast<std::ptrdiff_t>(last * kNumJoints), kNumJoints,
                coords_.begin() + static_cast<std::ptrdiff_t>(i * kNumJoints));
    nodes_.pop_back();
    coords_.resize(last * kNumJoints);
    return true;
  }
  [[nodiscard]] T nearest(const T& data) const override {
    // OMPL's structures throw on an empty set; the planners never ask one.
    if (nodes_.empty()) throw ompl::Exception("FlatNearestNeighbors: nearest of an empty set");
    const double* q = values(data);
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_i = 0;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const double d = squared_distance(q, i);
      if (d < best) {
        best = d;
        best_i = i;
      }
    }
    return nodes_[best_i];
  }
  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    std::vector<std::pair<double, std::size_t>> ranked = ranked_within(values(data), std::numeric_limits<double>::infinity());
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
  [[nodiscard]] double squared_distance(const double* q, std::size_t i) const {
    const double* c = coords_.data() + i * kNumJoints;
    double d = 0.0;
    for (int j = 0; j < kNumJoints; ++j) d += (c[j] - q[j]) * (c[j] - q[j]);
    return d;
  }
  [[nodiscard]] std::vector<std::pair<double, std::size_t>> ranked_within(const double* q, double max_sq) const {
    std::vector<std::pair<double, std::size_t>> ranked;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const double d = squared_distance(q, i);
      if (d <= max_sq) ranked.emplace_back(d, i);
    }
    return ranked;
  }

  std::vector<T> nodes_;
  std::vector<double> coords_;  // kNumJoints a node, in nodes_' order
};

}  // namespace cgrasp::motion
