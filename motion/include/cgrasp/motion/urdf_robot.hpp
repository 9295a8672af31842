// UrdfChain: a serial chain of a URDF read with liburdfdom, for forward kinematics and for
// extracting the UR DH geometry that the analytic IK needs.
//
// Frames: R the URDF root link, B base_link, Ji the frame of the i-th movable joint's child
// link, E tip_link. URDF revolute joint i turns its child about axis_i (in the joint frame).
// Loading allocates (init time); forward_kinematics is const, allocation-free and thread-safe.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/joint_types.hpp"
#include "cgrasp/motion/robot_model.hpp"

namespace cgrasp::motion {

class UrdfChain {
 public:
  // kNotFound when the file or a link is missing, kParseError for bad XML, kInvalidArgument
  // when the chain from base_link to tip_link does not hold exactly 6 revolute joints (fixed
  // joints are folded in; prismatic/continuous/floating joints are rejected).
  static lib::Result<UrdfChain> load(const std::filesystem::path& file, std::string_view base_link,
                                     std::string_view tip_link);
  // The same from the URDF's text (at most kMaxUrdfBytes when read from a file); source_name
  // stands in for the file in messages.
  static lib::Result<UrdfChain> parse(std::string_view xml, std::string_view source_name, std::string_view base_link,
                                      std::string_view tip_link);

  // X_BE at joint positions q (URDF joint order from base to tip).
  [[nodiscard]] lib::Isometry3 forward_kinematics(const JointVector& q) const noexcept;
  // The fixed chain from the URDF root to base_link (identity when base_link is the root).
  [[nodiscard]] const lib::Isometry3& X_RB() const noexcept { return X_RB_; }
  [[nodiscard]] const JointLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] const std::array<std::string, kNumJoints>& joint_names() const noexcept { return joint_names_; }
  // Joint i's axis line at q = 0 in B: a point on it and its unit direction.
  void axis_at_zero(int joint, lib::Vector3& p_B, lib::Vector3& u_B) const noexcept;

  // The UR DH description equivalent to this chain (dh, theta offsets, X_B0, X_6E, limits,
  // X_WB = X_RB), after the UR sign conventions (alpha1 = alpha4 = +pi/2, alpha5 = -pi/2,
  // a2, a3 <= 0). kInvalidArgument when the axes do not have the UR structure or the DH model
  // differs from this chain's FK by more than tolerance_m / tolerance_rad at sample
  // configurations.
  [[nodiscard]] lib::Result<RobotModel::Description> to_ur_description(double tolerance_m = 1e-6,
                                                                       double tolerance_rad = 1e-6) const;

 private:
  UrdfChain() = default;
  // X_{J(i-1)} -> joint i frame (fixed part, fixed joints before it folded in); J(-1) = B.
  std::array<lib::Isometry3, kNumJoints> X_parent_joint_;
  std::array<lib::Vector3, kNumJoints> axis_;
  lib::Isometry3 X_J5E_ = lib::Isometry3::Identity();
  lib::Isometry3 X_RB_ = lib::Isometry3::Identity();
  JointLimits limits_;
  std::array<std::string, kNumJoints> joint_names_;
  std::string robot_name_;
};

}  // namespace cgrasp::motion
