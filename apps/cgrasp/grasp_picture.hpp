// Grasp pictures, as the paper's Fig. 3(e): the cloud seen from the camera, the object's points,
// the points the C-shape envelops in red, and the C-shape's outline.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <span>
#include <utility>
#include <vector>

#include "cgrasp/grasp/gripper_description.hpp"
#include "cgrasp/hal/camera/depth_camera.hpp"
#include "cgrasp/lib/status.hpp"

namespace cgrasp::app {

// The C-shape's outline in F for a grasp at X_FG: arcs of radius r1 and r2 at x = +-w/2 from
// fingertip to fingertip around the palm, the fingertip faces and the approach line.
[[nodiscard]] std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> c_shape_edges(
    const grasp::GripperDescription& gripper, const Eigen::Isometry3d& X_FG);

struct GraspPictureInput {
  std::span<const Eigen::Vector3f> scene_C;  // the whole frame, camera frame C
  std::span<const Eigen::Vector3f> object_C;
  std::span<const Eigen::Vector3f> enveloped_C;
  Eigen::Isometry3d X_CG = Eigen::Isometry3d::Identity();
  grasp::GripperDescription gripper;
  hal::CameraIntrinsics intrinsics;
};

// Projects everything through the camera's intrinsics into a PNG of the image's size.
[[nodiscard]] lib::Status write_camera_view_grasp_png(const std::filesystem::path& file, const GraspPictureInput& in);

}  // namespace cgrasp::app
