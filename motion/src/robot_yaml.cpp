#include "robot_yaml.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "cgrasp/lib/config.hpp"

namespace cgrasp::motion::detail {
namespace {

void read_pose(lib::ConfigReader& r, lib::Isometry3& X) {
  lib::Vector3 xyz = lib::Vector3::Zero();
  lib::Vector3 rpy = lib::Vector3::Zero();
  r.optional_in("xyz_m", xyz, -100.0, 100.0)
      .optional_in("rpy_rad", rpy, -2.0 * std::numbers::pi, 2.0 * std::numbers::pi);
  X = pose_from_xyz_rpy(xyz, rpy);
}

void read_joint_vector(lib::ConfigReader& r, std::string_view key, JointVector& v, double lo, double hi) {
  std::array<double, kNumJoints> a{};
  r.required_in(key, a, lo, hi);
  for (int i = 0; i < kNumJoints; ++i) v[i] = a[i];
}

}  // namespace

lib::Isometry3 pose_from_xyz_rpy(const lib::Vector3& xyz, const lib::Vector3& rpy) noexcept {
  lib::Isometry3 X = lib::Isometry3::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), lib::Vector3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), lib::Vector3::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), lib::Vector3::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

lib::Result<RobotYaml> read_robot_yaml(const std::filesystem::path& file) {
  CGRASP_ASSIGN_OR_RETURN(lib::ConfigReader reader, lib::ConfigReader::from_file(file));
  return read_robot_yaml(reader);
}

lib::Result<RobotYaml> read_robot_yaml(lib::ConfigReader& reader) {
  RobotYaml y;
  auto& d = y.robot;
  reader.required("name", d.name);
  reader.section("dh", [&](lib::ConfigReader& s) {
    s.required_in("d1_m", d.dh.d1_m, -10.0, 10.0)
        .required_in("a2_m", d.dh.a2_m, -10.0, 10.0)
        .required_in("a3_m", d.dh.a3_m, -10.0, 10.0);
    s.required_in("d4_m", d.dh.d4_m, -10.0, 10.0)
        .required_in("d5_m", d.dh.d5_m, -10.0, 10.0)
        .required_in("d6_m", d.dh.d6_m, -10.0, 10.0);
  });
  reader.section("joints", [&](lib::ConfigReader& s) {
    read_joint_vector(s, "position_min_rad", d.limits.position_min_rad, -kMaxJointPositionRad, kMaxJointPositionRad);
    read_joint_vector(s, "position_max_rad", d.limits.position_max_rad, -kMaxJointPositionRad, kMaxJointPositionRad);
    read_joint_vector(s, "velocity_max_rad_s", d.limits.velocity_max_rad_s, 1e-6, kMaxJointVelocityRadS);
    read_joint_vector(s, "acceleration_max_rad_s2", d.limits.acceleration_max_rad_s2, 1e-6, kMaxJointAccelerationRadS2);
    if (s.has("theta_offset_rad")) {
      read_joint_vector(s, "theta_offset_rad", d.theta_offset_rad, -2.0 * std::numbers::pi, 2.0 * std::numbers::pi);
    }
  });
  reader.section(
      "base_mount", [&](lib::ConfigReader& s) { read_pose(s, d.X_WB); }, false);
  reader.section(
      "tool", [&](lib::ConfigReader& s) { read_pose(s, d.X_ET); }, false);
  y.has_collision = reader.has("collision");
  reader.section(
      "collision",
      [&](lib::ConfigReader& s) {
        s.optional_in("padding_m", y.padding_m, 0.0, 1.0)
            .optional_in("min_link_gap", y.min_link_gap, 0, kNumLinkFrames);
        s.list("bodies", [&](lib::ConfigReader& b, std::size_t) {
          std::string name;
          int link = 0;
          bool check_world = true;
          b.required("name", name).required("link", link).optional("check_world", check_world);
          b.check(link >= 0 && link < kNumLinkFrames, "link", "must be 0..6");
          const bool is_capsule = b.has("capsule");
          const bool is_box = b.has("box");
          b.check(is_capsule != is_box, "capsule", "give exactly one of capsule or box");
          if (b.failed()) return;
          if (is_capsule) {
            lib::Vector3 p_a = lib::Vector3::Zero();
            lib::Vector3 p_b = lib::Vector3::Zero();
            double radius_m = 0.0;
            b.section("capsule", [&](lib::ConfigReader& c) {
              c.required_in("a_m", p_a, -10.0, 10.0)
                  .required_in("b_m", p_b, -10.0, 10.0)
                  .required_in("radius_m", radius_m, 1e-4, 2.0);
            });
            if (!b.failed()) y.bodies.push_back(CollisionBody::capsule(name, link, p_a, p_b, radius_m));
          } else {
            lib::Vector3 size = lib::Vector3::Zero();
            lib::Isometry3 X_LS = lib::Isometry3::Identity();
            b.section("box", [&](lib::ConfigReader& c) {
              c.required_in("size_m", size, 1e-4, 10.0);
              read_pose(c, X_LS);
            });
            if (!b.failed()) y.bodies.push_back(CollisionBody::box(name, link, X_LS, size));
          }
          if (!y.bodies.empty()) y.bodies.back().check_world = check_world;
        });
        s.list(
            "allowed_pairs",
            [&](lib::ConfigReader& p, std::size_t) {
              std::pair<std::string, std::string> pair;
              p.required("a", pair.first).required("b", pair.second);
              y.allowed_pairs.push_back(pair);
            },
            false);
      },
      false);
  CGRASP_RETURN_IF_ERROR(reader.finish());
  return y;
}

}  // namespace cgrasp::motion::detail
