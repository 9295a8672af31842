#include <algorithm>
#include <cmath>
#include <optional>

#include "cgrasp/motion/collision_checker.hpp"
#include "cgrasp/motion/grasp_motion.hpp"
#include "cgrasp/motion/time_parameterization.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"
#include "stages/stream_trajectory.hpp"

namespace cgrasp::pipeline {
namespace {

using lib::ErrorCode;
using lib::Status;

// How far from the planned grasp joints the arm may have stopped for the lift to start from
// where it is (the servo loop's tracking lag at the approach's end, milliradians).
constexpr double kMaxGraspOffsetRad = 0.02;

// kNoSolution naming what meets what at the first invalid state of the path, each segment in
// the steps of motion::segment_free.
Status first_contact(const motion::CollisionChecker& checker, const motion::JointPath& path, double step_m) {
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const motion::JointVector& a = path[k];
    const motion::JointVector& b = path[k + 1];
    const int n = std::max(1, static_cast<int>(std::ceil(checker.displacement_bound_m(a, b) / step_m)));
    for (int i = 0; i <= n; ++i) {
      const motion::CheckResult why = checker.check(a + (b - a) * (static_cast<double>(i) / n));
      if (!why.free())
        return lib::make_error(ErrorCode::kNoSolution, "the lift collides: %s", motion::describe(checker, why).c_str());
    }
  }
  return Status::ok_status();
}

class LiftStage final : public PickStage {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "lift"; }
  [[nodiscard]] bool moves_hardware() const noexcept override { return true; }
  Status run(PickContext& context, const lib::Budget&) override {
    PickParts& parts = context.parts;
    PickReport& report = context.report;
    // The arm stops where its servo loop left it, a few milliradians short of the approach's
    // end under load; the lift then starts from the measured joints (checked again) rather
    // than from the planned grasp joints, which the executor would refuse.
    if (!context.planning.approach_checker) {
      return Status(ErrorCode::kFailedPrecondition, "lift: no approach checker (the plan stage builds it)");
    }
    hal::JointState at_grasp;
    CGRASP_RETURN_IF_ERROR(parts.arm->read(at_grasp));
    const double offset_rad = (at_grasp.q_rad - context.q_grasp).cwiseAbs().maxCoeff();
    if (offset_rad > kMaxGraspOffsetRad) {
      return lib::make_error(ErrorCode::kFailedPrecondition, "the arm stopped %.4f rad from the grasp (max %.4f)",
                             offset_rad, kMaxGraspOffsetRad);
    }
    if (offset_rad > 0.0) {
      // With the target in the hand when it is held (the close stage attached it).
      const std::optional<motion::CollisionChecker>& lift_checker = context.planning.lift_checker;
      const motion::CollisionChecker& checker =
          lift_checker && lift_checker->attached_count() > 0 ? *lift_checker : *context.planning.approach_checker;
      // The planned path (straight or around an obstacle) from where the arm is, all checked
      // again: the close stage attached the target at the measured tool pose.
      motion::JointPath path =
          context.lift_path.size() >= 2 ? context.lift_path : motion::JointPath{context.q_grasp, context.q_lift};
      path.front() = at_grasp.q_rad;
      const Status lift_free = first_contact(checker, path, context.planning.segment_step_m);
      if (!lift_free.ok()) return lift_free;
      motion::TimeParameterizationOptions options;
      options.period_s = context.period_s;
      auto lift = motion::time_parameterize(path, context.limits, options);
      if (!lift.ok()) return lift.status();
      report.lift = std::move(lift).value();
    }
    CGRASP_RETURN_IF_ERROR(detail::stream_trajectory(parts, report.lift, report.lift_execution));
    // Still holding after the lift?
    CGRASP_RETURN_IF_ERROR(parts.step_gripper(context.config.gripper_step_us));
    const hal::GripperStatus s = parts.gripper->status();
    if (s.feedback_available && !s.object_detected) {
      return Status(ErrorCode::kDeviceFault, "the gripper lost the object during the lift");
    }
    return Status::ok_status();
  }
};

}  // namespace

std::unique_ptr<PickStage> make_lift_stage() { return std::make_unique<LiftStage>(); }

}  // namespace cgrasp::pipeline
