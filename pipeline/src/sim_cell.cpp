#include "cgrasp/pipeline/sim_cell.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "cgrasp/firmware_bridge/gripper_cosim.hpp"
#include "cgrasp/grasp/grasp_config.hpp"
#include "cgrasp/grasp/gripper_description.hpp"
#include "cgrasp/hal/camera/pcd_replay.hpp"
#include "cgrasp/hal/camera/simulated_xtion.hpp"
#include "cgrasp/hal/sim/ur_sim_controller.hpp"
#include "cgrasp/hal/ur/ur_rtde_arm.hpp"
#include "cgrasp/lib/log.hpp"
#include "cgrasp/pipeline/capture_placement.hpp"

namespace cgrasp::pipeline {
namespace {

using lib::ErrorCode;
using lib::Status;

// Surface samples per true object for what the simulated fingers meet (one per 0.7 mm^2 of a
// 6 x 12 cm cylinder).
constexpr std::size_t kFingerSurfaceSamples = 40000;

// Farthest a replayed cloud's centroid may lie from its sensor: a depth camera sees a few metres.
constexpr double kMaxCloudCentroidRangeM = 100.0;

// A capture whose points lie far beyond any depth camera's range (1e30 m) is named by its file
// and coordinates before anything places or integrates it.
Status check_capture_range(const hal::PcdCloud& cloud, const std::filesystem::path& file) {
  lib::Vector3 sum = lib::Vector3::Zero();
  std::size_t n = 0;
  for (const Eigen::Vector3f& p : cloud.points) {
    if (!p.allFinite()) continue;
    sum += p.cast<double>();
    ++n;
  }
  if (n == 0) return Status::ok_status();  // the placement names an empty capture
  const lib::Vector3 centroid = sum / static_cast<double>(n);
  if (centroid.norm() <= kMaxCloudCentroidRangeM) return Status::ok_status();
  return lib::make_error(ErrorCode::kInvalidArgument,
                         "%s: the cloud's centroid (%g, %g, %g) m lies beyond %g m of its camera (not a depth image?)",
                         file.c_str(), centroid.x(), centroid.y(), centroid.z(), kMaxCloudCentroidRangeM);
}

}  // namespace

FingerContact contact_between_fingers(std::span<const std::vector<Eigen::Vector3f>> surfaces_W,
                                      const lib::Isometry3& X_WG, double hand_width_m, double depth_m) {
  const lib::Isometry3 X_GW = X_WG.inverse();
  double y_min = std::numeric_limits<double>::infinity();
  double y_max = -std::numeric_limits<double>::infinity();
  double nearest_m = std::numeric_limits<double>::infinity();
  FingerContact contact;
  for (std::size_t i = 0; i < surfaces_W.size(); ++i) {
    bool met = false;
    for (const Eigen::Vector3f& p : surfaces_W[i]) {
      const lib::Vector3 p_G = X_GW * p.cast<double>();
      if (std::abs(p_G.x()) > 0.5 * hand_width_m || std::abs(p_G.z()) > depth_m || std::abs(p_G.y()) > depth_m)
        continue;
      met = true;
      y_min = std::min(y_min, p_G.y());
      y_max = std::max(y_max, p_G.y());
      if (p_G.norm() < nearest_m) {
        nearest_m = p_G.norm();
        contact.object = static_cast<int>(i);
      }
    }
    contact.objects_met += met;
  }
  contact.width_m = y_max > y_min ? y_max - y_min : 0.0;
  return contact;
}

struct SimCell::Impl {
  SimCellConfig config;
  std::optional<hal::sim::Scene> scene;
  std::unique_ptr<hal::DepthCamera> camera;
  hal::CameraFrame frame{hal::kVgaFramePoints};
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
  std::optional<CapturePlacement> placement;  // a replayed capture's place in the cell
  std::unique_ptr<world::WorldModel> world;
  grasp::GraspConfig grasp_config;
  std::unique_ptr<grasp::GraspPlanner> grasp;
  std::optional<motion::RobotModel> robot;
  std::optional<motion::CollisionModel> collision_model;
  std::unique_ptr<hal::sim::UrSimController> ur_sim;
  std::unique_ptr<hal::ur::UrRtdeArm> arm;
  std::unique_ptr<hal::control::CyclicExecutor> executor;
  std::unique_ptr<firmware_bridge::GripperCoSim> gripper;
  std::string candump_path;
  lib::TimePoint gripper_clock{};
  std::vector<std::vector<Eigen::Vector3f>> surfaces_W;  // a synthetic scene's objects', for the fingers
  FingerContact contact;
  bool cut_gripper_power = false;
  std::optional<std::chrono::milliseconds> rtde_drop_delay;
  std::thread rtde_dropper;
  std::unique_ptr<PickPipeline> pipeline;

  ~Impl() {
    if (rtde_dropper.joinable()) rtde_dropper.join();
    if (arm) {
      if (arm->state() == hal::LifecycleState::kActive) (void)arm->deactivate();
      arm->disconnect();
    }
    if (ur_sim) ur_sim->stop();
  }

  // A replayed capture's place in the cell (capture_placement.hpp). Under
  // kOccupiedInWorkspace, unknown space counts as occupied only over the part of the workspace
  // box the capture looked at (its points' x-y bounds, up to its objects' top): beyond them the
  // capture tells nothing, and the cell holds nothing else. The shadow policy needs no crop.
  Status place_replayed_capture(const CellInput& input) {
    if (!input.cloud_file) return Status::ok_status();
    auto cloud = hal::load_pcd(*input.cloud_file);
    if (!cloud.ok()) return cloud.status();
    CGRASP_RETURN_IF_ERROR(check_capture_range(*cloud, *input.cloud_file));
    const double azimuth_rad = config.camera_mount ? config.camera_mount->azimuth_rad : M_PI;
    auto placed = place_capture(*cloud, grasp_config, config.cloud_target_W, azimuth_rad);
    if (!placed.ok()) {
      return lib::make_error(placed.status().code(), "%s: %.*s", input.cloud_file->c_str(),
                             static_cast<int>(placed.status().message().size()), placed.status().message().data());
    }
    placement = *placed;
    if (placement->sensor_estimated) {
      const lib::Vector3& p = placement->p_sensor_F;
      CGRASP_LOG_WARN("sim_cell",
                      "%s: %s, not its sensor; using an estimated sensor at (%.3f, %.3f, %.3f) in the file's frame",
                      input.cloud_file->c_str(), placement->why_not_sensor.c_str(), p.x(), p.y(), p.z());
    }
    world::WorldConfig& w = config.world;
    if (w.unknown_policy == world::UnknownPolicy::kOccupiedInShadows) {
      CGRASP_LOG_INFO("sim_cell", "%s: unknown space counts as occupied within %.2f m behind what it saw",
                      input.cloud_file->c_str(), w.shadow_depth_m);
      return Status::ok_status();
    }
    if (w.unknown_policy == world::UnknownPolicy::kFree) return Status::ok_status();
    lib::Vector3 lo = lib::Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Eigen::Vector3f& p : cloud->points) {
      if (!p.allFinite()) continue;
      const lib::Vector3 p_W = placement->X_WF * p.cast<double>();
      lo = lo.cwiseMin(p_W);
      hi = hi.cwiseMax(p_W);
    }
    for (int axis = 0; axis < 2; ++axis) {
      w.workspace_min_W(axis) = std::max(w.workspace_min_W(axis), lo(axis));
      w.workspace_max_W(axis) = std::min(w.workspace_max_W(axis), hi(axis));
    }
    // Seen from above its objects, a capture hides nothing higher than them: unknown space
    // counts as occupied up to one map cell above their top (the cell of a point at the top).
    w.workspace_max_W.z() = std::min(w.workspace_max_W.z(), placement->objects_top_W_m + w.resolution_m);
    if ((w.workspace_min_W.array() >= w.workspace_max_W.array()).any()) {
      return lib::make_error(ErrorCode::kInvalidArgument, "sim_cell: %s, placed, lies outside the cell's workspace box",
                             input.cloud_file->c_str());
    }
    CGRASP_LOG_INFO(
        "sim_cell",
        "%s: unknown space counts as occupied over x %.2f..%.2f, y %.2f..%.2f, z %.2f..%.2f m (what it saw)",
        input.cloud_file->c_str(), w.workspace_min_W.x(), w.workspace_max_W.x(), w.workspace_min_W.y(),
        w.workspace_max_W.y(), w.workspace_min_W.z(), w.workspace_max_W.z());
    return Status::ok_status();
  }

  Status build_camera(const CellInput& input) {
    if (input.cloud_file) {
      X_WC = placement->X_WC();
      hal::PcdReplayConfig replay;
      replay.files = {*input.cloud_file};
      replay.X_WC = X_WC;
      replay.X_CF = placement->X_CF();
      camera = std::make_unique<hal::PcdReplay>(replay);
    } else {
      if (int(input.kind.has_value()) + int(input.clutter.has_value()) + int(input.object.has_value()) > 1) {
        return Status(ErrorCode::kInvalidArgument,
                      "sim_cell: a scene is of one object kind, a clutter or one object's truth, not several");
      }
      auto s = input.object    ? hal::sim::build_scene(*input.object)
               : input.clutter ? hal::sim::make_clutter_scene(input.seed, *input.clutter)
               : input.kind    ? hal::sim::make_scene(*input.kind, input.seed)
                               : hal::sim::make_named_scene(input.scene_name);
      if (!s.ok()) return s.status();
      scene.emplace(std::move(s).value());
      for (const hal::sim::SceneObject& object : scene->objects()) {
        object.sample_surface(kFingerSurfaceSamples, 7, surfaces_W.emplace_back());
      }
      hal::SimulatedXtionConfig xtion;
      if (config.camera_mount) {
        const SimCellConfig::CameraMount& mount = *config.camera_mount;
        auto mounted = hal::orbit_camera(mount.target_W, mount.distance_m, mount.elevation_rad, mount.azimuth_rad);
        if (!mounted.ok()) return mounted.status();
        xtion.X_WC = *mounted;
      } else {
        xtion.X_WC = hal::default_camera_pose(*scene);
      }
      xtion.seed = config.camera_seed;
      X_WC = xtion.X_WC;
      camera = std::make_unique<hal::SimulatedXtion>(*scene, xtion);
    }
    return camera->configure();
  }

  Status build_modules(const CellInput& input) {
    auto gc = grasp::load_grasp_config(config.grasp_config_file);
    if (!gc.ok()) return gc.status();
    grasp_config = *gc;
    auto gripper_description = grasp::load_gripper(config.gripper_file);
    if (!gripper_description.ok()) return gripper_description.status();
    grasp_config.gripper = *gripper_description;
    auto g = grasp::GraspPlanner::create(grasp_config);
    if (!g.ok()) return g.status();
    grasp = std::move(g).value();
    CGRASP_RETURN_IF_ERROR(place_replayed_capture(input));
    auto w = world::WorldModel::create(config.world);
    if (!w.ok()) return w.status();
    world = std::move(w).value();
    auto r = motion::RobotModel::from_yaml(config.robot_file);
    if (!r.ok()) return r.status();
    robot.emplace(std::move(r).value());
    robot->set_base_mount(config.X_WB);
    const motion::JointLimits& limits = robot->limits();
    for (int i = 0; i < motion::kNumJoints; ++i) {
      if (!(config.home_q_rad[i] >= limits.position_min_rad[i] && config.home_q_rad[i] <= limits.position_max_rad[i])) {
        return lib::make_error(ErrorCode::kOutOfRange, "cell: home_q_rad[%d] %g rad lies outside %s's limits [%g, %g]",
                               i, config.home_q_rad[i], config.robot_file.filename().c_str(),
                               limits.position_min_rad[i], limits.position_max_rad[i]);
      }
    }
    auto cm = motion::CollisionModel::from_yaml(config.robot_file);
    if (!cm.ok()) return cm.status();
    collision_model.emplace(std::move(cm).value());
    return Status::ok_status();
  }

  Status build_devices() {
    hal::sim::UrSimConfig sim;
    sim.control_rate_hz = config.control_rate_hz;
    sim.q0_rad = config.home_q_rad;
    auto s = hal::sim::UrSimController::start(sim);
    if (!s.ok()) return s.status();
    ur_sim = std::move(s).value();
    hal::ur::UrRtdeConfig backend = ur_sim->backend_config();
    backend.connection_timeout_cycles = config.rtde_timeout_cycles;
    // The guard refuses what the robot description's limits refuse; the simulated controller
    // keeps the hardware's own limits, as a real robot would.
    backend.limits = robot->limits();
    // The robot-side keepalive must outlast the link timeout, or the program stops first.
    backend.servo.keepalive_cycles = std::max(backend.servo.keepalive_cycles, 2 * config.rtde_timeout_cycles);
    arm = std::make_unique<hal::ur::UrRtdeArm>(backend);
    CGRASP_RETURN_IF_ERROR(arm->configure());
    hal::control::ExecutorConfig executor_config;
    executor_config.rate_hz = config.control_rate_hz;
    executor = std::make_unique<hal::control::CyclicExecutor>(executor_config);

    firmware_bridge::GripperCoSimConfig cosim;
    cosim.candump_path = candump_path.empty() ? nullptr : candump_path.c_str();
    gripper = std::make_unique<firmware_bridge::GripperCoSim>(cosim);
    CGRASP_RETURN_IF_ERROR(gripper->start());
    // Boot-up, NMT start and the CiA 402 enable sequence run on bus time.
    return gripper->run_until([this] { return gripper->driver().status().ready; }, 2'000'000);
  }

  // Steps the co-simulation by dt_us of bus time, sleeping so that bus time follows wall time.
  Status step_gripper(std::uint32_t dt_us) {
    const lib::TimePoint now = lib::SteadyClock::now();
    if (gripper_clock < now - std::chrono::milliseconds(50)) gripper_clock = now;  // resync after a pause
    gripper_clock += std::chrono::microseconds(dt_us);
    std::this_thread::sleep_until(gripper_clock);
    return gripper->step(dt_us);
  }
};

SimCell::SimCell(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SimCell::~SimCell() = default;

lib::Result<std::unique_ptr<SimCell>> SimCell::create(const SimCellConfig& config, const CellInput& input,
                                                      const std::filesystem::path& candump_file) {
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  impl->candump_path = candump_file.string();
  CGRASP_RETURN_IF_ERROR(impl->build_modules(input));  // places a replayed capture
  CGRASP_RETURN_IF_ERROR(impl->build_camera(input));
  CGRASP_RETURN_IF_ERROR(impl->build_devices());

  Impl* m = impl.get();
  PickParts parts;
  parts.camera = m->camera.get();
  parts.frame = &m->frame;
  parts.X_WC = m->X_WC;
  parts.world = m->world.get();
  parts.grasp = m->grasp.get();
  parts.robot = &*m->robot;
  parts.collision_model = &*m->collision_model;
  parts.collision_objects = config.collision_objects;
  parts.planner = config.planner;
  parts.arm = m->arm.get();
  parts.executor = m->executor.get();
  parts.gripper = &m->gripper->driver();
  parts.step_gripper = [m](std::uint32_t dt_us) { return m->step_gripper(dt_us); };
  parts.on_grasp_chosen = [m](const lib::Isometry3& X_WG, const grasp::Grasp& g) {
    if (m->scene) {
      m->contact =
          contact_between_fingers(m->surfaces_W, X_WG, m->grasp_config.gripper.width_m, m->grasp_config.gripper.r1_m);
    } else {
      m->contact = FingerContact{g.width_m, -1, 0};
    }
    m->gripper->node().model().set_object_width(m->contact.width_m);
    if (m->cut_gripper_power) m->gripper->set_node_powered(false);
    m->cut_gripper_power = false;
    if (m->rtde_drop_delay) {
      if (m->rtde_dropper.joinable()) m->rtde_dropper.join();
      m->rtde_dropper = std::thread([sim = m->ur_sim.get(), delay = *m->rtde_drop_delay] {
        std::this_thread::sleep_for(delay);
        sim->drop_rtde_connections();
      });
      m->rtde_drop_delay.reset();
    }
  };
  auto pipeline = PickPipeline::create(config.pick, std::move(parts));
  if (!pipeline.ok()) return pipeline.status();
  m->pipeline = std::move(pipeline).value();
  return std::unique_ptr<SimCell>(new SimCell(std::move(impl)));
}

PickPipeline& SimCell::pipeline() noexcept { return *impl_->pipeline; }
hal::Arm& SimCell::arm() noexcept { return *impl_->arm; }
const hal::sim::Scene* SimCell::scene() const noexcept { return impl_->scene ? &*impl_->scene : nullptr; }
const world::WorldModel& SimCell::world() const noexcept { return *impl_->world; }
const grasp::GraspPlanner& SimCell::grasp_planner() const noexcept { return *impl_->grasp; }
const hal::CameraFrame& SimCell::frame() const noexcept { return impl_->frame; }
const lib::Isometry3& SimCell::X_WC() const noexcept { return impl_->X_WC; }
const std::optional<CapturePlacement>& SimCell::capture_placement() const noexcept { return impl_->placement; }
const grasp::GripperDescription& SimCell::gripper() const noexcept { return impl_->grasp_config.gripper; }
double SimCell::simulated_object_width_m() const noexcept { return impl_->contact.width_m; }
int SimCell::held_object() const noexcept { return impl_->contact.object; }
std::size_t SimCell::objects_between_fingers() const noexcept { return impl_->contact.objects_met; }
void SimCell::cut_gripper_power_at_grasp() noexcept { impl_->cut_gripper_power = true; }
void SimCell::drop_rtde_after_grasp(std::chrono::milliseconds delay) noexcept { impl_->rtde_drop_delay = delay; }

}  // namespace cgrasp::pipeline
