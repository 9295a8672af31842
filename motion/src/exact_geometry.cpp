#include "exact_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cgrasp::motion::detail {

double segment_aabb_distance_sq(const lib::Vector3& a, const lib::Vector3& b, const lib::Vector3& lo,
                                const lib::Vector3& hi) noexcept {
  const lib::Vector3 d = b - a;
  // The squared distance is convex and piecewise quadratic in t; its pieces change where a
  // coordinate of a + t d crosses a face plane. Minimise each piece in closed form.
  std::array<double, 8> ts{};
  int n = 0;
  ts[n++] = 0.0;
  ts[n++] = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) continue;
    for (const double bound : {lo[k], hi[k]}) {
      const double t = (bound - a[k]) / d[k];
      if (t > 0.0 && t < 1.0) ts[n++] = t;
    }
  }
  // Insertion sort of the at most 8 breakpoints. std::sort takes a branch for ranges of more
  // than 16 elements, which GCC 12 (aarch64, -O3) flags as reading past the array.
  for (int i = 1; i < n; ++i) {
    const double t = ts[i];
    int j = i;
    for (; j > 0 && ts[j - 1] > t; --j) ts[j] = ts[j - 1];
    ts[j] = t;
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i + 1 < n; ++i) {
    const double t0 = ts[i];
    const double t1 = ts[i + 1];
    const double tm = 0.5 * (t0 + t1);
    double num = 0.0;
    double den = 0.0;
    std::array<double, 3> target{};
    std::array<bool, 3> active{};
    for (int k = 0; k < 3; ++k) {
      const double p = a[k] + tm * d[k];
      active[k] = p < lo[k] || p > hi[k];
      target[k] = p < lo[k] ? lo[k] : hi[k];
      if (active[k]) {
        num += d[k] * (target[k] - a[k]);
        den += d[k] * d[k];
      }
    }
    const double t = den > 0.0 ? std::clamp(num / den, t0, t1) : t0;
    double f = 0.0;
    for (int k = 0; k < 3; ++k) {
      if (!active[k]) continue;
      const double e = a[k] + t * d[k] - target[k];
      f += e * e;
    }
    best = std::min(best, f);
  }
  return best;
}

double segment_segment_distance_sq(const lib::Vector3& p1, const lib::Vector3& q1, const lib::Vector3& p2,
                                   const lib::Vector3& q2) noexcept {
  const lib::Vector3 d1 = q1 - p1;
  const lib::Vector3 d2 = q2 - p2;
  const lib::Vector3 r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  constexpr double kTiny = 1e-300;
  double s = 0.0;
  double t = 0.0;
  if (a <= kTiny && e <= kTiny) return r.squaredNorm();
  if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + s * d1 - (p2 + t * d2)).squaredNorm();
}

bool capsule_aabb_overlap(const Capsule& c, const lib::Vector3& lo, const lib::Vector3& hi) noexcept {
  // Cheap exact rejection first: the capsule lies inside the box grown by r on every side, so
  // a segment that misses that grown box (slab clipping) misses the box by more than r.
  double t0 = 0.0;
  double t1 = 1.0;
  const lib::Vector3 d = c.b - c.a;
  for (int k = 0; k < 3; ++k) {
    const double lo_k = lo[k] - c.radius_m;
    const double hi_k = hi[k] + c.radius_m;
    if (d[k] == 0.0) {
      if (c.a[k] < lo_k || c.a[k] > hi_k) return false;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = (lo_k - c.a[k]) * inv;
    double tb = (hi_k - c.a[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return segment_aabb_distance_sq(c.a, c.b, lo, hi) <= c.radius_m * c.radius_m;
}

bool capsule_capsule_overlap(const Capsule& c1, const Capsule& c2) noexcept {
  const double r = c1.radius_m + c2.radius_m;
  return segment_segment_distance_sq(c1.a, c1.b, c2.a, c2.b) <= r * r;
}

bool capsule_obb_overlap(const Capsule& c, const Obb& box) noexcept {
  const lib::Vector3 a = box.R.transpose() * (c.a - box.center);
  const lib::Vector3 b = box.R.transpose() * (c.b - box.center);
  return segment_aabb_distance_sq(a, b, -box.half_m, box.half_m) <= c.radius_m * c.radius_m;
}

bool obb_obb_overlap(const Obb& A, const Obb& B) noexcept {
  // Separating axes: 3 + 3 face normals and 9 edge cross products. The epsilon on |R| keeps
  // near-parallel edge axes from separating on round-off (it can only report overlap).
  constexpr double kEps = 1e-12;
  const lib::Matrix3 R = A.R.transpose() * B.R;
  const lib::Vector3 t = A.R.transpose() * (B.center - A.center);
  const lib::Matrix3 absR = R.cwiseAbs().array() + kEps;
  const lib::Vector3& a = A.half_m;
  const lib::Vector3& b = B.half_m;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > a[i] + absR.row(i).dot(b)) return false;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(R.col(j))) > absR.col(j).dot(a) + b[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3;
    const int i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3;
      const int j2 = (j + 2) % 3;
      const double ra = a[i1] * absR(i2, j) + a[i2] * absR(i1, j);
      const double rb = b[j1] * absR(i, j2) + b[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

bool capsule_sphere_overlap(const Capsule& c, const lib::Vector3& p_center, double radius_m) noexcept {
  const double r = c.radius_m + radius_m;
  return segment_segment_distance_sq(c.a, c.b, p_center, p_center) <= r * r;
}

bool obb_sphere_overlap(const Obb& box, const lib::Vector3& p_center, double radius_m) noexcept {
  const lib::Vector3 local = box.R.transpose() * (p_center - box.center);
  const lib::Vector3 outside = (local.cwiseAbs() - box.half_m).cwiseMax(0.0);
  return outside.squaredNorm() <= radius_m * radius_m;
}

bool obb_aabb_overlap(const Obb& a, const lib::Vector3& lo, const lib::Vector3& hi) noexcept {
  const Obb cube{0.5 * (lo + hi), lib::Matrix3::Identity(), 0.5 * (hi - lo)};
  return obb_obb_overlap(cube, a);
}

namespace {

lib::Vector3 support(const Capsule& c, const lib::Vector3& d) noexcept {
  const lib::Vector3& end = c.a.dot(d) >= c.b.dot(d) ? c.a : c.b;
  const double n = d.norm();
  return n > 0.0 ? lib::Vector3(end + (c.radius_m / n) * d) : end;
}
lib::Vector3 support(const Obb& b, const lib::Vector3& d) noexcept {
  const lib::Vector3 local = b.R.transpose() * d;
  lib::Vector3 corner;
  for (int k = 0; k < 3; ++k) corner[k] = local[k] >= 0.0 ? b.half_m[k] : -b.half_m[k];
  return b.center + b.R * corner;
}
lib::Vector3 support(const Cylinder& c, const lib::Vector3& d) noexcept {
  const double along = c.axis.dot(d);
  const lib::Vector3 radial = d - along * c.axis;
  const double rn = radial.norm();
  lib::Vector3 p = c.center + (along >= 0.0 ? c.half_length_m : -c.half_length_m) * c.axis;
  if (rn > 0.0) p += (c.radius_m / rn) * radial;
  return p;
}

// The simplex of a boolean GJK on A - B (newest vertex last) and the direction of the next
// support point. The reductions follow Casey's formulation: keep the feature nearest the origin
// and point d at the origin from it; each returns true when the origin lies on or inside it.
struct GjkSimplex {
  std::array<lib::Vector3, 4> s;
  int n = 0;
  lib::Vector3 d;

  static lib::Vector3 triple(const lib::Vector3& x, const lib::Vector3& y, const lib::Vector3& z) noexcept {
    return lib::Vector3(x.cross(y).cross(z));
  }

  // Adds the support point p and reduces the simplex to the feature nearest the origin.
  bool add(const lib::Vector3& p) noexcept {
    s[n++] = p;
    if (n == 2) {
      reduce_line();
      return false;
    }
    if (n == 3) return reduce_triangle();
    return reduce_tetrahedron();
  }

  void reduce_line() noexcept {
    const lib::Vector3& A0 = s[1];
    const lib::Vector3 ab = s[0] - A0;
    const lib::Vector3 ao = -A0;
    if (ab.dot(ao) > 0.0) {
      d = triple(ab, ao, ab);
    } else {
      s[0] = A0;
      n = 1;
      d = ao;
    }
  }

  bool reduce_triangle() noexcept {
    const lib::Vector3 A0 = s[2];
    const lib::Vector3 ao = -A0;
    const lib::Vector3 ab = s[1] - A0;
    const lib::Vector3 ac = s[0] - A0;
    const lib::Vector3 abc = ab.cross(ac);
    if (abc.cross(ac).dot(ao) > 0.0) {
      if (ac.dot(ao) > 0.0) {
        s[1] = A0;  // edge C-A
        n = 2;
        d = triple(ac, ao, ac);
        return false;
      }
      s[0] = s[1];  // edge B-A
      s[1] = A0;
      n = 2;
      reduce_line();
      return false;
    }
    if (ab.cross(abc).dot(ao) > 0.0) {
      s[0] = s[1];
      s[1] = A0;
      n = 2;
      reduce_line();
      return false;
    }
    const double side = abc.dot(ao);
    if (side == 0.0) return true;  // origin inside the triangle
    d = side > 0.0 ? abc : lib::Vector3(-abc);
    return false;
  }

  // Tetrahedron D, C, B, A: keeps the face the origin is beyond, else the origin is inside.
  bool reduce_tetrahedron() noexcept {
    const lib::Vector3 A0 = s[3];
    const lib::Vector3 ao = -A0;
    const lib::Vector3 ab = s[2] - A0;
    const lib::Vector3 ac = s[1] - A0;
    const lib::Vector3 ad = s[0] - A0;
    // Face normals oriented away from the opposite vertex.
    const auto outward = [](const lib::Vector3& nrm, const lib::Vector3& opposite) {
      return nrm.dot(opposite) > 0.0 ? lib::Vector3(-nrm) : nrm;
    };
    const lib::Vector3 n_abc = outward(ab.cross(ac), ad);
    const lib::Vector3 n_acd = outward(ac.cross(ad), ab);
    const lib::Vector3 n_adb = outward(ad.cross(ab), ac);
    const lib::Vector3 B = s[2];
    const lib::Vector3 C = s[1];
    const lib::Vector3 D = s[0];
    if (n_abc.dot(ao) > 0.0) {
      s[0] = C;
      s[1] = B;
    } else if (n_acd.dot(ao) > 0.0) {
      s[0] = D;
      s[1] = C;
    } else if (n_adb.dot(ao) > 0.0) {
      s[0] = B;
      s[1] = D;
    } else {
      return true;  // origin inside the tetrahedron
    }
    s[2] = A0;
    n = 3;
    return reduce_triangle();
  }
};

// Boolean GJK on A - B. Correctness of "false" rests only on the support functions: it is
// returned when support_{A-B}(d) . d < 0, a separating direction.
template <typename ShapeA, typename ShapeB>
bool gjk_overlap(const ShapeA& a, const ShapeB& b, const lib::Vector3& first_direction) noexcept {
  const auto support_diff = [&](const lib::Vector3& d) -> lib::Vector3 { return support(a, d) - support(b, -d); };
  constexpr int kMaxIterations = 64;
  const lib::Vector3 d0 = first_direction.squaredNorm() > 0.0 ? first_direction : lib::Vector3::UnitX();
  GjkSimplex simplex;
  simplex.s[0] = support_diff(d0);
  simplex.n = 1;
  simplex.d = -simplex.s[0];
  for (int it = 0; it < kMaxIterations; ++it) {
    if (simplex.d.squaredNorm() == 0.0) return true;  // origin on the simplex: touching
    const lib::Vector3 p = support_diff(simplex.d);
    if (p.dot(simplex.d) < 0.0) return false;  // separating direction found
    if (simplex.add(p)) return true;
  }
  return true;  // no certificate of separation: report overlap (conservative)
}

}  // namespace

bool capsule_cylinder_overlap(const Capsule& c, const Cylinder& cyl) noexcept {
  return gjk_overlap(c, cyl, 0.5 * (c.a + c.b) - cyl.center);
}

bool obb_cylinder_overlap(const Obb& b, const Cylinder& cyl) noexcept {
  return gjk_overlap(b, cyl, b.center - cyl.center);
}

}  // namespace cgrasp::motion::detail
