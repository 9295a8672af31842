#include "cgrasp/pipeline/pick_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/motion/grasp_motion.hpp"
#include "cgrasp/motion/time_parameterization.hpp"
#include "cgrasp/pipeline/arm_limits.hpp"
#include "map_contact.hpp"

namespace cgrasp::pipeline {
namespace {

using lib::ErrorCode;
using lib::Status;

double ms_to_s(double ms) { return ms / 1000.0; }

// How far from the planned grasp joints the arm may have stopped for the lift to start from
// where it is (the servo loop's tracking lag at the approach's end, milliradians).
constexpr double kMaxGraspOffsetRad = 0.02;

// Robot bodies as capsules in W for the world's self-filter: capsules as they are, boxes as
// the capsule along their longest edge that contains them.
std::vector<world::Capsule> robot_capsules_W(const motion::RobotModel& robot, const motion::CollisionModel& model,
                                             const motion::JointVector& q) {
  motion::LinkPoses X_WL;
  robot.link_poses(q, X_WL, robot.X_WB());
  std::vector<world::Capsule> capsules;
  capsules.reserve(model.bodies.size());
  for (const motion::CollisionBody& body : model.bodies) {
    const lib::Isometry3 X_WS = X_WL[static_cast<std::size_t>(body.link)] * body.X_LS;
    world::Capsule c;
    if (body.shape == motion::CollisionBody::Shape::kCapsule) {
      c.a_W = X_WS * lib::Vector3(0, 0, -0.5 * body.length_m);
      c.b_W = X_WS * lib::Vector3(0, 0, 0.5 * body.length_m);
      c.radius_m = body.radius_m + model.padding_m;
    } else {
      Eigen::Index axis = 0;
      body.size_m.maxCoeff(&axis);
      lib::Vector3 half = 0.5 * body.size_m;
      lib::Vector3 along = lib::Vector3::Zero();
      along[axis] = half[axis];
      half[axis] = 0.0;
      c.a_W = X_WS * (-along);
      c.b_W = X_WS * along;
      c.radius_m = half.norm() + model.padding_m;
    }
    capsules.push_back(c);
  }
  return capsules;
}

// The box of the object's points and of its unseen part (the grasp search's rays behind the
// silhouette, in C), grown by margin_m except downward: it stops at the object's lowest
// observed point, so the space under the object's foot (the table) is not the object's.
Eigen::AlignedBox3d shadow_box_W(std::span<const Eigen::Vector3f> object_W, std::span<const Eigen::Vector3f> unseen_C,
                                 const Eigen::Isometry3f& X_WC, double margin_m) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& p : object_W) box.extend(p.cast<double>());
  const double floor_z = box.min().z();
  for (const Eigen::Vector3f& p : unseen_C) box.extend((X_WC * p).cast<double>());
  box.min().array() -= margin_m;
  box.max().array() += margin_m;
  box.min().z() = std::max(box.min().z(), floor_z);
  return box;
}

motion::JointLimits scaled_limits(const motion::JointLimits& limits, const PickConfig& c) {
  motion::JointLimits l = limits;
  l.velocity_max_rad_s *= c.velocity_scaling;
  l.acceleration_max_rad_s2 *= c.acceleration_scaling;
  return l;
}

}  // namespace

struct PickPipeline::Impl {
  PickConfig config;
  PickParts parts;
  // The checker of the current pick (rebuilt once the map and the target are known); the
  // planner's validity and free-stretch functions read it through this member.
  std::optional<motion::CollisionChecker> checker;
  // The same map with the target left out: the approach, grasp and lift (grasp_motion.hpp).
  std::optional<motion::CollisionChecker> approach_checker;
  std::unique_ptr<motion::Planner> planner;
  // The planner's bound on how far an arm point moves between checked states, also used for
  // the approach and lift segments (m).
  double segment_step_m = 0.0;
  // The frame as the grasp search sees it: points outside the crop box set to NaN (same
  // layout, so an organized frame stays organized). Sized to the frame's capacity at create().
  std::vector<Eigen::Vector3f> grasp_points_C;
};

PickPipeline::PickPipeline(const PickConfig& config, PickParts parts) : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  impl_->parts = std::move(parts);
}

PickPipeline::~PickPipeline() = default;

lib::Result<std::unique_ptr<PickPipeline>> PickPipeline::create(const PickConfig& config, PickParts parts) {
  CGRASP_RETURN_IF_ERROR(validate(config));
  if (parts.camera == nullptr || parts.frame == nullptr || parts.world == nullptr || parts.grasp == nullptr ||
      parts.robot == nullptr || parts.collision_model == nullptr || parts.arm == nullptr ||
      parts.executor == nullptr || parts.gripper == nullptr || !parts.step_gripper) {
    return Status(ErrorCode::kInvalidArgument, "pick: every part (camera, frame, world, grasp, robot, collision "
                                               "model, arm, executor, gripper, step_gripper) must be given");
  }
  // One source of joint limits: the guard that checks the streamed targets holds the limits
  // the trajectories are parameterised within (arm_limits.hpp).
  CGRASP_RETURN_IF_ERROR(check_arm_limits(parts.arm->limits(), parts.robot->limits()));
  std::unique_ptr<PickPipeline> p(new PickPipeline(config, std::move(parts)));
  Impl* impl = p->impl_.get();
  impl->grasp_points_C.reserve(impl->parts.frame->capacity());
  // Motion steps scaled by the arm's sweep radii: a property of the arm, not of the map, so a
  // checker without a world gives them (same bound on point motion, fewer checks).
  auto bare = motion::CollisionChecker::create(*impl->parts.robot, *impl->parts.collision_model,
                                               std::shared_ptr<const world::OctreeCollisionView>{});
  if (!bare.ok()) return bare.status();
  motion::PlannerConfig planner_config = impl->parts.planner;
  planner_config.sweep_radius_m = bare->sweep_radius_m();
  impl->segment_step_m = planner_config.sweep_radius_m.norm() * planner_config.motion_resolution_rad;
  if (config.free_stretches) {
    // Certified free stretches (planner.hpp) from the transit checker's clearance grid, which
    // the plan stage builds for each map.
    planner_config.free_stretch = [impl](const motion::JointVector& q, const motion::JointVector& delta, double cap,
                                         double floor) {
      return impl->checker.has_value() ? impl->checker->free_stretch(q, delta, cap, floor) : -1.0;
    };
  }
  auto planner = motion::Planner::create(
      impl->parts.robot->limits(),
      [impl](const motion::JointVector& q) { return impl->checker.has_value() && impl->checker->is_valid(q); },
      planner_config);
  if (!planner.ok()) return planner.status();
  impl->planner = std::move(planner).value();
  return p;
}

PickReport PickPipeline::run(const StageRunner::ProgressCallback& on_stage_done,
                             const StageRunner::AllocationCounter& allocation_counter, RunMode mode) {
  Impl& m = *impl_;
  const PickConfig& c = m.config;
  PickParts& parts = m.parts;
  PickReport report;
  StageRunner runner(c.overrun_policy, on_stage_done, allocation_counter);
  const lib::Budget total(lib::Nanoseconds::max());

  hal::JointState arm_state;
  lib::Isometry3 X_WC = lib::Isometry3::Identity();
  motion::JointVector q_grasp = motion::JointVector::Zero();
  motion::JointVector q_lift = motion::JointVector::Zero();
  const motion::JointLimits limits = scaled_limits(parts.robot->limits(), c);
  const double period_s = parts.arm->period_s();

  // Each stage's outcome is kept in the runner's records, and a failed stage makes the later
  // ones skip, so the Status each run() returns is not needed here.
  (void)runner.run("perceive", c.budgets_ms.perceive, [&](const lib::Budget&) -> Status {
    CGRASP_RETURN_IF_ERROR(parts.camera->read(*parts.frame));
    report.frame_points = parts.frame->points_C.size();
    if (parts.frame->X_WC) {
      X_WC = *parts.frame->X_WC;
    } else if (parts.X_WC) {
      X_WC = *parts.X_WC;
    } else {
      return Status(ErrorCode::kFailedPrecondition, "the camera gives no pose and the cell configures none");
    }
    // The arm's joints at the frame, for the self-filter and the start of the plan.
    CGRASP_RETURN_IF_ERROR(parts.arm->read(arm_state));
    return Status();
  });

  (void)runner.run("integrate", c.budgets_ms.integrate, [&](const lib::Budget&) -> Status {
    const std::vector<world::Capsule> robot_W =
        robot_capsules_W(*parts.robot, *parts.collision_model, arm_state.q_rad);
    CGRASP_RETURN_IF_ERROR(parts.world->set_self_filter(robot_W));
    parts.world->clear_target();
    CGRASP_RETURN_IF_ERROR(parts.world->integrate(parts.frame->points_C, X_WC));
    report.integration = parts.world->last_stats();
    report.octree_bytes = parts.world->memory_usage_bytes();
    return Status();
  });

  // The grasp planner's ranked alternatives (best first), copied: its views last only until
  // its next plan().
  std::vector<grasp::Grasp> candidates;
  (void)runner.run("grasp", c.budgets_ms.grasp, [&](const lib::Budget& budget) -> Status {
    grasp::GraspInput in;
    in.points_F = parts.frame->points_C;
    if (c.grasp_crop_to_workspace) {
      // Only what lies in the workspace box (grown by the margin) can be the object to pick:
      // the floor, walls and the table beyond the box are not searched.
      const world::WorldConfig& w = parts.world->config();
      const Eigen::AlignedBox3f box((w.workspace_min_W.array() - c.grasp_crop_margin_m).cast<float>().matrix(),
                                    (w.workspace_max_W.array() + c.grasp_crop_margin_m).cast<float>().matrix());
      const Eigen::Isometry3f X_WCf = X_WC.cast<float>();
      const std::span<const Eigen::Vector3f> frame = parts.frame->points_C;
      m.grasp_points_C.resize(frame.size());  // within the capacity reserved at create()
      const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
      for (std::size_t i = 0; i < frame.size(); ++i) {
        m.grasp_points_C[i] = box.contains(X_WCf * frame[i]) ? frame[i] : nan;
      }
      in.points_F = m.grasp_points_C;
    }
    in.width = parts.frame->organized() ? parts.frame->width : 0;
    in.height = parts.frame->organized() ? parts.frame->height : 1;
    in.p_camera_F = parts.frame->p_CV;
    auto result = parts.grasp->plan(in, budget.deadline());
    if (!result.ok()) return result.status();
    candidates.assign(result->ranked.begin(), result->ranked.end());
    if (candidates.empty()) candidates.push_back(result->grasp);
    // The object's points in W: the collision view leaves them (and a margin) out, and the
    // never-observed part of the box around them and their unseen part (pick_config.hpp).
    std::vector<Eigen::Vector3f> object_W;
    object_W.reserve(result->object_F.size());
    const Eigen::Isometry3f X_WCf = X_WC.cast<float>();
    for (const Eigen::Vector3f& p : result->object_F) object_W.push_back(X_WCf * p);
    CGRASP_RETURN_IF_ERROR(parts.world->set_target_points(object_W, c.target_margin_m));
    if (c.target_shadow) {
      CGRASP_RETURN_IF_ERROR(parts.world->set_target_shadow_box(
          shadow_box_W(object_W, result->unseen_F, X_WCf, c.target_margin_m)));
    }
    report.grasp = *result;
    report.grasp->object_F = {};
    report.grasp->unseen_F = {};
    report.grasp->enveloped_F = {};
    report.grasp->ranked = {};
    report.grasps_ranked = candidates.size();
    for (const grasp::Grasp& g : candidates) report.ranked_X_WG.push_back(X_WC * g.X_FG);
    report.X_WG = X_WC * result->grasp.X_FG;
    report.X_WT = report.X_WG * c.X_GT;
    return Status();
  });

  (void)runner.run("plan", c.budgets_ms.plan, [&](const lib::Budget& budget) -> Status {
    // Two views of the map (grasp_motion.hpp): the transit treats the object and its shadow as
    // obstacles, the approach, grasp and lift leave them out.
    auto transit_view =
        std::make_shared<const world::OctreeCollisionView>(parts.world->collision_view(world::TargetInView::kObstacle));
    auto approach_view =
        std::make_shared<const world::OctreeCollisionView>(parts.world->collision_view(world::TargetInView::kLeftOut));
    auto transit = motion::CollisionChecker::create(*parts.robot, *parts.collision_model, transit_view);
    if (!transit.ok()) return transit.status();
    auto approach = motion::CollisionChecker::create(*parts.robot, *parts.collision_model, approach_view);
    if (!approach.ok()) return approach.status();
    m.checker.emplace(std::move(transit).value());
    m.approach_checker.emplace(std::move(approach).value());
    if (c.free_stretches) {
      // Only the planner's view: its motion validation is where the checks are (the approach
      // and lift are a few short segments).
      const lib::Budget clearance(lib::Nanoseconds::max());
      report.clearance_built = m.checker->build_clearance(c.clearance_cell_m, c.clearance_margin_m);
      report.clearance_ms = lib::to_ms(clearance.elapsed());
    }
    const motion::JointVector q_start = arm_state.q_rad;
    if (!m.checker->is_valid(q_start)) {
      return Status(ErrorCode::kFailedPrecondition, "the arm's measured joints are in collision with the map");
    }
    // Failure reasons say what a colliding body meets in that view's map (map_contact.hpp).
    const auto contact_in = [&](const world::OctreeCollisionView& view) {
      return [&parts, &view](const motion::JointVector& q, const motion::CheckResult& why) {
        return detail::describe(detail::map_contact(
            *parts.robot, parts.collision_model->bodies[static_cast<std::size_t>(why.body)], q, *parts.world, view));
      };
    };
    motion::GraspMotionViews views;
    views.transit = {&*m.checker, contact_in(*transit_view)};
    views.approach = {&*m.approach_checker, contact_in(*approach_view)};
    views.segment_step_m = m.segment_step_m;
    motion::GraspApproach approach_request;
    approach_request.pre_grasp_distances_m = c.pregrasp_distances_m;
    approach_request.lift_height_m = c.lift_height_m;
    // Ranks in order; each query may use half of what is left (the last one 80 %), so a
    // planner timeout on one grasp still leaves time for the next.
    Status first_failure;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (k > 0 && budget.expired()) break;
      const double share = k + 1 == candidates.size() ? 0.8 : 0.5;
      const lib::Isometry3 X_WG = X_WC * candidates[k].X_FG;
      const lib::Isometry3 X_WT = X_WG * c.X_GT;
      motion::PlanOptions options;
      options.time_limit_s = std::max(1e-3, share * ms_to_s(lib::to_ms(budget.remaining())));
      options.simplify_time_limit_s = c.simplify_time_limit_s;
      auto motion_to_grasp =
          motion::plan_to_grasp(*m.planner, *parts.robot, views, q_start, X_WT, approach_request, options);
      ++report.grasps_tried;
      if (!motion_to_grasp.ok()) {
        report.grasp_failures.push_back(motion_to_grasp.status());
        if (first_failure.ok()) first_failure = motion_to_grasp.status();
        continue;
      }
      report.grasp_rank = static_cast<int>(k);
      report.grasp->grasp = candidates[k];
      report.X_WG = X_WG;
      report.X_WT = X_WT;
      report.pregrasp_distance_m = motion_to_grasp->pre_grasp_distance_m;
      q_grasp = motion_to_grasp->grasp;
      q_lift = motion_to_grasp->lift;
      report.path = motion_to_grasp->path;
      report.path_length_rad = motion::path_length_rad(report.path);
      report.plan_time_s = motion_to_grasp->transit.plan_time_s + motion_to_grasp->transit.simplify_time_s;
      report.validity_checks = motion_to_grasp->transit.validity_checks;
      report.stretch_checks = motion_to_grasp->transit.stretch_checks;
      if (parts.on_grasp_chosen) parts.on_grasp_chosen(report.X_WG, candidates[k]);
      return Status();
    }
    if (first_failure.ok()) return Status(ErrorCode::kFailedPrecondition, "plan: the grasp stage gave no grasp");
    if (candidates.size() == 1) return first_failure;
    return lib::make_error(first_failure.code(), "none of %zu ranked grasps is reachable (%zu tried); best: %.*s",
                           candidates.size(), report.grasps_tried, static_cast<int>(first_failure.message().size()),
                           first_failure.message().data());
  });

  (void)runner.run("parameterise", c.budgets_ms.parameterise, [&](const lib::Budget&) -> Status {
    motion::TimeParameterizationOptions options;
    options.period_s = period_s;
    auto approach = motion::time_parameterize(report.path, limits, options);
    if (!approach.ok()) return approach.status();
    report.approach = std::move(approach).value();
    auto lift = motion::time_parameterize(motion::JointPath{q_grasp, q_lift}, limits, options);
    if (!lift.ok()) return lift.status();
    report.lift = std::move(lift).value();
    return Status();
  });
  for (const StageRecord& r : runner.records()) {
    if (r.name == "perceive") continue;
    report.perceive_to_trajectory_ms += r.elapsed_ms;
    report.perceive_to_trajectory_cpu_ms += r.process_cpu_ms;
  }
  if (mode == RunMode::kPlanOnly) {
    report.gripper = parts.gripper->status();
    report.stages = runner.records();
    report.outcome = runner.first_error();
    report.total_ms = lib::to_ms(total.elapsed());
    return report;
  }

  // The arm's motion program runs only while a trajectory streams: it stops itself when its
  // targets stop coming (the robot's keepalive), so it is started and stopped around each one.
  const auto stream = [&](const motion::Trajectory& t, std::optional<hal::control::ExecutionReport>& out) -> Status {
    CGRASP_RETURN_IF_ERROR(parts.arm->activate());
    out = parts.executor->run(*parts.arm, hal::control::view_of(t));
    const Status stopped = parts.arm->state() == hal::LifecycleState::kActive ? parts.arm->deactivate() : Status();
    CGRASP_RETURN_IF_ERROR(out->status);
    return stopped;
  };

  (void)runner.run("execute", c.budgets_ms.execute, [&](const lib::Budget&) -> Status {
    CGRASP_RETURN_IF_ERROR(parts.gripper->open());
    return stream(report.approach, report.approach_execution);
  });

  (void)runner.run("close", c.budgets_ms.close, [&](const lib::Budget& budget) -> Status {
    CGRASP_RETURN_IF_ERROR(parts.gripper->close(c.close_force_n));
    while (!budget.expired()) {
      CGRASP_RETURN_IF_ERROR(parts.step_gripper(c.gripper_step_us));
      const hal::GripperStatus s = parts.gripper->status();
      if (s.fault) return Status(ErrorCode::kDeviceFault, "gripper fault while closing");
      if (s.motion_done) {
        if (s.feedback_available && !s.object_detected) {
          return Status(ErrorCode::kNoSolution, "the gripper closed without detecting the object");
        }
        return Status();
      }
    }
    return Status(ErrorCode::kTimeout, "the gripper did not finish closing within its budget");
  });

  (void)runner.run("lift", c.budgets_ms.lift, [&](const lib::Budget&) -> Status {
    // The arm stops where its servo loop left it, a few milliradians short of the approach's
    // end under load; the lift then starts from the measured joints (checked again) rather
    // than from the planned grasp joints, which the executor would refuse.
    hal::JointState at_grasp;
    CGRASP_RETURN_IF_ERROR(parts.arm->read(at_grasp));
    const double offset_rad = (at_grasp.q_rad - q_grasp).cwiseAbs().maxCoeff();
    if (offset_rad > kMaxGraspOffsetRad) {
      return lib::make_error(ErrorCode::kFailedPrecondition, "the arm stopped %.4f rad from the grasp (max %.4f)",
                             offset_rad, kMaxGraspOffsetRad);
    }
    if (offset_rad > 0.0) {
      if (!motion::segment_free(*m.approach_checker, at_grasp.q_rad, q_lift, m.segment_step_m)) {
        return Status(ErrorCode::kNoSolution, "the lift collides");
      }
      motion::TimeParameterizationOptions options;
      options.period_s = period_s;
      auto lift = motion::time_parameterize(motion::JointPath{at_grasp.q_rad, q_lift}, limits, options);
      if (!lift.ok()) return lift.status();
      report.lift = std::move(lift).value();
    }
    CGRASP_RETURN_IF_ERROR(stream(report.lift, report.lift_execution));
    // Still holding after the lift?
    CGRASP_RETURN_IF_ERROR(parts.step_gripper(c.gripper_step_us));
    const hal::GripperStatus s = parts.gripper->status();
    if (s.feedback_available && !s.object_detected) {
      return Status(ErrorCode::kDeviceFault, "the gripper lost the object during the lift");
    }
    return Status();
  });

  report.gripper = parts.gripper->status();
  report.stages = runner.records();
  report.outcome = runner.first_error();
  report.total_ms = lib::to_ms(total.elapsed());
  return report;
}

}  // namespace cgrasp::pipeline
