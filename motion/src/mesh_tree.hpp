// Internal: a triangle mesh of a collision object (collision_object.hpp) as the checkers test
// it exactly: a bounding-volume tree of axis-aligned boxes in the object's frame O over its
// triangles, and closed-form tests of a capsule (segment distance to each triangle) and of an
// oriented box (separating axes) against the triangles whose boxes they meet. Closed sets:
// touching counts as overlap. A mesh is a surface: a body inside a closed mesh that touches no
// triangle is free, as in FCL and MoveIt.
// References: C. Ericson, "Real-Time Collision Detection" (2005), 5.1.5 (closest point on a
// triangle), 5.1.9 (segment-segment), 5.2.9 (triangle-box separating axes, after
// T. Akenine-Moeller 2001).
// Real-time safety: build() allocates (init time); the tests are allocation-free, noexcept.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cgrasp/lib/frames.hpp"
#include "cgrasp/motion/collision_object.hpp"
#include "exact_geometry.hpp"

namespace cgrasp::motion::detail {

// Squared distance between segment [p, q] and triangle (a, b, c); 0 when they meet. A
// degenerate triangle (no area) is taken as its three edges.
[[nodiscard]] double segment_triangle_distance_sq(const lib::Vector3& p, const lib::Vector3& q, const lib::Vector3& a,
                                                  const lib::Vector3& b, const lib::Vector3& c) noexcept;
// Squared distance between point p and triangle (a, b, c).
[[nodiscard]] double point_triangle_distance_sq(const lib::Vector3& p, const lib::Vector3& a, const lib::Vector3& b,
                                                const lib::Vector3& c) noexcept;
// Whether the oriented box meets triangle (a, b, c) (13 separating axes).
[[nodiscard]] bool obb_triangle_overlap(const Obb& box, const lib::Vector3& a, const lib::Vector3& b,
                                        const lib::Vector3& c) noexcept;

class MeshTree {
 public:
  // The mesh must have passed CollisionObject::validate() (indices in range, counts capped).
  static MeshTree build(const TriangleMesh& mesh);

  // Shapes given in O.
  [[nodiscard]] bool capsule_overlap(const Capsule& capsule_O) const noexcept;
  [[nodiscard]] bool obb_overlap(const Obb& box_O) const noexcept;
  [[nodiscard]] std::size_t triangle_count() const noexcept { return triangles_.size(); }

 private:
  struct Triangle {
    lib::Vector3 a, b, c;
  };
  // A node's box; leaves hold triangles [first, first + count), inner nodes (count 0) their
  // children at first and first + 1.
  struct Node {
    lib::Vector3 lo = lib::Vector3::Zero();
    lib::Vector3 hi = lib::Vector3::Zero();
    std::uint32_t first = 0;
    std::uint32_t count = 0;
  };
  // Depth of the tree: halving the triangles per level, kLeafTriangles in a leaf, from at most
  // kMaxMeshTriangles.
  static constexpr std::uint32_t kLeafTriangles = 4;
  static constexpr int kMaxDepth = 48;

  template <typename HitsBox, typename HitsTriangle>
  bool any(const HitsBox& hits_box, const HitsTriangle& hits_triangle) const noexcept;

  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
};

}  // namespace cgrasp::motion::detail
