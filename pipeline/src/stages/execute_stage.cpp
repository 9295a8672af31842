#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"
#include "stages/stream_trajectory.hpp"

namespace cgrasp::pipeline {
namespace {

class ExecuteStage final : public PickStage {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "execute"; }
  [[nodiscard]] bool moves_hardware() const noexcept override { return true; }
  lib::Status run(PickContext& context, const lib::Budget&) override {
    CGRASP_RETURN_IF_ERROR(context.parts.gripper->open());
    return detail::stream_trajectory(context.parts, context.report.approach, context.report.approach_execution);
  }
};

}  // namespace

std::unique_ptr<PickStage> make_execute_stage() { return std::make_unique<ExecuteStage>(); }

}  // namespace cgrasp::pipeline
