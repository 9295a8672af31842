// The global operator new / delete replacements that make AllocationProbe count. They live in
// the same object file as AllocationProbe so that any binary using a probe pulls them in.
#include "cgrasp/lib/alloc_probe.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {

std::atomic<std::uint64_t> g_allocations{0};
std::atomic<std::uint64_t> g_bytes{0};
thread_local std::uint64_t t_allocations = 0;
thread_local std::uint64_t t_bytes = 0;

void count(std::size_t bytes) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(bytes, std::memory_order_relaxed);
  ++t_allocations;
  t_bytes += bytes;
}

void* allocate(std::size_t bytes) noexcept {
  count(bytes);
  return std::malloc(bytes == 0 ? 1 : bytes);
}

void* allocate_aligned(std::size_t bytes, std::align_val_t alignment) noexcept {
  count(bytes);
  const auto a = static_cast<std::size_t>(alignment);
  const std::size_t rounded = ((bytes == 0 ? 1 : bytes) + a - 1) / a * a;
  return std::aligned_alloc(a, rounded);
}

}  // namespace

void* operator new(std::size_t bytes) {
  if (void* p = allocate(bytes)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t bytes) {
  if (void* p = allocate(bytes)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept { return allocate(bytes); }
void* operator new[](std::size_t bytes, const std::nothrow_t&) noexcept { return allocate(bytes); }
void* operator new(std::size_t bytes, std::align_val_t alignment) {
  if (void* p = allocate_aligned(bytes, alignment)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t bytes, std::align_val_t alignment) {
  if (void* p = allocate_aligned(bytes, alignment)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t bytes, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_aligned(bytes, alignment);
}
void* operator new[](std::size_t bytes, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_aligned(bytes, alignment);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace cgrasp::lib {

AllocationProbe::AllocationProbe(Scope scope) noexcept : scope_(scope) { reset(); }

void AllocationProbe::reset() noexcept {
  start_allocations_ = scope_ == Scope::kThisThread ? t_allocations : g_allocations.load();
  start_bytes_ = scope_ == Scope::kThisThread ? t_bytes : g_bytes.load();
}

std::uint64_t AllocationProbe::allocations() const noexcept {
  return (scope_ == Scope::kThisThread ? t_allocations : g_allocations.load()) - start_allocations_;
}

std::uint64_t AllocationProbe::bytes() const noexcept {
  return (scope_ == Scope::kThisThread ? t_bytes : g_bytes.load()) - start_bytes_;
}

}  // namespace cgrasp::lib
