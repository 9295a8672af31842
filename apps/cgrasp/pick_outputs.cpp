#include "pick_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "grasp_picture.hpp"
#include "picture.hpp"

namespace cgrasp::app {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json joints(const motion::JointVector& q) { return {q[0], q[1], q[2], q[3], q[4], q[5]}; }

nlohmann::json execution_json(const std::optional<hal::control::ExecutionReport>& e) {
  if (!e) return nullptr;
  return {
      {"status", std::string(lib::to_string(e->status.code()))},
      {"cycles", e->cycles},
      {"points_streamed", e->points_streamed},
      {"overruns", e->overruns},
      {"realtime", e->realtime},
      {"period_jitter_us",
       {{"median", e->period_jitter.median_us}, {"p99", e->period_jitter.p99_us}, {"max", e->period_jitter.max_us}}}};
}

// A round tick step (1, 2 or 5 times a power of ten) giving about five ticks over range.
double tick_step(double range) {
  const double raw = range / 5.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

// Joint positions against time, approach then lift, one colour per joint; both axes carry
// ticks with their values, and the stages are named above their spans.
lib::Status write_trajectory_png(const std::filesystem::path& file, const pipeline::PickReport& r) {
  constexpr int kWidth = 900, kHeight = 440, kLeft = 70, kRight = 20, kTop = 40, kBottom = 60;
  constexpr std::uint32_t kColours[6] = {0xd62728, 0x1f77b4, 0x2ca02c, 0xff7f0e, 0x9467bd, 0x8c564b};
  constexpr const char* kJointNames[6] = {"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"};
  Picture p(kWidth, kHeight);
  std::vector<std::pair<double, motion::JointVector>> samples;
  double t0 = 0.0;
  for (const motion::Trajectory* t : {&r.approach, &r.lift}) {
    for (std::size_t k = 0; k < t->positions.size(); ++k) samples.emplace_back(t0 + k * t->period_s, t->positions[k]);
    t0 += t->duration_s;
  }
  if (samples.empty()) return lib::Status(lib::ErrorCode::kFailedPrecondition, "no trajectory to plot");
  double q_min = samples.front().second.minCoeff(), q_max = samples.front().second.maxCoeff();
  for (const auto& [t, q] : samples) {
    q_min = std::min(q_min, q.minCoeff());
    q_max = std::max(q_max, q.maxCoeff());
  }
  q_min -= 0.1;
  q_max += 0.1;
  const double t_max = std::max(t0, 1e-3);
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  const auto x = [&](double t) { return kLeft + plot_w * t / t_max; };
  const auto y = [&](double q) { return kTop + plot_h * (q_max - q) / (q_max - q_min); };
  char label[96];
  // Ticks: grey grid lines with their values on the left and below.
  const double q_step = tick_step(q_max - q_min);
  for (double q = std::ceil(q_min / q_step) * q_step; q <= q_max; q += q_step) {
    p.line(kLeft, y(q), kWidth - kRight, y(q), 0.5, 0xdddddd);
    p.line(kLeft - 5, y(q), kLeft, y(q), 1.0, 0x000000);
    std::snprintf(label, sizeof label, "%.*f", q_step < 1.0 ? 1 : 0, std::fabs(q) < 1e-9 ? 0.0 : q);
    p.text(kLeft - 40, y(q) + 4, label, 11, 0x000000);
  }
  const double t_step = tick_step(t_max);
  for (double t = 0.0; t <= t_max + 1e-9; t += t_step) {
    p.line(x(t), kTop, x(t), kHeight - kBottom, 0.5, 0xdddddd);
    p.line(x(t), kHeight - kBottom, x(t), kHeight - kBottom + 5, 1.0, 0x000000);
    std::snprintf(label, sizeof label, "%.*f", t_step < 1.0 ? 1 : 0, t);
    p.text(x(t) - 8, kHeight - kBottom + 17, label, 11, 0x000000);
  }
  p.rectangle(kLeft, kTop, plot_w, plot_h, 0x000000, false);
  // The stage boundary, and each stage's name over its span.
  p.line(x(r.approach.duration_s), kTop, x(r.approach.duration_s), kHeight - kBottom, 1.5, 0x555555);
  p.text(x(0.5 * r.approach.duration_s) - 25, kTop - 6, "approach", 12, 0x555555);
  p.text(x(r.approach.duration_s + 0.5 * r.lift.duration_s) - 10, kTop - 6, "lift", 12, 0x555555);
  for (std::size_t k = 1; k < samples.size(); ++k) {
    for (int j = 0; j < 6; ++j) {
      p.line(x(samples[k - 1].first), y(samples[k - 1].second[j]), x(samples[k].first), y(samples[k].second[j]), 1.5,
             kColours[j]);
    }
  }
  p.text(kLeft, 16, "UR5 joint positions during the pick", 13, 0x000000);
  p.text(8, kTop + plot_h / 2, "rad", 12, 0x000000);
  p.text(kLeft + plot_w / 2 - 20, kHeight - kBottom + 34, "time (s)", 12, 0x000000);
  for (int j = 0; j < 6; ++j) p.text(kLeft + 135.0 * j, kHeight - 8, kJointNames[j], 12, kColours[j]);
  return p.save_png(file);
}

}  // namespace

void print_stage_progress(const pipeline::StageRecord& r) {
  std::fprintf(stderr, "[pick] %-13s %-12s %9.2f ms of %8.0f ms  %6llu allocations%s%.*s\n", r.name.c_str(),
               std::string(pipeline::to_string(r.outcome)).c_str(), r.elapsed_ms, r.budget_ms,
               static_cast<unsigned long long>(r.allocations), r.status.ok() ? "" : "  ",
               static_cast<int>(r.status.message().size()), r.status.message().data());
}

void print_budget_table(const pipeline::PickReport& report) {
  std::fprintf(stderr, "\n%-14s %12s %12s %8s  %s\n", "stage", "time (ms)", "budget (ms)", "used", "outcome");
  for (const pipeline::StageRecord& r : report.stages) {
    std::fprintf(stderr, "%-14s %12.2f %12.0f %7.0f%%  %s\n", r.name.c_str(), r.elapsed_ms, r.budget_ms,
                 100.0 * r.elapsed_ms / r.budget_ms, std::string(pipeline::to_string(r.outcome)).c_str());
  }
  std::fprintf(stderr, "%-14s %12.2f  (integrate + grasp + plan + parameterise)\n%-14s %12.2f\n", "perceive..traj",
               report.perceive_to_trajectory_ms, "total", report.total_ms);
  if (report.grasp_rank >= 0) {
    std::fprintf(stderr,
                 "grasp rank %d of %zu ranked on object %zu of %zu (%zu grasps tried, %zu unreachable dropped, on %zu "
                 "objects)\n",
                 report.grasp_rank, report.grasps_ranked, report.grasp->object_index, report.objects_found,
                 report.grasps_tried, report.grasps_unreachable, report.objects_tried);
  } else if (report.grasps_tried + report.grasps_unreachable > 0) {
    std::fprintf(stderr, "no reachable grasp: %zu tried and %zu unreachable dropped on %zu of %zu objects\n",
                 report.grasps_tried, report.grasps_unreachable, report.objects_tried, report.objects_found);
  }
  std::fprintf(stderr, "\n");
}

nlohmann::json stages_json(const pipeline::PickReport& r) {
  nlohmann::json stages = nlohmann::json::array();
  for (const pipeline::StageRecord& s : r.stages) {
    stages.push_back({{"name", s.name},
                      {"elapsed_ms", s.elapsed_ms},
                      {"budget_ms", s.budget_ms},
                      {"outcome", std::string(pipeline::to_string(s.outcome))},
                      {"allocations", s.allocations},
                      {"status", std::string(lib::to_string(s.status.code()))},
                      {"message", std::string(s.status.message())}});
  }
  return stages;
}

nlohmann::json scene_objects_json(const hal::sim::Scene& scene) {
  nlohmann::json objects = nlohmann::json::array();
  for (const hal::sim::SceneObject& o : scene.objects()) {
    objects.push_back({{"kind", std::string(hal::sim::to_string(o.truth.kind))},
                       {"position_W_m", vec(o.truth.X_WO.translation())},
                       {"width_m", o.truth.width_m},
                       {"depth_m", o.truth.depth_m},
                       {"height_m", o.truth.height_m}});
  }
  return objects;
}

nlohmann::json camera_json(const pipeline::SimCell& cell) {
  const Eigen::Quaterniond q_WC(cell.X_WC().linear());
  return {{"position_W_m", vec(cell.X_WC().translation())},
          {"orientation_W_xyzw", {q_WC.x(), q_WC.y(), q_WC.z(), q_WC.w()}}};
}

template <typename Placement>
nlohmann::json capture_placement_json(const Placement& placed) {
  const Eigen::Quaterniond q_WF(placed.X_WF.linear());
  return {{"X_WF_position_m", vec(placed.X_WF.translation())},
          {"X_WF_orientation_xyzw", {q_WF.x(), q_WF.y(), q_WF.z(), q_WF.w()}},
          {"sensor_F_m", vec(placed.p_sensor_F)},
          {"sensor_estimated", placed.sensor_estimated},
          {"why_not_sensor", placed.why_not_sensor},
          {"table", placed.has_table},
          {"objects", placed.objects},
          {"object_centroid_F_m", vec(placed.object_centroid_F)}};
}

// Precondition: r.grasp is set.
nlohmann::json grasp_report_json(const pipeline::PickReport& r) {
  const Eigen::Quaterniond q(r.X_WG.linear());
  return {{"position_W_m", vec(r.X_WG.translation())},
          {"orientation_W_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"approach_W", vec(r.X_WG.linear().col(2))},
          {"rank", r.grasp_rank},
          {"ranked", r.grasps_ranked},
          {"tried", r.grasps_tried},
          {"unreachable", r.grasps_unreachable},
          {"object_index", r.grasp->object_index},
          {"objects_found", r.objects_found},
          {"objects_tried", r.objects_tried},
          {"width_m", r.grasp->grasp.width_m},
          {"score", r.grasp->grasp.score_sigma},
          {"object_points", r.grasp->points.object},
          {"timing_ms", {{"total", r.grasp->times.total_ms}, {"search", r.grasp->times.search_ms}}}};
}

nlohmann::json path_json(const pipeline::PickReport& r) {
  nlohmann::json path = nlohmann::json::array();
  for (const motion::JointVector& q : r.path) path.push_back(joints(q));
  return {{"waypoints_rad", path},
          {"length_rad", r.path_length_rad},
          {"plan_time_s", r.plan_time_s},
          {"validity_checks", r.validity_checks},
          {"approach_duration_s", r.approach.duration_s},
          {"lift_duration_s", r.lift.duration_s},
          {"lift_planned", r.lift_planned},
          {"lift_plan_time_s", r.lift_plan_time_s},
          {"released", r.released_W.has_value()}};
}

nlohmann::json pick_report_json(const pipeline::PickReport& r, const pipeline::SimCell& cell,
                                const std::filesystem::path& config_file) {
  nlohmann::json doc = {
      {"status", std::string(lib::to_string(r.outcome.code()))},
      {"config", config_file.string()},
      {"stages", stages_json(r)},
      {"perceive_to_trajectory_ms", r.perceive_to_trajectory_ms},
      {"total_ms", r.total_ms},
      {"points", {{"frame", r.frame_points}, {"integrated", r.integration.points_in}}},
      {"octree_bytes", r.octree_bytes},
      {"gripper",
       {{"object_detected", r.gripper.object_detected},
        {"width_m", r.gripper.width_m},
        {"force_n", r.gripper.force_n},
        {"fault", r.gripper.fault},
        {"simulated_object_width_m", cell.simulated_object_width_m()},
        {"held_object", cell.held_object()},
        {"objects_between_fingers", cell.objects_between_fingers()}}},
      {"approach_execution", execution_json(r.approach_execution)},
      {"lift_execution", execution_json(r.lift_execution)},
  };
  if (!r.outcome.ok()) doc["error"] = std::string(r.outcome.message());
  if (const hal::sim::Scene* scene = cell.scene()) doc["scene_objects"] = scene_objects_json(*scene);
  doc["camera"] = camera_json(cell);
  if (const auto& placed = cell.capture_placement()) doc["capture_placement"] = capture_placement_json(*placed);
  if (r.grasp) doc["grasp"] = grasp_report_json(r);
  if (!r.path.empty()) doc["path"] = path_json(r);
  return doc;
}

lib::Status write_pick_outputs(const std::filesystem::path& dir, const pipeline::PickReport& report,
                               const pipeline::SimCell& cell, const nlohmann::json& document) {
  {
    std::ofstream out(dir / "report.json");
    out << document.dump(2) << '\n';
    if (!out) return lib::make_error(lib::ErrorCode::kIoError, "cannot write %s/report.json", dir.c_str());
  }
  CGRASP_RETURN_IF_ERROR(cell.world().save_bt(dir / "map.bt"));
  if (report.grasp) {
    GraspPictureInput in;
    in.scene_C = cell.frame().points_C;
    in.object_C = report.object_C;
    // The enveloped points belong to the object's best grasp (rank 0) only.
    if (report.grasp_rank <= 0) in.enveloped_C = report.enveloped_C;
    in.X_CG = report.grasp->grasp.X_FG;
    in.gripper = cell.gripper();
    CGRASP_RETURN_IF_ERROR(write_camera_view_grasp_png(dir / "grasp.png", in));
  }
  if (!report.approach.empty()) CGRASP_RETURN_IF_ERROR(write_trajectory_png(dir / "trajectory.png", report));
  return lib::Status::ok_status();
}

}  // namespace cgrasp::app
