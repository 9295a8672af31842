#include "cgrasp/motion/time_parameterization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace cgrasp::motion {
namespace {

using lib::ErrorCode;
using lib::make_error;

// Steps shorter than this are skipped: a limit ratio v_max / step overflows to inf below about
// 1e-308 rad (a start 1e-320 rad from the goal made the sample count NaN), and no controller
// resolves them.
constexpr double kNegligibleStepRad = 1e-12;

// A rest-to-rest profile of s from 0 to 1: accelerate at accel, cruise at peak, decelerate.
struct SegmentProfile {
  JointVector start;
  JointVector delta;   // end - start
  double accel = 0.0;  // 1/s^2
  double peak = 0.0;   // 1/s
  double accel_time_s = 0.0;
  double cruise_time_s = 0.0;
  double duration_s = 0.0;
};

SegmentProfile make_profile(const JointVector& a, const JointVector& b, const JointVector& v_max,
                            const JointVector& a_max) {
  SegmentProfile p;
  p.start = a;
  p.delta = b - a;
  double sd_max = std::numeric_limits<double>::infinity();
  double sdd_max = std::numeric_limits<double>::infinity();
  for (int j = 0; j < kNumJoints; ++j) {
    const double d = std::abs(p.delta[j]);
    if (d == 0.0) continue;
    sd_max = std::min(sd_max, v_max[j] / d);
    sdd_max = std::min(sdd_max, a_max[j] / d);
  }
  p.accel = sdd_max;
  if (sd_max * sd_max / sdd_max >= 1.0) {  // never reaches the speed limit: triangular
    p.accel_time_s = std::sqrt(1.0 / sdd_max);
    p.peak = sdd_max * p.accel_time_s;
    p.cruise_time_s = 0.0;
  } else {
    p.accel_time_s = sd_max / sdd_max;
    p.peak = sd_max;
    p.cruise_time_s = (1.0 - sd_max * sd_max / sdd_max) / sd_max;
  }
  p.duration_s = 2.0 * p.accel_time_s + p.cruise_time_s;
  return p;
}

// s, ds/dt, d2s/dt2 at local time tau in [0, duration_s].
void evaluate(const SegmentProfile& p, double tau, double& s, double& sd, double& sdd) {
  if (tau <= p.accel_time_s) {
    s = 0.5 * p.accel * tau * tau;
    sd = p.accel * tau;
    sdd = p.accel;
  } else if (tau <= p.accel_time_s + p.cruise_time_s) {
    s = 0.5 * p.accel * p.accel_time_s * p.accel_time_s + p.peak * (tau - p.accel_time_s);
    sd = p.peak;
    sdd = 0.0;
  } else {
    const double to_end = std::max(0.0, p.duration_s - tau);
    s = 1.0 - 0.5 * p.accel * to_end * to_end;
    sd = p.accel * to_end;
    sdd = to_end > 0.0 ? -p.accel : 0.0;
  }
  s = std::clamp(s, 0.0, 1.0);
}

// time_parameterize()'s steps.

// The options, the limits and every waypoint (finite, within the limits).
lib::Status check_inputs(const JointPath& path, const JointLimits& limits, const TimeParameterizationOptions& options) {
  if (path.empty()) return make_error(ErrorCode::kInvalidArgument, "time parameterisation: empty path");
  if (!(options.period_s > 0.0) || !std::isfinite(options.period_s)) {
    return make_error(ErrorCode::kInvalidArgument, "time parameterisation: period_s %g must be > 0", options.period_s);
  }
  if (!(options.velocity_scaling > 0.0 && options.velocity_scaling <= 1.0) ||
      !(options.acceleration_scaling > 0.0 && options.acceleration_scaling <= 1.0)) {
    return make_error(ErrorCode::kInvalidArgument, "time parameterisation: scalings (%g, %g) must lie in (0, 1]",
                      options.velocity_scaling, options.acceleration_scaling);
  }
  CGRASP_RETURN_IF_ERROR(validate(limits));
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!path[i].allFinite()) {
      return make_error(ErrorCode::kInvalidArgument, "time parameterisation: waypoint %zu is not finite", i);
    }
    if (!limits.contains(path[i])) {
      return make_error(ErrorCode::kOutOfRange, "time parameterisation: waypoint %zu outside the joint limits", i);
    }
  }
  return lib::Status::ok_status();
}

// One rest-to-rest profile per step that is not negligible; their durations summed in total_s.
std::vector<SegmentProfile> segment_profiles(const JointPath& path, const JointVector& v_max, const JointVector& a_max,
                                             double& total_s) {
  std::vector<SegmentProfile> segments;
  segments.reserve(path.size());
  total_s = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if ((path[i] - path[i - 1]).cwiseAbs().maxCoeff() < kNegligibleStepRad) continue;
    segments.push_back(make_profile(path[i - 1], path[i], v_max, a_max));
    total_s += segments.back().duration_s;
  }
  return segments;
}

// Samples k = 0..sample_count of the segments at period_s, on a time axis stretched by stretch;
// the goal exactly and at rest at the end.
void sample_segments(const std::vector<SegmentProfile>& segments, const JointPath& path, std::size_t sample_count,
                     double period_s, double stretch, Trajectory& out) {
  out.positions.resize(sample_count + 1);
  out.velocities.resize(sample_count + 1);
  out.accelerations.resize(sample_count + 1);
  std::size_t seg = 0;
  double seg_start_s = 0.0;  // start of segment seg on the stretched time axis
  for (std::size_t k = 0; k <= sample_count; ++k) {
    if (segments.empty()) {
      out.positions[k] = path.front();
      out.velocities[k].setZero();
      out.accelerations[k].setZero();
      continue;
    }
    const double t = static_cast<double>(k) * period_s;
    while (seg + 1 < segments.size() && t >= seg_start_s + segments[seg].duration_s * stretch) {
      seg_start_s += segments[seg].duration_s * stretch;
      ++seg;
    }
    const SegmentProfile& p = segments[seg];
    double s = 0.0;
    double sd = 0.0;
    double sdd = 0.0;
    evaluate(p, std::min((t - seg_start_s) / stretch, p.duration_s), s, sd, sdd);
    out.positions[k] = p.start + s * p.delta;
    out.velocities[k] = p.delta * (sd / stretch);
    out.accelerations[k] = p.delta * (sdd / (stretch * stretch));
  }
  // The goal exactly, at rest (rounding would leave it a few ulp away).
  out.positions.back() = path.back();
  out.velocities.back().setZero();
  out.accelerations.back().setZero();
}

}  // namespace

lib::Result<Trajectory> time_parameterize(const JointPath& path, const JointLimits& limits,
                                          const TimeParameterizationOptions& options) {
  CGRASP_RETURN_IF_ERROR(check_inputs(path, limits, options));
  const JointVector v_max = limits.velocity_max_rad_s * options.velocity_scaling;
  const JointVector a_max = limits.acceleration_max_rad_s2 * options.acceleration_scaling;
  double total_s = 0.0;
  const std::vector<SegmentProfile> segments = segment_profiles(path, v_max, a_max, total_s);

  // Whole number of periods, stretched so that no limit is exceeded (stretch >= 1).
  const double periods = std::ceil(total_s / options.period_s);
  if (!(periods + 1.0 <= static_cast<double>(options.max_samples))) {
    return make_error(ErrorCode::kCapacityExceeded, "time parameterisation: %.0f samples exceed the cap of %zu",
                      periods + 1.0, options.max_samples);
  }
  auto sample_count = static_cast<std::size_t>(periods);
  if (static_cast<double>(sample_count) * options.period_s < total_s) ++sample_count;
  const double duration_s = static_cast<double>(sample_count) * options.period_s;
  const double stretch = total_s > 0.0 ? duration_s / total_s : 1.0;

  Trajectory out;
  out.period_s = options.period_s;
  out.duration_s = duration_s;
  sample_segments(segments, path, sample_count, options.period_s, stretch, out);
  return out;
}

}  // namespace cgrasp::motion
