#include <algorithm>
#include <limits>
#include <span>
#include <vector>

#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"

namespace cgrasp::pipeline {
namespace {

// The box of the object's points and of its unseen part (the grasp search's rays behind the
// silhouette, in C), grown by margin_m except downward: it stops at the object's lowest
// observed point, so the space under the object's foot (the table) is not the object's.
Eigen::AlignedBox3d shadow_box_W(std::span<const Eigen::Vector3f> object_W, std::span<const Eigen::Vector3f> unseen_C,
                                 const Eigen::Isometry3f& X_WC, double margin_m) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& p : object_W) box.extend(p.cast<double>());
  const double floor_z = box.min().z();
  for (const Eigen::Vector3f& p : unseen_C) box.extend((X_WC * p).cast<double>());
  box.min().array() -= margin_m;
  box.max().array() += margin_m;
  box.min().z() = std::max(box.min().z(), floor_z);
  return box;
}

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

// Searches the frame's objects from first_object of the grasp planner's order on, stopping at
// the first with a grasp: its ranked grasps become context.candidates, its points and shadow
// the world's target, and the report's grasp fields are its. On an error nothing is changed.
lib::Status grasp_objects_from(PickContext& context, std::size_t first_object, lib::Deadline deadline) {
  const PickConfig& c = context.config;
  PickParts& parts = context.parts;
  PickReport& report = context.report;
  grasp::GraspInput in;
  in.points_F = c.grasp_crop_to_workspace ? crop_to_workspace(context) : parts.frame->points_C;
  in.width = parts.frame->organized() ? parts.frame->width : 0;
  in.height = parts.frame->organized() ? parts.frame->height : 1;
  in.p_camera_F = parts.frame->p_CV;
  in.first_object = first_object;
  auto result = parts.grasp->plan(in, deadline);
  if (!result.ok()) return result.status();
  // The object's points in W: the collision view leaves them (and a margin) out, and the
  // never-observed part of the box around them and their unseen part (pick_config.hpp).
  std::vector<Eigen::Vector3f> object_W;
  object_W.reserve(result->object_F.size());
  const Eigen::Isometry3f X_WCf = context.X_WC.cast<float>();
  for (const Eigen::Vector3f& p : result->object_F) object_W.push_back(X_WCf * p);
  CGRASP_RETURN_IF_ERROR(parts.world->set_target_points(object_W, c.target_margin_m));
  if (c.target_shadow) {
    CGRASP_RETURN_IF_ERROR(
        parts.world->set_target_shadow_box(shadow_box_W(object_W, result->unseen_F, X_WCf, c.target_margin_m)));
  }
  std::vector<grasp::Grasp>& candidates = context.candidates;
  candidates.assign(result->ranked.begin(), result->ranked.end());
  if (candidates.empty()) candidates.push_back(result->grasp);
  report.object_C.assign(result->object_F.begin(), result->object_F.end());
  report.enveloped_C.assign(result->enveloped_F.begin(), result->enveloped_F.end());
  report.grasp = *result;
  report.grasp->object_F = {};
  report.grasp->unseen_F = {};
  report.grasp->enveloped_F = {};
  report.grasp->ranked = {};
  report.grasp->objects = {};
  report.objects_found = result->objects.size();
  report.grasps_ranked = candidates.size();
  report.ranked_X_WG.clear();
  for (const grasp::Grasp& g : candidates) report.ranked_X_WG.push_back(context.X_WC * g.X_FG);
  report.X_WG = context.X_WC * result->grasp.X_FG;
  report.X_WT = report.X_WG * c.X_GT;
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
