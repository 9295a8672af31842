// Internal: eight doubles treated as one value, held in a vector unit's own registers (GCC
// vector extensions): one 512-bit vector (AVX-512), two 256-bit (AVX2) or four 128-bit (SSE2,
// NEON). A function compiled for one unit uses the Lanes of its width; the same source then
// lowers to that unit's instructions without spills. Element-wise arithmetic, with a double on
// either side, selects, abs and the minimum across the lanes, all inlined.
// The lanes hold no NaN where max, min or min_coeff are used (the callers check their input
// finite): they are plain selects.
#pragma once

#include <cstdint>
#include <limits>

namespace cgrasp::motion::detail {

// GCC takes vector_size only from a constant, not from a template argument: one per width.
template <int kWidth>
struct NativeVector;
template <>
struct NativeVector<2> {
  using Vector = double __attribute__((vector_size(16)));
  using Bits = std::int64_t __attribute__((vector_size(16)));
};
template <>
struct NativeVector<4> {
  using Vector = double __attribute__((vector_size(32)));
  using Bits = std::int64_t __attribute__((vector_size(32)));
};
template <>
struct NativeVector<8> {
  using Vector = double __attribute__((vector_size(64)));
  using Bits = std::int64_t __attribute__((vector_size(64)));
};

template <int kWidth>
struct Lanes {
  static constexpr int kCount = 8;
  static constexpr int kParts = kCount / kWidth;
  using Vector = typename NativeVector<kWidth>::Vector;
  using Bits = typename NativeVector<kWidth>::Bits;

  Vector part[kParts];  // Lanes{} is all zeros

  [[gnu::always_inline]] static Lanes splat(double v) {
    Lanes out;
    for (Vector& p : out.part) p = Vector{} + v;
    return out;
  }
  [[gnu::always_inline]] double operator[](int k) const { return part[k / kWidth][k % kWidth]; }
  [[gnu::always_inline]] void set(int k, double v) { part[k / kWidth][k % kWidth] = v; }

  template <typename Op>
  [[gnu::always_inline]] static Lanes map(const Lanes& a, const Lanes& b, Op op) {
    Lanes out;
    for (int i = 0; i < kParts; ++i) out.part[i] = op(a.part[i], b.part[i]);
    return out;
  }
  template <typename Op>
  [[gnu::always_inline]] static Lanes map(const Lanes& a, Op op) {
    Lanes out;
    for (int i = 0; i < kParts; ++i) out.part[i] = op(a.part[i]);
    return out;
  }

  [[gnu::always_inline]] friend Lanes operator+(const Lanes& a, const Lanes& b) {
    return map(a, b, [](Vector x, Vector y) { return x + y; });
  }
  [[gnu::always_inline]] friend Lanes operator-(const Lanes& a, const Lanes& b) {
    return map(a, b, [](Vector x, Vector y) { return x - y; });
  }
  [[gnu::always_inline]] friend Lanes operator*(const Lanes& a, const Lanes& b) {
    return map(a, b, [](Vector x, Vector y) { return x * y; });
  }
  [[gnu::always_inline]] friend Lanes operator/(const Lanes& a, const Lanes& b) {
    return map(a, b, [](Vector x, Vector y) { return x / y; });
  }
  [[gnu::always_inline]] friend Lanes operator+(const Lanes& a, double s) {
    return map(a, [s](Vector x) { return x + s; });
  }
  [[gnu::always_inline]] friend Lanes operator+(double s, const Lanes& a) {
    return map(a, [s](Vector x) { return s + x; });
  }
  [[gnu::always_inline]] friend Lanes operator-(const Lanes& a, double s) {
    return map(a, [s](Vector x) { return x - s; });
  }
  [[gnu::always_inline]] friend Lanes operator-(double s, const Lanes& a) {
    return map(a, [s](Vector x) { return s - x; });
  }
  [[gnu::always_inline]] friend Lanes operator*(const Lanes& a, double s) {
    return map(a, [s](Vector x) { return x * s; });
  }
  [[gnu::always_inline]] friend Lanes operator*(double s, const Lanes& a) {
    return map(a, [s](Vector x) { return s * x; });
  }
  [[gnu::always_inline]] friend Lanes operator-(const Lanes& a) {
    return map(a, [](Vector x) { return -x; });
  }

  [[gnu::always_inline]] friend Lanes max(const Lanes& a, const Lanes& b) {
    return map(a, b, [](Vector x, Vector y) { return x > y ? x : y; });
  }
  [[gnu::always_inline]] friend Lanes min(const Lanes& a, const Lanes& b) {
    return map(a, b, [](Vector x, Vector y) { return x < y ? x : y; });
  }
  [[gnu::always_inline]] friend Lanes abs(const Lanes& a) {
    return map(a, [](Vector x) {
      return reinterpret_cast<Vector>(reinterpret_cast<Bits>(x) & std::numeric_limits<std::int64_t>::max());
    });
  }
  [[gnu::always_inline]] friend double min_coeff(const Lanes& a) {
    Vector m = a.part[0];
    for (int i = 1; i < kParts; ++i) m = m < a.part[i] ? m : a.part[i];
    // Halve the vector with shuffles down to two doubles.
    if constexpr (kWidth == 8) {
      Vector swapped = __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3);
      m = m < swapped ? m : swapped;
      swapped = __builtin_shufflevector(m, m, 2, 3, 0, 1, 6, 7, 4, 5);
      m = m < swapped ? m : swapped;
    } else if constexpr (kWidth == 4) {
      const Vector swapped = __builtin_shufflevector(m, m, 2, 3, 0, 1);
      m = m < swapped ? m : swapped;
    }
    return m[0] < m[1] ? m[0] : m[1];
  }
};

}  // namespace cgrasp::motion::detail
