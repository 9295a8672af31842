#include "cgrasp/motion/robot_model.hpp"

#include <cmath>

#include "cgrasp/motion/urdf_robot.hpp"
#include "robot_yaml.hpp"

namespace cgrasp::motion {
namespace {

bool is_rigid(const lib::Isometry3& X) noexcept {
  return X.matrix().allFinite() && (X.linear() * X.linear().transpose() - lib::Matrix3::Identity()).norm() < 1e-6 &&
         X.linear().determinant() > 0.0;
}

}  // namespace

RobotModel::RobotModel(const Description& d)
    : d_(d), X_B0_inv_(d.X_B0.inverse()), X_6T_inv_((d.X_6E * d.X_ET).inverse()) {}

lib::Result<RobotModel> RobotModel::create(const Description& d) {
  CGRASP_RETURN_IF_ERROR(validate(d.limits));
  const UrDhParameters& p = d.dh;
  const double values[] = {p.d1_m, p.a2_m, p.a3_m, p.d4_m, p.d5_m, p.d6_m};
  for (double v : values) {
    if (!std::isfinite(v)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "%s: DH parameter not finite", d.name.c_str());
    }
  }
  // The closed-form IK divides by a2 a3 (elbow) and needs d5, d6 for the wrist.
  if (p.a2_m == 0.0 || p.a3_m == 0.0) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "%s: a2 and a3 must be non-zero for the UR closed form",
                           d.name.c_str());
  }
  if (!d.theta_offset_rad.allFinite()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "%s: theta offsets not finite", d.name.c_str());
  }
  const struct {
    const lib::Isometry3* X;
    const char* what;
  } transforms[] = {
      {&d.X_WB, "base mount X_WB"}, {&d.X_B0, "DH base X_B0"}, {&d.X_6E, "flange X_6E"}, {&d.X_ET, "tool X_ET"}};
  for (const auto& t : transforms) {
    if (!is_rigid(*t.X)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "%s: %s is not a rigid transform", d.name.c_str(),
                             t.what);
    }
  }
  return RobotModel(d);
}

lib::Result<RobotModel> RobotModel::from_yaml(const std::filesystem::path& file) {
  CGRASP_ASSIGN_OR_RETURN(detail::RobotYaml y, detail::read_robot_yaml(file));
  return create(y.robot);
}

lib::Result<RobotModel> RobotModel::from_urdf(const std::filesystem::path& file, std::string_view base_link,
                                              std::string_view tip_link) {
  CGRASP_ASSIGN_OR_RETURN(UrdfChain chain, UrdfChain::load(file, base_link, tip_link));
  CGRASP_ASSIGN_OR_RETURN(RobotModel::Description d, chain.to_ur_description());
  return create(d);
}

void RobotModel::link_poses(const JointVector& q, LinkPoses& X_BL) const noexcept {
  ur_dh_frames(d_.dh, q + d_.theta_offset_rad, X_BL, d_.X_B0);
}

void RobotModel::link_poses(const JointVector& q, LinkPoses& X_AL, const lib::Isometry3& X_AB) const noexcept {
  ur_dh_frames(d_.dh, q + d_.theta_offset_rad, X_AL, X_AB * d_.X_B0);
}

lib::Isometry3 RobotModel::flange_pose(const JointVector& q) const noexcept {
  const JointVector theta = q + d_.theta_offset_rad;
  return d_.X_B0 * ur_dh_forward(d_.dh, theta) * d_.X_6E;
}

lib::Isometry3 RobotModel::forward_kinematics(const JointVector& q) const noexcept { return flange_pose(q) * d_.X_ET; }

int RobotModel::inverse_kinematics(const lib::Isometry3& X_BT, IkSolutions& solutions) const noexcept {
  return inverse_kinematics(X_BT, solutions, JointVector::Zero());
}

int RobotModel::inverse_kinematics(const lib::Isometry3& X_BT, IkSolutions& solutions,
                                   const JointVector& near) const noexcept {
  if (!X_BT.matrix().allFinite() || !near.allFinite()) return 0;
  const lib::Isometry3 X_06 = X_B0_inv_ * X_BT * X_6T_inv_;
  IkSolutions theta;
  const int n = ur_dh_inverse(d_.dh, X_06, theta, near[5] + d_.theta_offset_rad[5]);
  int count = 0;
  for (int k = 0; k < n; ++k) {
    JointVector q;
    bool inside = true;
    for (int j = 0; j < kNumJoints && inside; ++j) {
      inside = d_.limits.wrap_into(j, theta[k][j] - d_.theta_offset_rad[j], near[j], q[j]);
    }
    if (inside) solutions[count++] = q;
  }
  return count;
}

}  // namespace cgrasp::motion
