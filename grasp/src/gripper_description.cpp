#include "cgrasp/grasp/gripper_description.hpp"

#include <cmath>

#include "cgrasp/lib/config.hpp"

namespace cgrasp::grasp {

lib::Status validate(const GripperDescription& g) noexcept {
  using lib::ErrorCode;
  const double values[] = {g.r1_m,
                           g.r2_m,
                           g.width_m,
                           g.max_opening_m,
                           g.min_object_width_m,
                           g.body_length_m,
                           g.body_half_width_m,
                           g.body_half_depth_m,
                           g.body_front_m,
                           g.wrist_radius_m,
                           g.wrist_front_m,
                           g.wrist_back_m};
  for (double v : values) {
    if (!std::isfinite(v))
      return lib::make_error(ErrorCode::kInvalidArgument, "gripper '%s': a size is not finite", g.name.c_str());
  }
  if (!(g.r1_m > 0.0))
    return lib::make_error(ErrorCode::kInvalidArgument, "gripper '%s': r1_m must be > 0", g.name.c_str());
  if (!(g.r2_m > g.r1_m))
    return lib::make_error(ErrorCode::kInvalidArgument, "gripper '%s': r2_m must be > r1_m", g.name.c_str());
  if (!(g.width_m > 0.0))
    return lib::make_error(ErrorCode::kInvalidArgument, "gripper '%s': width_m must be > 0", g.name.c_str());
  if (!(g.min_object_width_m > 0.0 && g.min_object_width_m < g.max_opening_m)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "gripper '%s': need 0 < min_object_width_m < max_opening_m",
                           g.name.c_str());
  }
  if (g.max_opening_m > 2.0 * g.r1_m + 1e-9) {
    return lib::make_error(ErrorCode::kInvalidArgument,
                           "gripper '%s': max_opening_m %.3f exceeds the C's inner diameter 2 r1 = %.3f",
                           g.name.c_str(), g.max_opening_m, 2.0 * g.r1_m);
  }
  if (g.body_length_m < 0.0 || g.body_half_width_m < 0.0 || g.body_half_depth_m < 0.0 || g.body_front_m < 0.0) {
    return lib::make_error(ErrorCode::kInvalidArgument, "gripper '%s': body sizes must be >= 0", g.name.c_str());
  }
  if (g.body_length_m > 0.0 && !(g.body_front_m < g.r2_m + g.body_length_m)) {
    return lib::make_error(ErrorCode::kInvalidArgument,
                           "gripper '%s': body front_m must lie before its back face r2 + length_m", g.name.c_str());
  }
  if (g.wrist_radius_m < 0.0 || g.wrist_front_m < 0.0 || g.wrist_back_m < 0.0) {
    return lib::make_error(ErrorCode::kInvalidArgument, "gripper '%s': wrist sizes must be >= 0", g.name.c_str());
  }
  if (g.wrist_radius_m > 0.0 && !(g.wrist_front_m < g.wrist_back_m)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "gripper '%s': wrist front_m must be < back_m", g.name.c_str());
  }
  return lib::Status::ok_status();
}

lib::Status read_gripper(lib::ConfigReader& r, GripperDescription& out) {
  out.body_half_depth_m = -1.0;  // absent: the finger slab, once width_m is known
  r.required("name", out.name)
      .optional("source", out.source)
      .section("c_shape",
               [&](lib::ConfigReader& s) {
                 s.required_in("r1_m", out.r1_m, 0.001, 1.0)
                     .required_in("r2_m", out.r2_m, 0.001, 2.0)
                     .required_in("width_m", out.width_m, 0.001, 1.0);
               })
      .section("limits",
               [&](lib::ConfigReader& s) {
                 s.required_in("max_opening_m", out.max_opening_m, 0.001, 2.0)
                     .optional_in("min_object_width_m", out.min_object_width_m, 1e-4, 2.0);
               })
      .section(
          "body",
          [&](lib::ConfigReader& s) {
            s.required_in("length_m", out.body_length_m, 0.0, 2.0)
                .required_in("half_width_m", out.body_half_width_m, 0.0, 1.0)
                .optional_in("half_depth_m", out.body_half_depth_m, 0.0, 1.0)
                .optional_in("front_m", out.body_front_m, 0.0, 2.0);
          },
          /*is_required=*/false)
      .section(
          "wrist",
          [&](lib::ConfigReader& s) {
            s.required_in("radius_m", out.wrist_radius_m, 0.0, 1.0)
                .required_in("front_m", out.wrist_front_m, 0.0, 2.0)
                .required_in("back_m", out.wrist_back_m, 0.0, 2.0);
          },
          /*is_required=*/false);
  CGRASP_RETURN_IF_ERROR(r.finish());
  if (out.body_half_depth_m == -1.0) out.body_half_depth_m = 0.5 * out.width_m;
  const lib::Status st = validate(out);
  if (!st.ok()) {
    return lib::make_error(st.code(), "%s: %.*s", r.source().c_str(), static_cast<int>(st.message().size()),
                           st.message().data());
  }
  return st;
}

namespace {
lib::Result<GripperDescription> finish_gripper(lib::Result<lib::ConfigReader> reader) {
  if (!reader.ok()) return reader.status();
  GripperDescription g;
  CGRASP_RETURN_IF_ERROR(read_gripper(*reader, g));
  return g;
}
}  // namespace

lib::Result<GripperDescription> load_gripper(const std::filesystem::path& file) {
  return finish_gripper(lib::ConfigReader::from_file(file));
}

lib::Result<GripperDescription> parse_gripper(std::string_view yaml, std::string_view source_name) {
  return finish_gripper(lib::ConfigReader::from_string(yaml, source_name));
}

}  // namespace cgrasp::grasp
