#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"
#include "stages/reach_filter.hpp"

namespace cgrasp::pipeline {
namespace {

// The frame's points for the grasp search: only what lies in the workspace box (grown by the
// margin) can be the object to pick, so the floor, walls and the table beyond the box are set
// to NaN (same layout, so an organized frame stays organized).
std::span<const Eigen::Vector3f> crop_to_workspace(PickContext& context) {
  const PickConfig& c = context.config;
  const world::WorldConfig& w = context.parts.world->config();
  const Eigen::AlignedBox3f box((w.workspace_min_W.array() - c.grasp_crop_margin_m).cast<float>().matrix(),
                                (w.workspace_max_W.array() + c.grasp_crop_margin_m).cast<float>().matrix());
  const Eigen::Isometry3f X_WCf = context.X_WC.cast<float>();
  const std::span<const Eigen::Vector3f> frame = context.parts.frame->points_C;
  std::vector<Eigen::Vector3f>& cropped = context.planning.grasp_points_C;
  cropped.resize(frame.size());  // within the capacity reserved at create()
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    cropped[i] = box.contains(X_WCf * frame[i]) ? frame[i] : nan;
  }
  return cropped;
}

// The report's fields of the object whose grasps are the candidates.
void report_object(PickContext& context, const grasp::GraspResult& result) {
  const PickConfig& c = context.config;
  PickReport& report = context.report;
  report.object_C.assign(result.object_F.begin(), result.object_F.end());
  report.enveloped_C.assign(result.enveloped_F.begin(), result.enveloped_F.end());
  report.grasp = result;
  report.grasp->object_F = {};
  report.grasp->unseen_F = {};
  report.grasp->enveloped_F = {};
  report.grasp->ranked = {};
  report.grasp->objects = {};
  report.objects_found = result.objects.size();
  report.grasps_ranked = context.candidates.size();
  report.ranked_X_WG.clear();
  for (const grasp::Grasp& g : context.candidates) report.ranked_X_WG.push_back(context.X_WC * g.X_FG);
  report.X_WG = context.X_WC * result.grasp.X_FG;
  report.X_WT = report.X_WG * c.X_GT;
}

// Searches the frame's objects from first_object of the grasp planner's order on, with the
// reach filter (reach_filter.hpp), until one has a grasp the arm can reach: its reachable
// grasps become the candidates (with their goals), its points and shadow the world's target,
// and the report's grasp fields are its. The grasps the filter rejected are in the report's
// grasp_failures. The planner's error when no object has one (kNotFound past the last), with
// the first unreachable grasp's reason when the filter rejected any.
lib::Status grasp_objects_from(PickContext& context, std::size_t first_object, lib::Deadline deadline) {
  const PickConfig& c = context.config;
  PickParts& parts = context.parts;
  PickReport& report = context.report;
  detail::ReachFilter reach(context);
  grasp::GraspInput in;
  in.points_F = c.grasp_crop_to_workspace ? crop_to_workspace(context) : parts.frame->points_C;
  in.width = parts.frame->organized() ? parts.frame->width : 0;
  in.height = parts.frame->organized() ? parts.frame->height : 1;
  in.p_camera_F = parts.frame->p_CV;
  in.first_object = first_object;
  in.filter = &reach;
  auto result = parts.grasp->plan(in, deadline);
  report.grasp_failures.insert(report.grasp_failures.end(), reach.rejections().begin(), reach.rejections().end());
  report.grasps_unreachable += reach.rejections().size();
  // Objects begun whose grasps were all unreachable (the one with a reachable grasp is counted
  // by the plan stage that tries it).
  report.objects_tried += reach.objects_begun() - (result.ok() && reach.objects_begun() > 0 ? 1 : 0);
  if (!result.ok()) {
    if (reach.rejections().empty()) return result.status();
    const lib::Status& first = reach.rejections().front();
    return lib::make_error(result.status().code(), "no grasp the arm reaches: %.*s; the first: %.*s",
                           static_cast<int>(result.status().message().size()), result.status().message().data(),
                           static_cast<int>(first.message().size()), first.message().data());
  }
  context.candidates.assign(result->ranked.begin(), result->ranked.end());
  if (context.candidates.empty()) context.candidates.push_back(result->grasp);
  context.candidate_goals.clear();
  for (const grasp::Grasp& g : context.candidates) {
    const auto same_pose = [&g](const CandidateGoals& a) { return a.X_FG.matrix() == g.X_FG.matrix(); };
    const auto found = std::find_if(reach.accepted().begin(), reach.accepted().end(), same_pose);
    if (found == reach.accepted().end()) break;  // the plan stage finds the goals of the rest itself
    context.candidate_goals.push_back(*found);
  }
  report_object(context, *result);
  return lib::Status::ok_status();
}

class GraspStage final : public PickStage {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "grasp"; }
  lib::Status run(PickContext& context, const lib::Budget& budget) override {
    context.next_object = [](PickContext& next, lib::Deadline deadline) {
      return grasp_objects_from(next, next.report.grasp->object_index + 1, deadline);
    };
    return grasp_objects_from(context, 0, budget.deadline());
  }
};

}  // namespace

std::unique_ptr<PickStage> make_grasp_stage() { return std::make_unique<GraspStage>(); }

}  // namespace cgrasp::pipeline
