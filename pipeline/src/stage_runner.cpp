#include "cgrasp/pipeline/stage_runner.hpp"

#include <chrono>

#include "cgrasp/lib/cpu_time.hpp"

namespace cgrasp::pipeline {

std::string_view to_string(StageOutcome outcome) noexcept {
  switch (outcome) {
    case StageOutcome::kOk: return "ok";
    case StageOutcome::kFailed: return "failed";
    case StageOutcome::kOverBudget: return "over_budget";
    case StageOutcome::kSkipped: return "skipped";
  }
  return "unknown";
}

StageRunner::StageRunner(OverrunPolicy policy, ProgressCallback on_stage_done, AllocationCounter allocation_counter)
    : policy_(policy), on_stage_done_(std::move(on_stage_done)), allocation_counter_(std::move(allocation_counter)) {}

lib::Status StageRunner::run(std::string_view name, double budget_ms, const Stage& stage) {
  StageRecord record;
  record.name = std::string(name);
  record.budget_ms = budget_ms;
  if (stopped_) {
    record.status = lib::Status(lib::ErrorCode::kFailedPrecondition, "skipped: an earlier stage stopped the pick");
    records_.push_back(record);
    if (on_stage_done_) on_stage_done_(records_.back());
    return record.status;
  }
  const auto budget_ns =
      std::chrono::duration_cast<lib::Nanoseconds>(std::chrono::duration<double, std::milli>(budget_ms));
  const std::uint64_t allocations_before = allocation_counter_ ? allocation_counter_() : 0;
  const double process_before = lib::process_cpu_ms();
  const double thread_before = lib::thread_cpu_ms();
  const lib::Budget budget(budget_ns);
  record.status = stage(budget);
  record.elapsed_ms = lib::to_ms(budget.elapsed());
  record.process_cpu_ms = lib::process_cpu_ms() - process_before;
  record.thread_cpu_ms = lib::thread_cpu_ms() - thread_before;
  record.allocations = allocation_counter_ ? allocation_counter_() - allocations_before : 0;
  if (!record.status.ok()) {
    record.outcome = StageOutcome::kFailed;
    stopped_ = true;
  } else if (record.elapsed_ms > budget_ms) {
    record.outcome = StageOutcome::kOverBudget;
    if (policy_ == OverrunPolicy::kAbort) {
      record.status = lib::make_error(lib::ErrorCode::kTimeout, "stage %s took %.1f ms, over its %.1f ms budget",
                                      record.name.c_str(), record.elapsed_ms, budget_ms);
      stopped_ = true;
    }
  } else {
    record.outcome = StageOutcome::kOk;
  }
  records_.push_back(record);
  if (on_stage_done_) on_stage_done_(records_.back());
  return records_.back().status;
}

lib::Status StageRunner::first_error() const noexcept {
  for (const StageRecord& r : records_) {
    if (!r.status.ok()) return r.status;
  }
  return lib::Status::ok_status();
}

double StageRunner::total_elapsed_ms() const noexcept {
  double total = 0.0;
  for (const StageRecord& r : records_) total += r.elapsed_ms;
  return total;
}

}  // namespace cgrasp::pipeline
