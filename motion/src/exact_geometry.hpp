// Internal: exact overlap tests between capsules (segment + radius), boxes (oriented) and
// axis-aligned cubes, used by CollisionChecker. Closed sets: touching counts as overlap.
// References: C. Ericson, "Real-Time Collision Detection" (2005), 5.1.9 (segment-segment
// closest points) and 4.4.1 (separating axes for oriented boxes).
// Real-time safety: allocation-free, noexcept.
#pragma once

#include <Eigen/Core>

#include "cgrasp/lib/frames.hpp"

namespace cgrasp::motion::detail {

struct Capsule {
  lib::Vector3 a;  // segment ends, W
  lib::Vector3 b;
  double radius_m;
};
struct Obb {
  lib::Vector3 center;
  lib::Matrix3 R;  // columns: box axes in W
  lib::Vector3 half_m;
};
struct Cylinder {
  lib::Vector3 center;
  lib::Vector3 axis;  // unit
  double radius_m;
  double half_length_m;
};

// Squared distance between segment [a, b] and the axis-aligned box [lo, hi] (0 inside).
[[nodiscard]] double segment_aabb_distance_sq(const lib::Vector3& a, const lib::Vector3& b, const lib::Vector3& lo,
                                              const lib::Vector3& hi) noexcept;
// Squared distance between segments [p1, q1] and [p2, q2].
[[nodiscard]] double segment_segment_distance_sq(const lib::Vector3& p1, const lib::Vector3& q1, const lib::Vector3& p2,
                                                 const lib::Vector3& q2) noexcept;

[[nodiscard]] bool capsule_aabb_overlap(const Capsule& c, const lib::Vector3& lo, const lib::Vector3& hi) noexcept;
[[nodiscard]] bool capsule_capsule_overlap(const Capsule& c1, const Capsule& c2) noexcept;
[[nodiscard]] bool capsule_obb_overlap(const Capsule& c, const Obb& box) noexcept;
[[nodiscard]] bool obb_obb_overlap(const Obb& a, const Obb& b) noexcept;
// Against a ball of radius_m around p_center: the closest point of the segment, of the box.
[[nodiscard]] bool capsule_sphere_overlap(const Capsule& c, const lib::Vector3& p_center, double radius_m) noexcept;
[[nodiscard]] bool obb_sphere_overlap(const Obb& box, const lib::Vector3& p_center, double radius_m) noexcept;
// An oriented box against an axis-aligned box (a cube of the octree).
[[nodiscard]] bool obb_aabb_overlap(const Obb& a, const lib::Vector3& lo, const lib::Vector3& hi) noexcept;

// Shapes against a cylinder: GJK (Gilbert, Johnson, Keerthi 1988) on the Minkowski difference
// that answers "free" only with a certificate, a direction d whose support point lies strictly
// behind the origin; without one (touching, no convergence in 64 steps) it answers "overlap".
[[nodiscard]] bool capsule_cylinder_overlap(const Capsule& c, const Cylinder& cyl) noexcept;
[[nodiscard]] bool obb_cylinder_overlap(const Obb& b, const Cylinder& cyl) noexcept;

}  // namespace cgrasp::motion::detail
