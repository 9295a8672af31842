#include "mesh_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace cgrasp::motion::detail {
namespace {

// Whether p lies in the prism over triangle (a, b, c) along its normal n (not zero): on the
// inner side of, or on, all three edges.
bool in_prism(const lib::Vector3& p, const lib::Vector3& a, const lib::Vector3& b, const lib::Vector3& c,
              const lib::Vector3& n) noexcept {
  return n.dot((b - a).cross(p - a)) >= 0.0 && n.dot((c - b).cross(p - b)) >= 0.0 && n.dot((a - c).cross(p - c)) >= 0.0;
}

double edges_distance_sq(const lib::Vector3& p, const lib::Vector3& q, const lib::Vector3& a, const lib::Vector3& b,
                         const lib::Vector3& c) noexcept {
  return std::min({segment_segment_distance_sq(p, q, a, b), segment_segment_distance_sq(p, q, b, c),
                   segment_segment_distance_sq(p, q, c, a)});
}

}  // namespace

double point_triangle_distance_sq(const lib::Vector3& p, const lib::Vector3& a, const lib::Vector3& b,
                                  const lib::Vector3& c) noexcept {
  const lib::Vector3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0.0 && in_prism(p, a, b, c, n)) {
    const double h = n.dot(p - a);
    return h * h / nn;
  }
  return edges_distance_sq(p, p, a, b, c);
}

double segment_triangle_distance_sq(const lib::Vector3& p, const lib::Vector3& q, const lib::Vector3& a,
                                    const lib::Vector3& b, const lib::Vector3& c) noexcept {
  // Apart, the closest pair has an end of the segment over the triangle's face or a point of
  // an edge; meeting, the segment crosses the face (or an edge).
  const lib::Vector3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0.0) {
    const double hp = n.dot(p - a);
    const double hq = n.dot(q - a);
    if (((hp <= 0.0 && hq >= 0.0) || (hp >= 0.0 && hq <= 0.0)) && hp != hq) {
      const lib::Vector3 x = p + (q - p) * (hp / (hp - hq));
      if (in_prism(x, a, b, c, n)) return 0.0;
    }
    double best = edges_distance_sq(p, q, a, b, c);
    if (in_prism(p, a, b, c, n)) best = std::min(best, hp * hp / nn);
    if (in_prism(q, a, b, c, n)) best = std::min(best, hq * hq / nn);
    return best;
  }
  return edges_distance_sq(p, q, a, b, c);
}

bool obb_triangle_overlap(const Obb& box, const lib::Vector3& a, const lib::Vector3& b,
                          const lib::Vector3& c) noexcept {
  // In the box's frame, centred on it.
  const lib::Matrix3 Rt = box.R.transpose();
  const std::array<lib::Vector3, 3> v = {Rt * (a - box.center), Rt * (b - box.center), Rt * (c - box.center)};
  const lib::Vector3& h = box.half_m;
  // The box's face normals: the triangle's extent along each.
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min({v[0][k], v[1][k], v[2][k]});
    const double hi = std::max({v[0][k], v[1][k], v[2][k]});
    if (lo > h[k] || hi < -h[k]) return false;
  }
  const std::array<lib::Vector3, 3> f = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  // The triangle's normal.
  const lib::Vector3 n = f[0].cross(f[1]);
  if (std::abs(n.dot(v[0])) > h.dot(n.cwiseAbs())) return false;
  // The nine edge-edge axes: e_k x f_j.
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) {
      const lib::Vector3 axis = lib::Vector3::Unit(k).cross(f[j]);
      const double p0 = axis.dot(v[0]);
      const double p1 = axis.dot(v[1]);
      const double p2 = axis.dot(v[2]);
      const double r = h.dot(axis.cwiseAbs());
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  return true;
}

MeshTree MeshTree::build(const TriangleMesh& mesh) {
  MeshTree tree;
  const std::size_t n = mesh.triangles.size();
  std::vector<Triangle> source(n);
  std::vector<lib::Vector3> centroid(n);
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[t];
    source[t] = {mesh.vertices_O[tri[0]], mesh.vertices_O[tri[1]], mesh.vertices_O[tri[2]]};
    centroid[t] = (source[t].a + source[t].b + source[t].c) / 3.0;
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  tree.nodes_.reserve(2 * (n / kLeafTriangles + 1));
  // Median splits along the longest axis of the centroids' box: a balanced tree (depth about
  // log2(n / kLeafTriangles)).
  struct Range {
    std::uint32_t node, begin, end;
  };
  std::vector<Range> todo;
  tree.nodes_.push_back({});
  todo.push_back({0, 0, static_cast<std::uint32_t>(n)});
  while (!todo.empty()) {
    const Range r = todo.back();
    todo.pop_back();
    lib::Vector3 lo = lib::Vector3::Constant(std::numeric_limits<double>::infinity());
    lib::Vector3 hi = -lo;
    lib::Vector3 clo = lo;
    lib::Vector3 chi = hi;
    for (std::uint32_t k = r.begin; k < r.end; ++k) {
      const Triangle& t = source[order[k]];
      lo = lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
      hi = hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
      clo = clo.cwiseMin(centroid[order[k]]);
      chi = chi.cwiseMax(centroid[order[k]]);
    }
    tree.nodes_[r.node].lo = lo;
    tree.nodes_[r.node].hi = hi;
    if (r.end - r.begin <= kLeafTriangles) {
      tree.nodes_[r.node].first = r.begin;
      tree.nodes_[r.node].count = r.end - r.begin;
      continue;
    }
    int axis = 0;
    (chi - clo).maxCoeff(&axis);
    const std::uint32_t mid = r.begin + (r.end - r.begin) / 2;
    std::nth_element(
        order.begin() + r.begin, order.begin() + mid, order.begin() + r.end,
        [&centroid, axis](std::uint32_t x, std::uint32_t y) { return centroid[x][axis] < centroid[y][axis]; });
    const auto left = static_cast<std::uint32_t>(tree.nodes_.size());
    tree.nodes_[r.node].first = left;
    tree.nodes_[r.node].count = 0;
    tree.nodes_.push_back({});
    tree.nodes_.push_back({});
    todo.push_back({left, r.begin, mid});
    todo.push_back({left + 1, mid, r.end});
  }
  tree.triangles_.resize(n);
  for (std::size_t k = 0; k < n; ++k) tree.triangles_[k] = source[order[k]];
  return tree;
}

template <typename HitsBox, typename HitsTriangle>
bool MeshTree::any(const HitsBox& hits_box, const HitsTriangle& hits_triangle) const noexcept {
  if (nodes_.empty()) return false;
  std::array<std::uint32_t, kMaxDepth + 1> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!hits_box(node.lo, node.hi)) continue;
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const Triangle& t = triangles_[k];
        if (hits_triangle(t.a, t.b, t.c)) return true;
      }
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = node.first + 1;
  }
  return false;
}

bool MeshTree::capsule_overlap(const Capsule& c) const noexcept {
  const double r_sq = c.radius_m * c.radius_m;
  const lib::Vector3 lo = c.a.cwiseMin(c.b).array() - c.radius_m;
  const lib::Vector3 hi = c.a.cwiseMax(c.b).array() + c.radius_m;
  return any(
      [&](const lib::Vector3& node_lo, const lib::Vector3& node_hi) {
        return (node_lo.array() <= hi.array()).all() && (lo.array() <= node_hi.array()).all() &&
               segment_aabb_distance_sq(c.a, c.b, node_lo, node_hi) <= r_sq;
      },
      [&](const lib::Vector3& a, const lib::Vector3& b, const lib::Vector3& t) {
        return segment_triangle_distance_sq(c.a, c.b, a, b, t) <= r_sq;
      });
}

bool MeshTree::obb_overlap(const Obb& box) const noexcept {
  const lib::Vector3 extent = box.R.cwiseAbs() * box.half_m;
  const lib::Vector3 lo = box.center - extent;
  const lib::Vector3 hi = box.center + extent;
  return any(
      [&](const lib::Vector3& node_lo, const lib::Vector3& node_hi) {
        return (node_lo.array() <= hi.array()).all() && (lo.array() <= node_hi.array()).all() &&
               obb_aabb_overlap(box, node_lo, node_hi);
      },
      [&](const lib::Vector3& a, const lib::Vector3& b, const lib::Vector3& c) {
        return obb_triangle_overlap(box, a, b, c);
      });
}

}  // namespace cgrasp::motion::detail
