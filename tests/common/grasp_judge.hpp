// Judges a grasp against the full-resolution cloud it was found on, and against per-point
// object labels where the cloud has them (mOSD: 0 invalid, 1-19 table and background, label /
// 10 = object id from 2 up). Shared by the real-scene test and benchmark.
//
// A grasp holds when, with the nominal hand (no search clearance) at X_FG:
//   - no observed point lies in the hand's solid (fingers, palm, body, wrist: CShape::collides);
//   - the points between the fingers (CShape::envelops) lie on both sides of the closing axis,
//     at least kMinSidePoints on each;
//   - with labels: those points are all one object's (no table, no second object).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <cstdio>
#include <map>
#include <span>
#include <string>

#include "cgrasp/grasp/c_shape.hpp"
#include "cgrasp/grasp/grasp_planner.hpp"

namespace cgrasp::test {

struct GraspVerdict {
  bool holds = false;
  std::size_t in_hand = 0;    // observed points in the hand's solid
  std::size_t enveloped = 0;  // points between the fingers
  std::size_t side_neg = 0, side_pos = 0;
  int object_id = -1;                 // labelled: the object between the fingers
  std::size_t foreign_enveloped = 0;  // labelled: enveloped points of the table or another object
  std::string reason;                 // why it does not hold
};

inline constexpr std::size_t kMinSidePoints = 5;

inline int object_id_of_label(std::uint32_t label) {
  return label >= 20 ? static_cast<int>(label / 10) : (label == 0 ? -1 : 0);
}

// labels: empty, or one per point (object_id_of_label).
inline GraspVerdict judge_grasp(const grasp::Grasp& g, const grasp::GripperDescription& gripper,
                                std::span<const Eigen::Vector3f> points_F, std::span<const std::uint32_t> labels) {
  GraspVerdict v;
  const grasp::CShape hand = grasp::CShape::from(gripper);
  const Eigen::Isometry3f X_GF = g.X_FG.inverse().cast<float>();
  std::map<int, std::size_t> enveloped_by_object;
  std::map<int, std::size_t> in_hand_by_object;
  for (std::size_t i = 0; i < points_F.size(); ++i) {
    if (!points_F[i].allFinite()) continue;
    const int id = labels.empty() ? 0 : object_id_of_label(labels[i]);
    if (id < 0) continue;  // labelled invalid
    const Eigen::Vector3f p = X_GF * points_F[i];
    if (hand.collides(p.x(), p.y(), p.z())) {
      ++v.in_hand;
      ++in_hand_by_object[id];
    } else if (hand.envelops(p.x(), p.y(), p.z())) {
      ++v.enveloped;
      ++enveloped_by_object[id];
      (p.y() < 0.f ? v.side_neg : v.side_pos) += 1;
    }
  }
  if (!labels.empty()) {
    std::size_t best = 0;
    for (const auto& [id, n] : enveloped_by_object) {
      if (id >= 2 && n > best) {
        best = n;
        v.object_id = id;
      }
    }
    v.foreign_enveloped = v.enveloped - best;
  }
  char why[200] = "";
  if (v.in_hand > 0) {
    std::string owners;
    for (const auto& [id, n] : in_hand_by_object)
      owners +=
          (owners.empty() ? "" : ", ") + std::to_string(n) + (id == 0 ? " table" : " of object " + std::to_string(id));
    std::snprintf(why, sizeof why, "%zu observed points in the hand (%s)", v.in_hand, owners.c_str());
  } else if (v.side_neg < kMinSidePoints || v.side_pos < kMinSidePoints) {
    std::snprintf(why, sizeof why, "not enclosed from both sides (%zu and %zu points between the fingers)", v.side_neg,
                  v.side_pos);
  } else if (!labels.empty() && v.object_id < 2) {
    std::snprintf(why, sizeof why, "no labelled object between the fingers");
  } else if (v.foreign_enveloped > 0) {
    std::snprintf(why, sizeof why, "%zu points of the table or another object between the fingers",
                  v.foreign_enveloped);
  }
  v.reason = why;
  v.holds = v.reason.empty();
  return v;
}

}  // namespace cgrasp::test
