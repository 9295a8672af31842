// The plan stage: the grasp stage's reachable grasps in rank order, each planned to over two
// views of the map (to the goals the grasp stage found while they still hold, else with
// motion::plan_to_grasp), until one is reached; when none of an object's is, the next
// object's (PickContext::next_object). A grasp whose straight lift the held object blocks has
// its lift planned around (detail::plan_lift_around) once its transit is planned.
#include <algorithm>
#include <memory>

#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/motion/grasp_motion.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"
#include "stages/grasp_checkers.hpp"

namespace cgrasp::pipeline {
namespace {

using lib::ErrorCode;
using lib::Status;

double ms_to_s(double ms) { return ms / 1000.0; }

class PlanStage final : public PickStage {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "plan"; }
  Status run(PickContext& context, const lib::Budget& budget) override {
    PickReport& report = context.report;
    // The objects in the grasp planner's order, each until one of its grasps is reachable.
    Status first_failure;
    for (;;) {
      ++report.objects_tried;
      bool unreachable = false;
      const Status tried = plan_to_object(context, budget, first_failure, unreachable);
      if (tried.ok() || !unreachable) return tried;
      if (!context.next_object || budget.expired()) return summary(report, first_failure, tried);
      const Status next = context.next_object(context, budget.deadline());
      if (!next.ok()) {
        if (next.code() != ErrorCode::kNotFound) report.grasp_failures.push_back(next);
        return summary(report, first_failure, tried);
      }
    }
  }

 private:
  // The plan stage's error once no object is left: the one object's own when only one was
  // tried, else a count with the first object's best failure.
  static Status summary(const PickReport& report, const Status& first_failure, const Status& last) {
    if (report.objects_tried == 1) return last;
    return lib::make_error(first_failure.code(),
                           "no reachable grasp on %zu objects (%zu grasps tried); the first object's best: %.*s",
                           report.objects_tried, report.grasps_tried, static_cast<int>(first_failure.message().size()),
                           first_failure.message().data());
  }

  // The current object's candidates in rank order. When none is reachable, unreachable is set
  // and the first failure over all objects kept in first_failure; any other error means the
  // pick cannot go on.
  static Status plan_to_object(PickContext& context, const lib::Budget& budget, Status& first_failure,
                               bool& unreachable) {
    const PickConfig& c = context.config;
    PickParts& parts = context.parts;
    PickPlanningState& m = context.planning;
    PickReport& report = context.report;
    const std::vector<grasp::Grasp>& candidates = context.candidates;
    CGRASP_RETURN_IF_ERROR(detail::build_grasp_checkers(context));
    if (c.free_stretches) {
      // Only the planner's view: its motion validation is where the checks are (the approach
      // and lift are a few short segments).
      const lib::Budget clearance(lib::Nanoseconds::max());
      report.clearance_built = m.checker->build_clearance(c.clearance_cell_m, c.clearance_margin_m);
      report.clearance_ms = lib::to_ms(clearance.elapsed());
    }
    const motion::JointVector q_start = context.arm_state.q_rad;
    if (!m.checker->is_valid(q_start)) {
      return Status(ErrorCode::kFailedPrecondition, "the arm's measured joints are in collision with the map");
    }
    const motion::GraspMotionViews views = detail::grasp_motion_views(context);
    const motion::GraspApproach approach_request = detail::grasp_approach(c);
    // Ranks in order; each query may use half of what is left (the last one of the last
    // object 80 %), so a planner timeout on one grasp still leaves time for the next.
    Status object_failure;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (k > 0 && budget.expired()) break;
      const double share = k + 1 == candidates.size() && !context.next_object ? 0.8 : 0.5;
      const lib::Isometry3 X_WG = context.X_WC * candidates[k].X_FG;
      const lib::Isometry3 X_WT = X_WG * c.X_GT;
      motion::PlanOptions options;
      options.time_limit_s = std::max(1e-3, share * ms_to_s(lib::to_ms(budget.remaining())));
      options.simplify_time_limit_s = c.simplify_time_limit_s;
      // The grasp stage's goals while they are still this candidate's, else found here.
      CGRASP_RETURN_IF_ERROR(detail::hold_target(context, X_WT));  // the lift is checked with it in the hand
      const bool goals_hold = k < context.candidate_goals.size() &&
                              context.candidate_goals[k].X_FG.matrix() == candidates[k].X_FG.matrix() &&
                              context.candidate_goals[k].q_start == q_start;
      auto motion_to_grasp =
          goals_hold ? motion::plan_to_grasp_goals(*m.planner, context.candidate_goals[k].goals, q_start, options)
                     : motion::plan_to_grasp(*m.planner, *parts.robot, views, q_start, X_WT, approach_request, options);
      ++report.grasps_tried;
      if (!motion_to_grasp.ok()) {
        report.grasp_failures.push_back(motion_to_grasp.status());
        if (object_failure.ok()) object_failure = motion_to_grasp.status();
        continue;
      }
      // A lift the held object blocks straight up is planned around, from what is left now.
      motion::JointPath lift_path{motion_to_grasp->grasp, motion_to_grasp->lift};
      double lift_plan_time_s = 0.0;
      if (!motion_to_grasp->lift_goals.empty()) {
        motion::PlanOptions lift_options = options;
        lift_options.time_limit_s = std::max(1e-3, share * ms_to_s(lib::to_ms(budget.remaining())));
        auto lift = detail::plan_lift_around(context, *motion_to_grasp, lift_options);
        if (!lift.ok()) {
          report.grasp_failures.push_back(lift.status());
          if (object_failure.ok()) object_failure = lift.status();
          continue;
        }
        lift_plan_time_s = lift->plan_time_s + lift->simplify_time_s;
        lift_path = std::move(lift->path);
      }
      report.grasp_rank = static_cast<int>(k);
      report.grasp->grasp = candidates[k];
      report.X_WG = X_WG;
      report.X_WT = X_WT;
      report.pregrasp_distance_m = motion_to_grasp->pre_grasp_distance_m;
      context.q_grasp = motion_to_grasp->grasp;
      context.q_lift = lift_path.back();
      context.lift_path = std::move(lift_path);
      report.lift_planned = !motion_to_grasp->lift_goals.empty();
      report.lift_plan_time_s = lift_plan_time_s;
      if (detail::holds_target(context)) report.held_W = context.target_W;
      report.path = motion_to_grasp->path;
      report.path_length_rad = motion::path_length_rad(report.path);
      report.plan_time_s = motion_to_grasp->transit.plan_time_s + motion_to_grasp->transit.simplify_time_s;
      report.validity_checks = motion_to_grasp->transit.validity_checks;
      report.stretch_checks = motion_to_grasp->transit.stretch_checks;
      if (parts.on_grasp_chosen) parts.on_grasp_chosen(report.X_WG, candidates[k]);
      return Status::ok_status();
    }
    if (object_failure.ok()) return Status(ErrorCode::kFailedPrecondition, "plan: the grasp stage gave no grasp");
    unreachable = true;
    if (first_failure.ok()) first_failure = object_failure;
    if (candidates.size() == 1) return object_failure;
    return lib::make_error(object_failure.code(), "none of %zu ranked grasps is reachable (%zu tried); best: %.*s",
                           candidates.size(), report.grasps_tried, static_cast<int>(object_failure.message().size()),
                           object_failure.message().data());
  }
};

}  // namespace

std::unique_ptr<PickStage> make_plan_stage() { return std::make_unique<PlanStage>(); }

}  // namespace cgrasp::pipeline
