// StageRunner: runs the named stages of one pick under per-stage time budgets and keeps, for
// each, its time against its budget, its heap allocations and its outcome.
//
// A stage is a callable taking its Budget and returning a Status. The runner measures it; when
// it returns an error, or it ran past its budget and the policy is kAbort, the runner stops
// and later stages are recorded as skipped. With kKeepBestSoFar an overrun is reported but
// the result stands (anytime stages return their best result within the budget anyway).
// Allocations are counted when the caller gives an allocation counter (the cgrasp tool links
// cgrasp::alloc_probe and passes its all-threads count); without one they read zero.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "cgrasp/lib/status.hpp"
#include "cgrasp/lib/time.hpp"

namespace cgrasp::pipeline {

enum class OverrunPolicy { kAbort, kKeepBestSoFar };
enum class StageOutcome { kOk, kFailed, kOverBudget, kSkipped };

[[nodiscard]] std::string_view to_string(StageOutcome outcome) noexcept;

struct StageRecord {
  std::string name;
  double budget_ms = 0.0;
  double elapsed_ms = 0.0;
  // CPU time over the stage: of the whole process (every thread: the world's ray-casting
  // worker, but also whatever else the process runs meanwhile, e.g. a simulated controller's
  // loop) and of the thread that ran the stage (a lower bound when the stage uses workers).
  // On a loaded machine these say what the stage cost; elapsed_ms adds the wait for a core.
  double process_cpu_ms = 0.0;
  double thread_cpu_ms = 0.0;
  std::uint64_t allocations = 0;
  StageOutcome outcome = StageOutcome::kSkipped;
  lib::Status status;
};

class StageRunner {
 public:
  using Stage = std::function<lib::Status(const lib::Budget&)>;
  using ProgressCallback = std::function<void(const StageRecord&)>;
  // Heap allocations so far, process-wide; differences give a stage's count.
  using AllocationCounter = std::function<std::uint64_t()>;

  explicit StageRunner(OverrunPolicy policy, ProgressCallback on_stage_done = {},
                       AllocationCounter allocation_counter = {});

  // Runs the stage unless an earlier one stopped the run. Returns the stage's Status, or the
  // overrun as kTimeout under kAbort, or kFailedPrecondition when skipped.
  lib::Status run(std::string_view name, double budget_ms, const Stage& stage);

  [[nodiscard]] bool stopped() const noexcept { return stopped_; }
  [[nodiscard]] const std::vector<StageRecord>& records() const noexcept { return records_; }
  // The first failing stage's Status, or ok.
  [[nodiscard]] lib::Status first_error() const noexcept;
  [[nodiscard]] double total_elapsed_ms() const noexcept;
  [[nodiscard]] bool allocations_counted() const noexcept { return bool(allocation_counter_); }

 private:
  OverrunPolicy policy_;
  ProgressCallback on_stage_done_;
  AllocationCounter allocation_counter_;
  std::vector<StageRecord> records_;
  bool stopped_ = false;
};

}  // namespace cgrasp::pipeline
