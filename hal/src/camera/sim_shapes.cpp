#include "cgrasp/hal/camera/sim_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cgrasp::hal::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Hits closer than this are the surface the ray starts on (rounding), not a new surface.
constexpr double kMinT = 1e-9;

// Smallest root of a t^2 + 2 b t + c = 0 in (kMinT, max_t) that passes accept(t), else +inf.
template <typename Accept>
double first_root(double a, double b, double c, double max_t, Accept accept) noexcept {
  double roots[2];
  int n = 0;
  if (std::abs(a) < 1e-14) {
    if (std::abs(b) < 1e-14) return kInf;
    roots[n++] = -c / (2.0 * b);
  } else {
    const double disc = b * b - a * c;
    if (disc < 0.0) return kInf;
    const double s = std::sqrt(disc);
    const double t0 = (-b - s) / a;
    const double t1 = (-b + s) / a;
    roots[n++] = std::min(t0, t1);
    roots[n++] = std::max(t0, t1);
  }
  for (int i = 0; i < n; ++i) {
    if (roots[i] > kMinT && roots[i] < max_t && accept(roots[i])) return roots[i];
  }
  return kInf;
}

double ray_sphere(const lib::Vector3& centre, double r, const lib::Vector3& o, const lib::Vector3& d,
                  double max_t) noexcept {
  const lib::Vector3 oc = o - centre;
  return first_root(1.0, oc.dot(d), oc.squaredNorm() - r * r, max_t, [](double) { return true; });
}

double ray_capsule(double r, double hl, const lib::Vector3& o, const lib::Vector3& d, double max_t) noexcept {
  const double side = first_root(d.x() * d.x() + d.y() * d.y(), o.x() * d.x() + o.y() * d.y(),
                                 o.x() * o.x() + o.y() * o.y() - r * r, max_t, [&](double t) {
                                   const double z = o.z() + t * d.z();
                                   return z >= -hl && z <= hl;
                                 });
  return std::min({side, ray_sphere({0, 0, hl}, r, o, d, max_t), ray_sphere({0, 0, -hl}, r, o, d, max_t)});
}

// Each profile edge sweeps a cone (or cylinder, or flat annulus when horizontal).
double ray_revolved(const std::vector<Eigen::Vector2d>& profile, const lib::Vector3& o, const lib::Vector3& d,
                    double max_t) noexcept {
  double best = max_t;
  const std::size_t n = profile.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = profile[i];
    const Eigen::Vector2d& b = profile[(i + 1) % n];
    if (a.x() == 0.0 && b.x() == 0.0) continue;  // on the axis: not a surface
    const double z_lo = std::min(a.y(), b.y());
    const double z_hi = std::max(a.y(), b.y());
    if (z_hi - z_lo < 1e-12) {
      if (std::abs(d.z()) < 1e-14) continue;
      const double t = (a.y() - o.z()) / d.z();
      if (t <= kMinT || t >= best) continue;
      const double x = o.x() + t * d.x();
      const double y = o.y() + t * d.y();
      const double r2 = x * x + y * y;
      const double r_lo = std::min(a.x(), b.x());
      const double r_hi = std::max(a.x(), b.x());
      if (r2 >= r_lo * r_lo && r2 <= r_hi * r_hi) best = t;
      continue;
    }
    // x^2 + y^2 = (r0 + k (z - z0))^2 along the ray.
    const double k = (b.x() - a.x()) / (b.y() - a.y());
    const double w0 = a.x() + k * (o.z() - a.y());  // cone radius at the ray origin's height
    const double wk = k * d.z();
    const double t = first_root(d.x() * d.x() + d.y() * d.y() - wk * wk, o.x() * d.x() + o.y() * d.y() - w0 * wk,
                                o.x() * o.x() + o.y() * o.y() - w0 * w0, best, [&](double tt) {
                                  const double z = o.z() + tt * d.z();
                                  return z >= z_lo && z <= z_hi;
                                });
    best = std::min(best, t);
  }
  return best < max_t ? best : kInf;
}

bool revolved_contains(const std::vector<Eigen::Vector2d>& profile, const lib::Vector3& p) noexcept {
  const double r = std::hypot(p.x(), p.y());
  const double z = p.z();
  bool inside = false;
  const std::size_t n = profile.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = profile[i];
    const Eigen::Vector2d& b = profile[j];
    if ((a.y() > z) != (b.y() > z)) {
      const double r_cross = a.x() + (z - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (r < r_cross) inside = !inside;
    }
  }
  return inside;
}

double edge_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept {
  return std::numbers::pi * (a.x() + b.x()) * (b - a).norm();
}

lib::Vector3 unit_vector(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const lib::Vector3 v(n(rng), n(rng), n(rng));
    const double len = v.norm();
    if (len > 1e-9) return v / len;
  }
}

}  // namespace

Shape make_box(const lib::Vector3& half_extents_m) {
  Shape s;
  s.type = Shape::Type::kBox;
  s.half_extents_m = half_extents_m;
  return s;
}

Shape make_sphere(double radius_m) {
  Shape s;
  s.type = Shape::Type::kSphere;
  s.radius_m = radius_m;
  return s;
}

Shape make_capsule(double radius_m, double half_length_m) {
  Shape s;
  s.type = Shape::Type::kCapsule;
  s.radius_m = radius_m;
  s.half_length_m = half_length_m;
  return s;
}

Shape make_cylinder(double radius_m, double height_m) {
  return make_revolved({{0.0, 0.0}, {radius_m, 0.0}, {radius_m, height_m}, {0.0, height_m}});
}

Shape make_revolved(std::vector<Eigen::Vector2d> profile_rz) {
  Shape s;
  s.type = Shape::Type::kRevolved;
  s.profile_rz = std::move(profile_rz);
  return s;
}

bool contains(const Shape& s, const lib::Vector3& p) noexcept {
  switch (s.type) {
    case Shape::Type::kBox: return (p.cwiseAbs().array() <= s.half_extents_m.array()).all();
    case Shape::Type::kSphere: return p.squaredNorm() <= s.radius_m * s.radius_m;
    case Shape::Type::kCapsule: {
      const double z = std::clamp(p.z(), -s.half_length_m, s.half_length_m);
      return (p - lib::Vector3(0, 0, z)).squaredNorm() <= s.radius_m * s.radius_m;
    }
    case Shape::Type::kRevolved: return revolved_contains(s.profile_rz, p);
  }
  return false;
}

double ray_box_entry(const Aabb& box, const lib::Vector3& o, const lib::Vector3& inv_d, double max_t) noexcept {
  double t_in = 0.0;
  double t_out = max_t;
  for (int i = 0; i < 3; ++i) {
    const double t0 = (box.min()[i] - o[i]) * inv_d[i];
    const double t1 = (box.max()[i] - o[i]) * inv_d[i];
    // fmin/fmax drop the NaN of 0 * inf (origin on a slab plane, ray parallel to it).
    t_in = std::fmax(t_in, std::fmin(t0, t1));
    t_out = std::fmin(t_out, std::fmax(t0, t1));
  }
  return t_in <= t_out ? t_in : kInf;
}

double ray_distance(const Shape& s, const lib::Vector3& o, const lib::Vector3& d, double max_t) noexcept {
  switch (s.type) {
    case Shape::Type::kBox: {
      const lib::Vector3 inv_d = d.cwiseInverse();
      const Aabb box(-s.half_extents_m, s.half_extents_m);
      const double t = ray_box_entry(box, o, inv_d, max_t);
      if (t == kInf) return kInf;
      if (t > kMinT) return t;
      // Inside the box: the exit is the first surface.
      double t_out = max_t;
      for (int i = 0; i < 3; ++i) {
        t_out = std::fmin(t_out, std::fmax((box.min()[i] - o[i]) * inv_d[i], (box.max()[i] - o[i]) * inv_d[i]));
      }
      return t_out < max_t ? t_out : kInf;
    }
    case Shape::Type::kSphere: return ray_sphere(lib::Vector3::Zero(), s.radius_m, o, d, max_t);
    case Shape::Type::kCapsule: return ray_capsule(s.radius_m, s.half_length_m, o, d, max_t);
    case Shape::Type::kRevolved: return ray_revolved(s.profile_rz, o, d, max_t);
  }
  return kInf;
}

Aabb local_bounds(const Shape& s) noexcept {
  switch (s.type) {
    case Shape::Type::kBox: return Aabb(-s.half_extents_m, s.half_extents_m);
    case Shape::Type::kSphere: return Aabb(lib::Vector3::Constant(-s.radius_m), lib::Vector3::Constant(s.radius_m));
    case Shape::Type::kCapsule: {
      const lib::Vector3 h(s.radius_m, s.radius_m, s.radius_m + s.half_length_m);
      return Aabb(-h, h);
    }
    case Shape::Type::kRevolved: {
      double r = 0.0;
      double z_lo = kInf;
      double z_hi = -kInf;
      for (const auto& v : s.profile_rz) {
        r = std::max(r, v.x());
        z_lo = std::min(z_lo, v.y());
        z_hi = std::max(z_hi, v.y());
      }
      return Aabb(lib::Vector3(-r, -r, z_lo), lib::Vector3(r, r, z_hi));
    }
  }
  return Aabb();
}

double surface_area_m2(const Shape& s) noexcept {
  constexpr double pi = std::numbers::pi;
  switch (s.type) {
    case Shape::Type::kBox: {
      const lib::Vector3& h = s.half_extents_m;
      return 8.0 * (h.x() * h.y() + h.y() * h.z() + h.x() * h.z());
    }
    case Shape::Type::kSphere: return 4.0 * pi * s.radius_m * s.radius_m;
    case Shape::Type::kCapsule: return 4.0 * pi * s.radius_m * (s.radius_m + s.half_length_m);
    case Shape::Type::kRevolved: {
      double area = 0.0;
      for (std::size_t i = 0; i < s.profile_rz.size(); ++i) {
        area += edge_area(s.profile_rz[i], s.profile_rz[(i + 1) % s.profile_rz.size()]);
      }
      return area;
    }
  }
  return 0.0;
}

lib::Vector3 sample_surface(const Shape& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  switch (s.type) {
    case Shape::Type::kBox: {
      const lib::Vector3& h = s.half_extents_m;
      const double areas[3] = {h.y() * h.z(), h.x() * h.z(), h.x() * h.y()};  // faces normal to x, y, z
      double pick = u(rng) * (areas[0] + areas[1] + areas[2]);
      int axis = 0;
      while (axis < 2 && pick > areas[axis]) pick -= areas[axis++];
      lib::Vector3 p(h.x() * (2 * u(rng) - 1), h.y() * (2 * u(rng) - 1), h.z() * (2 * u(rng) - 1));
      p[axis] = u(rng) < 0.5 ? -h[axis] : h[axis];
      return p;
    }
    case Shape::Type::kSphere: return s.radius_m * unit_vector(rng);
    case Shape::Type::kCapsule: {
      const double side = 2.0 * s.half_length_m;
      if (u(rng) * (side + 2.0 * s.radius_m) < side) {  // lateral area 2 pi r L vs caps 4 pi r^2
        const double phi = 2.0 * std::numbers::pi * u(rng);
        return {s.radius_m * std::cos(phi), s.radius_m * std::sin(phi), s.half_length_m * (2 * u(rng) - 1)};
      }
      const lib::Vector3 v = s.radius_m * unit_vector(rng);
      return v + lib::Vector3(0, 0, v.z() >= 0 ? s.half_length_m : -s.half_length_m);
    }
    case Shape::Type::kRevolved: {
      const std::size_t n = s.profile_rz.size();
      double pick = u(rng) * surface_area_m2(s);
      std::size_t i = 0;
      for (; i + 1 < n; ++i) {
        const double a = edge_area(s.profile_rz[i], s.profile_rz[i + 1]);
        if (pick <= a) break;
        pick -= a;
      }
      const Eigen::Vector2d& a = s.profile_rz[i];
      const Eigen::Vector2d& b = s.profile_rz[(i + 1) % n];
      // Area density along the edge grows with the radius: invert its CDF.
      const double w = u(rng);
      const double dr = b.x() - a.x();
      // Clamped: fused multiply-add rounding can take the radicand a hair below zero.
      const double f =
          std::abs(dr) < 1e-12
              ? w
              : (-a.x() + std::sqrt(std::max(0.0, a.x() * a.x() + w * (b.x() * b.x() - a.x() * a.x())))) / dr;
      const Eigen::Vector2d rz = a + f * (b - a);
      const double phi = 2.0 * std::numbers::pi * u(rng);
      return {rz.x() * std::cos(phi), rz.x() * std::sin(phi), rz.y()};
    }
  }
  return lib::Vector3::Zero();
}

PlacedShape::PlacedShape(Shape shape, const lib::Isometry3& X_WS)
    : shape_(std::move(shape)), X_WS_(X_WS), X_SW_(X_WS.inverse()) {
  // Tight bounds keep ray culling effective: round solids are bounded through their circles
  // and spheres, which stay exact under any rotation.
  const lib::Vector3 axis_W = X_WS_.linear().col(2);
  const lib::Vector3 disk_extent = (lib::Vector3::Ones() - axis_W.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  const auto add_ball = [&](const lib::Vector3& c_S, double r) {
    bounds_W_.extend(X_WS_ * c_S + lib::Vector3::Constant(r));
    bounds_W_.extend(X_WS_ * c_S - lib::Vector3::Constant(r));
  };
  switch (shape_.type) {
    case Shape::Type::kSphere: add_ball(lib::Vector3::Zero(), shape_.radius_m); break;
    case Shape::Type::kCapsule:
      add_ball({0, 0, shape_.half_length_m}, shape_.radius_m);
      add_ball({0, 0, -shape_.half_length_m}, shape_.radius_m);
      break;
    case Shape::Type::kRevolved:
      for (const auto& v : shape_.profile_rz) {
        const lib::Vector3 c_W = X_WS_ * lib::Vector3(0, 0, v.y());
        bounds_W_.extend(c_W + v.x() * disk_extent);
        bounds_W_.extend(c_W - v.x() * disk_extent);
      }
      break;
    case Shape::Type::kBox: {
      const Aabb local = local_bounds(shape_);
      for (int corner = 0; corner < 8; ++corner) {
        bounds_W_.extend(X_WS_ * local.corner(static_cast<Aabb::CornerType>(corner)));
      }
      world_aligned_box_ = X_WS_.linear().isIdentity(0.0);
      break;
    }
  }
}

double PlacedShape::ray_distance_W(const lib::Vector3& o_W, const lib::Vector3& d_W, const lib::Vector3& inv_d_W,
                                   double max_t) const noexcept {
  const double entry = ray_box_entry(bounds_W_, o_W, inv_d_W, max_t);
  if (entry == kInf) return kInf;
  // A world-aligned box (the table) is its own bounds: the slab entry is the exact hit.
  if (world_aligned_box_ && entry > kMinT) return entry;
  return ray_distance(shape_, X_SW_ * o_W, X_SW_.linear() * d_W, max_t);
}

}  // namespace cgrasp::hal::sim
