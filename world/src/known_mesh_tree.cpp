#include "known_mesh_tree.hpp"

#include <algorithm>
#include <array>

#include "cgrasp/lib/invariant.hpp"

namespace cgrasp::world::detail {

float squared_distance_to_triangle(const Eigen::Vector3f& p, const TriangleF& t) noexcept {
  // Ericson's Voronoi-region walk, in coordinates relative to a: the closest point is a vertex,
  // a point of an edge or the projection onto the face, decided by the dot products below.
  const Eigen::Vector3f ap = p - t.a;
  const float d1 = t.ab.dot(ap);
  const float d2 = t.ac.dot(ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return ap.squaredNorm();  // vertex a
  const Eigen::Vector3f bp = ap - t.ab;
  const float d3 = t.ab.dot(bp);
  const float d4 = t.ac.dot(bp);
  if (d3 >= 0.0f && d4 <= d3) return bp.squaredNorm();  // vertex b
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return (ap - (d1 / (d1 - d3)) * t.ab).squaredNorm();  // edge ab
  const Eigen::Vector3f cp = ap - t.ac;
  const float d5 = t.ab.dot(cp);
  const float d6 = t.ac.dot(cp);
  if (d6 >= 0.0f && d5 <= d6) return cp.squaredNorm();  // vertex c
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return (ap - (d2 / (d2 - d6)) * t.ac).squaredNorm();  // edge ac
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && d4 - d3 >= 0.0f && d5 - d6 >= 0.0f) {  // edge bc
    const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (bp - w * (t.ac - t.ab)).squaredNorm();
  }
  // The face: the distance to its plane, which in float keeps more digits on thin triangles
  // than the point given by barycentric coordinates from the products above.
  const float height = t.normal.dot(ap);
  return height * height;
}

bool within_triangle(const Eigen::Vector3f& p, const TriangleF& t, float margin_sq) noexcept {
  const float height = t.normal.dot(p - t.a);
  return height * height <= margin_sq && squared_distance_to_triangle(p, t) <= margin_sq;
}

TriangleF TriangleF::from(const lib::Vector3& a, const lib::Vector3& b, const lib::Vector3& c) noexcept {
  return {a.cast<float>(), (b - a).cast<float>(), (c - a).cast<float>(),
          (b - a).cross(c - a).normalized().cast<float>()};
}

bool has_area(const KnownMesh& mesh, const std::array<std::uint32_t, 3>& triangle) noexcept {
  const lib::Vector3& a = mesh.vertices_O[triangle[0]];
  return 0.5 * (mesh.vertices_O[triangle[1]] - a).cross(mesh.vertices_O[triangle[2]] - a).norm() >
         kMinKnownTriangleAreaM2;
}

std::size_t KnownMeshTree::bytes_for(std::size_t max_triangles) noexcept {
  static_assert(sizeof(TriangleF) + sizeof(Node) == 80, "world_config.hpp states 80 bytes a triangle");
  return max_triangles * (sizeof(TriangleF) + sizeof(Node));
}

void KnownMeshTree::reserve(std::size_t max_triangles) {
  triangles_.reserve(max_triangles);
  nodes_.reserve(max_triangles);  // a tree of n >= 1 triangles has at most n nodes (header)
}

void KnownMeshTree::clear() noexcept {
  triangles_.clear();
  nodes_.clear();
}

std::size_t KnownMeshTree::bytes() const noexcept {
  return triangles_.capacity() * sizeof(TriangleF) + nodes_.capacity() * sizeof(Node);
}

std::uint32_t KnownMeshTree::add(const KnownMesh& mesh, const lib::Isometry3& X_WO) noexcept {
  const auto begin = static_cast<std::uint32_t>(triangles_.size());
  for (const std::array<std::uint32_t, 3>& tri : mesh.triangles) {
    if (!has_area(mesh, tri)) continue;
    CGRASP_INVARIANT(triangles_.size() < triangles_.capacity(), "known mesh triangles beyond the reserve");
    triangles_.push_back(TriangleF::from(X_WO * mesh.vertices_O[tri[0]], X_WO * mesh.vertices_O[tri[1]],
                                         X_WO * mesh.vertices_O[tri[2]]));
  }
  const auto end = static_cast<std::uint32_t>(triangles_.size());
  CGRASP_INVARIANT(end > begin, "a known mesh without a triangle of area");
  const auto root = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  build(root, begin, end);
  return root;
}

void KnownMeshTree::build(std::uint32_t node, std::uint32_t begin, std::uint32_t end) noexcept {
  Eigen::AlignedBox3f box;
  Eigen::AlignedBox3f centroids;  // three times the centroids: the order is all a split needs
  for (std::uint32_t i = begin; i < end; ++i) {
    const TriangleF& t = triangles_[i];
    box.extend(t.a).extend(t.a + t.ab).extend(t.a + t.ac);
    centroids.extend(Eigen::Vector3f(3.0f * t.a + t.ab + t.ac));
  }
  nodes_[node].box = box;
  if (end - begin <= kLeafTriangles) {
    nodes_[node].first = begin;
    nodes_[node].count = end - begin;
    return;
  }
  Eigen::Index axis = 0;
  centroids.sizes().maxCoeff(&axis);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(triangles_.begin() + begin, triangles_.begin() + mid, triangles_.begin() + end,
                   [axis](const TriangleF& x, const TriangleF& y) {
                     return 3.0f * x.a[axis] + x.ab[axis] + x.ac[axis] < 3.0f * y.a[axis] + y.ab[axis] + y.ac[axis];
                   });
  CGRASP_INVARIANT(nodes_.size() + 2 <= nodes_.capacity(), "known mesh nodes beyond the reserve");
  const auto children = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[node].first = children;
  nodes_[node].count = 0;
  build(children, begin, mid);
  build(children + 1, mid, end);
}

bool KnownMeshTree::within(std::uint32_t root, const Eigen::Vector3f& p_W, float margin_sq) const noexcept {
  if (nodes_[root].box.squaredExteriorDistance(p_W) > margin_sq) return false;
  // Nodes on the stack are within the margin; filled as pushed, so not initialised.
  std::array<std::uint32_t, kStackNodes> stack;
  int top = 0;
  stack[top++] = root;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
        if (within_triangle(p_W, triangles_[i], margin_sq)) return true;
      }
      continue;
    }
    const float near_first = nodes_[n.first].box.squaredExteriorDistance(p_W);
    const float near_second = nodes_[n.first + 1].box.squaredExteriorDistance(p_W);
    const bool first_within = near_first <= margin_sq;
    const bool second_within = near_second <= margin_sq;
    // The nearer child is pushed last, so it is searched first.
    if (first_within && second_within) {
      const bool first_nearer = near_first <= near_second;
      stack[top++] = first_nearer ? n.first + 1 : n.first;
      stack[top++] = first_nearer ? n.first : n.first + 1;
    } else if (first_within) {
      stack[top++] = n.first;
    } else if (second_within) {
      stack[top++] = n.first + 1;
    }
  }
  return false;
}

}  // namespace cgrasp::world::detail
