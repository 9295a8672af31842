#include "cgrasp/pipeline/stage_runner.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "cgrasp/lib/alloc_probe.hpp"

namespace cgrasp::pipeline {
namespace {

using namespace std::chrono_literals;

lib::Status ok_stage(const lib::Budget&) { return lib::Status::ok_status(); }

TEST(StageRunner, RecordsEveryStageInOrder) {
  std::vector<std::string> progress;
  StageRunner runner(OverrunPolicy::kAbort, [&](const StageRecord& r) { progress.push_back(r.name); });
  EXPECT_TRUE(runner.run("perceive", 100.0, ok_stage).ok());
  EXPECT_TRUE(runner.run("grasp", 100.0, ok_stage).ok());
  ASSERT_EQ(runner.records().size(), 2u);
  EXPECT_EQ(runner.records()[1].name, "grasp");
  EXPECT_EQ(runner.records()[1].outcome, StageOutcome::kOk);
  EXPECT_EQ(progress, (std::vector<std::string>{"perceive", "grasp"}));
  EXPECT_TRUE(runner.first_error().ok());
}

TEST(StageRunner, FailureStopsAndLaterStagesAreSkipped) {
  StageRunner runner(OverrunPolicy::kKeepBestSoFar);
  bool later_ran = false;
  const lib::Status s =
      runner.run("plan", 50.0, [](const lib::Budget&) { return lib::Status(lib::ErrorCode::kNoSolution, "no path"); });
  EXPECT_EQ(s.code(), lib::ErrorCode::kNoSolution);
  EXPECT_TRUE(runner.stopped());
  const lib::Status skipped = runner.run("execute", 50.0, [&](const lib::Budget&) {
    later_ran = true;
    return lib::Status::ok_status();
  });
  EXPECT_FALSE(later_ran);
  EXPECT_EQ(skipped.code(), lib::ErrorCode::kFailedPrecondition);
  EXPECT_EQ(runner.records()[1].outcome, StageOutcome::kSkipped);
  EXPECT_EQ(runner.first_error().code(), lib::ErrorCode::kNoSolution);
}

TEST(StageRunner, OverrunAbortsUnderAbortPolicy) {
  StageRunner runner(OverrunPolicy::kAbort);
  const lib::Status s = runner.run("grasp", 1.0, [](const lib::Budget&) {
    std::this_thread::sleep_for(5ms);
    return lib::Status::ok_status();
  });
  EXPECT_EQ(s.code(), lib::ErrorCode::kTimeout);
  EXPECT_EQ(runner.records()[0].outcome, StageOutcome::kOverBudget);
  EXPECT_GE(runner.records()[0].elapsed_ms, 5.0);
  EXPECT_TRUE(runner.stopped());
}

TEST(StageRunner, OverrunIsReportedButKeptUnderKeepBestSoFar) {
  StageRunner runner(OverrunPolicy::kKeepBestSoFar);
  const lib::Status s = runner.run("grasp", 1.0, [](const lib::Budget&) {
    std::this_thread::sleep_for(3ms);
    return lib::Status::ok_status();
  });
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(runner.records()[0].outcome, StageOutcome::kOverBudget);
  EXPECT_FALSE(runner.stopped());
}

TEST(StageRunner, StageSeesItsBudget) {
  StageRunner runner(OverrunPolicy::kAbort);
  lib::Nanoseconds seen{};
  EXPECT_TRUE(runner
                  .run("integrate", 33.0,
                       [&](const lib::Budget& b) {
                         seen = b.allowed();
                         return lib::Status::ok_status();
                       })
                  .ok());
  EXPECT_EQ(std::chrono::duration_cast<std::chrono::microseconds>(seen).count(), 33000);
}

TEST(StageRunner, CountsAllocationsWithACounter) {
  lib::AllocationProbe probe(lib::AllocationProbe::Scope::kAllThreads);
  StageRunner runner(OverrunPolicy::kAbort, {}, [&probe] { return probe.allocations(); });
  EXPECT_TRUE(runner.allocations_counted());
  EXPECT_TRUE(runner
                  .run("allocates", 100.0,
                       [](const lib::Budget&) {
                         auto p = std::make_unique<std::array<char, 256>>();
                         asm volatile("" : : "r"(p.get()) : "memory");
                         return lib::Status::ok_status();
                       })
                  .ok());
  EXPECT_TRUE(runner.run("quiet", 100.0, ok_stage).ok());
  EXPECT_GE(runner.records()[0].allocations, 1u);
  EXPECT_EQ(runner.records()[1].allocations, 0u);
}

}  // namespace
}  // namespace cgrasp::pipeline
