#include "stages/grasp_checkers.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>

#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "map_contact.hpp"

namespace cgrasp::pipeline::detail {
namespace {

// The held body's pad for a planned lift (plan_lift_around); below the held box's clearance
// above the object's foot (reach_filter.cpp), so the box at the grasp stays off the support.
constexpr double kHeldLiftPadM = 0.002;

// object grown by pad_m on every side.
motion::CollisionObject grown(motion::CollisionObject object, double pad_m) {
  switch (object.shape) {
    case motion::CollisionObject::Shape::kBox: object.size_m.array() += 2.0 * pad_m; break;
    case motion::CollisionObject::Shape::kCylinder:
      object.radius_m += pad_m;
      object.length_m += 2.0 * pad_m;
      break;
    case motion::CollisionObject::Shape::kSphere: object.radius_m += pad_m; break;
    // The held body is the target's box: an attached body is never a mesh (AttachedBody
    // refuses one), so there is nothing to grow.
    case motion::CollisionObject::Shape::kMesh: break;
  }
  return object;
}

}  // namespace

lib::Status build_grasp_checkers(PickContext& context) {
  PickParts& parts = context.parts;
  PickPlanningState& m = context.planning;
  // Each checker walks the map's leaves at creation: keep them while their views are of the
  // world's current map and target.
  const std::uint64_t now = parts.world->generation();
  if (m.checker && m.approach_checker && m.lift_checker && m.transit_view && m.approach_view && m.held_view &&
      m.transit_view->map_generation == now && m.approach_view->map_generation == now &&
      m.held_view->map_generation == now) {
    return lib::Status::ok_status();
  }
  m.transit_view =
      std::make_shared<const world::OctreeCollisionView>(parts.world->collision_view(world::TargetInView::kObstacle));
  m.approach_view =
      std::make_shared<const world::OctreeCollisionView>(parts.world->collision_view(world::TargetInView::kLeftOut));
  m.held_view = std::make_shared<const world::OctreeCollisionView>(
      parts.world->collision_view(world::TargetInView::kLeftOutObservedOnly));
  auto transit = motion::CollisionChecker::create(*parts.robot, *parts.collision_model, m.transit_view);
  if (!transit.ok()) return transit.status();
  auto approach = motion::CollisionChecker::create(*parts.robot, *parts.collision_model, m.approach_view);
  if (!approach.ok()) return approach.status();
  auto lift = motion::CollisionChecker::create(*parts.robot, *parts.collision_model, m.approach_view);
  if (!lift.ok()) return lift.status();
  // The held target meets what the camera saw occupied, not its own never-observed shadow.
  CGRASP_RETURN_IF_ERROR(lift->set_attached_octree(m.held_view, "observed voxels"));
  // The cell's known solids, exactly, in both views (the table, fixtures).
  for (const motion::CollisionObject& object : parts.collision_objects) {
    CGRASP_RETURN_IF_ERROR(transit->add_object(object));
    CGRASP_RETURN_IF_ERROR(approach->add_object(object));
    CGRASP_RETURN_IF_ERROR(lift->add_object(object));
  }
  m.checker.emplace(std::move(transit).value());
  m.approach_checker.emplace(std::move(approach).value());
  m.lift_checker.emplace(std::move(lift).value());
  return lib::Status::ok_status();
}

std::vector<std::string> held_object_contacts(const PickConfig& config, const motion::CollisionModel& model) {
  return config.held_object_contacts.empty() ? motion::touch_links(model, motion::kToolLink)
                                             : config.held_object_contacts;
}

bool holds_target(const PickContext& context) noexcept {
  return context.config.attach_target && context.target_W && context.planning.lift_checker;
}

lib::Status hold_target(PickContext& context, const lib::Isometry3& X_WT) {
  PickPlanningState& m = context.planning;
  if (!holds_target(context)) return lib::Status::ok_status();
  CGRASP_ASSIGN_OR_RETURN(
      motion::AttachedBody held,
      motion::AttachedBody::held_by_tool(*context.parts.robot, *context.target_W, X_WT,
                                         held_object_contacts(context.config, *context.parts.collision_model)));
  // With check_octree (held_by_tool's default) it meets the lift checker's octree for attached
  // bodies: the held view (build_grasp_checkers).
  return m.lift_checker->attach(held);
}

motion::GraspMotionViews grasp_motion_views(PickContext& context) {
  PickParts& parts = context.parts;
  PickPlanningState& m = context.planning;
  const auto contact_in = [&parts](const world::OctreeCollisionView& view) {
    return [&parts, &view](const motion::JointVector& q, const motion::CheckResult& why) {
      return describe(map_contact(*parts.robot, parts.collision_model->bodies[static_cast<std::size_t>(why.body)], q,
                                  *parts.world, view));
    };
  };
  motion::GraspMotionViews views;
  views.transit = {&*m.checker, contact_in(*m.transit_view)};
  views.approach = {&*m.approach_checker, contact_in(*m.approach_view)};
  if (holds_target(context)) {
    views.lift = {&*m.lift_checker, contact_in(*m.approach_view)};
  }
  views.segment_step_m = m.segment_step_m;
  return views;
}

motion::GraspApproach grasp_approach(const PickConfig& config) {
  motion::GraspApproach approach;
  approach.pre_grasp_distances_m = config.pregrasp_distances_m;
  approach.lift_height_m = config.lift_height_m;
  approach.plan_blocked_lift = true;
  return approach;
}

lib::Result<motion::PlanResult> plan_lift_around(PickContext& context, const motion::GraspMotion& motion,
                                                 const motion::PlanOptions& options) {
  PickPlanningState& m = context.planning;
  // The target as hold_target attached it, when it is held.
  const motion::AttachedBody* target = nullptr;
  if (holds_target(context)) {
    for (std::size_t k = 0; k < m.lift_checker->attached_count(); ++k) {
      if (m.lift_checker->attached(k).object.name == context.target_W->name) target = &m.lift_checker->attached(k);
    }
  }
  const bool held = target != nullptr;
  motion::CollisionChecker& checker = held ? *m.lift_checker : *m.approach_checker;
  motion::PlannerConfig config = context.parts.planner;
  // The configuration's free stretches, margins and batch segment checks answer for other
  // checkers than this one.
  config.free_stretch = {};
  config.margin = {};
  config.segment_free = {};
  if (!held) {
    config.sweep_radius_m = checker.sweep_radius_m();
    CGRASP_ASSIGN_OR_RETURN(std::unique_ptr<motion::Planner> planner,
                            motion::Planner::create(
                                context.parts.robot->limits(),
                                [&checker](const motion::JointVector& q) { return checker.is_valid(q); }, config));
    return motion::plan_lift(*planner, motion, options);
  }
  // The held body grown by kHeldLiftPadM, and steps in which no point of it moves more than
  // twice that: every state between two checked ones is within the pad of one of them, so the
  // body itself is clear all along the path, not only at the checked states.
  const motion::AttachedBody as_held = *target;
  motion::AttachedBody padded = as_held;
  padded.object = grown(as_held.object, kHeldLiftPadM);
  CGRASP_RETURN_IF_ERROR(checker.attach(padded));
  config.sweep_radius_m = checker.sweep_radius_m();
  config.motion_resolution_rad =
      std::min(config.motion_resolution_rad, 2.0 * kHeldLiftPadM / config.sweep_radius_m.norm());
  auto planner = motion::Planner::create(
      context.parts.robot->limits(), [&checker](const motion::JointVector& q) { return checker.is_valid(q); }, config);
  lib::Result<motion::PlanResult> lift =
      planner.ok() ? motion::plan_lift(**planner, motion, options) : lib::Result<motion::PlanResult>(planner.status());
  CGRASP_RETURN_IF_ERROR(checker.attach(as_held));  // the lift stage checks the path with the body as held
  return lift;
}

}  // namespace cgrasp::pipeline::detail
