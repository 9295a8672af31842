// ScatterSum: the sum over points of d d^T (d a point minus the mean, double precision),
// accumulated in the matrix's six distinct entries. `cov += d * d.transpose()` builds each
// outer product in a stack temporary and adds it back through loads that straddle its stores
// (a stalled store forwarding per point: most of a plane refit's time); the entries here are
// the same products added in the same order, so matrix() equals that sum exactly.
// Real-time safety: no allocation. Thread safety: a value type.
#pragma once

#include <Eigen/Core>

namespace cgrasp::grasp {

struct ScatterSum {
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;

  void add(const Eigen::Vector3d& d) noexcept {
    xx += d.x() * d.x();
    xy += d.x() * d.y();
    xz += d.x() * d.z();
    yy += d.y() * d.y();
    yz += d.y() * d.z();
    zz += d.z() * d.z();
  }
  [[nodiscard]] Eigen::Matrix3d matrix() const noexcept {
    Eigen::Matrix3d m;
    m << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    return m;
  }
};

}  // namespace cgrasp::grasp
