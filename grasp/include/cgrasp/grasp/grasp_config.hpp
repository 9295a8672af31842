// GraspConfig: every parameter and capacity of the C-shape grasp search (grasp_planner.hpp).
//
// Frames: the workspace box is in the cloud frame F; ranges are measured from the camera.
// Units: metres and radians. Capacities size every buffer once, in GraspPlanner::create().
// Loading is an init-time activity (allocates, reads a file).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

#include "cgrasp/grasp/gripper_description.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"

namespace cgrasp::grasp {

// Which force-balance extreme wins (III.I). The paper keeps the largest sigma
// (|atan k1| + |atan k2|); sides parallel to the C-shape axis give sigma = 0, which is the
// physically squarer grip, so both are offered and the quality benchmark compares them.
enum class SigmaPreference : std::uint8_t { kLargest, kSmallest };

struct GraspConfig {
  GripperDescription gripper;

  // III.B object cloud.
  lib::Vector3 workspace_min_F{-5.0, -5.0, -5.0};
  lib::Vector3 workspace_max_F{5.0, 5.0, 5.0};
  double min_range_m = 0.0;  // from the camera position
  double max_range_m = 5.0;
  double voxel_m = 0.004;  // down-sampling voxel edge
  int max_planes = 2;      // table (and wall) planes removed by RANSAC, 0 = none
  int plane_iterations = 120;
  double plane_distance_m = 0.008;          // inlier band around a plane
  double plane_min_extent_m = 0.25;         // a plane narrower than this in its short direction
                                            // is part of an object, not a table
  double plane_min_inlier_fraction = 0.15;  // of the points left when the plane is searched
  double cluster_tolerance_m = 0.012;       // Euclidean clustering neighbour distance
  int min_cluster_points = 30;              // smaller clusters are not objects, but obstacles
  // A viewpoint that cannot be the sensor (on or below the support plane, or surrounded by
  // the points; GraspInput::camera_is_measured false) is replaced by a point this far above
  // the centroid of the points left above the support plane, along its normal.
  double estimated_camera_distance_m = 0.8;
  double min_camera_height_m = 0.05;  // a sensor closer to the support plane is not one

  // III.C.2 unseen part.
  double unseen_depth_m = 0.12;       // length of each ray behind a boundary point
  double unseen_step_m = 0.008;       // spacing along a ray (below the fingers' thickness)
  double boundary_pixel_scale = 1.5;  // boundary image pixel = scale * voxel at the object's range

  // III.D normals.
  int normal_k = 12;                 // neighbours (at most kMaxNormalK)
  double normal_radius_m = 0.015;    // neighbours are searched within this radius
  double candidate_voxel_m = 0.010;  // III.D.2 down-sampling of the normals
  std::uint64_t seed = 1;            // order of the "random normal" of III.I

  // III.C.1, III.E-I search.
  double delta_rad = 0.5235987755982988;  // 30 deg between C-shape axes around a normal
  int min_enveloped_points = 12;
  double side_bin_m = 0.004;  // grasp-side points: one per bin along x_G
  int min_side_bins = 3;
  double max_side_variance_m = 0.10;  // v = sum of side point distances to their line (the
                                      // paper gives no value; bench_grasp_quality picked it:
                                      // 0.05 rejected every ball, see docs/grasp.md)
  SigmaPreference sigma_preference = SigmaPreference::kLargest;
  int successful_normals_to_compare = 1;  // 1 = the paper: stop at the first normal with grasps
  bool avoid_planes = true;               // the hand must stay above every removed plane (not
                                          // in the paper, which leaves the table to the planner)
  double table_clearance_m = 0.005;       // C-shape keeps this far above a removed plane
  double clearance_m = 0.003;             // the search inflates the hand by this much (r1 - c,
                                          // r2 + c, w + 2c): down-sampled points miss edges
  // Ranked alternatives (GraspResult::ranked) for a motion planner that cannot reach the best.
  // Two grasps are distinct when their approaches differ by more than ranked_min_angle_rad or
  // their centres lie farther apart than ranked_min_separation_m; of two that are not, the
  // better is kept. After the stop rule above, the search tries up to ranked_extra_normals
  // more normals while fewer than max_ranked_grasps are held (1 = the paper's search alone).
  int max_ranked_grasps = 8;
  double ranked_min_angle_rad = 0.3490658503988659;  // 20 deg
  double ranked_min_separation_m = 0.03;
  int ranked_extra_normals = 32;

  // Capacities.
  std::size_t max_input_points = std::size_t{640} * 480;
  std::size_t max_scene_voxels = 200000;     // occupied voxels after cropping (table included)
  std::size_t max_object_points = 30000;     // the object's cluster
  std::size_t max_clusters = 64;             // object clusters above the support plane(s)
  std::size_t max_neighbour_points = 60000;  // other objects' points within the hand's reach
  std::size_t max_unseen_points = 120000;
  std::size_t max_candidates = 4096;  // down-sampled normals
  int max_boundary_image_px = 512;    // side of the boundary image
};

inline constexpr int kMaxNormalK = 32;
inline constexpr int kMaxRankedGrasps = 256;

// kInvalidArgument naming the field for any non-finite, non-positive or inconsistent value.
[[nodiscard]] lib::Status validate(const GraspConfig& c) noexcept;

// YAML keys mirror the field names (workspace: {min_F, max_F, min_range_m, max_range_m},
// object_cloud: {...}, unseen: {...}, normals: {...}, search: {...}, capacity: {...});
// gripper_file is read relative to the config file. Missing keys keep the defaults above.
[[nodiscard]] lib::Result<GraspConfig> load_grasp_config(const std::filesystem::path& file);
[[nodiscard]] lib::Result<GraspConfig> parse_grasp_config(std::string_view yaml, std::string_view source_name,
                                                          const std::filesystem::path& base_dir);

}  // namespace cgrasp::grasp
