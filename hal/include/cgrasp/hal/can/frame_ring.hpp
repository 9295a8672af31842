// FrameRing: a fixed-capacity FIFO of CAN frames, sized once at init (the TX queue of both
// CanBus backends and the receive queue of a virtual endpoint).
//
// Real-time safety: reset(capacity) allocates; push/pop/front never do.
#pragma once

#include <cstddef>
#include <memory>

#include "cgrasp/hal/can/can_frame.hpp"

namespace cgrasp::hal::can {

class FrameRing {
 public:
  FrameRing() = default;
  // Allocates room for `capacity` frames and empties the ring.
  void reset(std::size_t capacity) {
    storage_ = std::make_unique<CanFrame[]>(capacity);
    capacity_ = capacity;
    clear();
  }
  void clear() noexcept {
    head_ = 0;
    size_ = 0;
  }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] bool full() const noexcept { return size_ == capacity_; }

  // False (and nothing stored) when full.
  bool push(const CanFrame& frame) noexcept {
    if (full()) return false;
    storage_[(head_ + size_) % capacity_] = frame;
    ++size_;
    return true;
  }
  // Precondition: !empty().
  [[nodiscard]] const CanFrame& front() const noexcept { return storage_[head_]; }
  [[nodiscard]] CanFrame& front() noexcept { return storage_[head_]; }
  void pop() noexcept {
    if (empty()) return;
    head_ = (head_ + 1) % capacity_;
    --size_;
  }

 private:
  std::unique_ptr<CanFrame[]> storage_;
  std::size_t capacity_ = 0;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace cgrasp::hal::can
