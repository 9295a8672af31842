#include "grasp_picture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "picture.hpp"

namespace cgrasp::app {

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> c_shape_edges(const grasp::GripperDescription& g,
                                                                       const Eigen::Isometry3d& X_FG) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> edges;
  const double start = std::atan2(std::sqrt(g.r2_m * g.r2_m - g.r1_m * g.r1_m), g.r1_m);  // the fingertip
  const int n = 36;
  for (double r : {g.r1_m, g.r2_m}) {
    for (double x : {-0.5 * g.width_m, 0.5 * g.width_m}) {
      // From one fingertip around the palm (-z) to the other: angle t measured from +y.
      const double t0 = r == g.r1_m ? 0.0 : start, t1 = 2.0 * M_PI - t0;
      for (int i = 0; i < n; ++i) {
        const double a = t0 + (t1 - t0) * i / n, b = t0 + (t1 - t0) * (i + 1) / n;
        edges.emplace_back(X_FG * Eigen::Vector3d(x, r * std::cos(a), -r * std::sin(a)),
                           X_FG * Eigen::Vector3d(x, r * std::cos(b), -r * std::sin(b)));
      }
    }
  }
  const double tip_z = std::sqrt(g.r2_m * g.r2_m - g.r1_m * g.r1_m);
  for (double y : {-g.r1_m, g.r1_m}) {  // fingertip faces
    edges.emplace_back(X_FG * Eigen::Vector3d(-0.5 * g.width_m, y, 0), X_FG * Eigen::Vector3d(0.5 * g.width_m, y, 0));
    edges.emplace_back(X_FG * Eigen::Vector3d(0, y, 0), X_FG * Eigen::Vector3d(0, (y > 0 ? 1 : -1) * g.r1_m, tip_z));
  }
  edges.emplace_back(X_FG * Eigen::Vector3d(0, 0, -g.r2_m - 0.08), X_FG * Eigen::Vector3d(0, 0, -g.r1_m));  // approach
  return edges;
}

lib::Status write_camera_view_grasp_png(const std::filesystem::path& file, const GraspPictureInput& in) {
  const hal::CameraIntrinsics& k = in.intrinsics;
  Picture picture(k.width, k.height, 0x000000);
  const auto project = [&](const Eigen::Vector3d& p, double& u, double& v) {
    if (!(p.z() > 1e-3)) return false;
    u = k.fx * p.x() / p.z() + k.cx;
    v = k.fy * p.y() / p.z() + k.cy;
    return true;
  };
  // Depth shading: near is bright.
  double z_min = std::numeric_limits<double>::infinity(), z_max = 0.0;
  for (const Eigen::Vector3f& p : in.scene_C) {
    if (!p.allFinite() || p.z() <= 0.f) continue;
    z_min = std::min(z_min, double(p.z()));
    z_max = std::max(z_max, double(p.z()));
  }
  const double z_span = std::max(1e-6, z_max - z_min);
  double u = 0.0, v = 0.0;
  for (const Eigen::Vector3f& p : in.scene_C) {
    if (!p.allFinite() || !project(p.cast<double>(), u, v)) continue;
    const auto grey = static_cast<std::uint32_t>(200.0 - 150.0 * (p.z() - z_min) / z_span);
    picture.dot(u, v, 0.6, grey << 16 | grey << 8 | grey);
  }
  for (const Eigen::Vector3f& p : in.object_C) {
    if (project(p.cast<double>(), u, v)) picture.dot(u, v, 1.0, 0x30c030);
  }
  for (const Eigen::Vector3f& p : in.enveloped_C) {
    if (project(p.cast<double>(), u, v)) picture.dot(u, v, 1.5, 0xff2020);
  }
  for (const auto& [a, b] : c_shape_edges(in.gripper, in.X_CG)) {
    double u0 = 0.0, v0 = 0.0, u1 = 0.0, v1 = 0.0;
    if (project(a, u0, v0) && project(b, u1, v1)) picture.line(u0, v0, u1, v1, 1.5, 0x4080ff);
  }
  picture.text(8, 18, "cgrasp: grey = frame, green = object, red = enveloped, blue = C-shape", 12, 0xffffff);
  return picture.save_png(file);
}

}  // namespace cgrasp::app
