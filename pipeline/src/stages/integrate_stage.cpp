#include <vector>

#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"

namespace cgrasp::pipeline {
namespace {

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

class IntegrateStage final : public PickStage {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "integrate"; }
  lib::Status run(PickContext& context, const lib::Budget&) override {
    PickParts& parts = context.parts;
    const std::vector<world::Capsule> robot_W =
        robot_capsules_W(*parts.robot, *parts.collision_model, context.arm_state.q_rad);
    CGRASP_RETURN_IF_ERROR(parts.world->set_self_filter(robot_W));
    parts.world->clear_target();
    CGRASP_RETURN_IF_ERROR(parts.world->integrate(parts.frame->points_C, context.X_WC));
    context.report.integration = parts.world->last_stats();
    context.report.octree_bytes = parts.world->memory_usage_bytes();
    return lib::Status::ok_status();
  }
};

}  // namespace

std::unique_ptr<PickStage> make_integrate_stage() { return std::make_unique<IntegrateStage>(); }

}  // namespace cgrasp::pipeline
