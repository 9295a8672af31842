// Internal: sine and cosine of one angle in one call, branch-free, for the forward kinematics
// of every collision check (libm's sin and cos cost about 20 ns each here, more than the rest
// of a link's transform). Reduction by pi/2 in three parts (Cody and Waite), then the minimax
// polynomials of fdlibm's __kernel_sin and __kernel_cos on [-pi/4, pi/4]; within 2 ulp of the
// true values for |x| <= 2^20 rad (tests/motion/kinematics_test.cpp compares with libm).
// NaN in, NaN out; beyond 2^20 rad the result is not accurate.
// Real-time safety: allocation-free, noexcept, no table.
#pragma once

#include <cstdint>

namespace cgrasp::motion::detail {

// The reduction of x by pi/2 and the two polynomials, for one double or for the lanes of a
// vector of doubles (the same operations in the same order, so each lane is the scalar result): n,
// the multiple of pi/2 taken off, and the sine and cosine of what is left.
template <typename T>
[[gnu::always_inline]] inline void reduce_by_half_pi(const T& x, T& n, T& sin_r, T& cos_r) noexcept {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;   // next 33 bits
  constexpr double kPio2_2t = 2.02226624879595063154e-21;  // pi/2 - (kPio2_1 + kPio2_2)
  constexpr double kRound = 6755399441055744.0;            // 1.5 * 2^52: adding it rounds to an integer
  n = (x * kTwoOverPi + kRound) - kRound;
  const T r = ((x - n * kPio2_1) - n * kPio2_2) - n * kPio2_2t;
  const T z = r * r;
  sin_r = r + r * z *
                  (-1.66666666666666324348e-01 +
                   z * (8.33333333332248946124e-03 +
                        z * (-1.98412698298579493134e-04 +
                             z * (2.75573137070700676789e-06 +
                                  z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  cos_r = 1.0 - 0.5 * z +
          z * z *
              (4.16666666666666019037e-02 +
               z * (-1.38888888888741095749e-03 +
                    z * (2.48015872894767294178e-05 +
                         z * (-2.75573143513906633035e-07 +
                              z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
}

inline void sincos_rad(double x, double& sin_out, double& cos_out) noexcept {
  double n = 0.0, sin_r = 0.0, cos_r = 0.0;
  reduce_by_half_pi(x, n, sin_r, cos_r);
  // The quadrant n mod 4 (two's complement keeps it right for negative n); a NaN or huge n
  // (whose r is NaN or meaningless anyway) takes quadrant 0 rather than an undefined cast.
  const auto quadrant = static_cast<std::int64_t>(n > -1e15 && n < 1e15 ? n : 0.0) & 3;
  const double s = (quadrant & 1) != 0 ? cos_r : sin_r;
  const double c = (quadrant & 1) != 0 ? sin_r : cos_r;
  sin_out = (quadrant & 2) != 0 ? -s : s;
  cos_out = ((quadrant + 1) & 2) != 0 ? -c : c;
}

}  // namespace cgrasp::motion::detail
