#include "cgrasp/hal/camera/depth_camera.hpp"

#include <cmath>

namespace cgrasp::hal {

lib::Status validate(const CameraIntrinsics& k) noexcept {
  const bool finite = std::isfinite(k.fx) && std::isfinite(k.fy) && std::isfinite(k.cx) && std::isfinite(k.cy) &&
                      std::isfinite(k.min_range_m) && std::isfinite(k.max_range_m);
  if (!finite) return lib::Status(lib::ErrorCode::kInvalidArgument, "camera intrinsics are not finite");
  if (k.width <= 0 || k.height <= 0) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "image size %dx%d is not positive", k.width, k.height);
  }
  if (k.fx <= 0.0 || k.fy <= 0.0) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "focal lengths fx=%g fy=%g must be > 0", k.fx, k.fy);
  }
  if (k.cx < 0.0 || k.cx > k.width || k.cy < 0.0 || k.cy > k.height) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "principal point (%g, %g) outside the %dx%d image", k.cx,
                           k.cy, k.width, k.height);
  }
  if (!(k.min_range_m > 0.0 && k.min_range_m < k.max_range_m)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "range [%g, %g] m must satisfy 0 < min < max",
                           k.min_range_m, k.max_range_m);
  }
  return lib::Status::ok_status();
}

}  // namespace cgrasp::hal
