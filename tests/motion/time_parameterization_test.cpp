// Time parameterisation: every sample within the velocity and acceleration limits (checked on
// the stored values and on finite differences of the sampled positions), on the path, exact
// end points; bad input gives typed errors.
#include "cgrasp/motion/time_parameterization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace cgrasp::motion {
namespace {

JointLimits ur5_like_limits() {
  JointLimits limits;
  limits.position_min_rad = JointVector::Constant(-2.0 * M_PI);
  limits.position_max_rad = JointVector::Constant(2.0 * M_PI);
  limits.velocity_max_rad_s << 3.15, 3.15, 3.15, 3.2, 3.2, 3.2;
  limits.acceleration_max_rad_s2 << 8.0, 8.0, 8.0, 12.0, 12.0, 12.0;
  return limits;
}

// Distance from q to the polyline path (rad).
double distance_to_path(const JointPath& path, const JointVector& q) {
  double best = (q - path.front()).norm();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const JointVector d = path[i] - path[i - 1];
    const double len2 = d.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((q - path[i - 1]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (q - (path[i - 1] + s * d)).norm());
  }
  return best;
}

void expect_within_limits(const Trajectory& traj, const JointPath& path, const JointLimits& limits, double v_scale,
                          double a_scale) {
  constexpr double kTol = 1e-9;
  const JointVector v_max = limits.velocity_max_rad_s * v_scale;
  const JointVector a_max = limits.acceleration_max_rad_s2 * a_scale;
  ASSERT_GE(traj.size(), 1u);
  EXPECT_NEAR(traj.duration_s, static_cast<double>(traj.size() - 1) * traj.period_s, 1e-12);
  EXPECT_EQ(traj.positions.front(), path.front());
  EXPECT_EQ(traj.positions.back(), path.back());
  EXPECT_EQ(traj.velocities.front(), JointVector::Zero());
  EXPECT_EQ(traj.velocities.back(), JointVector::Zero());
  const double T = traj.period_s;
  for (std::size_t k = 0; k < traj.size(); ++k) {
    EXPECT_LE(distance_to_path(path, traj.positions[k]), 1e-9) << "sample " << k;
    for (int j = 0; j < kNumJoints; ++j) {
      ASSERT_LE(std::abs(traj.velocities[k][j]), v_max[j] * (1 + kTol)) << "k " << k << " j " << j;
      ASSERT_LE(std::abs(traj.accelerations[k][j]), a_max[j] * (1 + kTol)) << "k " << k << " j " << j;
    }
    if (k > 0) {  // a first difference is a mean velocity over one period
      const JointVector v = (traj.positions[k] - traj.positions[k - 1]) / T;
      for (int j = 0; j < kNumJoints; ++j) ASSERT_LE(std::abs(v[j]), v_max[j] * (1 + 1e-6) + 1e-9);
    }
    if (k > 0 && k + 1 < traj.size()) {  // a second difference is a weighted mean acceleration
      const JointVector a = (traj.positions[k + 1] - 2.0 * traj.positions[k] + traj.positions[k - 1]) / (T * T);
      for (int j = 0; j < kNumJoints; ++j) ASSERT_LE(std::abs(a[j]), a_max[j] * (1 + 1e-6) + 1e-6);
    }
  }
}

TEST(TimeParameterization, RandomPathsRespectLimitsAt125And500Hz) {
  const JointLimits limits = ur5_like_limits();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (const double period_s : {0.008, 0.002}) {
    for (int trial = 0; trial < 40; ++trial) {
      JointPath path;
      const int waypoints = 2 + trial % 5;
      for (int w = 0; w < waypoints; ++w) {
        JointVector q;
        for (int j = 0; j < kNumJoints; ++j) q[j] = angle(rng) * (trial % 3 == 0 ? 0.01 : 1.0);
        path.push_back(q);
      }
      const double scale = trial % 2 == 0 ? 1.0 : 0.3;
      TimeParameterizationOptions options;
      options.period_s = period_s;
      options.velocity_scaling = scale;
      options.acceleration_scaling = scale;
      auto traj = time_parameterize(path, limits, options);
      ASSERT_TRUE(traj.ok()) << traj.status().to_string();
      expect_within_limits(*traj, path, limits, scale, scale);
    }
  }
}

TEST(TimeParameterization, SlowestJointReachesItsLimitOnALongMove) {
  const JointLimits limits = ur5_like_limits();
  JointVector a = JointVector::Zero();
  JointVector b = JointVector::Zero();
  b[0] = 3.0;  // 3 rad at 3.15 rad/s and 8 rad/s^2: cruises, so the peak is the limit
  b[4] = 1.0;
  auto traj = time_parameterize({a, b}, limits, {.period_s = 0.002});
  ASSERT_TRUE(traj.ok());
  double peak = 0.0;
  for (const auto& v : traj->velocities) peak = std::max(peak, std::abs(v[0]));
  // Stretching to a whole period changes the peak by at most a period's share.
  EXPECT_GT(peak, 3.15 * 0.99);
  EXPECT_LE(peak, 3.15 * (1 + 1e-9));
  // The minimum-time rest-to-rest move: 2 v/a + (d - v^2/a)/v.
  const double expected_s = 2.0 * 3.15 / 8.0 + (3.0 - 3.15 * 3.15 / 8.0) / 3.15;
  EXPECT_NEAR(traj->duration_s, expected_s, 0.002 + 1e-9);
  // Joints stay synchronised: joint 4 moves by a third of joint 0 at every sample.
  for (const auto& q : traj->positions) EXPECT_NEAR(q[4], q[0] / 3.0, 1e-12);
}

TEST(TimeParameterization, SingleWaypointAndRepeatedWaypoints) {
  const JointLimits limits = ur5_like_limits();
  const JointVector q = JointVector::Constant(0.5);
  auto one = time_parameterize({q}, limits);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->size(), 1u);
  EXPECT_EQ(one->duration_s, 0.0);
  JointVector q2 = q;
  q2[1] += 0.2;
  auto repeated = time_parameterize({q, q, q2, q2}, limits);
  ASSERT_TRUE(repeated.ok());
  expect_within_limits(*repeated, {q, q2}, limits, 1.0, 1.0);
}

// cgrasp plan --from 1e-320,0,0,0,0,0 --to 0,0,0,0,0,0 aborted with std::length_error: the
// step's limit ratios overflowed and the sample count became NaN.
TEST(TimeParameterization, StepOf1e320RadIsAtRestNotANaNSampleCount) {
  const JointLimits limits = ur5_like_limits();
  const JointVector goal = JointVector::Zero();
  for (const double step_rad : {1e-320, 1e-308, 1e-13}) {
    JointVector start = goal;
    start[0] = step_rad;
    auto traj = time_parameterize({start, goal}, limits);
    ASSERT_TRUE(traj.ok()) << step_rad << ": " << traj.status().message();
    EXPECT_EQ(traj->duration_s, 0.0) << step_rad;
    EXPECT_EQ(traj->positions.back(), goal) << step_rad;
  }
}

TEST(TimeParameterization, BadInputIsATypedError) {
  const JointLimits limits = ur5_like_limits();
  const JointVector q = JointVector::Zero();
  EXPECT_EQ(time_parameterize({}, limits).status().code(), lib::ErrorCode::kInvalidArgument);
  JointVector nan_q = q;
  nan_q[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(time_parameterize({q, nan_q}, limits).status().code(), lib::ErrorCode::kInvalidArgument);
  JointVector far = q;
  far[2] = 7.0;
  EXPECT_EQ(time_parameterize({q, far}, limits).status().code(), lib::ErrorCode::kOutOfRange);
  EXPECT_EQ(time_parameterize({q, q}, limits, {.period_s = 0.0}).status().code(), lib::ErrorCode::kInvalidArgument);
  EXPECT_EQ(time_parameterize({q, q}, limits, {.velocity_scaling = 1.5}).status().code(),
            lib::ErrorCode::kInvalidArgument);
  JointVector b = q;
  b[0] = 3.0;
  EXPECT_EQ(time_parameterize({q, b}, limits, {.period_s = 0.002, .max_samples = 10}).status().code(),
            lib::ErrorCode::kCapacityExceeded);
  JointLimits broken = limits;
  broken.velocity_max_rad_s[1] = 0.0;
  EXPECT_EQ(time_parameterize({q, b}, broken).status().code(), lib::ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace cgrasp::motion
