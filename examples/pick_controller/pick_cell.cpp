#include "pick_cell.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <numbers>
#include <optional>
#include <thread>

#include "cgrasp/firmware_bridge/firmware/gripper_node.hpp"
#include "cgrasp/firmware_bridge/firmware/node_host.hpp"
#include "cgrasp/firmware_bridge/gripper_driver.hpp"
#include "cgrasp/grasp/grasp_config.hpp"
#include "cgrasp/grasp/grasp_planner.hpp"
#include "cgrasp/grasp/gripper_description.hpp"
#include "cgrasp/hal/camera/sim_scene.hpp"
#include "cgrasp/hal/camera/simulated_xtion.hpp"
#include "cgrasp/hal/can/virtual_can_bus.hpp"
#include "cgrasp/hal/control/cyclic_executor.hpp"
#include "cgrasp/lib/config.hpp"
#include "cgrasp/motion/collision_model.hpp"
#include "cgrasp/motion/robot_model.hpp"
#include "cgrasp/world/world_model.hpp"

namespace pick_controller {

namespace lib = cgrasp::lib;
namespace hal = cgrasp::hal;
namespace fw = cgrasp::firmware_bridge;
using lib::ErrorCode;
using lib::Status;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Bus time the gripper gets to boot, pass its CiA 302-2 check and enable (CiA 402).
constexpr std::uint64_t kGripperBootTimeoutUs = 2'000'000;

std::filesystem::path resolve(const std::filesystem::path& data_dir, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute() ? p : (data_dir / p).lexically_normal();
}

}  // namespace

lib::Result<PickCellConfig> load_pick_cell_config(const std::filesystem::path& file,
                                                  const std::filesystem::path& data_dir) {
  auto reader = lib::ConfigReader::from_file(file);
  if (!reader.ok()) return reader.status();
  PickCellConfig c;
  std::string robot_file, grasp_file, gripper_file, planner = c.planner.planner;
  lib::Vector3 base_xyz = lib::Vector3::Zero();
  double base_yaw_rad = 0.0;
  int node_id = c.gripper_node_id;
  int heartbeat_ms = c.gripper_heartbeat_ms;
  int rtde_port = c.rtde_port, script_port = c.script_port;
  Status nested;
  reader->required("robot_file", robot_file)
      .required("grasp_config_file", grasp_file)
      .required("gripper_file", gripper_file)
      .optional_in("robot_base_xyz_m", base_xyz, -100.0, 100.0)
      .optional_in("robot_base_yaw_rad", base_yaw_rad, -kTwoPi, kTwoPi)
      .section("arm",
               [&](lib::ConfigReader& s) {
                 s.required("address", c.arm_address)
                     .optional_in("rtde_port", rtde_port, 1, 65535)
                     .optional_in("script_port", script_port, 1, 65535)
                     .optional("control_rate_hz", c.control_rate_hz)
                     .check(c.control_rate_hz == 125.0 || c.control_rate_hz == 500.0, "control_rate_hz",
                            "must be 125 or 500")
                     .optional_in("rtde_timeout_cycles", c.rtde_timeout_cycles, 1, 1000);
               })
      .section("gripper",
               [&](lib::ConfigReader& s) {
                 s.optional_in("node_id", node_id, 1, 127).optional_in("heartbeat_ms", heartbeat_ms, 10, 10000);
               })
      .section("camera",
               [&](lib::ConfigReader& s) {
                 s.optional("scene", c.scene)
                     .optional("seed", c.camera_seed)
                     .required_in("target_W", c.camera_target_W, -100.0, 100.0)
                     .optional_in("distance_m", c.camera_distance_m, 0.05, 20.0)
                     .optional_in("elevation_rad", c.camera_elevation_rad, -kTwoPi, kTwoPi)
                     .optional_in("azimuth_rad", c.camera_azimuth_rad, -kTwoPi, kTwoPi);
               })
      .section(
          "planner",
          [&](lib::ConfigReader& s) {
            s.optional("name", planner)
                .optional_in("motion_resolution_rad", c.planner.motion_resolution_rad, 1e-4, 1.0)
                .optional_in("max_states", c.planner.max_states, std::size_t{1}, std::size_t{1} << 26);
          },
          false)
      .section("world", [&](lib::ConfigReader& s) { nested = cgrasp::world::read_world_config(s, c.world); })
      .section("pick", [&](lib::ConfigReader& s) {
        if (nested.ok()) nested = cgrasp::pipeline::read_pick_config(s, c.pick);
      });
  CGRASP_RETURN_IF_ERROR(reader->finish());
  CGRASP_RETURN_IF_ERROR(nested);
  c.robot_file = resolve(data_dir, robot_file);
  c.grasp_config_file = resolve(data_dir, grasp_file);
  c.gripper_file = resolve(data_dir, gripper_file);
  c.X_WB = Eigen::Translation3d(base_xyz) * Eigen::AngleAxisd(base_yaw_rad, lib::Vector3::UnitZ());
  c.rtde_port = static_cast<std::uint16_t>(rtde_port);
  c.script_port = static_cast<std::uint16_t>(script_port);
  c.gripper_node_id = static_cast<std::uint8_t>(node_id);
  c.gripper_heartbeat_ms = static_cast<std::uint16_t>(heartbeat_ms);
  c.planner.planner = planner;
  return c;
}

struct PickCell::Parts {
  PickCellConfig config;
  // Runtime.
  std::unique_ptr<cgrasp::world::WorldModel> world;
  std::unique_ptr<cgrasp::grasp::GraspPlanner> grasp;
  std::optional<cgrasp::motion::RobotModel> robot;
  std::optional<cgrasp::motion::CollisionModel> collision_model;
  std::unique_ptr<hal::ur::UrRtdeArm> arm;
  std::unique_ptr<hal::control::CyclicExecutor> executor;
  hal::can::VirtualCanBus bus{hal::can::VirtualCanBusOptions{}};  // on a robot: hal::can::SocketCanBus
  std::unique_ptr<hal::can::VirtualCanEndpoint> driver_endpoint;
  std::unique_ptr<fw::GripperDriver> gripper;
  // Stand-ins.
  std::unique_ptr<hal::SimulatedXtion> camera;
  hal::CameraFrame frame{640 * 480};
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
  std::unique_ptr<hal::can::VirtualCanEndpoint> node_endpoint;
  std::unique_ptr<fw::firmware::CanBusPort> node_port;
  std::unique_ptr<fw::firmware::GripperNode> node;
  std::unique_ptr<fw::firmware::NodeHost> node_host;
  lib::TimePoint gripper_clock{};
  // Last, so that it goes first: it points at every part above.
  std::unique_ptr<cgrasp::pipeline::PickPipeline> pipeline;

  ~Parts() {
    if (arm) {
      if (arm->state() == hal::LifecycleState::kActive && !arm->deactivate().ok()) {
        std::fprintf(stderr, "pick_controller: stopping the arm: %s\n", arm->last_error().to_string().c_str());
      }
      arm->disconnect();
    }
    if (gripper && gripper->state() == hal::LifecycleState::kActive && !gripper->deactivate().ok()) {
      std::fprintf(stderr, "pick_controller: the gripper driver did not deactivate\n");
    }
  }

  Status build_models() {
    auto grasp_config = cgrasp::grasp::load_grasp_config(config.grasp_config_file);
    if (!grasp_config.ok()) return grasp_config.status();
    auto gripper_description = cgrasp::grasp::load_gripper(config.gripper_file);
    if (!gripper_description.ok()) return gripper_description.status();
    grasp_config->gripper = *gripper_description;
    auto g = cgrasp::grasp::GraspPlanner::create(*grasp_config);
    if (!g.ok()) return g.status();
    grasp = std::move(g).value();
    auto w = cgrasp::world::WorldModel::create(config.world);
    if (!w.ok()) return w.status();
    world = std::move(w).value();
    auto r = cgrasp::motion::RobotModel::from_yaml(config.robot_file);
    if (!r.ok()) return r.status();
    robot.emplace(std::move(r).value());
    robot->set_base_mount(config.X_WB);
    auto cm = cgrasp::motion::CollisionModel::from_yaml(config.robot_file);
    if (!cm.ok()) return cm.status();
    collision_model.emplace(std::move(cm).value());
    return Status::ok_status();
  }

  Status build_camera() {
    auto scene = hal::sim::make_named_scene(config.scene);
    if (!scene.ok()) return scene.status();
    hal::SimulatedXtionConfig xtion;
    auto mount = hal::orbit_camera(config.camera_target_W, config.camera_distance_m, config.camera_elevation_rad,
                                   config.camera_azimuth_rad);
    if (!mount.ok()) return mount.status();
    xtion.X_WC = *mount;
    xtion.seed = config.camera_seed;
    X_WC = xtion.X_WC;
    camera = std::make_unique<hal::SimulatedXtion>(std::move(scene).value(), xtion);
    return camera->configure();
  }

  // The arm's limit guard holds the robot description's limits (the pipeline checks it).
  Status build_arm() {
    hal::ur::UrRtdeConfig backend;
    backend.robot_address = config.arm_address;
    backend.rtde_port = config.rtde_port;
    backend.script_port = config.script_port;
    backend.frequency_hz = config.control_rate_hz;
    backend.connection_timeout_cycles = config.rtde_timeout_cycles;
    backend.limits = robot->limits();
    // The robot-side keepalive must outlast the link timeout, or the program stops first.
    backend.servo.keepalive_cycles = std::max(backend.servo.keepalive_cycles, 2 * config.rtde_timeout_cycles);
    arm = std::make_unique<hal::ur::UrRtdeArm>(backend);
    CGRASP_RETURN_IF_ERROR(arm->configure());
    hal::control::ExecutorConfig executor_config;
    executor_config.rate_hz = config.control_rate_hz;
    executor = std::make_unique<hal::control::CyclicExecutor>(executor_config);
    return Status::ok_status();
  }

  // The driver and the firmware node on one bus, each on its own endpoint; the driver
  // configures its endpoint's filters itself, the node's host sets the node's.
  Status build_gripper() {
    driver_endpoint = bus.endpoint();
    node_endpoint = bus.endpoint();
    if (!driver_endpoint || !node_endpoint)
      return Status(ErrorCode::kInternal, "gripper: no virtual CAN endpoint left");
    fw::firmware::GripperNodeConfig node_config;
    node_config.node_id = config.gripper_node_id;
    node_port = std::make_unique<fw::firmware::CanBusPort>(*node_endpoint);
    node = std::make_unique<fw::firmware::GripperNode>(node_config, *node_port);
    node_host = std::make_unique<fw::firmware::NodeHost>(*node_endpoint, *node);
    CGRASP_RETURN_IF_ERROR(node_endpoint->configure(fw::firmware::node_bus_options(config.gripper_node_id)));
    CGRASP_RETURN_IF_ERROR(node_endpoint->activate());
    node->start();
    fw::GripperDriverConfig driver_config;
    driver_config.node_id = config.gripper_node_id;
    driver_config.heartbeat_ms = config.gripper_heartbeat_ms;
    gripper = std::make_unique<fw::GripperDriver>(*driver_endpoint, driver_config);
    CGRASP_RETURN_IF_ERROR(gripper->configure());
    CGRASP_RETURN_IF_ERROR(gripper->activate());
    for (std::uint64_t t_us = 0; !gripper->status().ready; t_us += config.pick.gripper_step_us) {
      if (t_us > kGripperBootTimeoutUs) {
        return lib::make_error(ErrorCode::kTimeout, "gripper: node %d not ready after %g s (driver phase %.*s)",
                               config.gripper_node_id, 1e-6 * kGripperBootTimeoutUs,
                               static_cast<int>(fw::to_string(gripper->phase()).size()),
                               fw::to_string(gripper->phase()).data());
      }
      CGRASP_RETURN_IF_ERROR(step_gripper(config.pick.gripper_step_us));
    }
    return Status::ok_status();
  }

  // One step of bus time dt_us, paced to wall time: the node takes its frames and steps (the
  // stand-in's MCU loop), then the driver.
  Status step_gripper(std::uint32_t dt_us) {
    const lib::TimePoint now = lib::SteadyClock::now();
    if (gripper_clock < now - std::chrono::milliseconds(50)) gripper_clock = now;  // resync after a pause
    gripper_clock += std::chrono::microseconds(dt_us);
    std::this_thread::sleep_until(gripper_clock);
    CGRASP_RETURN_IF_ERROR(node_host->step(dt_us));
    return gripper->process(dt_us);
  }
};

PickCell::PickCell(std::unique_ptr<Parts> parts) : parts_(std::move(parts)) {}
PickCell::~PickCell() = default;

lib::Result<std::unique_ptr<PickCell>> PickCell::create(const PickCellConfig& config) {
  auto p = std::make_unique<Parts>();
  p->config = config;
  CGRASP_RETURN_IF_ERROR(p->build_models());
  CGRASP_RETURN_IF_ERROR(p->build_camera());
  CGRASP_RETURN_IF_ERROR(p->build_arm());
  CGRASP_RETURN_IF_ERROR(p->build_gripper());

  Parts* m = p.get();
  cgrasp::pipeline::PickParts parts;
  parts.camera = m->camera.get();
  parts.frame = &m->frame;
  parts.X_WC = m->X_WC;
  parts.world = m->world.get();
  parts.grasp = m->grasp.get();
  parts.robot = &*m->robot;
  parts.collision_model = &*m->collision_model;
  parts.planner = config.planner;
  parts.arm = m->arm.get();
  parts.executor = m->executor.get();
  parts.gripper = m->gripper.get();
  parts.step_gripper = [m](std::uint32_t dt_us) { return m->step_gripper(dt_us); };
  // Stand-in only: the simulated fingers stop on an object as wide as the grasp measured it.
  parts.on_grasp_chosen = [m](const lib::Isometry3&, const cgrasp::grasp::Grasp& g) {
    m->node->model().set_object_width(g.width_m);
  };
  auto pipeline = cgrasp::pipeline::PickPipeline::create(config.pick, std::move(parts));
  if (!pipeline.ok()) return pipeline.status();
  m->pipeline = std::move(pipeline).value();
  return std::unique_ptr<PickCell>(new PickCell(std::move(p)));
}

cgrasp::pipeline::PickPipeline& PickCell::pipeline() noexcept { return *parts_->pipeline; }
const hal::ur::UrRtdeArm& PickCell::arm() const noexcept { return *parts_->arm; }

}  // namespace pick_controller
