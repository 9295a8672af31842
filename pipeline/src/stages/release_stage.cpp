// The release stage: opens the gripper where the lift left the arm and detaches the target there
// (CollisionChecker::detach), so it stays in the pick's world as a collision object at that
// pose and every later motion of the pick checks against it, as MoveIt's detach does.
#include <string>

#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"

namespace cgrasp::pipeline {
namespace {

using lib::ErrorCode;
using lib::Status;

bool holds_attached(const motion::CollisionChecker& checker, const std::string& name) {
  for (std::size_t k = 0; k < checker.attached_count(); ++k) {
    if (checker.attached(k).object.name == name) return true;
  }
  return false;
}

class ReleaseStage final : public PickStage {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "release"; }
  [[nodiscard]] bool moves_hardware() const noexcept override { return true; }
  Status run(PickContext& context, const lib::Budget& budget) override {
    PickParts& parts = context.parts;
    PickPlanningState& m = context.planning;
    CGRASP_RETURN_IF_ERROR(parts.gripper->open());
    for (;;) {
      CGRASP_RETURN_IF_ERROR(parts.step_gripper(context.config.gripper_step_us));
      const hal::GripperStatus s = parts.gripper->status();
      if (s.fault) return Status(ErrorCode::kDeviceFault, "gripper fault while opening to release");
      // Without feedback nothing says when the hand is open: the command is all there is.
      if (!s.feedback_available || (s.motion_done && !s.object_detected)) break;
      if (budget.expired()) return Status(ErrorCode::kTimeout, "the gripper did not open within its budget");
    }
    // The target as the close stage attached it (PickContext::target_W's name); nothing to
    // detach when the pick does not hold it in its checks.
    if (!context.target_W || !m.lift_checker || !holds_attached(*m.lift_checker, context.target_W->name)) {
      return Status::ok_status();
    }
    hal::JointState at_release;
    CGRASP_RETURN_IF_ERROR(parts.arm->read(at_release));
    CGRASP_ASSIGN_OR_RETURN(motion::CollisionObject released,
                            m.lift_checker->detach(context.target_W->name, at_release.q_rad));
    // The pick's other checkers see it where it was left too (the transit's is the planner's).
    for (std::optional<motion::CollisionChecker>* checker : {&m.checker, &m.approach_checker}) {
      if (checker->has_value()) CGRASP_RETURN_IF_ERROR((*checker)->add_object(released));
    }
    context.report.released_W = std::move(released);
    return Status::ok_status();
  }
};

}  // namespace

std::unique_ptr<PickStage> make_release_stage() { return std::make_unique<ReleaseStage>(); }

}  // namespace cgrasp::pipeline
