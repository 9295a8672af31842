#include "cgrasp/lib/arena.hpp"

#include <cstdint>

namespace cgrasp::lib {

FixedArena::FixedArena(std::size_t capacity_bytes)
    : storage_(capacity_bytes ? std::make_unique<std::byte[]>(capacity_bytes) : nullptr),
      capacity_bytes_(capacity_bytes) {}

void* FixedArena::try_allocate(std::size_t bytes, std::size_t alignment) noexcept {
  if (bytes == 0) bytes = 1;  // distinct non-null pointers, as operator new gives
  const auto base = reinterpret_cast<std::uintptr_t>(storage_.get());
  const std::uintptr_t current = base + used_bytes_;
  const std::uintptr_t aligned = (current + (alignment - 1)) & ~(std::uintptr_t{alignment} - 1);
  const std::size_t padding = aligned - current;
  if (storage_ == nullptr || padding > capacity_bytes_ - used_bytes_ ||
      bytes > capacity_bytes_ - used_bytes_ - padding) {
    ++failed_allocations_;
    return nullptr;
  }
  std::byte* const p = storage_.get() + used_bytes_ + padding;  // a pointer from the storage, not from an integer
  used_bytes_ += padding + bytes;
  if (used_bytes_ > peak_bytes_) peak_bytes_ = used_bytes_;
  return p;
}

void* FixedArena::do_allocate(std::size_t bytes, std::size_t alignment) {
  void* p = try_allocate(bytes, alignment);
  if (p == nullptr) throw ArenaExhausted();
  return p;
}

Status FixedArena::exhausted_status(std::size_t requested_bytes) const noexcept {
  return make_error(ErrorCode::kCapacityExceeded, "arena exhausted: %zu bytes requested, %zu of %zu used",
                    requested_bytes, used_bytes_, capacity_bytes_);
}

}  // namespace cgrasp::lib
