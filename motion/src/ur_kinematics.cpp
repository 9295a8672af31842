#include "cgrasp/motion/ur_kinematics.hpp"

#include "sincos.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cgrasp::motion {
namespace {

constexpr double kPi = std::numbers::pi;
// acos/asin arguments this far beyond +-1 are round-off at a reach boundary, not misses.
constexpr double kBoundaryTolerance = 1e-10;
// Two DH solutions closer than this on every joint are one solution (coinciding branches).
constexpr double kSameSolution_rad = 1e-9;

// sin and cos of the UR alphas, exact (no round-off of pi/2).
constexpr std::array<double, 6> kSinAlpha = {1.0, 0.0, 0.0, 1.0, -1.0, 0.0};
constexpr std::array<double, 6> kCosAlpha = {0.0, 1.0, 1.0, 0.0, 0.0, 1.0};

double wrap_pi(double a) noexcept {
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha), from the sine and cosine of theta.
lib::Isometry3 dh_transform_sc(int i, double st, double ct, double d, double a) noexcept {
  const double ca = kCosAlpha[i];
  const double sa = kSinAlpha[i];
  lib::Isometry3 X = lib::Isometry3::Identity();
  auto& m = X.matrix();
  m(0, 0) = ct;
  m(0, 1) = -st * ca;
  m(0, 2) = st * sa;
  m(0, 3) = a * ct;
  m(1, 0) = st;
  m(1, 1) = ct * ca;
  m(1, 2) = -ct * sa;
  m(1, 3) = a * st;
  m(2, 0) = 0;
  m(2, 1) = sa;
  m(2, 2) = ca;
  m(2, 3) = d;
  return X;
}

lib::Isometry3 dh_transform(int i, double theta, double d, double a) noexcept {
  return dh_transform_sc(i, std::sin(theta), std::cos(theta), d, a);
}

std::array<double, 6> d_of(const UrDhParameters& dh) noexcept { return {dh.d1_m, 0.0, 0.0, dh.d4_m, dh.d5_m, dh.d6_m}; }
std::array<double, 6> a_of(const UrDhParameters& dh) noexcept { return {0.0, dh.a2_m, dh.a3_m, 0.0, 0.0, 0.0}; }

// acos of x when |x| <= 1 up to round-off; false when the value is out of reach.
bool safe_acos(double x, double& out) noexcept {
  if (!(std::abs(x) <= 1.0 + kBoundaryTolerance)) return false;
  out = std::acos(std::clamp(x, -1.0, 1.0));
  return true;
}

bool is_new(const std::array<JointVector, 8>& sols, int count, const JointVector& t) noexcept {
  for (int k = 0; k < count; ++k) {
    double worst = 0.0;
    for (int j = 0; j < kNumJoints; ++j) worst = std::max(worst, std::abs(wrap_pi(sols[k][j] - t[j])));
    if (worst < kSameSolution_rad) return false;
  }
  return true;
}

}  // namespace

void ur_dh_frames(const UrDhParameters& dh, const JointVector& theta_rad, std::array<lib::Isometry3, 7>& X_Ai,
                  const lib::Isometry3& X_A0) noexcept {
  const auto d = d_of(dh);
  const auto a = a_of(dh);
  X_Ai[0] = X_A0;
  for (int i = 0; i < kNumJoints; ++i) {
    double s = 0.0;
    double c = 0.0;
    detail::sincos_rad(theta_rad[i], s, c);
    // X_Ai[i] A_i with A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha) written out by columns (r0, r1, r2
    // of X_Ai[i]'s rotation): a third of the flops of a general transform product.
    const auto& R = X_Ai[i].linear();
    const lib::Vector3 c0 = c * R.col(0) + s * R.col(1);
    const lib::Vector3 perp = c * R.col(1) - s * R.col(0);
    auto& out = X_Ai[i + 1].matrix();
    out.block<3, 1>(0, 0) = c0;
    out.block<3, 1>(0, 1) = kCosAlpha[i] * perp + kSinAlpha[i] * R.col(2);
    out.block<3, 1>(0, 2) = kCosAlpha[i] * R.col(2) - kSinAlpha[i] * perp;
    out.block<3, 1>(0, 3) = X_Ai[i].translation() + a[i] * c0 + d[i] * R.col(2);
    out.row(3) << 0.0, 0.0, 0.0, 1.0;
  }
}

lib::Isometry3 ur_dh_forward(const UrDhParameters& dh, const JointVector& theta_rad) noexcept {
  std::array<lib::Isometry3, 7> frames;
  ur_dh_frames(dh, theta_rad, frames);
  return frames[6];
}

// One function of about 80 lines on purpose: the closed form reads top to bottom as its
// derivation (shoulder pan, wrist 2, wrist 3, the planar shoulder-elbow pair, wrist 1), and
// the three nested sign loops are the 2 x 2 x 2 solution branches. Helpers per step would
// each take and return most of the dozen intermediates (t1, z1, t5, t6, X_14, c3) that the
// later steps read.
int ur_dh_inverse(const UrDhParameters& dh, const lib::Isometry3& X_06_target, std::array<JointVector, 8>& theta_rad,
                  double theta6_hint_rad) noexcept {
  if (!X_06_target.matrix().allFinite()) return 0;
  const auto d = d_of(dh);
  const auto a = a_of(dh);
  const lib::Matrix3 R = X_06_target.linear();
  const lib::Vector3 p = X_06_target.translation();
  const lib::Vector3 n = R.col(0);
  const lib::Vector3 o = R.col(1);
  const lib::Vector3 z6 = R.col(2);

  // Shoulder pan: the wrist centre p5 lies d4 off the plane the arm moves in.
  const lib::Vector3 p5 = p - dh.d6_m * z6;
  const double r_m = std::hypot(p5.x(), p5.y());
  if (!(r_m > 0.0)) return 0;  // on axis 1 with d4 != 0: out of reach; d4 = 0: pan undefined
  double psi = 0.0;
  if (!safe_acos(dh.d4_m / r_m, psi)) return 0;  // wrist centre inside the d4 cylinder
  const double phi = std::atan2(p5.y(), p5.x());

  int count = 0;
  for (const double s1_sign : {1.0, -1.0}) {
    const double t1 = phi + s1_sign * psi + kPi / 2.0;
    const double s1 = std::sin(t1);
    const double c1 = std::cos(t1);
    const lib::Vector3 z1(s1, -c1, 0.0);  // shoulder-lift axis at this pan angle

    // Wrist 2: z1 seen from the flange is (s5 c6, -s5 s6, c5); atan2 keeps theta5 accurate
    // near the wrist singularity where acos(c5) would lose half the digits.
    const double nz = n.dot(z1);
    const double oz = o.dot(z1);
    const double t5_abs = std::atan2(std::hypot(nz, oz), z6.dot(z1));
    for (const double s5_sign : {1.0, -1.0}) {
      const double t5 = s5_sign * t5_abs;
      const double s5 = std::sin(t5);
      // Wrist 3 from where z1 lies in the flange frame. At the wrist singularity axes 2, 3, 4
      // and 6 are parallel and theta6 is free: the hint is used when the elbow then reaches,
      // else the sampled theta6 that leaves the elbow the most margin.
      const bool singular = std::abs(s5) < kWristSingularSin;
      double t6 = singular ? theta6_hint_rad : std::atan2(-oz / s5, nz / s5);
      double x = 0.0;
      double y = 0.0;
      double c3 = 0.0;
      lib::Isometry3 X_14;
      // Planar 2R (shoulder lift, elbow) on X_14 = A1^-1 X_06_target A6^-1 A5^-1.
      const auto solve_planar = [&](double theta6) {
        X_14 = dh_transform(0, t1, d[0], a[0]).inverse() * X_06_target * dh_transform(5, theta6, d[5], a[5]).inverse() *
               dh_transform(4, t5, d[4], a[4]).inverse();
        x = X_14.translation().x();
        y = X_14.translation().y();
        c3 = (x * x + y * y - dh.a2_m * dh.a2_m - dh.a3_m * dh.a3_m) / (2.0 * dh.a2_m * dh.a3_m);
      };
      solve_planar(t6);
      if (singular && !(std::abs(c3) <= 1.0)) {
        constexpr int kSamples = 64;
        double best_t6 = t6;
        double best_c3 = c3;
        for (int k = 1; k < kSamples; ++k) {
          const double candidate = theta6_hint_rad + 2.0 * kPi * k / kSamples;
          solve_planar(candidate);
          if (std::abs(c3) < std::abs(best_c3)) {
            best_c3 = c3;
            best_t6 = candidate;
          }
        }
        t6 = best_t6;
        solve_planar(t6);
      }
      double t3_abs = 0.0;
      if (!safe_acos(c3, t3_abs)) continue;  // beyond the elbow's reach
      const double t234 = std::atan2(X_14.linear()(1, 0), X_14.linear()(0, 0));
      for (const double s3_sign : {1.0, -1.0}) {
        const double t3 = s3_sign * t3_abs;
        const double t2 = std::atan2(y, x) - std::atan2(dh.a3_m * std::sin(t3), dh.a2_m + dh.a3_m * std::cos(t3));
        const double t4 = t234 - t2 - t3;
        JointVector t;
        t << wrap_pi(t1), wrap_pi(t2), wrap_pi(t3), wrap_pi(t4), wrap_pi(t5), wrap_pi(t6);
        if (!t.allFinite() || !is_new(theta_rad, count, t)) continue;
        theta_rad[count++] = t;
      }
    }
  }
  return count;
}

}  // namespace cgrasp::motion
