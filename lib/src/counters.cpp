#include "cgrasp/lib/counters.hpp"

#include <algorithm>

namespace cgrasp::lib {

CounterRegistry::CounterRegistry(std::size_t capacity)
    : counters_(std::make_unique<Counter[]>(capacity)), capacity_(capacity) {}

const Counter* CounterRegistry::find(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < size_; ++i) {
    if (counters_[i].name() == name) return &counters_[i];
  }
  return nullptr;
}

Result<Counter*> CounterRegistry::counter(std::string_view name) noexcept {
  if (const Counter* existing = find(name)) return const_cast<Counter*>(existing);
  const std::size_t colon = name.find(": ");
  if (colon == 0 || colon == std::string_view::npos || colon + 2 >= name.size()) {
    return make_error(ErrorCode::kInvalidArgument, "counter name '%.*s' is not 'module: event'",
                      static_cast<int>(name.size()), name.data());
  }
  if (name.size() > Counter::kMaxNameBytes) {
    return make_error(ErrorCode::kInvalidArgument, "counter name '%.*s' longer than %zu bytes",
                      static_cast<int>(name.size()), name.data(), Counter::kMaxNameBytes);
  }
  if (size_ == capacity_) {
    return make_error(ErrorCode::kCapacityExceeded, "counter registry full (%zu counters)", capacity_);
  }
  Counter& c = counters_[size_++];
  std::copy(name.begin(), name.end(), c.name_.begin());
  c.name_length_ = name.size();
  return &c;
}

}  // namespace cgrasp::lib
