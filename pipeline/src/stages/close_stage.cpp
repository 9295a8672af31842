#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"
#include "stages/grasp_checkers.hpp"

namespace cgrasp::pipeline {
namespace {

using lib::ErrorCode;
using lib::Status;

class CloseStage final : public PickStage {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "close"; }
  [[nodiscard]] bool moves_hardware() const noexcept override { return true; }
  Status run(PickContext& context, const lib::Budget& budget) override {
    const PickConfig& c = context.config;
    PickParts& parts = context.parts;
    CGRASP_RETURN_IF_ERROR(parts.gripper->close(c.close_force_n));
    while (!budget.expired()) {
      CGRASP_RETURN_IF_ERROR(parts.step_gripper(c.gripper_step_us));
      const hal::GripperStatus s = parts.gripper->status();
      if (s.fault) return Status(ErrorCode::kDeviceFault, "gripper fault while closing");
      if (s.motion_done) {
        if (s.feedback_available && !s.object_detected) {
          return Status(ErrorCode::kNoSolution, "the gripper closed without detecting the object");
        }
        // The hand holds the target where the tool is now (detail::hold_target).
        if (!detail::holds_target(context)) return Status::ok_status();
        hal::JointState closed_at;
        CGRASP_RETURN_IF_ERROR(parts.arm->read(closed_at));
        const motion::RobotModel& robot = *parts.robot;
        return detail::hold_target(context, robot.X_WB() * robot.forward_kinematics(closed_at.q_rad));
      }
    }
    return Status(ErrorCode::kTimeout, "the gripper did not finish closing within its budget");
  }
};

}  // namespace

std::unique_ptr<PickStage> make_close_stage() { return std::make_unique<CloseStage>(); }

}  // namespace cgrasp::pipeline
