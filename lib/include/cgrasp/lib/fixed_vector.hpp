// FixedVector<T>: a vector whose capacity is fixed at construction (init time).
//
// push_back past capacity returns kCapacityExceeded and leaves the vector unchanged: no
// reallocation, no truncation that the caller does not see.
// Real-time safety: only the constructor allocates; every other member is allocation-free.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <type_traits>
#include <utility>

#include "cgrasp/lib/status.hpp"

namespace cgrasp::lib {

template <typename T>
class FixedVector {
  static_assert(std::is_default_constructible_v<T> && std::is_move_assignable_v<T>);

 public:
  FixedVector() = default;
  explicit FixedVector(std::size_t capacity)
      : storage_(capacity ? std::make_unique<T[]>(capacity) : nullptr), capacity_(capacity) {}

  [[nodiscard]] Status push_back(T value) noexcept(std::is_nothrow_move_assignable_v<T>) {
    if (size_ == capacity_) {
      return make_error(ErrorCode::kCapacityExceeded, "FixedVector full at capacity %zu", capacity_);
    }
    storage_[size_++] = std::move(value);
    return Status::ok_status();
  }
  // Sets the size to n (elements keep their old values), or kCapacityExceeded.
  [[nodiscard]] Status resize(std::size_t n) noexcept {
    if (n > capacity_) {
      return make_error(ErrorCode::kCapacityExceeded, "FixedVector resize to %zu > capacity %zu", n, capacity_);
    }
    size_ = n;
    return Status::ok_status();
  }
  void clear() noexcept { size_ = 0; }
  void pop_back() noexcept {
    if (size_ > 0) --size_;
  }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] bool full() const noexcept { return size_ == capacity_; }

  T& operator[](std::size_t i) noexcept { return storage_[i]; }
  const T& operator[](std::size_t i) const noexcept { return storage_[i]; }
  T& back() noexcept { return storage_[size_ - 1]; }
  T* data() noexcept { return storage_.get(); }
  const T* data() const noexcept { return storage_.get(); }
  T* begin() noexcept { return data(); }
  T* end() noexcept { return data() + size_; }
  const T* begin() const noexcept { return data(); }
  const T* end() const noexcept { return data() + size_; }
  [[nodiscard]] std::span<T> span() noexcept { return {data(), size_}; }
  [[nodiscard]] std::span<const T> span() const noexcept { return {data(), size_}; }

 private:
  std::unique_ptr<T[]> storage_;
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
};

}  // namespace cgrasp::lib
