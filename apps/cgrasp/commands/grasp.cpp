// `cgrasp grasp FILE.pcd`: find a C-shape grasp (Lei, Meijer, Wisse, AIM 2017) on one cloud.
//
//   cgrasp grasp FILE.pcd [--camera X Y Z] [--gripper FILE] [--config FILE] [--target X Y Z]
//                [--budget-ms N] [--first-object-only] [--json] [--out DIR]
//
// --camera is the sensor position in the cloud frame. Without it the PCD's VIEWPOINT is tried;
// when that cannot be the sensor (on or below the table, or among the points: a cloud in a robot
// or world frame), the planner estimates one above the table, and the tool prints it
// (grasp_planner.hpp, Viewpoint). Every object on the table is searched and listed (--json:
// "objects", with each one's grasp or the reason it has none); the grasp is the first in the
// search order that has one.
// --out DIR writes grasp.png (grasp_picture.hpp: the cloud seen from the camera position looking
// at the grasp, the object in green, the enveloped points in red and the C-shape in blue) and
// grasp.pcd (the same colours plus the unseen part in orange, for pcl_viewer or CloudCompare).
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cgrasp/grasp/grasp_config.hpp"
#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/hal/camera/pcd_file.hpp"
#include "cgrasp/lib/cpu_time.hpp"
#include "cli_numbers.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"
#include "grasp_picture.hpp"

namespace {

using cgrasp::lib::ErrorCode;
using cgrasp::lib::Status;

struct Options {
  std::string file;
  std::vector<double> camera;
  std::vector<double> target;
  std::string gripper;
  std::string config;
  double budget_ms = 200.0;
  bool first_object_only = false;
  bool json = false;
  std::string out;
};

constexpr std::uint32_t kGrey = 0x8c8c8c, kGreen = 0x3cb44b, kRed = 0xe6194b, kOrange = 0xf58231, kBlue = 0x1f4fe0;

// The picture's camera frame C: at the camera position, z toward the grasp, y down as in a
// camera frame (the cloud's own frame need not be the camera's optical frame).
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye_F, const Eigen::Vector3d& target_F) {
  const Eigen::Vector3d f = (target_F - eye_F).normalized();
  Eigen::Vector3d down_hint = Eigen::Vector3d::UnitY();
  if (std::fabs(f.dot(down_hint)) > 0.95) down_hint = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d right = down_hint.cross(f).normalized();
  Eigen::Matrix3d R_CF;
  R_CF.row(0) = right.transpose();
  R_CF.row(1) = f.cross(right).transpose();
  R_CF.row(2) = f.transpose();
  Eigen::Isometry3d X_CF = Eigen::Isometry3d::Identity();
  X_CF.linear() = R_CF;
  X_CF.translation() = -R_CF * eye_F;
  return X_CF;
}

Status write_outputs(const std::filesystem::path& dir, const cgrasp::hal::PcdCloud& cloud,
                     const cgrasp::grasp::GraspResult& r, const cgrasp::grasp::GripperDescription& g,
                     const Eigen::Vector3d& camera) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    return cgrasp::lib::make_error(ErrorCode::kIoError, "cannot create %s: %s", dir.c_str(), ec.message().c_str());
  const Eigen::Isometry3f X_CF = look_at(camera, r.grasp.X_FG.translation()).cast<float>();
  const auto to_C = [&](std::span<const Eigen::Vector3f> set_F) {
    std::vector<Eigen::Vector3f> out;
    out.reserve(set_F.size());
    for (const auto& p : set_F) out.push_back(X_CF * p);
    return out;
  };
  std::vector<Eigen::Vector3f> pts;
  std::vector<std::uint32_t> colours;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    pts.push_back(cloud.points[i]);
    colours.push_back(cloud.rgb.empty() ? kGrey : cloud.rgb[i]);
  }
  const std::vector<Eigen::Vector3f> scene_C = to_C(pts), object_C = to_C(r.object_F),
                                     enveloped_C = to_C(r.enveloped_F);
  const auto add = [&](std::span<const Eigen::Vector3f> set, std::uint32_t c) {
    for (const auto& p : set) {
      pts.push_back(p);
      colours.push_back(c);
    }
  };
  add(r.object_F, kGreen);
  add(r.unseen_F, kOrange);
  add(r.enveloped_F, kRed);
  for (const auto& [a, b] : cgrasp::app::c_shape_edges(g, r.grasp.X_FG)) {
    for (int i = 0; i <= 4; ++i) {
      pts.push_back((a + (b - a) * (i / 4.0)).cast<float>());
      colours.push_back(kBlue);
    }
  }
  cgrasp::app::GraspPictureInput picture;
  picture.scene_C = scene_C;
  picture.object_C = object_C;
  picture.enveloped_C = enveloped_C;
  picture.X_CG = X_CF.cast<double>() * r.grasp.X_FG;
  picture.gripper = g;
  CGRASP_RETURN_IF_ERROR(cgrasp::app::write_camera_view_grasp_png(dir / "grasp.png", picture));
  return cgrasp::hal::save_pcd(dir / "grasp.pcd", pts, colours);
}

template <typename Derived>
nlohmann::json vec(const Eigen::MatrixBase<Derived>& v) {
  return {double(v.x()), double(v.y()), double(v.z())};
}

nlohmann::json grasp_json(const cgrasp::grasp::Grasp& g) {
  const Eigen::Quaterniond q(g.X_FG.linear());
  return {{"position_m", vec(g.X_FG.translation())},
          {"orientation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"approach", vec(g.approach_F)},
          {"width_m", g.width_m},
          {"score", g.score_sigma}};
}

nlohmann::json viewpoint_json(const cgrasp::grasp::ViewpointUsed& v, const cgrasp::grasp::GraspInput& in) {
  nlohmann::json j = {{"camera_m", vec(v.p_camera_F)},
                      {"given_m", vec(in.p_camera_F)},
                      {"source", in.camera_is_measured ? "--camera"
                                 : v.estimated         ? "estimated"
                                                       : "pcd viewpoint"}};
  if (v.estimated) j["why_not_sensor"] = std::string(v.why_not_sensor.message());
  return j;
}

// Every object above the table, in the order searched, with its grasp or why it has none.
nlohmann::json objects_json(std::span<const cgrasp::grasp::ObjectOutcome> objects) {
  nlohmann::json list = nlohmann::json::array();
  for (const cgrasp::grasp::ObjectOutcome& o : objects) {
    nlohmann::json j = {{"centroid_m", vec(o.cluster.centroid_F)},
                        {"extent_m", vec(o.cluster.extents_m)},
                        {"bounds_m", {vec(o.cluster.min_F), vec(o.cluster.max_F)}},
                        {"points", o.cluster.points},
                        {"fits_hand", o.cluster.fits_hand}};
    if (!o.searched) {
      j["reason"] = "not searched: an object earlier in the order has a grasp, or the budget ran out";
    } else if (o.status.ok()) {
      j["grasp"] = grasp_json(o.best);
      j["ranked"] = o.ranked;
    } else {
      j["reason"] = std::string(o.status.message());
      j["error"] = std::string(cgrasp::lib::to_string(o.status.code()));
    }
    list.push_back(std::move(j));
  }
  return list;
}

// The search configuration: --config, then --gripper over it, sized for the cloud.
cgrasp::lib::Result<cgrasp::grasp::GraspConfig> load_config(const Options& o, std::size_t cloud_points) {
  cgrasp::grasp::GraspConfig config;
  if (!o.config.empty()) {
    CGRASP_ASSIGN_OR_RETURN(config, cgrasp::grasp::load_grasp_config(o.config));
  }
  if (!o.gripper.empty()) {
    CGRASP_ASSIGN_OR_RETURN(config.gripper, cgrasp::grasp::load_gripper(o.gripper));
  }
  config.max_input_points = std::max(config.max_input_points, cloud_points);
  if (!(o.budget_ms > 0.0) || !std::isfinite(o.budget_ms)) {
    return cgrasp::lib::make_error(ErrorCode::kInvalidArgument, "--budget-ms must be > 0");
  }
  return config;
}

cgrasp::grasp::GraspInput grasp_input(const Options& o, const cgrasp::hal::PcdCloud& cloud) {
  cgrasp::grasp::GraspInput in;
  in.points_F = cloud.points;
  in.width = cloud.organized() ? cloud.width : 0;
  in.height = cloud.organized() ? cloud.height : 1;
  // A --camera is the sensor; a VIEWPOINT may be a frame origin (the planner then estimates one).
  in.camera_is_measured = o.camera.size() == 3;
  in.p_camera_F = in.camera_is_measured ? Eigen::Vector3d(o.camera[0], o.camera[1], o.camera[2])
                                        : Eigen::Vector3d(cloud.viewpoint.translation());
  if (o.target.size() == 3) in.target_F = Eigen::Vector3d(o.target[0], o.target[1], o.target[2]);
  in.search_every_object = !o.first_object_only;
  return in;
}

void warn_estimated_viewpoint(const cgrasp::grasp::ViewpointUsed& v, const cgrasp::grasp::GraspConfig& config) {
  const Eigen::Vector3d& c = v.p_camera_F;
  std::fprintf(
      stderr,
      "cgrasp grasp: %.*s: not the sensor; using an estimated sensor at (%.3f, %.3f, %.3f), %.2f m above the points"
      " (--camera X Y Z gives the real one)\n",
      static_cast<int>(v.why_not_sensor.message().size()), v.why_not_sensor.message().data(), c.x(), c.y(), c.z(),
      config.estimated_camera_distance_m);
}

// A failed search's error; one about the viewpoint says --camera gives it when no table was found.
Status search_error(const Status& error, const cgrasp::grasp::GraspInput& in, const cgrasp::grasp::GraspResult& seen) {
  if (!in.camera_is_measured && seen.points.planes == 0 && error.code() == ErrorCode::kInvalidArgument &&
      error.message().find("viewpoint") != std::string_view::npos) {
    return cgrasp::lib::make_error(error.code(), "%.*s (--camera X Y Z)", static_cast<int>(error.message().size()),
                                   error.message().data());
  }
  return error;
}

nlohmann::json result_json(const cgrasp::grasp::GraspResult& r, const cgrasp::grasp::GraspConfig& config,
                           const nlohmann::json& scene, double cpu_ms) {
  const Eigen::Quaterniond q(r.grasp.X_FG.linear());
  nlohmann::json ranked = nlohmann::json::array();  // alternatives for a motion planner, best first
  for (const cgrasp::grasp::Grasp& g : r.ranked) ranked.push_back(grasp_json(g));
  nlohmann::json doc = {{"status", "ok"},
                        {"gripper", config.gripper.name},
                        {"camera_m", vec(r.viewpoint.p_camera_F)},
                        {"viewpoint", scene["viewpoint"]},
                        {"objects", scene["objects"]},
                        {"object_index", r.object_index},
                        {"grasp",
                         {{"position_m", vec(r.grasp.X_FG.translation())},
                          {"orientation_xyzw", {q.x(), q.y(), q.z(), q.w()}},
                          {"approach", vec(r.grasp.approach_F)},
                          {"closing", vec(r.grasp.closing_F)},
                          {"width_m", r.grasp.width_m},
                          {"score", r.grasp.score_sigma},
                          {"variance_m", r.grasp.variance_m},
                          {"enveloped_points", r.grasp.enveloped_points},
                          {"budget_expired", r.budget_expired}}},
                        {"timing_ms",
                         {{"crop", r.times.crop_ms},
                          {"voxel", r.times.voxel_ms},
                          {"planes", r.times.planes_ms},
                          {"cluster", r.times.cluster_ms},
                          {"unseen", r.times.unseen_ms},
                          {"normals", r.times.normals_ms},
                          {"search", r.times.search_ms},
                          {"total", r.times.total_ms},
                          {"total_cpu", cpu_ms}}},
                        {"points",
                         {{"input", r.points.input},
                          {"finite", r.points.finite},
                          {"cropped", r.points.cropped},
                          {"voxels", r.points.voxels},
                          {"planes_removed", r.points.planes},
                          {"object", r.points.object},
                          {"unseen", r.points.unseen},
                          {"candidate_normals", r.points.candidates}}},
                        {"search",
                         {{"normals_tried", r.search.normals_tried},
                          {"rotations", r.search.rotations},
                          {"collisions", r.search.collisions},
                          {"neighbour_hits", r.search.neighbour_hits},
                          {"valid", r.search.valid}}}};
  doc["ranked"] = std::move(ranked);
  return doc;
}

void print_result(const Options& o, const cgrasp::grasp::GraspResult& r, const cgrasp::grasp::GraspConfig& config,
                  double cpu_ms) {
  const Eigen::Quaterniond q(r.grasp.X_FG.linear());
  const Eigen::Vector3d p = r.grasp.X_FG.translation();
  std::printf("grasp (%s) on %s\n", config.gripper.name.c_str(), o.file.c_str());
  std::printf("  position_m        %.4f %.4f %.4f\n", p.x(), p.y(), p.z());
  std::printf("  orientation_xyzw  %.4f %.4f %.4f %.4f\n", q.x(), q.y(), q.z(), q.w());
  std::printf("  approach          %.4f %.4f %.4f\n", r.grasp.approach_F.x(), r.grasp.approach_F.y(),
              r.grasp.approach_F.z());
  std::printf("  width_m           %.4f\n  score (sigma)     %.4f rad%s\n", r.grasp.width_m, r.grasp.score_sigma,
              r.budget_expired ? "  (budget expired: best so far)" : "");
  std::printf("  alternatives      %zu distinct grasps (--json lists them)\n", r.ranked.size());
  std::printf(
      "  objects           %zu above the table; the grasp is on object %zu (--json lists each one's grasp or why "
      "none)\n",
      r.objects.size(), r.object_index);
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    const cgrasp::grasp::ObjectOutcome& ob = r.objects[k];
    const Eigen::Vector3f& c = ob.cluster.centroid_F;
    std::printf("    %2zu  centroid %7.3f %7.3f %7.3f  extent %.3f x %.3f x %.3f m  %5u points  %s\n", k, c.x(), c.y(),
                c.z(), ob.cluster.extents_m(0), ob.cluster.extents_m(1), ob.cluster.extents_m(2), ob.cluster.points,
                !ob.searched     ? "not searched"
                : ob.status.ok() ? "grasp"
                                 : std::string(ob.status.message()).c_str());
  }
  std::printf("  points            input %zu, cropped %zu, voxels %zu, object %zu, unseen %zu, normals %zu\n",
              r.points.input, r.points.cropped, r.points.voxels, r.points.object, r.points.unseen, r.points.candidates);
  std::printf(
      "  timing_ms         crop %.2f voxel %.2f planes %.2f cluster %.2f unseen %.2f normals %.2f search %.2f total "
      "%.2f"
      " (wall; CPU of all threads %.2f)\n",
      r.times.crop_ms, r.times.voxel_ms, r.times.planes_ms, r.times.cluster_ms, r.times.unseen_ms, r.times.normals_ms,
      r.times.search_ms, r.times.total_ms, cpu_ms);
  if (!o.out.empty()) std::printf("  wrote             %s/grasp.png, %s/grasp.pcd\n", o.out.c_str(), o.out.c_str());
}

int run(const Options& o) {
  const char* cmd = "grasp";
  auto cloud = cgrasp::hal::load_pcd(o.file);
  if (!cloud.ok()) return cgrasp::app::report_error(cmd, cloud.status(), o.json);
  if (cloud->points.empty()) {
    return cgrasp::app::report_error(
        cmd,
        cgrasp::lib::make_error(cgrasp::lib::ErrorCode::kInvalidArgument, "%s: no points (WIDTH %d x HEIGHT %d)",
                                o.file.c_str(), cloud->width, cloud->height),
        o.json);
  }
  auto config = load_config(o, cloud->points.size());
  if (!config.ok()) return cgrasp::app::report_error(cmd, config.status(), o.json);
  auto planner = cgrasp::grasp::GraspPlanner::create(*config);
  if (!planner.ok()) return cgrasp::app::report_error(cmd, planner.status(), o.json);

  const cgrasp::grasp::GraspInput in = grasp_input(o, *cloud);
  const auto deadline = cgrasp::lib::Deadline::after(
      std::chrono::duration_cast<cgrasp::lib::Nanoseconds>(std::chrono::duration<double, std::milli>(o.budget_ms)));
  // CPU of the whole process (all threads the search uses), beside the stages' wall times.
  const double cpu_before_ms = cgrasp::lib::process_cpu_ms();
  auto result = (*planner)->plan(in, deadline);
  const double cpu_ms = cgrasp::lib::process_cpu_ms() - cpu_before_ms;
  const cgrasp::grasp::GraspResult& seen = (*planner)->last();
  const nlohmann::json scene = {{"viewpoint", viewpoint_json(seen.viewpoint, in)},
                                {"objects", objects_json(seen.objects)}};
  if (seen.viewpoint.estimated) warn_estimated_viewpoint(seen.viewpoint, *config);
  if (!result.ok()) return cgrasp::app::report_error(cmd, search_error(result.status(), in, seen), o.json, scene);
  const auto& r = *result;
  const nlohmann::json doc = result_json(r, *config, scene, cpu_ms);
  if (!o.out.empty()) {
    const Status st = write_outputs(o.out, *cloud, r, config->gripper, r.viewpoint.p_camera_F);
    if (!st.ok()) return cgrasp::app::report_error(cmd, st, o.json);
  }
  if (o.json) {
    cgrasp::app::print_json(doc);
    return 0;
  }
  print_result(o, r, *config, cpu_ms);
  return 0;
}

const cgrasp::app::CommandRegistration kGrasp{
    "grasp", [](CLI::App& root) {
      auto* cmd = root.add_subcommand("grasp", "Find a C-shape grasp on a point cloud (PCD file)");
      auto o = std::make_shared<Options>();
      cmd->add_option("file", o->file, "PCD file (x y z, optional rgb)")->required();
      cmd->add_option("--camera", o->camera, "Camera position X Y Z in the cloud frame (default: the PCD VIEWPOINT)")
          ->expected(3)
          ->check(cgrasp::app::number_in(-1000.0, 1000.0));
      cmd->add_option("--target", o->target,
                      "Grasp the object nearest to X Y Z (default: the first in the search order with a grasp)")
          ->expected(3)
          ->check(cgrasp::app::number_in(-1000.0, 1000.0));
      cmd->add_flag("--first-object-only", o->first_object_only,
                    "Stop at the first object with a grasp (default: search every object, to list each one's grasp)");
      cmd->add_option("--gripper", o->gripper, "Gripper description YAML (default: built-in Lacquey Fetch estimate)");
      cmd->add_option("--config", o->config, "Grasp search config YAML (grasp/config/grasp_default.yaml)");
      cmd->add_option("--budget-ms", o->budget_ms, "Time budget for the whole search, ms (default 200)")
          ->check(cgrasp::app::number_in(0.001, 3.6e6));
      cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
      cmd->add_option("--out", o->out, "Write grasp.png and grasp.pcd into this folder");
      cmd->callback([o] { cgrasp::app::set_exit_code(run(*o)); });
    }};

}  // namespace
