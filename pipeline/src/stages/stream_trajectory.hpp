// Streams one trajectory to the arm. The arm's motion program runs only while a trajectory
// streams: it stops itself when its targets stop coming (the robot's keepalive), so it is
// started and stopped around each one. out: the executor's report.
#pragma once

#include <optional>

#include "cgrasp/hal/control/cyclic_executor.hpp"
#include "cgrasp/motion/trajectory.hpp"
#include "cgrasp/pipeline/pick_pipeline.hpp"

namespace cgrasp::pipeline::detail {

lib::Status stream_trajectory(PickParts& parts, const motion::Trajectory& trajectory,
                              std::optional<hal::control::ExecutionReport>& out);

}  // namespace cgrasp::pipeline::detail
