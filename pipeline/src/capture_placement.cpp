#include "cgrasp/pipeline/capture_placement.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/grasp/object_cloud.hpp"

namespace cgrasp::pipeline {
namespace {

using lib::ErrorCode;

constexpr double kSegmentedViewElevationRad = 0.7853981633974483;  // 45 deg

lib::Status bad(const char* format, const std::string& detail) {
  return lib::make_error(ErrorCode::kInvalidArgument, format, detail.c_str());
}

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
  grasp::ObjectCloud oc(c);
  const Eigen::Vector3f viewpoint = cloud.viewpoint.translation().cast<float>();
  const lib::Deadline never = lib::Deadline::never();
  CGRASP_RETURN_IF_ERROR(oc.crop(cloud.points, viewpoint, never).status());
  CGRASP_RETURN_IF_ERROR(oc.downsample(never).status());
  const float cone = oc.view_cone_resultant(viewpoint);
  CGRASP_RETURN_IF_ERROR(oc.remove_planes(viewpoint, false, never).status());
  const Eigen::Vector3f above_centroid = oc.remaining_centroid();
  CGRASP_RETURN_IF_ERROR(oc.cluster(never).status());

  // The object placed at the target is the one the grasp search takes (the first in its order
  // with a grasp), else the first in its order.
  grasp::Cluster object = oc.clusters()[0];
  CGRASP_ASSIGN_OR_RETURN(std::unique_ptr<grasp::GraspPlanner> planner, grasp::GraspPlanner::create(c));
  grasp::GraspInput in;
  in.points_F = cloud.points;
  in.width = cloud.organized() ? cloud.width : 0;
  in.height = cloud.organized() ? cloud.height : 1;
  in.p_camera_F = viewpoint.cast<double>();
  in.camera_is_measured = false;
  if (planner->plan(in, never).ok()) object = planner->last().objects[planner->last().object_index].cluster;

  CapturePlacement out;
  out.objects = oc.clusters().size();
  out.object_centroid_F = object.centroid_F.cast<double>();
  out.p_sensor_F = viewpoint.cast<double>();
  const bool surrounded = cone < grasp::kMinViewConeResultant;
  char why[160] = "";
  if (oc.planes().empty()) {
    if (surrounded) {
      std::snprintf(why, sizeof why, "viewpoint (%.3f, %.3f, %.3f) lies among the points (view cone resultant %.2f)",
                    static_cast<double>(viewpoint.x()), static_cast<double>(viewpoint.y()), static_cast<double>(viewpoint.z()),
                    static_cast<double>(cone));
      return bad("capture placement: %s and the capture shows no table: nothing tells where its sensor was", why);
    }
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
    return out;
  }
  out.has_table = true;
  const grasp::Plane& table = oc.planes()[0];
  const double height = static_cast<double>(table.signed_distance(viewpoint));
  if (height < c.min_camera_height_m || surrounded) {
    std::snprintf(why, sizeof why, "viewpoint (%.3f, %.3f, %.3f) %s", static_cast<double>(viewpoint.x()),
                  static_cast<double>(viewpoint.y()), static_cast<double>(viewpoint.z()),
                  surrounded ? "lies among the points" : (height < 0.0 ? "lies below the table" : "lies on the table"));
    out.why_not_sensor = why;
    out.sensor_estimated = true;
    out.p_sensor_F = (above_centroid + table.n_F * static_cast<float>(c.estimated_camera_distance_m)).cast<double>();
  }
  // Up onto +z, then about z so that the sensor looks from the azimuth.
  const lib::Vector3 n_F = table.n_F.cast<double>();
  const Eigen::Matrix3d R_up = Eigen::Quaterniond::FromTwoVectors(n_F, lib::Vector3::UnitZ()).toRotationMatrix();
  const lib::Vector3 foot_F = out.object_centroid_F - n_F * static_cast<double>(table.signed_distance(object.centroid_F));
  const lib::Vector3 sensor_up = R_up * (out.p_sensor_F - foot_F);
  const double yaw = std::hypot(sensor_up.x(), sensor_up.y()) > 1e-6 ? std::atan2(sensor_up.y(), sensor_up.x()) : view_azimuth_rad;
  const Eigen::Matrix3d R_WF = Eigen::AngleAxisd(view_azimuth_rad - yaw, lib::Vector3::UnitZ()).toRotationMatrix() * R_up;
  out.X_WF.linear() = R_WF;
  out.X_WF.translation() = lib::Vector3(target_W.x(), target_W.y(), 0.0) - R_WF * foot_F;
  return out;
}

}  // namespace cgrasp::pipeline
