#include "cgrasp/pipeline/pick_stage.hpp"

#include <utility>

#include "cgrasp/pipeline/pick_stages.hpp"

namespace cgrasp::pipeline {
namespace {

class FunctionStage final : public PickStage {
 public:
  FunctionStage(std::string name, PickStageFunction run, bool moves_hardware)
      : name_(std::move(name)), run_(std::move(run)), moves_hardware_(moves_hardware) {}
  [[nodiscard]] std::string_view name() const noexcept override { return name_; }
  [[nodiscard]] bool moves_hardware() const noexcept override { return moves_hardware_; }
  lib::Status run(PickContext& context, const lib::Budget& budget) override {
    if (!run_) return lib::Status(lib::ErrorCode::kFailedPrecondition, "pick: a stage made without a function");
    return run_(context, budget);
  }

 private:
  std::string name_;
  PickStageFunction run_;
  bool moves_hardware_;
};

}  // namespace

std::unique_ptr<PickStage> make_stage(std::string name, PickStageFunction run, bool moves_hardware) {
  return std::make_unique<FunctionStage>(std::move(name), std::move(run), moves_hardware);
}

std::vector<PickStageSlot> default_pick_stages(const PickConfig& config) {
  const StageBudgetsMs& b = config.budgets_ms;
  std::vector<PickStageSlot> stages;
  stages.push_back({make_perceive_stage(), b.perceive});
  stages.push_back({make_integrate_stage(), b.integrate});
  stages.push_back({make_grasp_stage(), b.grasp});
  stages.push_back({make_plan_stage(), b.plan});
  stages.push_back({make_parameterise_stage(), b.parameterise});
  stages.push_back({make_execute_stage(), b.execute});
  stages.push_back({make_close_stage(), b.close});
  stages.push_back({make_lift_stage(), b.lift});
  if (config.release_after_lift) stages.push_back({make_release_stage(), b.release});
  return stages;
}

}  // namespace cgrasp::pipeline
