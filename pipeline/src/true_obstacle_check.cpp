#include "cgrasp/pipeline/true_obstacle_check.hpp"

#include <algorithm>
#include <cmath>

#include "cgrasp/lib/invariant.hpp"

namespace cgrasp::pipeline {

TrueObstacleCheck::TrueObstacleCheck(const hal::sim::Scene& scene, const motion::RobotModel& robot,
                                     const motion::CollisionModel& model, double spacing_m)
    : robot_(robot), model_(model) {
  CGRASP_INVARIANT(spacing_m > 0.0, "true obstacle check: spacing must be > 0");
  for (const hal::sim::SceneObject& o : scene.objects()) {
    double area_m2 = 0.0;
    for (const hal::sim::PlacedShape& p : o.parts) area_m2 += hal::sim::surface_area_m2(p.shape());
    Object object{o.bounds_W, {}};
    o.sample_surface(static_cast<std::size_t>(std::ceil(area_m2 / (spacing_m * spacing_m))), 11, object.surface_W);
    objects_.push_back(std::move(object));
  }
}

std::size_t TrueObstacleCheck::samples() const noexcept {
  std::size_t n = 0;
  for (const Object& o : objects_) n += o.surface_W.size();
  return n;
}

std::optional<std::size_t> TrueObstacleCheck::object_met(const motion::JointVector& q, int ignored_object,
                                                         std::size_t& body) const {
  motion::LinkPoses X_WL;
  robot_.link_poses(q, X_WL, robot_.X_WB());
  const double pad = model_.padding_m;
  for (std::size_t b = 0; b < model_.bodies.size(); ++b) {
    const motion::CollisionBody& c = model_.bodies[b];
    if (!c.check_world) continue;
    const lib::Isometry3 X_WS = X_WL[static_cast<std::size_t>(c.link)] * c.X_LS;
    const lib::Isometry3 X_SW = X_WS.inverse();
    const bool capsule = c.shape == motion::CollisionBody::Shape::kCapsule;
    const double radius = c.radius_m + pad;
    const double half_length = 0.5 * c.length_m;
    const lib::Vector3 half_box = 0.5 * c.size_m + lib::Vector3::Constant(pad);
    hal::sim::Aabb bounds_W;
    if (capsule) {
      for (double z : {-half_length, half_length}) {
        const lib::Vector3 end_W = X_WS * lib::Vector3(0, 0, z);
        bounds_W.extend(end_W - lib::Vector3::Constant(radius));
        bounds_W.extend(end_W + lib::Vector3::Constant(radius));
      }
    } else {
      for (int k = 0; k < 8; ++k) {
        bounds_W.extend(X_WS * half_box.cwiseProduct(lib::Vector3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1)));
      }
    }
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      if (static_cast<int>(i) == ignored_object || !objects_[i].bounds_W.intersects(bounds_W)) continue;
      for (const Eigen::Vector3f& p : objects_[i].surface_W) {
        const lib::Vector3 p_S = X_SW * p.cast<double>();
        const bool inside =
            capsule ? (p_S - lib::Vector3(0, 0, std::clamp(p_S.z(), -half_length, half_length))).norm() <= radius
                    : (p_S.cwiseAbs().array() <= half_box.array()).all();
        if (inside) {
          body = b;
          return i;
        }
      }
    }
  }
  return std::nullopt;
}

std::optional<TrueObstacleHit> TrueObstacleCheck::first_hit(const motion::JointPath& path, int ignored_object,
                                                            double step_rad) const {
  CGRASP_INVARIANT(step_rad > 0.0, "true obstacle check: step must be > 0");
  std::size_t body = 0;
  if (path.size() == 1) {
    if (auto object = object_met(path.front(), ignored_object, body)) {
      return TrueObstacleHit{0, 0.0, model_.bodies[body].name, *object};
    }
    return std::nullopt;
  }
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    const motion::JointVector delta = path[s + 1] - path[s];
    const int steps = std::max(1, static_cast<int>(std::ceil(delta.cwiseAbs().maxCoeff() / step_rad)));
    for (int k = s == 0 ? 0 : 1; k <= steps; ++k) {
      const double f = static_cast<double>(k) / steps;
      if (auto object = object_met(path[s] + f * delta, ignored_object, body)) {
        return TrueObstacleHit{s, f, model_.bodies[body].name, *object};
      }
    }
  }
  return std::nullopt;
}

}  // namespace cgrasp::pipeline
