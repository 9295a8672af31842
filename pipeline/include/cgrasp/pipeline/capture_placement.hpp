// Placing a real capture in a cell: a recorded cloud (a PCD from any camera, in the camera's
// frame or a robot's) becomes the cell's view of its table.
//
// The capture's support plane (the largest table-wide RANSAC plane, ObjectCloud) becomes the
// cell's table top, z = 0 in W, its upper side (the side holding more points) up; the object
// the grasp search takes (grasp_planner.hpp: the first in its order with a grasp, else the
// first in its order) lands with the foot of its centroid at
// (target_W.x, target_W.y); the sensor keeps its view of the scene, turned about z so that it
// looks from view_azimuth_rad (as hal::orbit_camera's azimuth: from -x for pi). A capture
// without a table (an object already segmented) is taken as seen by a camera 45 deg above
// the table from that azimuth, and rests on the table by its lowest points.
// The sensor: the file's VIEWPOINT when it can be one; on or below the table, or surrounded by
// the points (a robot-frame cloud's origin), it is estimated as the grasp search estimates it
// (grasp_planner.hpp, Viewpoint) and reported.
// Frames: F is the file's frame, C the sensor's: C has F's axes and its origin at the sensor,
// so the cell's camera pose is X_WC = X_WF * Translation(p_sensor_F).
// Not real-time: allocates a grasp planner's buffers and runs one grasp
// search; call at cell set-up.
#pragma once

#include <string>

#include "cgrasp/grasp/grasp_config.hpp"
#include "cgrasp/hal/camera/pcd_file.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::pipeline {

struct CapturePlacement {
  lib::Isometry3 X_WF = lib::Isometry3::Identity();  // the capture's frame in the cell
  lib::Vector3 p_sensor_F = lib::Vector3::Zero();
  bool sensor_estimated = false;
  std::string why_not_sensor;  // when estimated
  bool has_table = false;
  std::size_t objects = 0;
  lib::Vector3 object_centroid_F = lib::Vector3::Zero();  // the object placed at the target
  // Height in W of the objects' highest point (a voxel centroid of the search's grid): a
  // sensor above them left nothing unseen higher than that.
  double objects_top_W_m = 0.0;
  [[nodiscard]] lib::Isometry3 X_WC() const;  // X_WF * Translation(p_sensor_F)
  [[nodiscard]] lib::Isometry3 X_CF() const;  // Translation(-p_sensor_F)
};

// kInvalidArgument when the capture has no finite point, no object above its planes, or no
// table and a viewpoint among its points (then nothing tells where the sensor was); the
// object cloud's errors otherwise. config: the cell's grasp search settings (its gripper
// decides which objects fit the hand; its workspace is ignored: the capture is not in W yet).
[[nodiscard]] lib::Result<CapturePlacement> place_capture(const hal::PcdCloud& cloud, const grasp::GraspConfig& config,
                                                          const lib::Vector3& target_W, double view_azimuth_rad);

}  // namespace cgrasp::pipeline
