#include "cgrasp/motion/time_parameterization.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"
#include "cgrasp/pipeline/pick_stages.hpp"

namespace cgrasp::pipeline {
namespace {

class ParameteriseStage final : public PickStage {
 public:
  [[nodiscard]] std::string_view name() const noexcept override { return "parameterise"; }
  lib::Status run(PickContext& context, const lib::Budget&) override {
    PickReport& report = context.report;
    motion::TimeParameterizationOptions options;
    options.period_s = context.period_s;
    auto approach = motion::time_parameterize(report.path, context.limits, options);
    if (!approach.ok()) return approach.status();
    report.approach = std::move(approach).value();
    auto lift = motion::time_parameterize(
        context.lift_path.empty() ? motion::JointPath{context.q_grasp, context.q_lift} : context.lift_path,
        context.limits, options);
    if (!lift.ok()) return lift.status();
    report.lift = std::move(lift).value();
    return lib::Status::ok_status();
  }
};

}  // namespace

std::unique_ptr<PickStage> make_parameterise_stage() { return std::make_unique<ParameteriseStage>(); }

}  // namespace cgrasp::pipeline
