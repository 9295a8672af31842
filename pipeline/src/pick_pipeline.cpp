#include "cgrasp/pipeline/pick_pipeline.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"

namespace cgrasp::pipeline {
namespace {

using lib::ErrorCode;
using lib::Status;

motion::JointLimits scaled_limits(const motion::JointLimits& limits, const PickConfig& c) {
  motion::JointLimits l = limits;
  l.velocity_max_rad_s *= c.velocity_scaling;
  l.acceleration_max_rad_s2 *= c.acceleration_scaling;
  return l;
}

Status check_stages(const std::vector<PickStageSlot>& stages) {
  for (const PickStageSlot& slot : stages) {
    if (slot.stage == nullptr) return Status(ErrorCode::kInvalidArgument, "pick: a stage slot holds no stage");
    if (!(slot.budget_ms > 0.0)) {
      return lib::make_error(ErrorCode::kInvalidArgument, "pick: stage %.*s: budget_ms must be > 0",
                             static_cast<int>(slot.stage->name().size()), slot.stage->name().data());
    }
  }
  return Status::ok_status();
}

// The collision object as the map's known-object filter takes it (world does not know motion:
// a mesh's vertices and triangles are copied into world's own mesh type).
world::KnownObject known_object(const motion::CollisionObject& o) {
  world::KnownObject k;
  k.name = o.name;
  switch (o.shape) {
    case motion::CollisionObject::Shape::kBox: k.shape = world::KnownObject::Shape::kBox; break;
    case motion::CollisionObject::Shape::kCylinder: k.shape = world::KnownObject::Shape::kCylinder; break;
    case motion::CollisionObject::Shape::kSphere: k.shape = world::KnownObject::Shape::kSphere; break;
    case motion::CollisionObject::Shape::kMesh: {
      k.shape = world::KnownObject::Shape::kMesh;
      auto mesh = std::make_shared<world::KnownMesh>();
      if (o.mesh != nullptr) {
        mesh->vertices_O = o.mesh->vertices_O;
        mesh->triangles = o.mesh->triangles;
      }
      k.mesh = std::move(mesh);
      break;
    }
  }
  k.X_WO = o.X_WO;
  k.size_m = o.size_m;
  k.radius_m = o.radius_m;
  k.length_m = o.length_m;
  return k;
}

}  // namespace

struct PickPipeline::Impl {
  PickConfig config;
  PickParts parts;
  PickPlanningState planning;
  std::vector<PickStageSlot> stages;

  [[nodiscard]] std::vector<PickStageSlot>::iterator find(std::string_view name) {
    return std::find_if(stages.begin(), stages.end(),
                        [name](const PickStageSlot& slot) { return slot.stage->name() == name; });
  }
};

PickPipeline::PickPipeline(const PickConfig& config, PickParts parts) : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  impl_->parts = std::move(parts);
}

PickPipeline::~PickPipeline() = default;

lib::Result<std::unique_ptr<PickPipeline>> PickPipeline::create(const PickConfig& config, PickParts parts) {
  return create(config, std::move(parts), default_pick_stages(config));
}

lib::Result<std::unique_ptr<PickPipeline>> PickPipeline::create(const PickConfig& config, PickParts parts,
                                                                std::vector<PickStageSlot> stages) {
  CGRASP_RETURN_IF_ERROR(validate(config));
  CGRASP_RETURN_IF_ERROR(check_stages(stages));
  if (parts.camera == nullptr || parts.frame == nullptr || parts.world == nullptr || parts.grasp == nullptr ||
      parts.robot == nullptr || parts.collision_model == nullptr || parts.arm == nullptr || parts.executor == nullptr ||
      parts.gripper == nullptr || !parts.step_gripper) {
    return Status(ErrorCode::kInvalidArgument,
                  "pick: every part (camera, frame, world, grasp, robot, collision "
                  "model, arm, executor, gripper, step_gripper) must be given");
  }
  // One source of joint limits: the guard that checks the streamed targets holds the limits
  // the trajectories are parameterised within.
  if (const Status same = lib::check_same_limits(parts.arm->limits(), parts.robot->limits()); !same.ok()) {
    return lib::make_error(ErrorCode::kInvalidArgument, "arm limit guard differs from the robot description: %.*s",
                           static_cast<int>(same.message().size()), same.message().data());
  }
  std::unique_ptr<PickPipeline> p(new PickPipeline(config, std::move(parts)));
  Impl* impl = p->impl_.get();
  impl->stages = std::move(stages);
  PickPlanningState& planning = impl->planning;
  planning.grasp_points_C.reserve(impl->parts.frame->capacity());
  // Motion steps scaled by the arm's sweep radii: a property of the arm, not of the map, so a
  // checker without a world gives them (same bound on point motion, fewer checks).
  auto bare = motion::CollisionChecker::create(*impl->parts.robot, *impl->parts.collision_model,
                                               std::shared_ptr<const world::OctreeCollisionView>{});
  if (!bare.ok()) return bare.status();
  // A bad collision object fails here, not in the first pick's plan stage. The map leaves out
  // the points on them, which the checkers test exactly (no double counting).
  std::vector<world::KnownObject> known;
  known.reserve(impl->parts.collision_objects.size());
  for (const motion::CollisionObject& object : impl->parts.collision_objects) {
    CGRASP_RETURN_IF_ERROR(bare->add_object(object));
    known.push_back(known_object(object));
  }
  CGRASP_RETURN_IF_ERROR(impl->parts.world->set_known_objects(known));
  // The held target's allowed contacts (hold_target attaches it for every grasp tried).
  const motion::CollisionModel& model = *impl->parts.collision_model;
  for (std::size_t k = 0; k < config.held_object_contacts.size(); ++k) {
    const std::string& name = config.held_object_contacts[k];
    if (model.find(name) < 0) {
      std::string bodies;
      for (const motion::CollisionBody& body : model.bodies) bodies += (bodies.empty() ? "" : ", ") + body.name;
      return lib::make_error(ErrorCode::kInvalidArgument,
                             "pick.held_object_contacts[%zu]: '%s' is no collision body (bodies: %s)", k, name.c_str(),
                             bodies.c_str());
    }
  }
  motion::PlannerConfig planner_config = impl->parts.planner;
  planner_config.sweep_radius_m = bare->sweep_radius_m();
  planning.segment_step_m = planner_config.sweep_radius_m.norm() * planner_config.motion_resolution_rad;
  if (config.free_stretches) {
    // Certified free stretches (planner.hpp) from the transit checker's clearance grid, which
    // the plan stage builds for each map.
    planner_config.free_stretch = [&planning](const motion::JointVector& q, const motion::JointVector& delta,
                                              double cap, double floor) {
      return planning.checker.has_value() ? planning.checker->free_stretch(q, delta, cap, floor) : -1.0;
    };
  }
  auto planner = motion::Planner::create(
      impl->parts.robot->limits(),
      [&planning](const motion::JointVector& q) {
        return planning.checker.has_value() && planning.checker->is_valid(q);
      },
      planner_config);
  if (!planner.ok()) return planner.status();
  planning.planner = std::move(planner).value();
  return p;
}

std::vector<PickStageInfo> PickPipeline::stages() const {
  std::vector<PickStageInfo> out;
  out.reserve(impl_->stages.size());
  for (const PickStageSlot& slot : impl_->stages) {
    out.push_back({std::string(slot.stage->name()), slot.budget_ms, slot.stage->moves_hardware()});
  }
  return out;
}

Status PickPipeline::replace_stage(std::string_view name, std::unique_ptr<PickStage> stage) {
  if (stage == nullptr) return Status(ErrorCode::kInvalidArgument, "pick: replace_stage: no stage given");
  const auto it = impl_->find(name);
  if (it == impl_->stages.end()) {
    return lib::make_error(ErrorCode::kNotFound, "pick: no stage named %.*s", static_cast<int>(name.size()),
                           name.data());
  }
  it->stage = std::move(stage);
  return Status::ok_status();
}

Status PickPipeline::insert_stage(std::string_view before, PickStageSlot slot) {
  std::vector<PickStageSlot> one;
  one.push_back(std::move(slot));
  CGRASP_RETURN_IF_ERROR(check_stages(one));
  const auto it = impl_->find(before);
  if (it == impl_->stages.end()) {
    return lib::make_error(ErrorCode::kNotFound, "pick: no stage named %.*s", static_cast<int>(before.size()),
                           before.data());
  }
  impl_->stages.insert(it, std::move(one.front()));
  return Status::ok_status();
}

PickReport PickPipeline::run(const StageRunner::ProgressCallback& on_stage_done,
                             const StageRunner::AllocationCounter& allocation_counter, RunMode mode) {
  Impl& m = *impl_;
  PickReport report;
  StageRunner runner(m.config.overrun_policy, on_stage_done, allocation_counter);
  const lib::Budget total(lib::Nanoseconds::max());
  PickContext context(m.config, m.parts, m.planning, report);
  context.limits = scaled_limits(m.parts.robot->limits(), m.config);
  context.period_s = m.parts.arm->period_s();
  // From a frame in hand to trajectories: the stages before the first that moves hardware,
  // but the camera's own frame time (perceive), reported beside it.
  const auto add_perceive_to_trajectory = [&] {
    for (const StageRecord& r : runner.records()) {
      if (r.name == "perceive") continue;
      report.perceive_to_trajectory_ms += r.elapsed_ms;
      report.perceive_to_trajectory_cpu_ms += r.process_cpu_ms;
    }
  };
  bool moved = false;
  for (PickStageSlot& slot : m.stages) {
    if (slot.stage->moves_hardware() && !moved) {
      add_perceive_to_trajectory();
      moved = true;
      if (mode == RunMode::kPlanOnly) break;
    }
    // The runner keeps each stage's outcome in its records and skips the stages after a
    // failure, so the Status it returns is not needed here.
    (void)runner.run(slot.stage->name(), slot.budget_ms,
                     [&](const lib::Budget& budget) { return slot.stage->run(context, budget); });
  }
  if (!moved) add_perceive_to_trajectory();
  report.gripper = m.parts.gripper->status();
  report.stages = runner.records();
  report.outcome = runner.first_error();
  report.total_ms = lib::to_ms(total.elapsed());
  return report;
}

}  // namespace cgrasp::pipeline
