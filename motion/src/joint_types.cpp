#include "cgrasp/motion/joint_types.hpp"

#include <cmath>

namespace cgrasp::motion {

lib::Status check_finite(const JointVector& q) noexcept {
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(q[i])) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "joint %d is not finite (%g)", i, q[i]);
    }
  }
  return lib::Status::ok_status();
}

}  // namespace cgrasp::motion
