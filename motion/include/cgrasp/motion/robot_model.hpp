// RobotModel: a 6-axis UR-type arm as data (YAML DH description or URDF chain), with forward
// kinematics, all-solutions analytic inverse kinematics and the link frames for collision.
//
// Frames (monogram notation, lib/frames.hpp):
//   W  world; B  robot base (the description's base: DH frame 0 for YAML, base_link for URDF);
//   L0..L6  link frames for collision: L0 = DH base, Li = DH frame i (moves with joint i);
//   E  flange (DH frame 6 / UR tool0 convention); T  tool frame of the gripper (X_ET).
//   X_WB is the base mount; X_B0 the DH base in B (identity for YAML); X_6E the flange in DH 6.
// Joint angle q_i relates to the DH angle by theta_i = q_i + theta_offset_i.
// Units: metres, radians. Loading allocates (init time); every query is const, allocation-free,
// noexcept and thread-safe.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/joint_types.hpp"
#include "cgrasp/motion/ur_kinematics.hpp"

namespace cgrasp::motion {

inline constexpr int kNumLinkFrames = 7;
using LinkPoses = std::array<lib::Isometry3, kNumLinkFrames>;
inline constexpr int kMaxIkSolutions = 8;
using IkSolutions = std::array<JointVector, kMaxIkSolutions>;

class RobotModel {
 public:
  // Everything a description holds; from_yaml/from_urdf fill it, create() validates it.
  struct Description {
    std::string name;
    UrDhParameters dh;
    JointVector theta_offset_rad = JointVector::Zero();
    JointLimits limits;
    lib::Isometry3 X_WB = lib::Isometry3::Identity();
    lib::Isometry3 X_B0 = lib::Isometry3::Identity();
    lib::Isometry3 X_6E = lib::Isometry3::Identity();
    lib::Isometry3 X_ET = lib::Isometry3::Identity();
  };

  // kInvalidArgument when limits are invalid, transforms not rigid or the DH not a UR arm.
  static lib::Result<RobotModel> create(const Description& description);

  // A robot YAML (motion/robots/ur5.yaml shows every key): name, dh {d1_m, a2_m, a3_m, d4_m,
  // d5_m, d6_m}, joints {position_min_rad, position_max_rad, velocity_max_rad_s,
  // acceleration_max_rad_s2} (6 numbers each), optional base_mount {xyz_m, rpy_rad} (X_WB),
  // optional tool {xyz_m, rpy_rad} (X_ET). Other top-level sections (collision) are ignored
  // here and read by CollisionModel::from_yaml.
  static lib::Result<RobotModel> from_yaml(const std::filesystem::path& file);

  // A URDF: the chain of revolute joints from base_link to tip_link (6 of them), its joint
  // limits (velocity from the URDF, acceleration set to velocity x kUrdfAccelPerVel_per_s since
  // URDF has none), X_WB = the fixed chain from the URDF root to base_link, E = tip_link. The UR
  // DH parameters are extracted from the joint axes and checked against the chain's FK at
  // random configurations (kInvalidArgument when the arm is not UR-type).
  static lib::Result<RobotModel> from_urdf(const std::filesystem::path& file, std::string_view base_link,
                                           std::string_view tip_link);
  static constexpr double kUrdfAccelPerVel_per_s = 2.0;

  [[nodiscard]] const std::string& name() const noexcept { return d_.name; }
  [[nodiscard]] const JointLimits& limits() const noexcept { return d_.limits; }
  [[nodiscard]] const UrDhParameters& dh() const noexcept { return d_.dh; }
  [[nodiscard]] const Description& description() const noexcept { return d_; }
  [[nodiscard]] lib::Isometry3 X_WB() const noexcept { return d_.X_WB; }
  [[nodiscard]] lib::Isometry3 X_ET() const noexcept { return d_.X_ET; }
  // Replaces the tool frame (e.g. another gripper's TCP). Not thread-safe: init time only.
  void set_tool(const lib::Isometry3& X_ET) noexcept { d_.X_ET = X_ET; }
  void set_base_mount(const lib::Isometry3& X_WB) noexcept { d_.X_WB = X_WB; }

  // X_BT: the tool frame in the base. q need not be within limits; NaN in, NaN out.
  [[nodiscard]] lib::Isometry3 forward_kinematics(const JointVector& q) const noexcept;
  // X_BE: the flange in the base.
  [[nodiscard]] lib::Isometry3 flange_pose(const JointVector& q) const noexcept;
  // X_B_Li for the 7 link frames (L0 fixed, L6 = DH frame 6) from one FK pass.
  void link_poses(const JointVector& q, LinkPoses& X_BL) const noexcept;
  // The same in another frame A given X_AB (e.g. X_WB for world poses), in the same pass.
  void link_poses(const JointVector& q, LinkPoses& X_AL, const lib::Isometry3& X_AB) const noexcept;

  // All joint solutions q within the limits with forward_kinematics(q) = X_BT, up to 8. For
  // joints whose range spans more than 2 pi the representative closest to `near` is chosen
  // (default: closest to 0). Returns the number found; 0 when X_BT is out of reach, outside
  // the limits or not finite (the caller maps 0 to kNoSolution).
  [[nodiscard]] int inverse_kinematics(const lib::Isometry3& X_BT, IkSolutions& solutions) const noexcept;
  [[nodiscard]] int inverse_kinematics(const lib::Isometry3& X_BT, IkSolutions& solutions,
                                       const JointVector& near) const noexcept;

 private:
  explicit RobotModel(const Description& d);
  Description d_;
  lib::Isometry3 X_B0_inv_;
  lib::Isometry3 X_6T_inv_;  // (X_6E X_ET)^-1
};

}  // namespace cgrasp::motion
