#include "stages/stream_trajectory.hpp"

namespace cgrasp::pipeline::detail {

lib::Status stream_trajectory(PickParts& parts, const motion::Trajectory& trajectory,
                              std::optional<hal::control::ExecutionReport>& out) {
  CGRASP_RETURN_IF_ERROR(parts.arm->activate());
  out = parts.executor->run(*parts.arm, hal::control::view_of(trajectory));
  const lib::Status stopped =
      parts.arm->state() == hal::LifecycleState::kActive ? parts.arm->deactivate() : lib::Status::ok_status();
  CGRASP_RETURN_IF_ERROR(out->status);
  return stopped;
}

}  // namespace cgrasp::pipeline::detail
