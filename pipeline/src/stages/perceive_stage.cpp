#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"

namespace cgrasp::pipeline {
namespace {

class PerceiveStage final : public PickStage {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "perceive"; }
  lib::Status run(PickContext& context, const lib::Budget&) override {
    PickParts& parts = context.parts;
    CGRASP_RETURN_IF_ERROR(parts.camera->read(*parts.frame));
    context.report.frame_points = parts.frame->points_C.size();
    if (parts.frame->X_WC) {
      context.X_WC = *parts.frame->X_WC;
    } else if (parts.X_WC) {
      context.X_WC = *parts.X_WC;
    } else {
      return lib::Status(lib::ErrorCode::kFailedPrecondition, "the camera gives no pose and the cell configures none");
    }
    // The arm's joints at the frame, for the self-filter and the start of the plan.
    return parts.arm->read(context.arm_state);
  }
};

}  // namespace

std::unique_ptr<PickStage> make_perceive_stage() { return std::make_unique<PerceiveStage>(); }

}  // namespace cgrasp::pipeline
