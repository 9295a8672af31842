// Fixed-capacity storage: a monotonic std::pmr arena over a buffer allocated once at init.
//
// The arena never falls back to the heap. Running out is reported as a typed error by the
// try_ functions; through the std::pmr interface (pmr containers), it throws ArenaExhausted,
// since std::pmr has no other channel: real-time code uses try_allocate / allocate_span.
// Thread safety: none; one arena per thread or per request.
#pragma once

#include <cstddef>
#include <memory>
#include <memory_resource>
#include <new>
#include <span>

#include "cgrasp/lib/result.hpp"

namespace cgrasp::lib {

class ArenaExhausted : public std::bad_alloc {
 public:
  const char* what() const noexcept override { return "cgrasp::lib::FixedArena exhausted"; }
};

class FixedArena final : public std::pmr::memory_resource {
 public:
  // Allocates the backing storage (the only heap allocation the arena ever makes).
  explicit FixedArena(std::size_t capacity_bytes);
  FixedArena(const FixedArena&) = delete;
  FixedArena& operator=(const FixedArena&) = delete;

  // nullptr when the request does not fit; counted in failed_allocations(). Never allocates.
  [[nodiscard]] void* try_allocate(std::size_t bytes, std::size_t alignment) noexcept;

  // n default-initialised objects of trivially destructible T, or kCapacityExceeded.
  template <typename T>
  [[nodiscard]] Result<std::span<T>> allocate_span(std::size_t n) noexcept {
    static_assert(std::is_trivially_destructible_v<T>, "the arena never runs destructors");
    void* p = try_allocate(n * sizeof(T), alignof(T));
    if (p == nullptr && n != 0) return exhausted_status(n * sizeof(T));
    T* first = static_cast<T*>(p);
    for (std::size_t i = 0; i < n; ++i) new (first + i) T;
    return std::span<T>(first, n);
  }

  // Releases everything at once (monotonic arena: individual frees are no-ops).
  void reset() noexcept { used_bytes_ = 0; }

  [[nodiscard]] std::size_t capacity_bytes() const noexcept { return capacity_bytes_; }
  [[nodiscard]] std::size_t used_bytes() const noexcept { return used_bytes_; }
  [[nodiscard]] std::size_t peak_bytes() const noexcept { return peak_bytes_; }
  [[nodiscard]] std::size_t failed_allocations() const noexcept { return failed_allocations_; }

 private:
  void* do_allocate(std::size_t bytes, std::size_t alignment) override;
  void do_deallocate(void*, std::size_t, std::size_t) noexcept override {}
  bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override { return this == &other; }
  Status exhausted_status(std::size_t requested_bytes) const noexcept;

  std::unique_ptr<std::byte[]> storage_;
  std::size_t capacity_bytes_ = 0;
  std::size_t used_bytes_ = 0;
  std::size_t peak_bytes_ = 0;
  std::size_t failed_allocations_ = 0;
};

}  // namespace cgrasp::lib
