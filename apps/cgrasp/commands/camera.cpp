// `cgrasp camera`: depth sources from the command line.
//   camera render  renders a simulated Xtion frame of a scene with ground truth and writes it
//                  as an organized PCD whose VIEWPOINT is the camera pose (feeds `cgrasp grasp`
//                  and `cgrasp world integrate`).
//   camera info    summarises a PCD file: size, finite points, organization, viewpoint.
//   camera grab    reads frames from a real Xtion through OpenNI2 (builds with
//                  -DCGRASP_WITH_OPENNI2=ON) and writes the last one as an organized PCD.
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "cgrasp/hal/camera/openni2_xtion.hpp"
#include "cgrasp/hal/camera/pcd_file.hpp"
#include "cgrasp/hal/camera/simulated_xtion.hpp"
#include "cli_numbers.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"

namespace {

using namespace cgrasp;
using nlohmann::json;

json vector_json(const lib::Vector3& v) { return json::array({v.x(), v.y(), v.z()}); }

json pose_json(const lib::Isometry3& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"position_m", vector_json(X.translation())},
          {"orientation_xyzw", json::array({q.x(), q.y(), q.z(), q.w()})}};
}

struct RenderOptions {
  std::string scene;
  std::string kind;
  std::uint64_t seed = 1;
  std::string out;
  std::string frame = "world";
  double distance_m = 0.8;
  double elevation_deg = 45.0;
  double azimuth_deg = 180.0;
  double noise_per_m = 1.425e-3;
  bool json = false;
};

// The scene of --kind (random or clutter, seeded) or the named --scene.
lib::Result<hal::sim::Scene> render_scene(const RenderOptions& o) {
  if (o.kind == "clutter") return hal::sim::make_clutter_scene(o.seed);
  if (!o.kind.empty()) {
    auto kind = hal::sim::parse_object_kind(o.kind);
    if (!kind.ok()) {
      return lib::Status(kind.status().code(),
                         std::string("--kind: ") + std::string(kind.status().message()) + " or clutter");
    }
    return hal::sim::make_scene(*kind, o.seed);
  }
  return hal::sim::make_named_scene(o.scene.empty() ? "default" : o.scene);
}

// The frame as an organised PCD, in the world frame (viewpoint X_WC) or the camera frame.
lib::Status save_frame(const std::string& file, const hal::CameraFrame& frame, bool in_world,
                       const lib::Isometry3& X_WC) {
  std::vector<Eigen::Vector3f> points = frame.points_C;
  if (in_world) {
    const Eigen::Isometry3f X = X_WC.cast<float>();
    for (auto& p : points) {
      if (p.allFinite()) p = X * p;  // NaN holes stay NaN
    }
  }
  const lib::Isometry3 viewpoint = in_world ? X_WC : lib::Isometry3::Identity();
  return hal::save_pcd(file, points, {}, frame.width, frame.height, viewpoint);
}

int run_render(const RenderOptions& o) {
  constexpr std::string_view kCommand = "camera render";
  if (!o.scene.empty() && !o.kind.empty()) {
    return app::report_error(kCommand,
                             lib::Status(lib::ErrorCode::kInvalidArgument, "give --scene or --kind, not both"), o.json);
  }
  if (o.frame != "world" && o.frame != "camera") {
    return app::report_error(kCommand, lib::Status(lib::ErrorCode::kInvalidArgument, "--frame must be world or camera"),
                             o.json);
  }
  auto scene = render_scene(o);
  if (!scene.ok()) return app::report_error(kCommand, scene.status(), o.json);
  const hal::sim::Scene& s = *scene;

  constexpr double kDeg = std::numbers::pi / 180.0;
  auto X_WC =
      hal::orbit_camera(s.object_bounds_W().center(), o.distance_m, o.elevation_deg * kDeg, o.azimuth_deg * kDeg);
  if (!X_WC.ok()) return app::report_error(kCommand, X_WC.status(), o.json);
  hal::SimulatedXtionConfig config;
  config.X_WC = *X_WC;
  config.noise_coefficient_per_m = o.noise_per_m;
  config.seed = o.seed;
  hal::SimulatedXtion camera(s, config);
  if (auto st = camera.configure(); !st.ok()) return app::report_error(kCommand, st, o.json);
  hal::CameraFrame frame;
  const auto t0 = std::chrono::steady_clock::now();
  if (auto st = camera.read(frame); !st.ok()) return app::report_error(kCommand, st, o.json);
  const double render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  std::size_t finite = 0;
  for (const auto& p : frame.points_C) finite += p.allFinite() ? 1 : 0;
  const bool in_world = o.frame == "world";
  if (!o.out.empty()) {
    if (auto st = save_frame(o.out, frame, in_world, *X_WC); !st.ok()) return app::report_error(kCommand, st, o.json);
  }
  const auto yaw_of = [](const hal::sim::ObjectTruth& t) {
    return std::atan2(t.X_WO.linear()(1, 0), t.X_WO.linear()(0, 0));
  };
  if (o.json) {
    json objects = json::array();
    for (const hal::sim::SceneObject& object : s.objects()) {
      const hal::sim::ObjectTruth& t = object.truth;
      objects.push_back({{"kind", std::string(hal::sim::to_string(t.kind))},
                         {"object_pose_W", pose_json(t.X_WO)},
                         {"yaw_rad", yaw_of(t)},
                         {"width_m", t.width_m},
                         {"depth_m", t.depth_m},
                         {"height_m", t.height_m}});
    }
    app::print_json(
        {{"status", "ok"},
         {"file", o.out.empty() ? json(nullptr) : json(o.out)},
         {"frame", o.frame},
         {"scene",
          {{"name", o.kind.empty() ? json(o.scene.empty() ? "default" : o.scene) : json(nullptr)},
           {"kind", o.kind == "clutter" ? json("clutter") : json(std::string(hal::sim::to_string(s.object().kind)))},
           {"seed", o.kind.empty() ? json(nullptr) : json(o.seed)},
           {"objects", objects},
           {"table_top_z_m", s.table_top_z_m()},
           {"bounds_min_m", vector_json(s.object_bounds_W().min())},
           {"bounds_max_m", vector_json(s.object_bounds_W().max())}}},
         {"camera", pose_json(*X_WC)},
         {"points", {{"width", frame.width}, {"height", frame.height}, {"finite", finite}}},
         {"render_ms", render_ms}});
  } else {
    for (const hal::sim::SceneObject& object : s.objects()) {
      const hal::sim::ObjectTruth& t = object.truth;
      std::printf("%s (w %.3f d %.3f h %.3f m) at (%.3f, %.3f) yaw %.2f rad\n",
                  std::string(hal::sim::to_string(t.kind)).c_str(), t.width_m, t.depth_m, t.height_m,
                  t.X_WO.translation().x(), t.X_WO.translation().y(), yaw_of(t));
    }
    std::printf("camera at (%.3f, %.3f, %.3f)\n", X_WC->translation().x(), X_WC->translation().y(),
                X_WC->translation().z());
    std::printf("%dx%d frame, %zu finite points, rendered in %.1f ms%s%s\n", frame.width, frame.height, finite,
                render_ms, o.out.empty() ? "" : ", written to ", o.out.c_str());
  }
  return 0;
}

int run_info(const std::string& file, bool as_json) {
  auto cloud = hal::load_pcd(file);
  if (!cloud.ok()) return app::report_error("camera info", cloud.status(), as_json);
  std::size_t finite = 0;
  Eigen::AlignedBox3f bounds;
  for (const auto& p : cloud->points) {
    if (!p.allFinite()) continue;
    ++finite;
    bounds.extend(p);
  }
  const lib::Isometry3& vp = cloud->viewpoint;
  if (as_json) {
    json doc = {{"status", "ok"},
                {"file", file},
                {"points", cloud->points.size()},
                {"finite_points", finite},
                {"width", cloud->width},
                {"height", cloud->height},
                {"organized", cloud->organized()},
                {"colour", !cloud->rgb.empty()},
                {"viewpoint", pose_json(vp)}};
    if (finite > 0) {
      doc["bounds_min_m"] = vector_json(bounds.min().cast<double>());
      doc["bounds_max_m"] = vector_json(bounds.max().cast<double>());
    }
    app::print_json(doc);
    return 0;
  }
  const Eigen::Quaterniond q(vp.linear());
  std::printf("%s: %zu points (%zu finite), %dx%d %s, %s\n", file.c_str(), cloud->points.size(), finite, cloud->width,
              cloud->height, cloud->organized() ? "organized" : "unorganized",
              cloud->rgb.empty() ? "no colour" : "rgb");
  std::printf("viewpoint: position (%.4f, %.4f, %.4f) m, orientation xyzw (%.4f, %.4f, %.4f, %.4f)\n",
              vp.translation().x(), vp.translation().y(), vp.translation().z(), q.x(), q.y(), q.z(), q.w());
  if (finite > 0) {
    std::printf("bounds: (%.3f, %.3f, %.3f) .. (%.3f, %.3f, %.3f) m\n", bounds.min().x(), bounds.min().y(),
                bounds.min().z(), bounds.max().x(), bounds.max().y(), bounds.max().z());
  }
  return 0;
}

struct GrabOptions {
  std::string uri;
  int frames = 1;
  std::string out;
  bool json = false;
};

// Frames before the last let the sensor's auto exposure settle; the last one is written in C
// (VIEWPOINT identity: the sensor is the origin).
int run_grab(const GrabOptions& o) {
  constexpr std::string_view kCommand = "camera grab";
  hal::OpenNi2XtionConfig config;
  config.device_uri = o.uri;
  hal::OpenNi2Xtion camera(config);
  if (auto st = camera.configure(); !st.ok()) return app::report_error(kCommand, st, o.json);
  hal::CameraFrame frame;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < o.frames; ++i) {
    if (auto st = camera.read(frame); !st.ok()) return app::report_error(kCommand, st, o.json);
  }
  const double period_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / o.frames;
  std::size_t finite = 0;
  for (const auto& p : frame.points_C) finite += p.allFinite() ? 1 : 0;
  if (!o.out.empty()) {
    if (auto st = hal::save_pcd(o.out, frame.points_C, {}, frame.width, frame.height, lib::Isometry3::Identity());
        !st.ok()) {
      return app::report_error(kCommand, st, o.json);
    }
  }
  const hal::CameraIntrinsics k = camera.intrinsics();
  if (o.json) {
    app::print_json({{"status", "ok"},
                     {"file", o.out.empty() ? json(nullptr) : json(o.out)},
                     {"frames", o.frames},
                     {"mean_frame_period_ms", period_ms},
                     {"points", {{"width", frame.width}, {"height", frame.height}, {"finite", finite}}},
                     {"intrinsics", {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}}});
  } else {
    std::printf("%d frame(s) of %dx%d, %.1f ms apart; last: %zu finite points%s%s\n", o.frames, frame.width,
                frame.height, period_ms, finite, o.out.empty() ? "" : ", written to ", o.out.c_str());
  }
  return 0;
}

const cgrasp::app::CommandRegistration kCamera{
    "camera", [](CLI::App& root) {
      auto* cmd = root.add_subcommand(
          "camera", "Depth sources: render simulated Xtion frames, grab real ones, inspect PCD files");
      cmd->require_subcommand(1);

      auto render = std::make_shared<RenderOptions>();
      auto* r = cmd->add_subcommand("render", "Render a simulated Xtion frame (640x480, noise, ground truth) to a PCD");
      r->add_option("--scene", render->scene,
                    "Named scene: default, cylinder, box, sphere, bottle, mug, wine_glass, drill");
      r->add_option(
          "--kind", render->kind,
          "Random scene of this kind (sizes and pose drawn from --seed), or clutter: 3 to 6 objects of random kinds");
      r->add_option("--seed", render->seed, "Seed of the random scene and of the depth noise")
          ->check(cgrasp::app::integer_in(0, cgrasp::app::kMaxSeed))
          ->capture_default_str();
      r->add_option("--out", render->out, "Write the frame as an organized binary PCD (VIEWPOINT = camera pose)");
      r->add_option("--frame", render->frame, "Frame of the written points: world (VIEWPOINT = X_WC) or camera")
          ->capture_default_str();
      r->add_option("--distance", render->distance_m, "Camera distance to the object centre, m")
          ->check(cgrasp::app::number_in(0.05, 100.0))
          ->capture_default_str();
      r->add_option("--elevation-deg", render->elevation_deg, "Camera elevation above the table, degrees")
          ->check(cgrasp::app::number_in(-90.0, 90.0))
          ->capture_default_str();
      r->add_option("--azimuth-deg", render->azimuth_deg,
                    "Camera azimuth about the object from +x, degrees (180: robot side)")
          ->check(cgrasp::app::number_in(-360.0, 360.0))
          ->capture_default_str();
      r->add_option("--noise", render->noise_per_m, "Depth noise coefficient k in sigma_z = k z^2, 1/m (0: exact)")
          ->check(cgrasp::app::number_in(0.0, 1.0))
          ->capture_default_str();
      r->add_flag("--json", render->json, "Print the result (with the ground truth) as JSON on stdout");
      r->callback([render] { cgrasp::app::set_exit_code(run_render(*render)); });

      auto file = std::make_shared<std::string>();
      auto info_json = std::make_shared<bool>(false);
      auto* i = cmd->add_subcommand("info", "Summarise a PCD file: points, finite points, organization, viewpoint");
      i->add_option("file", *file, "PCD file")->required();
      i->add_flag("--json", *info_json, "Print as JSON on stdout");
      i->callback([file, info_json] { cgrasp::app::set_exit_code(run_info(*file, *info_json)); });

      auto grab = std::make_shared<GrabOptions>();
      auto* g = cmd->add_subcommand("grab", "Read frames from a real Xtion (OpenNI2) and write the last as a PCD in C");
      g->add_option("--uri", grab->uri, "OpenNI2 device URI (default: the first device found)");
      g->add_option("--frames", grab->frames, "Frames to read; the last one is kept")
          ->check(cgrasp::app::integer_in(1, 100000))
          ->capture_default_str();
      g->add_option("--out", grab->out, "Write the frame as an organized binary PCD (VIEWPOINT identity)");
      g->add_flag("--json", grab->json, "Print the result as JSON on stdout");
      g->callback([grab] { cgrasp::app::set_exit_code(run_grab(*grab)); });
    }};

}  // namespace
