#include "cgrasp/lib/frames.hpp"

#include <cmath>

namespace cgrasp::lib {

Result<Isometry3> rigid_transform_from_matrix(const Matrix4& m, double tolerance) noexcept {
  if (!m.allFinite()) return Status(ErrorCode::kInvalidArgument, "transform has NaN or infinite entries");
  if (m.row(3).head<3>().cwiseAbs().maxCoeff() > tolerance || std::abs(m(3, 3) - 1.0) > tolerance) {
    return Status(ErrorCode::kInvalidArgument, "transform's last row is not (0 0 0 1)");
  }
  const Matrix3 r = m.topLeftCorner<3, 3>();
  const double orthonormality_error = (r.transpose() * r - Matrix3::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality_error > tolerance) {
    return make_error(ErrorCode::kInvalidArgument, "rotation block is not orthonormal (max |R^T R - I| = %.3g)",
                      orthonormality_error);
  }
  if (r.determinant() < 0.0) {
    return Status(ErrorCode::kInvalidArgument, "rotation block is a reflection (det < 0)");
  }
  Isometry3 x = Isometry3::Identity();
  x.linear() = r;
  x.translation() = m.topRightCorner<3, 1>();
  return x;
}

Result<Isometry3> pose_from_position_quaternion(const Vector3& p, double qx, double qy, double qz, double qw,
                                                double tolerance) noexcept {
  const Quaternion q(qw, qx, qy, qz);
  if (!p.allFinite() || !q.coeffs().allFinite()) {
    return Status(ErrorCode::kInvalidArgument, "pose has NaN or infinite entries");
  }
  if (std::abs(q.norm() - 1.0) > tolerance) {
    return make_error(ErrorCode::kInvalidArgument, "quaternion norm %.9g is not 1", q.norm());
  }
  Isometry3 x = Isometry3::Identity();
  x.linear() = q.normalized().toRotationMatrix();
  x.translation() = p;
  return x;
}

}  // namespace cgrasp::lib
