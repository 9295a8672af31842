// Internal: the known-object filter's triangle meshes (world_model.hpp, KnownObject::Shape::kMesh)
// in W, in float like the other known shapes, each under its own tree of axis-aligned boxes
// over one storage that create() sizes for max_known_triangles: is a point within a margin of
// a mesh's surface?
//
// A tree's nodes are built by median splits (the triangles ordered by centroid along the
// longest axis of their box), leaves of at most kLeafTriangles: a mesh of n triangles takes at
// most n nodes (n >= 1) and a depth of at most log2(n) + 1, so a fixed stack descends it. A
// query visits only the nodes whose box lies within the margin, the nearer child first, and
// stops at the first triangle within it: a triangle whose plane lies farther than the margin
// is passed with one dot product, else the squared distance to its closest point is found by
// the Voronoi regions of its vertices, edges and face (Ericson, Real-Time Collision Detection,
// 2005, section 5.1.5), in the face region as the distance to the plane. Triangles of area at most
// kMinKnownTriangleAreaM2 have no surface and are left out. add() and within() are real-time
// safe; reserve() allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cgrasp/world/world_model.hpp"

namespace cgrasp::world::detail {

inline constexpr double kMinKnownTriangleAreaM2 = 1e-12;

// Vertices a, a + ab, a + ac in W and the unit normal of the plane through them.
struct TriangleF {
  Eigen::Vector3f a;
  Eigen::Vector3f ab;
  Eigen::Vector3f ac;
  Eigen::Vector3f normal;

  // From vertices in double (the normal computed there).
  static TriangleF from(const lib::Vector3& a, const lib::Vector3& b, const lib::Vector3& c) noexcept;
};

// Whether the triangle (indices into mesh.vertices_O, in range) has an area above
// kMinKnownTriangleAreaM2, in O: the triangles the tree keeps.
[[nodiscard]] bool has_area(const KnownMesh& mesh, const std::array<std::uint32_t, 3>& triangle) noexcept;

// The squared distance from p to the triangle's closest point (its surface, edges, vertices).
// Precondition: the triangle has area (ab x ac != 0).
[[nodiscard]] float squared_distance_to_triangle(const Eigen::Vector3f& p, const TriangleF& t) noexcept;
// squared_distance_to_triangle(p, t) <= margin_sq, ruling out a point farther from the
// triangle's plane than the margin with one dot product first.
[[nodiscard]] bool within_triangle(const Eigen::Vector3f& p, const TriangleF& t, float margin_sq) noexcept;

class KnownMeshTree {
 public:
  static constexpr std::uint32_t kLeafTriangles = 4;
  // Median splits over fewer than 2^32 triangles nest at most 32 deep; a descent's stack holds
  // at most one node per level and one more.
  static constexpr int kStackNodes = 64;

  // The bytes reserve(max_triangles) takes.
  [[nodiscard]] static std::size_t bytes_for(std::size_t max_triangles) noexcept;
  // Sizes the storage for max_triangles triangles and their nodes (allocates, init only).
  void reserve(std::size_t max_triangles);
  void clear() noexcept;
  [[nodiscard]] std::size_t capacity() const noexcept { return triangles_.capacity(); }
  [[nodiscard]] std::size_t size() const noexcept { return triangles_.size(); }
  [[nodiscard]] std::size_t bytes() const noexcept;

  // Appends the mesh's triangles of area (posed by X_WO) and builds their tree; returns its root
  // node. Precondition: the mesh is valid (indices in range, finite vertices, a triangle of
  // area) and size() + its triangle count <= capacity(). No allocation.
  [[nodiscard]] std::uint32_t add(const KnownMesh& mesh, const lib::Isometry3& X_WO) noexcept;
  // The box (in W) of the triangles under node.
  [[nodiscard]] const Eigen::AlignedBox3f& box(std::uint32_t node) const noexcept { return nodes_[node].box; }
  // True when a triangle of the tree at root lies within sqrt(margin_sq) of p_W.
  [[nodiscard]] bool within(std::uint32_t root, const Eigen::Vector3f& p_W, float margin_sq) const noexcept;

 private:
  // A leaf holds triangles [first, first + count); an inner node (count 0) has its children at
  // nodes first and first + 1.
  struct Node {
    Eigen::AlignedBox3f box;
    std::uint32_t first = 0;
    std::uint32_t count = 0;
  };
  // Builds the node over triangles [begin, end) (at index node, already appended).
  void build(std::uint32_t node, std::uint32_t begin, std::uint32_t end) noexcept;

  std::vector<TriangleF> triangles_;
  std::vector<Node> nodes_;
};

}  // namespace cgrasp::world::detail
