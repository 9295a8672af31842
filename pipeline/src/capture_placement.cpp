#include "cgrasp/pipeline/capture_placement.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <span>

#include "cgrasp/grasp/grasp_planner.hpp"

namespace cgrasp::pipeline {
namespace {

using lib::ErrorCode;

constexpr double kSegmentedViewElevationRad = 0.7853981633974483;  // 45 deg

// The rotation of a camera frame (z forward, y down in the image) looking along view_W with
// the world's z up in the image.
Eigen::Matrix3d look_along(const lib::Vector3& view_W) {
  const lib::Vector3 z = view_W.normalized();
  const lib::Vector3 x = z.cross(lib::Vector3::UnitZ()).normalized();
  const lib::Vector3 y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

// The height in W of the highest point of the objects (the clusters the search listed).
double objects_top_W_m(const grasp::GraspPlanner& planner, const lib::Isometry3& X_WF) {
  const grasp::ObjectCloud& scene = planner.object_cloud();
  const std::span<const Eigen::Vector3f> points = scene.remaining();
  const std::span<const std::int32_t> labels = scene.labels();
  const std::span<const grasp::ObjectOutcome> objects = planner.last().objects;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size() && i < labels.size(); ++i) {
    const bool in_object = std::any_of(objects.begin(), objects.end(),
                                       [&](const grasp::ObjectOutcome& o) { return o.cluster.label == labels[i]; });
    if (in_object) top = std::max(top, (X_WF * points[i].cast<double>()).z());
  }
  return top;
}

}  // namespace

lib::Isometry3 CapturePlacement::X_WC() const { return X_WF * Eigen::Translation3d(p_sensor_F); }
lib::Isometry3 CapturePlacement::X_CF() const { return lib::Isometry3(Eigen::Translation3d(-p_sensor_F)); }

lib::Result<CapturePlacement> place_capture(const hal::PcdCloud& cloud, const grasp::GraspConfig& config,
                                            const lib::Vector3& target_W, double view_azimuth_rad) {
  if (!target_W.allFinite() || !std::isfinite(view_azimuth_rad)) {
    return lib::Status(ErrorCode::kInvalidArgument, "capture placement: target or azimuth is not finite");
  }
  grasp::GraspConfig c = config;
  c.workspace_min_F = lib::Vector3::Constant(-1e3);  // the capture is in its own frame, not W
  c.workspace_max_F = lib::Vector3::Constant(1e3);
  c.max_range_m = 1e4;
  c.max_input_points = std::max(c.max_input_points, cloud.points.size());
  // One grasp search on the capture gives the table, the objects in the search's order and the
  // sensor: the VIEWPOINT, or the search's estimate when that cannot be the sensor.
  CGRASP_ASSIGN_OR_RETURN(std::unique_ptr<grasp::GraspPlanner> planner, grasp::GraspPlanner::create(c));
  grasp::GraspInput in;
  in.points_F = cloud.points;
  in.width = cloud.organized() ? cloud.width : 0;
  in.height = cloud.organized() ? cloud.height : 1;
  in.p_camera_F = cloud.viewpoint.translation();
  in.camera_is_measured = false;
  const lib::Result<grasp::GraspResult> searched = planner->plan(in, lib::Deadline::never());
  const grasp::GraspResult& last = planner->last();
  if (last.objects.empty()) {
    const lib::Status& st = searched.status();
    // The cause first: a Status message is cut at 191 bytes.
    const char* why = !last.viewpoint.why_not_sensor.ok() && !last.viewpoint.estimated
                          ? "the capture shows no table, so nothing tells where its sensor was: "
                          : "";
    return lib::make_error(st.code(), "capture placement: %s%.*s", why, static_cast<int>(st.message().size()),
                           st.message().data());
  }
  // The object placed at the target is the one the grasp search takes (the first in its order
  // with a grasp), else the first in its order.
  const grasp::Cluster& object = last.objects[searched.ok() ? last.object_index : 0].cluster;

  CapturePlacement out;
  out.objects = last.objects.size();
  out.object_centroid_F = object.centroid_F.cast<double>();
  out.p_sensor_F = last.viewpoint.p_camera_F;
  out.sensor_estimated = last.viewpoint.estimated;
  out.why_not_sensor = std::string(last.viewpoint.why_not_sensor.message());
  const std::span<const grasp::Plane> planes = planner->planes();
  if (planes.empty()) {
    // Seen by a camera 45 deg above the table from the azimuth; resting on its lowest points.
    const lib::Vector3 to_sensor_W(std::cos(kSegmentedViewElevationRad) * std::cos(view_azimuth_rad),
                                   std::cos(kSegmentedViewElevationRad) * std::sin(view_azimuth_rad),
                                   std::sin(kSegmentedViewElevationRad));
    const Eigen::Matrix3d R_WC = look_along(-to_sensor_W);
    // F is taken as the sensor's optical frame: rotate about the sensor, then translate.
    const lib::Vector3 centroid_S = out.object_centroid_F - out.p_sensor_F;
    double lowest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3f& p : cloud.points) {
      if (p.allFinite()) lowest = std::min(lowest, (R_WC * (p.cast<double>() - out.p_sensor_F)).z());
    }
    const lib::Vector3 c_W = R_WC * centroid_S;
    const lib::Vector3 t(target_W.x() - c_W.x(), target_W.y() - c_W.y(), -lowest);  // the sensor in W
    out.X_WF.linear() = R_WC;
    out.X_WF.translation() = t - R_WC * out.p_sensor_F;
    out.objects_top_W_m = objects_top_W_m(*planner, out.X_WF);
    return out;
  }
  out.has_table = true;
  const grasp::Plane& table = planes[0];
  // Up onto +z, then about z so that the sensor looks from the azimuth.
  const lib::Vector3 n_F = table.n_F.cast<double>();
  const Eigen::Matrix3d R_up = Eigen::Quaterniond::FromTwoVectors(n_F, lib::Vector3::UnitZ()).toRotationMatrix();
  const lib::Vector3 foot_F =
      out.object_centroid_F - n_F * static_cast<double>(table.signed_distance(object.centroid_F));
  const lib::Vector3 sensor_up = R_up * (out.p_sensor_F - foot_F);
  const double yaw =
      std::hypot(sensor_up.x(), sensor_up.y()) > 1e-6 ? std::atan2(sensor_up.y(), sensor_up.x()) : view_azimuth_rad;
  const Eigen::Matrix3d R_WF =
      Eigen::AngleAxisd(view_azimuth_rad - yaw, lib::Vector3::UnitZ()).toRotationMatrix() * R_up;
  out.X_WF.linear() = R_WF;
  out.X_WF.translation() = lib::Vector3(target_W.x(), target_W.y(), 0.0) - R_WF * foot_F;
  out.objects_top_W_m = objects_top_W_m(*planner, out.X_WF);
  return out;
}

}  // namespace cgrasp::pipeline
