#include "cgrasp/grasp/grasp_sides.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cgrasp::grasp {

float force_balance_sigma(float k1, float k2) noexcept { return std::fabs(std::atan(k1)) + std::fabs(std::atan(k2)); }

SideLine fit_side_line(std::span<const Eigen::Vector2f> xy) noexcept {
  SideLine line;
  if (xy.size() < 2) return line;
  double mx = 0, my = 0;
  for (const auto& p : xy) mx += p.x(), my += p.y();
  mx /= static_cast<double>(xy.size());
  my /= static_cast<double>(xy.size());
  double sxx = 0, sxy = 0;
  for (const auto& p : xy) sxx += (p.x() - mx) * (p.x() - mx), sxy += (p.x() - mx) * (p.y() - my);
  if (!(sxx > 1e-12)) return line;
  const double k = sxy / sxx;
  line.k = static_cast<float>(k);
  line.b = static_cast<float>(my - k * mx);
  const double norm = std::sqrt(1.0 + k * k);
  double v = 0;
  for (const auto& p : xy) v += std::fabs(k * p.x() - p.y() + line.b) / norm;
  line.variance_m = static_cast<float>(v);
  line.points = static_cast<int>(xy.size());
  return line;
}

GraspSides analyse_sides(std::span<const Eigen::Vector2f> xy, float half_width, float bin_m, int min_bins) noexcept {
  GraspSides out;
  if (xy.empty()) return out;
  const int bins = std::clamp(static_cast<int>(std::ceil(2.f * half_width / bin_m)), 1, kMaxSideBins);
  const float inv = static_cast<float>(bins) / (2.f * half_width);
  std::array<Eigen::Vector2f, kMaxSideBins> hi, lo;
  std::array<bool, kMaxSideBins> used{};
  float ymin = std::numeric_limits<float>::max(), ymax = -ymin;
  for (const auto& p : xy) {
    const int b = std::clamp(static_cast<int>((p.x() + half_width) * inv), 0, bins - 1);
    if (!used[b]) {
      used[b] = true;
      hi[b] = lo[b] = p;
    } else {
      if (p.y() > hi[b].y()) hi[b] = p;
      if (p.y() < lo[b].y()) lo[b] = p;
    }
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  int n = 0;
  for (int b = 0; b < bins; ++b) {
    if (!used[b]) continue;
    hi[n] = hi[b];
    lo[n] = lo[b];
    ++n;
  }
  out.width_m = ymax - ymin;
  if (n < min_bins) return out;
  out.plus_y = fit_side_line(std::span<const Eigen::Vector2f>(hi.data(), n));
  out.minus_y = fit_side_line(std::span<const Eigen::Vector2f>(lo.data(), n));
  if (out.plus_y.points == 0 || out.minus_y.points == 0) return out;
  out.variance_m = out.plus_y.variance_m + out.minus_y.variance_m;
  out.sigma = force_balance_sigma(out.plus_y.k, out.minus_y.k);
  out.valid = true;
  return out;
}

}  // namespace cgrasp::grasp
