#include "cgrasp/motion/urdf_robot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "cgrasp/lib/input_file.hpp"

namespace cgrasp::motion {
namespace {

constexpr double kPi = std::numbers::pi;

lib::Isometry3 to_isometry(const urdf::Pose& pose) {
  lib::Isometry3 X = lib::Isometry3::Identity();
  X.linear() = lib::Quaternion(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = lib::Vector3(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

lib::Isometry3 rotation_about(const lib::Vector3& axis, double angle_rad) {
  lib::Isometry3 X = lib::Isometry3::Identity();
  X.linear() = Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
  return X;
}

// The point of line (p, u) closest to point x.
lib::Vector3 foot_on_line(const lib::Vector3& p, const lib::Vector3& u, const lib::Vector3& x) {
  return p + (x - p).dot(u) * u;
}

// Closest points of two non-parallel lines (p1, u1) and (p2, u2).
void closest_points(const lib::Vector3& p1, const lib::Vector3& u1, const lib::Vector3& p2, const lib::Vector3& u2,
                    lib::Vector3& c1, lib::Vector3& c2) {
  const lib::Vector3 w = p1 - p2;
  const double b = u1.dot(u2);
  const double d = u1.dot(w);
  const double e = u2.dot(w);
  const double denom = 1.0 - b * b;
  const double s = (b * e - d) / denom;
  const double t = (e - b * d) / denom;
  c1 = p1 + s * u1;
  c2 = p2 + t * u2;
}

double signed_angle(const lib::Vector3& from, const lib::Vector3& to, const lib::Vector3& axis) {
  return std::atan2(from.cross(to).dot(axis), from.dot(to));
}

// liburdfdom's links own their children; a link that is its own ancestor (which it accepts
// beside the root) is a reference cycle that would outlive the model. Only the chain's values
// are kept, so the child lists are cleared when the parse ends.
struct ChildLinkCycleBreaker {
  urdf::ModelInterface& model;
  ~ChildLinkCycleBreaker() {
    for (auto& [name, link] : model.links_) {
      if (link) link->child_links.clear();
    }
  }
};

// liburdfdom's XML parser recurses once per nesting level: a file nested 100000 deep overflows
// the stack. A URDF nests a few levels (robot, link, visual, geometry, mesh).
constexpr std::size_t kMaxUrdfDepth = 64;

// The deepest element nesting of xml; comments, CDATA, declarations and quoted attribute
// values are skipped, so their '<' and '>' do not count.
std::size_t element_depth(std::string_view xml) {
  std::size_t depth = 0;
  std::size_t deepest = 0;
  std::size_t i = 0;
  const auto skip_past = [&](std::string_view end) {
    const std::size_t at = xml.find(end, i);
    i = at == std::string_view::npos ? xml.size() : at + end.size();
  };
  while ((i = xml.find('<', i)) != std::string_view::npos) {
    const std::string_view rest = xml.substr(i);
    if (rest.starts_with("<!--")) {
      skip_past("-->");
    } else if (rest.starts_with("<![CDATA[")) {
      skip_past("]]>");
    } else if (rest.starts_with("<?") || rest.starts_with("<!")) {
      skip_past(">");
    } else if (rest.starts_with("</")) {
      if (depth > 0) --depth;
      skip_past(">");
    } else {
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < xml.size() && (quote != 0 || xml[j] != '>'); ++j) {
        if (quote == 0 && (xml[j] == '"' || xml[j] == '\'')) {
          quote = xml[j];
        } else if (xml[j] == quote) {
          quote = 0;
        }
      }
      if (j < xml.size() && xml[j - 1] != '/') deepest = std::max(deepest, ++depth);
      i = j;
    }
  }
  return deepest;
}

// parse()'s steps.

// The joints from base to tip, walked from the tip up and reversed. liburdfdom accepts a link
// that is its own ancestor (a loop beside the tree's root): a walk longer than the link count
// is one.
lib::Result<std::vector<urdf::JointConstSharedPtr>> joints_from_base_to_tip(const urdf::ModelInterface& model,
                                                                            const std::string& base,
                                                                            const std::string& tip,
                                                                            const std::string& source) {
  const std::size_t max_steps = model.links_.size();
  std::vector<urdf::JointConstSharedPtr> chain;
  for (urdf::LinkConstSharedPtr link = model.getLink(tip); link->name != base;) {
    if (!link->parent_joint) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "URDF %s: '%s' is not below '%s'", source.c_str(),
                             tip.c_str(), base.c_str());
    }
    if (chain.size() == max_steps) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "URDF %s: the links above '%s' form a loop",
                             source.c_str(), tip.c_str());
    }
    chain.insert(chain.begin(), link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
    if (!link) {
      return lib::make_error(lib::ErrorCode::kParseError, "URDF %s: joint '%s' names a missing parent link",
                             source.c_str(), chain.front()->name.c_str());
    }
  }
  return chain;
}

// The base mount X_RB: the fixed joints from the root down to base.
lib::Result<lib::Isometry3> base_mount(const urdf::ModelInterface& model, const std::string& base,
                                       const std::string& source) {
  const std::size_t max_steps = model.links_.size();
  lib::Isometry3 X_RB = lib::Isometry3::Identity();
  std::size_t steps = 0;
  for (urdf::LinkConstSharedPtr link = model.getLink(base); link->parent_joint;) {
    if (++steps > max_steps) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "URDF %s: the links above '%s' form a loop",
                             source.c_str(), base.c_str());
    }
    if (link->parent_joint->type != urdf::Joint::FIXED) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "URDF %s: base '%s' hangs from a movable joint '%s'",
                             source.c_str(), base.c_str(), link->parent_joint->name.c_str());
    }
    X_RB = to_isometry(link->parent_joint->parent_to_joint_origin_transform) * X_RB;
    const std::string& parent = link->parent_joint->parent_link_name;
    link = model.getLink(parent);
    if (!link) {
      return lib::make_error(lib::ErrorCode::kParseError, "URDF %s: link '%s' is missing", source.c_str(),
                             parent.c_str());
    }
  }
  return X_RB;
}

// to_ur_description()'s steps.

// UR alphas (robot_model.hpp): the sign of each x axis is chosen to match them.
constexpr std::array<double, 5> kUrAlpha = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2};

// DH frame k: origin O[k], axes x[k], z[k] (z[k] = axis of joint k+1), k = 0..6, and the DH
// parameters of frame k relative to frame k-1.
struct DhFrames {
  std::array<lib::Vector3, 7> O;
  std::array<lib::Vector3, 7> x;
  std::array<lib::Vector3, 7> z;
  std::array<double, 7> a{};
  std::array<double, 7> d{};
  std::array<double, 7> alpha{};
};

// Frames 0..5 from the joint axes (p[k], u[k]) at zero: each x along the common normal of two
// consecutive axes, or, between parallel axes, from one to the other.
lib::Status dh_frames_from_axes(const std::array<lib::Vector3, kNumJoints>& p,
                                const std::array<lib::Vector3, kNumJoints>& u, const std::string& robot_name,
                                DhFrames& f) {
  constexpr double kParallelSin = 1e-6;
  f.z[0] = u[0];
  f.O[0] = foot_on_line(p[0], u[0], lib::Vector3::Zero());
  for (int k = 1; k <= 5; ++k) {
    f.z[k] = u[k];
    const lib::Vector3 cross = f.z[k - 1].cross(f.z[k]);
    lib::Vector3 c_prev;
    lib::Vector3 c_k;
    if (cross.norm() > kParallelSin) {
      closest_points(f.O[k - 1], f.z[k - 1], p[k], u[k], c_prev, c_k);
      f.x[k] = (kUrAlpha[k - 1] >= 0.0 ? 1.0 : -1.0) * cross.normalized();
    } else {
      c_prev = f.O[k - 1];
      c_k = foot_on_line(p[k], u[k], f.O[k - 1]);
      const lib::Vector3 v = c_k - c_prev;
      if (v.norm() < 1e-9) {
        return lib::make_error(lib::ErrorCode::kInvalidArgument, "URDF %s: joints %d and %d share one axis",
                               robot_name.c_str(), k, k + 1);
      }
      f.x[k] = -v.normalized();  // UR convention: a2, a3 < 0
    }
    f.a[k] = (c_k - c_prev).dot(f.x[k]);
    f.d[k] = (c_prev - f.O[k - 1]).dot(f.z[k - 1]);
    f.alpha[k] = signed_angle(f.z[k - 1], f.z[k], f.x[k]);
    f.O[k] = c_k;
  }
  f.x[0] = f.x[1];
  return lib::Status::ok_status();
}

// The UR structure: the UR alphas, a1 = a4 = a5 = 0 and d2 = d3 = 0, within the tolerances.
lib::Status check_ur_geometry(const DhFrames& f, double tolerance_m, double tolerance_rad,
                              const std::string& robot_name) {
  for (int k = 1; k <= 5; ++k) {
    const bool wants_zero_a = (k == 1 || k == 4 || k == 5);
    const bool wants_zero_d = (k == 2 || k == 3);
    if (std::abs(f.alpha[k] - kUrAlpha[k - 1]) > tolerance_rad || (wants_zero_a && std::abs(f.a[k]) > tolerance_m) ||
        (wants_zero_d && std::abs(f.d[k]) > tolerance_m)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "URDF %s: joint %d does not have the UR geometry (alpha %.6f, a %.6f "
                             "m, d %.6f m)",
                             robot_name.c_str(), k, f.alpha[k], f.a[k], f.d[k]);
    }
  }
  return lib::Status::ok_status();
}

// The DH model must reproduce the chain: compared at 64 deterministic sample configurations.
lib::Status check_dh_reproduces_chain(const UrdfChain& chain, const RobotModel::Description& desc, double tolerance_m,
                                      double tolerance_rad) {
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (int sample = 0; sample < 64; ++sample) {
    JointVector q;
    for (int j = 0; j < kNumJoints; ++j) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const double unit = static_cast<double>(state >> 11) * 0x1.0p-53;
      q[j] = -kPi + 2.0 * kPi * unit;
    }
    const lib::Isometry3 X_urdf = chain.forward_kinematics(q);
    const lib::Isometry3 X_dh = desc.X_B0 * ur_dh_forward(desc.dh, q + desc.theta_offset_rad) * desc.X_6E;
    const double dp = (X_urdf.translation() - X_dh.translation()).norm();
    const double dr = Eigen::AngleAxisd(X_urdf.linear().transpose() * X_dh.linear()).angle();
    if (dp > tolerance_m || dr > tolerance_rad) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "URDF %s: extracted DH differs from the chain by %.3g m / %.3g rad", desc.name.c_str(), dp,
                             dr);
    }
  }
  return lib::Status::ok_status();
}

}  // namespace

lib::Result<UrdfChain> UrdfChain::load(const std::filesystem::path& file, std::string_view base_link,
                                       std::string_view tip_link) {
  CGRASP_ASSIGN_OR_RETURN(const std::string xml, lib::read_input_file(file, lib::kMaxUrdfBytes, "URDF"));
  return parse(xml, file.string(), base_link, tip_link);
}

lib::Result<UrdfChain> UrdfChain::parse(std::string_view xml, std::string_view source_name, std::string_view base_link,
                                        std::string_view tip_link) {
  const std::string source(source_name);
  if (element_depth(xml) > kMaxUrdfDepth) {
    return lib::make_error(lib::ErrorCode::kParseError, "URDF %s: XML nested deeper than %zu elements", source.c_str(),
                           kMaxUrdfDepth);
  }
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(std::string(xml));
  if (!model) {
    return lib::make_error(lib::ErrorCode::kParseError, "URDF %s: not a valid URDF", source.c_str());
  }
  const ChildLinkCycleBreaker breaker{*model};
  const std::string base(base_link);
  const std::string tip(tip_link);
  if (!model->getLink(base) || !model->getLink(tip)) {
    return lib::make_error(lib::ErrorCode::kNotFound, "URDF %s: link '%s' or '%s' missing", source.c_str(),
                           base.c_str(), tip.c_str());
  }
  CGRASP_ASSIGN_OR_RETURN(const std::vector<urdf::JointConstSharedPtr> chain,
                          joints_from_base_to_tip(*model, base, tip, source));
  UrdfChain c;
  c.robot_name_ = model->getName();
  int n = 0;
  lib::Isometry3 pending = lib::Isometry3::Identity();  // fixed transforms since the last joint
  for (const auto& joint : chain) {
    pending = pending * to_isometry(joint->parent_to_joint_origin_transform);
    if (joint->type == urdf::Joint::FIXED) continue;
    if (joint->type != urdf::Joint::REVOLUTE || n == kNumJoints || !joint->limits) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "URDF %s: joint '%s' must be one of 6 revolute joints with limits", source.c_str(),
                             joint->name.c_str());
    }
    if (joint->mimic) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "URDF %s: joint '%s' mimics '%s': the arm's 6 joints must move independently",
                             source.c_str(), joint->name.c_str(), joint->mimic->joint_name.c_str());
    }
    c.X_parent_joint_[n] = pending;
    c.axis_[n] = lib::Vector3(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
    c.joint_names_[n] = joint->name;
    c.limits_.position_min_rad[n] = joint->limits->lower;
    c.limits_.position_max_rad[n] = joint->limits->upper;
    c.limits_.velocity_max_rad_s[n] = joint->limits->velocity;
    c.limits_.acceleration_max_rad_s2[n] = joint->limits->velocity * RobotModel::kUrdfAccelPerVel_per_s;
    pending.setIdentity();
    ++n;
  }
  if (n != kNumJoints) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "URDF %s: %d movable joints from '%s' to '%s', need 6",
                           source.c_str(), n, base.c_str(), tip.c_str());
  }
  c.X_J5E_ = pending;
  const lib::Status limits = validate(c.limits_);
  if (!limits.ok()) {
    return lib::make_error(limits.code(), "URDF %s: %.*s", source.c_str(), static_cast<int>(limits.message().size()),
                           limits.message().data());
  }
  CGRASP_ASSIGN_OR_RETURN(c.X_RB_, base_mount(*model, base, source));
  return c;
}

lib::Isometry3 UrdfChain::forward_kinematics(const JointVector& q) const noexcept {
  lib::Isometry3 X = lib::Isometry3::Identity();
  for (int i = 0; i < kNumJoints; ++i) X = X * X_parent_joint_[i] * rotation_about(axis_[i], q[i]);
  return X * X_J5E_;
}

void UrdfChain::axis_at_zero(int joint, lib::Vector3& p_B, lib::Vector3& u_B) const noexcept {
  lib::Isometry3 X = lib::Isometry3::Identity();
  for (int i = 0; i <= joint; ++i) X = X * X_parent_joint_[i];
  p_B = X.translation();
  u_B = X.linear() * axis_[joint];
}

lib::Result<RobotModel::Description> UrdfChain::to_ur_description(double tolerance_m, double tolerance_rad) const {
  std::array<lib::Vector3, kNumJoints> p;
  std::array<lib::Vector3, kNumJoints> u;
  for (int i = 0; i < kNumJoints; ++i) axis_at_zero(i, p[i], u[i]);
  DhFrames f;
  CGRASP_RETURN_IF_ERROR(dh_frames_from_axes(p, u, robot_name_, f));
  JointVector offset = JointVector::Zero();
  for (int k = 1; k <= 5; ++k) offset[k - 1] = signed_angle(f.x[k - 1], f.x[k], f.z[k - 1]);
  // Flange frame: along joint 6's axis to the tip's foot on it, x kept from frame 5.
  const lib::Isometry3 X_BE0 = forward_kinematics(JointVector::Zero());
  f.d[6] = (X_BE0.translation() - f.O[5]).dot(f.z[5]);
  offset[5] = 0.0;
  CGRASP_RETURN_IF_ERROR(check_ur_geometry(f, tolerance_m, tolerance_rad, robot_name_));

  RobotModel::Description desc;
  desc.name = robot_name_;
  desc.dh = {f.d[1], f.a[2], f.a[3], f.d[4], f.d[5], f.d[6]};
  desc.theta_offset_rad = offset;
  desc.limits = limits_;
  desc.X_WB = X_RB_;
  desc.X_B0.setIdentity();
  desc.X_B0.linear().col(0) = f.x[0];
  desc.X_B0.linear().col(1) = f.z[0].cross(f.x[0]);
  desc.X_B0.linear().col(2) = f.z[0];
  desc.X_B0.translation() = f.O[0];
  const lib::Isometry3 X_B6 = desc.X_B0 * ur_dh_forward(desc.dh, offset);
  desc.X_6E = X_B6.inverse() * X_BE0;
  // Re-orthonormalise (the URDF's rounded angles leave ~1e-9 skew).
  desc.X_6E.linear() = lib::Quaternion(desc.X_6E.linear()).normalized().toRotationMatrix();

  CGRASP_RETURN_IF_ERROR(check_dh_reproduces_chain(*this, desc, tolerance_m, tolerance_rad));
  return desc;
}

}  // namespace cgrasp::motion
