#include "cgrasp/grasp/grasp_config.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "cgrasp/lib/config.hpp"
#include "cgrasp/lib/input_file.hpp"

namespace cgrasp::grasp {

namespace {
// Smallest voxel, grid cell or step in metres: 0.1 mm, far below a depth camera's noise.
constexpr double kMinCellM = 1e-4;
// Largest capacity of a buffer in points or voxels: 2^24, 55 full 640x480 frames.
constexpr std::uint64_t kMaxCapacity = std::uint64_t{1} << 24;

lib::Status bad(const char* field, const char* reason) {
  return lib::make_error(lib::ErrorCode::kInvalidArgument, "grasp config: %s %s", field, reason);
}
}  // namespace

lib::Status validate(const GraspConfig& c) noexcept {
  CGRASP_RETURN_IF_ERROR(validate(c.gripper));
  if (!c.workspace_min_F.allFinite() || !c.workspace_max_F.allFinite() ||
      (c.workspace_min_F.array() >= c.workspace_max_F.array()).any()) {
    return bad("workspace", "min_F must be finite and below max_F on every axis");
  }
  if (!(c.min_range_m >= 0.0 && c.max_range_m > c.min_range_m && std::isfinite(c.max_range_m))) {
    return bad("range", "needs 0 <= min_range_m < max_range_m");
  }
  struct Positive {
    const char* name;
    double v;
  };
  const Positive positives[] = {{"voxel_m", c.voxel_m},
                                {"plane_distance_m", c.plane_distance_m},
                                {"plane_min_extent_m", c.plane_min_extent_m},
                                {"cluster_tolerance_m", c.cluster_tolerance_m},
                                {"unseen_depth_m", c.unseen_depth_m},
                                {"unseen_step_m", c.unseen_step_m},
                                {"boundary_pixel_scale", c.boundary_pixel_scale},
                                {"normal_radius_m", c.normal_radius_m},
                                {"candidate_voxel_m", c.candidate_voxel_m},
                                {"delta_rad", c.delta_rad},
                                {"side_bin_m", c.side_bin_m},
                                {"max_side_variance_m", c.max_side_variance_m},
                                {"estimated_camera_distance_m", c.estimated_camera_distance_m},
                                {"min_camera_height_m", c.min_camera_height_m}};
  for (const Positive& p : positives) {
    if (!(p.v > 0.0) || !std::isfinite(p.v)) return bad(p.name, "must be a finite number > 0");
  }
  if (c.delta_rad > std::numbers::pi) return bad("delta_rad", "must be <= pi");
  if (!(c.plane_min_inlier_fraction > 0.0 && c.plane_min_inlier_fraction <= 1.0)) {
    return bad("plane_min_inlier_fraction", "must be in (0, 1]");
  }
  if (!(c.table_clearance_m >= 0.0)) return bad("table_clearance_m", "must be >= 0");
  if (!(c.clearance_m >= 0.0 && c.clearance_m < 0.5 * c.gripper.r1_m))
    return bad("clearance_m", "must be in [0, r1/2)");
  if (c.max_planes < 0 || c.plane_iterations < 1) return bad("max_planes/plane_iterations", "out of range");
  if (c.min_cluster_points < 1) return bad("min_cluster_points", "must be >= 1");
  if (c.normal_k < 3 || c.normal_k > kMaxNormalK) return bad("normal_k", "must be in [3, 32]");
  if (c.min_enveloped_points < 1 || c.min_side_bins < 2) return bad("min_enveloped_points/min_side_bins", "too small");
  if (c.successful_normals_to_compare < 1) return bad("successful_normals_to_compare", "must be >= 1");
  if (c.max_ranked_grasps < 1 || c.max_ranked_grasps > kMaxRankedGrasps)
    return bad("max_ranked_grasps", "must be in [1, 256]");
  if (!(c.ranked_min_angle_rad >= 0.0 && c.ranked_min_angle_rad <= std::numbers::pi)) {
    return bad("ranked_min_angle_rad", "must be in [0, pi]");
  }
  if (!(c.ranked_min_separation_m >= 0.0) || !std::isfinite(c.ranked_min_separation_m)) {
    return bad("ranked_min_separation_m", "must be a finite number >= 0");
  }
  if (c.ranked_extra_normals < 0) return bad("ranked_extra_normals", "must be >= 0");
  if (c.max_input_points == 0 || c.max_scene_voxels == 0 || c.max_object_points == 0 || c.max_unseen_points == 0 ||
      c.max_candidates == 0 || c.max_clusters == 0 || c.max_neighbour_points == 0 || c.max_boundary_image_px < 8) {
    return bad("capacity", "every capacity must be > 0 (boundary image >= 8 px)");
  }
  return lib::Status::ok_status();
}

lib::Result<GraspConfig> parse_grasp_config(std::string_view yaml, std::string_view source_name,
                                            const std::filesystem::path& base_dir) {
  auto reader = lib::ConfigReader::from_string(yaml, source_name);
  if (!reader.ok()) return reader.status();
  GraspConfig c;
  std::string gripper_file;
  std::string preference = "largest";
  std::uint64_t max_input = c.max_input_points, max_scene = c.max_scene_voxels, max_object = c.max_object_points,
                max_unseen = c.max_unseen_points, max_candidates = c.max_candidates, max_clusters = c.max_clusters,
                max_neighbours = c.max_neighbour_points;
  lib::ConfigReader& r = *reader;
  r.required("gripper_file", gripper_file)
      .section(
          "workspace",
          [&](lib::ConfigReader& s) {
            s.optional_in("min_F", c.workspace_min_F, -100.0, 100.0)
                .optional_in("max_F", c.workspace_max_F, -100.0, 100.0)
                .optional_in("min_range_m", c.min_range_m, 0.0, 100.0)
                .optional_in("max_range_m", c.max_range_m, 0.01, 100.0);
          },
          false)
      .section(
          "object_cloud",
          [&](lib::ConfigReader& s) {
            s.optional_in("voxel_m", c.voxel_m, kMinCellM, 0.1)
                .optional_in("max_planes", c.max_planes, 0, 8)
                .optional_in("plane_iterations", c.plane_iterations, 1, 100000)
                .optional_in("plane_distance_m", c.plane_distance_m, kMinCellM, 1.0)
                .optional_in("plane_min_extent_m", c.plane_min_extent_m, kMinCellM, 10.0)
                .optional_in("plane_min_inlier_fraction", c.plane_min_inlier_fraction, 1e-6, 1.0)
                .optional_in("cluster_tolerance_m", c.cluster_tolerance_m, kMinCellM, 1.0)
                .optional_in("min_cluster_points", c.min_cluster_points, 1, 1 << 24)
                .optional_in("estimated_camera_distance_m", c.estimated_camera_distance_m, 0.01, 100.0)
                .optional_in("min_camera_height_m", c.min_camera_height_m, kMinCellM, 100.0);
          },
          false)
      .section(
          "unseen",
          [&](lib::ConfigReader& s) {
            s.optional_in("depth_m", c.unseen_depth_m, kMinCellM, 2.0)
                .optional_in("step_m", c.unseen_step_m, kMinCellM, 1.0)
                .optional_in("boundary_pixel_scale", c.boundary_pixel_scale, 0.1, 100.0);
          },
          false)
      .section(
          "normals",
          [&](lib::ConfigReader& s) {
            s.optional_in("k", c.normal_k, 3, kMaxNormalK)
                .optional_in("radius_m", c.normal_radius_m, kMinCellM, 1.0)
                .optional_in("candidate_voxel_m", c.candidate_voxel_m, kMinCellM, 0.5)
                .optional("seed", c.seed);
          },
          false)
      .section(
          "search",
          [&](lib::ConfigReader& s) {
            s.optional_in("delta_rad", c.delta_rad, 1e-3, std::numbers::pi)
                .optional_in("min_enveloped_points", c.min_enveloped_points, 1, 1 << 24)
                .optional_in("side_bin_m", c.side_bin_m, kMinCellM, 0.1)
                .optional_in("min_side_bins", c.min_side_bins, 2, 10000)
                .optional_in("max_side_variance_m", c.max_side_variance_m, 1e-6, 100.0)
                .optional("sigma_preference", preference)
                .check(preference == "largest" || preference == "smallest", "sigma_preference",
                       "must be 'largest' (the paper) or 'smallest'")
                .optional_in("successful_normals_to_compare", c.successful_normals_to_compare, 1, 1 << 24)
                .optional("avoid_planes", c.avoid_planes)
                .optional_in("table_clearance_m", c.table_clearance_m, 0.0, 1.0)
                .optional_in("clearance_m", c.clearance_m, 0.0, 0.5)
                .optional_in("max_ranked_grasps", c.max_ranked_grasps, 1, kMaxRankedGrasps)
                .optional_in("ranked_min_angle_rad", c.ranked_min_angle_rad, 0.0, std::numbers::pi)
                .optional_in("ranked_min_separation_m", c.ranked_min_separation_m, 0.0, 10.0)
                .optional_in("ranked_extra_normals", c.ranked_extra_normals, 0, 1 << 24);
          },
          false)
      .section(
          "capacity",
          [&](lib::ConfigReader& s) {
            s.optional_in("max_input_points", max_input, std::uint64_t{1}, kMaxCapacity)
                .optional_in("max_scene_voxels", max_scene, std::uint64_t{1}, kMaxCapacity)
                .optional_in("max_object_points", max_object, std::uint64_t{1}, kMaxCapacity)
                .optional_in("max_unseen_points", max_unseen, std::uint64_t{1}, kMaxCapacity)
                .optional_in("max_candidates", max_candidates, std::uint64_t{1}, kMaxCapacity)
                .optional_in("max_clusters", max_clusters, std::uint64_t{1}, std::uint64_t{1} << 16)
                .optional_in("max_neighbour_points", max_neighbours, std::uint64_t{1}, kMaxCapacity)
                .optional_in("max_boundary_image_px", c.max_boundary_image_px, 8, 4096);
          },
          false);
  CGRASP_RETURN_IF_ERROR(r.finish());
  c.sigma_preference = preference == "smallest" ? SigmaPreference::kSmallest : SigmaPreference::kLargest;
  c.max_input_points = max_input;
  c.max_scene_voxels = max_scene;
  c.max_object_points = max_object;
  c.max_unseen_points = max_unseen;
  c.max_candidates = max_candidates;
  c.max_clusters = max_clusters;
  c.max_neighbour_points = max_neighbours;
  const std::filesystem::path gripper_path =
      std::filesystem::path(gripper_file).is_absolute() ? std::filesystem::path(gripper_file) : base_dir / gripper_file;
  CGRASP_ASSIGN_OR_RETURN(c.gripper, load_gripper(gripper_path));
  const lib::Status st = validate(c);
  if (!st.ok()) {
    return lib::make_error(st.code(), "%.*s: %.*s", static_cast<int>(source_name.size()), source_name.data(),
                           static_cast<int>(st.message().size()), st.message().data());
  }
  return c;
}

lib::Result<GraspConfig> load_grasp_config(const std::filesystem::path& file) {
  CGRASP_ASSIGN_OR_RETURN(const std::string text, lib::read_input_file(file, lib::kMaxYamlBytes, "grasp config"));
  return parse_grasp_config(text, file.string(), file.parent_path());
}

}  // namespace cgrasp::grasp
