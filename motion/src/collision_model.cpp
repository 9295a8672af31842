#include "cgrasp/motion/collision_model.hpp"

#include <cmath>
#include <cstdlib>

#include "robot_yaml.hpp"

namespace cgrasp::motion {

CollisionBody CollisionBody::capsule(std::string name, int link, const lib::Vector3& p_a_L, const lib::Vector3& p_b_L,
                                     double radius_m) {
  CollisionBody b;
  b.name = std::move(name);
  b.link = link;
  b.shape = Shape::kCapsule;
  b.radius_m = radius_m;
  const lib::Vector3 axis = p_b_L - p_a_L;
  b.length_m = axis.norm();
  b.X_LS.setIdentity();
  b.X_LS.translation() = 0.5 * (p_a_L + p_b_L);
  if (b.length_m > 0.0) {
    b.X_LS.linear() = Eigen::Quaterniond::FromTwoVectors(lib::Vector3::UnitZ(), axis).toRotationMatrix();
  }
  return b;
}

CollisionBody CollisionBody::box(std::string name, int link, const lib::Isometry3& X_LS, const lib::Vector3& size_m) {
  CollisionBody b;
  b.name = std::move(name);
  b.link = link;
  b.shape = Shape::kBox;
  b.X_LS = X_LS;
  b.size_m = size_m;
  return b;
}

int CollisionModel::find(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

lib::Result<CollisionModel> CollisionModel::create(
    std::vector<CollisionBody> bodies, int min_link_gap,
    const std::vector<std::pair<std::string, std::string>>& allowed_pairs, double padding_m) {
  if (!(padding_m >= 0.0) || !std::isfinite(padding_m)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "padding %g m must be >= 0", padding_m);
  }
  for (const auto& b : bodies) {
    const bool size_ok =
        b.shape == CollisionBody::Shape::kCapsule ? (b.radius_m > 0.0 && b.length_m >= 0.0) : b.size_m.minCoeff() > 0.0;
    if (b.link < 0 || b.link > 6 || !size_ok || !b.X_LS.matrix().allFinite()) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument,
                             "collision body '%s': link must be 0..6, sizes > 0, pose finite", b.name.c_str());
    }
  }
  CollisionModel m;
  m.bodies = std::move(bodies);
  m.padding_m = padding_m;
  std::vector<std::pair<int, int>> allowed;
  for (const auto& [a, b] : allowed_pairs) {
    const int ia = m.find(a);
    const int ib = m.find(b);
    if (ia < 0 || ib < 0) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "allowed pair (%s, %s) names an unknown body", a.c_str(),
                             b.c_str());
    }
    allowed.emplace_back(std::min(ia, ib), std::max(ia, ib));
  }
  for (int i = 0; i < static_cast<int>(m.bodies.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(m.bodies.size()); ++j) {
      if (std::abs(m.bodies[i].link - m.bodies[j].link) < min_link_gap) continue;
      bool is_allowed = false;
      for (const auto& p : allowed) is_allowed = is_allowed || (p == std::pair<int, int>(i, j));
      if (!is_allowed) m.self_pairs.emplace_back(i, j);
    }
  }
  return m;
}

lib::Result<CollisionModel> CollisionModel::from_yaml(const std::filesystem::path& file) {
  CGRASP_ASSIGN_OR_RETURN(detail::RobotYaml y, detail::read_robot_yaml(file));
  if (!y.has_collision) {
    return lib::make_error(lib::ErrorCode::kNotFound, "%s: no 'collision' section", file.c_str());
  }
  return create(std::move(y.bodies), y.min_link_gap, y.allowed_pairs, y.padding_m);
}

}  // namespace cgrasp::motion
