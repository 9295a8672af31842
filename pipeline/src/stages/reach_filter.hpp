// ReachFilter: the pick's test of the grasp search's grasps (grasp::GraspFilter), so that the
// search keeps looking, on the same object and then on the next, until it holds grasps the arm
// can reach. For each object the search begins, the object's points and the shadow box of its
// points and unseen part become the world's target and the two checkers are built over that
// map (grasp_checkers.hpp); a grasp is accepted when motion::find_grasp_goals finds goals for
// it from the arm's joints at the frame. The goals of the accepted grasps and the reasons of
// the rejected ones are kept for the grasp and plan stages.
// Per-request code: allocates (the goals, the checkers, the target's points).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/lib/status.hpp"
#include "cgrasp/motion/grasp_motion.hpp"
#include "cgrasp/pipeline/pick_stage.hpp"

namespace cgrasp::pipeline::detail {

class ReachFilter final : public grasp::GraspFilter {
 public:
  // context.X_WC and context.arm_state are those of the frame searched.
  explicit ReachFilter(PickContext& context) : context_(context) {}

  // kFailedPrecondition when the arm's joints collide with the map (no grasp can be planned).
  lib::Status begin_object(std::span<const Eigen::Vector3f> object_F,
                           std::span<const Eigen::Vector3f> unseen_F) override;
  bool accepts(const grasp::Grasp& grasp) override;

  // The accepted grasps of the last object begun, with their goals, in the order accepted.
  [[nodiscard]] const std::vector<CandidateGoals>& accepted() const noexcept { return accepted_; }
  // Why each rejected grasp is unreachable, over every object begun, in the order asked.
  [[nodiscard]] const std::vector<lib::Status>& rejections() const noexcept { return rejections_; }
  [[nodiscard]] std::size_t objects_begun() const noexcept { return objects_begun_; }

 private:
  PickContext& context_;
  motion::GraspMotionViews views_;
  motion::GraspApproach approach_;
  std::vector<Eigen::Vector3f> object_W_;
  std::vector<CandidateGoals> accepted_;
  std::vector<lib::Status> rejections_;
  std::size_t objects_begun_ = 0;
};

}  // namespace cgrasp::pipeline::detail
