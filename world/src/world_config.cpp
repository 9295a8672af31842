#include "cgrasp/world/world_config.hpp"

#include <cmath>
#include <optional>
#include <string>

namespace cgrasp::world {
namespace {

bool is_probability(double p) noexcept { return std::isfinite(p) && p > 0.0 && p < 1.0; }

}  // namespace

std::string_view to_string(UnknownPolicy policy) noexcept {
  switch (policy) {
    case UnknownPolicy::kOccupiedInWorkspace: return "occupied_in_workspace";
    case UnknownPolicy::kFree: return "free";
    case UnknownPolicy::kOccupiedInShadows: return "occupied_in_shadows";
  }
  return "occupied_in_workspace";
}

std::optional<UnknownPolicy> unknown_policy_from_string(std::string_view name) noexcept {
  for (UnknownPolicy p :
       {UnknownPolicy::kOccupiedInWorkspace, UnknownPolicy::kOccupiedInShadows, UnknownPolicy::kFree}) {
    if (name == to_string(p)) return p;
  }
  return std::nullopt;
}

lib::Status validate(const WorldConfig& c) noexcept {
  using lib::ErrorCode;
  if (!std::isfinite(c.resolution_m) || c.resolution_m < 0.001 || c.resolution_m > 1.0)
    return lib::make_error(ErrorCode::kInvalidArgument, "resolution_m %g: must be in [0.001, 1]", c.resolution_m);
  if (!c.workspace_min_W.allFinite() || !c.workspace_max_W.allFinite() ||
      (c.workspace_min_W.array() >= c.workspace_max_W.array()).any())
    return lib::make_error(ErrorCode::kInvalidArgument,
                           "workspace_min_W must be finite and below workspace_max_W on every axis");
  // OctoMap keys are 16 bits: the workspace must lie within +-2^15 voxels of the origin.
  const double half_extent_m = 32767.0 * c.resolution_m;
  if ((c.workspace_min_W.array().abs() >= half_extent_m).any() ||
      (c.workspace_max_W.array().abs() >= half_extent_m).any())
    return lib::make_error(ErrorCode::kInvalidArgument, "workspace exceeds the octree's range of +-%g m",
                           half_extent_m);
  if (!std::isfinite(c.max_range_m) || c.max_range_m <= 0.0)
    return lib::make_error(ErrorCode::kInvalidArgument, "max_range_m %g: must be > 0", c.max_range_m);
  if (c.max_points_per_frame == 0 || c.max_points_per_frame > kMaxPointsPerFrame)
    return lib::make_error(ErrorCode::kInvalidArgument, "max_points_per_frame %zu: must be in [1, %zu]",
                           c.max_points_per_frame, kMaxPointsPerFrame);
  if (c.max_robot_shapes > kMaxRobotShapes)
    return lib::make_error(ErrorCode::kInvalidArgument, "max_robot_shapes %zu: must be <= %zu", c.max_robot_shapes,
                           kMaxRobotShapes);
  if (c.max_known_objects > kMaxKnownObjects)
    return lib::make_error(ErrorCode::kInvalidArgument, "max_known_objects %zu: must be <= %zu", c.max_known_objects,
                           kMaxKnownObjects);
  if (c.max_known_triangles > kMaxKnownTriangles)
    return lib::make_error(ErrorCode::kInvalidArgument, "max_known_triangles %zu: must be <= %zu",
                           c.max_known_triangles, kMaxKnownTriangles);
  if (!std::isfinite(c.known_object_margin_m) || c.known_object_margin_m < 0.0 || c.known_object_margin_m > 0.1)
    return lib::make_error(ErrorCode::kInvalidArgument, "known_object_margin_m %g: must be in [0, 0.1]",
                           c.known_object_margin_m);
  if (c.threads != 1 && c.threads != 2)
    return lib::make_error(ErrorCode::kInvalidArgument, "threads %d: must be 1 or 2", c.threads);
  if (!is_probability(c.prob_hit) || c.prob_hit <= 0.5)
    return lib::make_error(ErrorCode::kInvalidArgument, "prob_hit %g: must be in (0.5, 1)", c.prob_hit);
  if (!is_probability(c.prob_miss) || c.prob_miss >= 0.5)
    return lib::make_error(ErrorCode::kInvalidArgument, "prob_miss %g: must be in (0, 0.5)", c.prob_miss);
  if (!is_probability(c.clamping_min) || !is_probability(c.clamping_max) || c.clamping_min >= 0.5 ||
      c.clamping_max <= 0.5)
    return lib::make_error(ErrorCode::kInvalidArgument, "clamping_min/max %g/%g: need 0 < min < 0.5 < max < 1",
                           c.clamping_min, c.clamping_max);
  if (!is_probability(c.occupancy_threshold))
    return lib::make_error(ErrorCode::kInvalidArgument, "occupancy_threshold %g: must be in (0, 1)",
                           c.occupancy_threshold);
  if (!std::isfinite(c.self_filter_padding_m) || c.self_filter_padding_m < 0.0)
    return lib::make_error(ErrorCode::kInvalidArgument, "self_filter_padding_m must be >= 0");
  if (!std::isfinite(c.shadow_depth_m) || c.shadow_depth_m < 0.01 || c.shadow_depth_m > 2.0)
    return lib::make_error(ErrorCode::kInvalidArgument, "shadow_depth_m %g: must be in [0.01, 2]", c.shadow_depth_m);
  return lib::Status::ok_status();
}

lib::Status read_world_config(lib::ConfigReader& reader, WorldConfig& c) {
  std::uint64_t cap = c.memory_cap_bytes;
  std::uint64_t max_points = c.max_points_per_frame;
  std::uint64_t max_shapes = c.max_robot_shapes;
  std::uint64_t max_known = c.max_known_objects;
  std::uint64_t max_triangles = c.max_known_triangles;
  std::string policy(to_string(c.unknown_policy));
  reader.optional_in("resolution_m", c.resolution_m, 0.001, 1.0)
      .optional_in("workspace_min_W", c.workspace_min_W, -1000.0, 1000.0)
      .optional_in("workspace_max_W", c.workspace_max_W, -1000.0, 1000.0)
      .optional_in("max_range_m", c.max_range_m, 0.01, 100.0)
      .optional_in("memory_cap_bytes", cap, kMinMemoryCapBytes, kMaxMemoryCapBytes)
      .optional_in("max_points_per_frame", max_points, std::uint64_t{1}, kMaxPointsPerFrame)
      .optional("outside_points_clear", c.outside_points_clear)
      .optional_in("threads", c.threads, 1, 2)
      .optional_in("prob_hit", c.prob_hit, 0.5, 1.0)
      .optional_in("prob_miss", c.prob_miss, 0.0, 0.5)
      .optional_in("clamping_min", c.clamping_min, 0.0, 0.5)
      .optional_in("clamping_max", c.clamping_max, 0.5, 1.0)
      .optional_in("occupancy_threshold", c.occupancy_threshold, 0.0, 1.0)
      .optional("unknown_policy", policy)
      .optional_in("max_robot_shapes", max_shapes, std::uint64_t{0}, kMaxRobotShapes)
      .optional_in("self_filter_padding_m", c.self_filter_padding_m, 0.0, 1.0)
      .optional_in("max_known_objects", max_known, std::uint64_t{0}, std::uint64_t{kMaxKnownObjects})
      .optional_in("max_known_triangles", max_triangles, std::uint64_t{0}, std::uint64_t{kMaxKnownTriangles})
      .optional_in("known_object_margin_m", c.known_object_margin_m, 0.0, 0.1)
      .optional_in("shadow_depth_m", c.shadow_depth_m, 0.01, 2.0);
  const std::optional<UnknownPolicy> parsed = unknown_policy_from_string(policy);
  reader.check(parsed.has_value(), "unknown_policy",
               "expected 'occupied_in_workspace', 'occupied_in_shadows' or 'free'");
  c.memory_cap_bytes = static_cast<std::size_t>(cap);
  c.max_points_per_frame = static_cast<std::size_t>(max_points);
  c.max_robot_shapes = static_cast<std::size_t>(max_shapes);
  c.max_known_objects = static_cast<std::size_t>(max_known);
  c.max_known_triangles = static_cast<std::size_t>(max_triangles);
  if (parsed) c.unknown_policy = *parsed;
  CGRASP_RETURN_IF_ERROR(reader.finish());
  const lib::Status valid = validate(c);
  if (!valid.ok())
    return lib::make_error(valid.code(), "%s: %.*s", reader.source().c_str(), static_cast<int>(valid.message().size()),
                           valid.message().data());
  return lib::Status::ok_status();
}

lib::Result<WorldConfig> load_world_config(const std::filesystem::path& file) {
  CGRASP_ASSIGN_OR_RETURN(lib::ConfigReader reader, lib::ConfigReader::from_file(file));
  WorldConfig config;
  CGRASP_RETURN_IF_ERROR(read_world_config(reader, config));
  return config;
}

}  // namespace cgrasp::world
