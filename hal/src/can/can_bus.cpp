#include "cgrasp/hal/can/can_bus.hpp"

namespace cgrasp::hal::can {

lib::Status CanBusOptions::add_filter(CanFilter filter) noexcept {
  if (filter_count >= kMaxFilters) {
    return lib::make_error(lib::ErrorCode::kCapacityExceeded, "at most %zu CAN filters", kMaxFilters);
  }
  filters[filter_count++] = filter;
  return lib::Status::ok_status();
}

lib::Status CanBusOptions::validate(const char* backend) const noexcept {
  if (tx_queue_capacity == 0 || filter_count > kMaxFilters) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "%s: tx_queue_capacity must be >= 1 and filters <= %zu (got %zu, %zu)", backend, kMaxFilters,
                           tx_queue_capacity, filter_count);
  }
  return lib::Status::ok_status();
}

}  // namespace cgrasp::hal::can
