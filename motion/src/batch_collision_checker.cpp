#include "cgrasp/motion/batch_collision_checker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>

#include <Eigen/Core>

#include "exact_geometry.hpp"
#include "lanes.hpp"
#include "mesh_tree.hpp"
#include "sincos.hpp"

namespace cgrasp::motion {
namespace {

constexpr int kLanes = BatchCollisionChecker::kLanes;
constexpr int kMaxBodies = 32;
constexpr double kSlack_m = BatchCollisionChecker::kDecisionSlack_m;

// The helpers below take any detail::Lanes<W> (lanes.hpp) as Lane: Kernels (below) pick
// the width of the unit each is compiled for.
template <typename Lane>
struct LaneVector {
  Lane x, y, z;
};
// A rigid frame per lane: rotation columns and the origin.
template <typename Lane>
struct LaneFrame {
  std::array<LaneVector<Lane>, 3> R;
  LaneVector<Lane> p;
};

template <typename Lane>
[[gnu::always_inline]] inline LaneVector<Lane> add(const LaneVector<Lane>& u, const LaneVector<Lane>& v) {
  return {u.x + v.x, u.y + v.y, u.z + v.z};
}
template <typename Lane>
[[gnu::always_inline]] inline LaneVector<Lane> sub(const LaneVector<Lane>& u, const LaneVector<Lane>& v) {
  return {u.x - v.x, u.y - v.y, u.z - v.z};
}
template <typename Lane>
[[gnu::always_inline]] inline LaneVector<Lane> scale(const Lane& s, const LaneVector<Lane>& v) {
  return {s * v.x, s * v.y, s * v.z};
}
template <typename Lane>
[[gnu::always_inline]] inline LaneVector<Lane> scale(double s, const LaneVector<Lane>& v) {
  return {s * v.x, s * v.y, s * v.z};
}
template <typename Lane>
[[gnu::always_inline]] inline LaneVector<Lane> neg(const LaneVector<Lane>& v) {
  return {-v.x, -v.y, -v.z};
}
template <typename Lane>
[[gnu::always_inline]] inline Lane dot(const LaneVector<Lane>& u, const LaneVector<Lane>& v) {
  return u.x * v.x + u.y * v.y + u.z * v.z;
}

// sincos_rad (sincos.hpp) in lanes: the same reduction and polynomials (reduce_by_half_pi), so
// each lane's result is the scalar one; the quadrant from n mod 4 computed in doubles (n is an integer).
template <typename Lane>
[[gnu::always_inline]] inline void sincos_lanes(const Lane& x, Lane& sin_out, Lane& cos_out) {
  Lane n, sin_r, cos_r;
  detail::reduce_by_half_pi(x, n, sin_r, cos_r);
  // Selects as products with 0 and 1 (exact: x * 1 = x, x * 0 + y = y), without a comparison.
  // The floor of a multiple of 1/4 is the rounding of it less 3/8 (no ties), without floor(),
  // which baseline SSE2 lacks.
  const auto floor_quarters = [](const Lane& v) -> Lane {
    constexpr double kRoundToInteger = 6755399441055744.0;
    return ((v - 0.375) + kRoundToInteger) - kRoundToInteger;
  };
  const Lane quadrant = n - 4.0 * floor_quarters(0.25 * n);   // 0, 1, 2 or 3
  const Lane half_quadrant = floor_quarters(0.5 * quadrant);  // 0 or 1
  const Lane odd = quadrant - 2.0 * half_quadrant;
  const Lane s = odd * cos_r + (1.0 - odd) * sin_r;
  const Lane c = odd * sin_r + (1.0 - odd) * cos_r;
  const Lane next = quadrant + 1.0;  // cos is negative in quadrants 1 and 2
  sin_out = s * (1.0 - 2.0 * half_quadrant);
  cos_out = c * (1.0 - 2.0 * floor_quarters(0.5 * (next - 4.0 * floor_quarters(0.25 * next))));
}

// X p + t for a constant point p in every lane, summed in the order of Eigen's Isometry3 *
// Vector3 (so each lane is the scalar pose to the bit); zero coordinates (most body points lie
// on a link axis) are skipped, which changes no value.
template <typename Lane>
[[gnu::always_inline]] inline LaneVector<Lane> transform(const LaneFrame<Lane>& X, const lib::Vector3& p) {
  LaneVector<Lane> sum{};
  bool any = false;
  for (int c = 0; c < 3; ++c) {
    if (p[c] == 0.0) continue;
    const LaneVector<Lane> term = scale(p[c], X.R[static_cast<std::size_t>(c)]);
    sum = any ? add(sum, term) : term;
    any = true;
  }
  return any ? add(sum, X.p) : X.p;
}

template <typename Lane>
[[gnu::always_inline]] inline lib::Vector3 lane_of(const LaneVector<Lane>& v, int k) {
  return {v.x[k], v.y[k], v.z[k]};
}

// Squared distance between segments [p1, q1] and [p2, q2] (of positive length) in lanes:
// Ericson 5.1.9 without branches. s from the lines' closest points (any s in [0, 1] where they
// are parallel), t the closest to it on the second segment, then s again the closest to that
// t: the pair is never farther apart than Ericson's, which is the closest.
template <typename Lane>
[[gnu::always_inline]] inline Lane segment_distance_sq(const LaneVector<Lane>& p1, const LaneVector<Lane>& q1,
                                                       const LaneVector<Lane>& p2, const LaneVector<Lane>& q2,
                                                       double length1_sq, double length2_sq, double inv_length1_sq,
                                                       double inv_length2_sq) {
  // The squared lengths and their inverses (0 for a ball) are the bodies' own (rigid): two
  // divisions fewer per pair. Clamped s and t keep both points on their segments whatever the
  // round-off.
  const LaneVector<Lane> d1 = sub(q1, p1);
  const LaneVector<Lane> d2 = sub(q2, p2);
  const LaneVector<Lane> r = sub(p1, p2);
  const Lane f = dot(d2, r);
  const Lane c = dot(d1, r);
  const Lane b = dot(d1, d2);
  const Lane denom = length1_sq * length2_sq - b * b;
  const auto clamp01 = [](const Lane& v) { return min(max(v, Lane{}), Lane::splat(1.0)); };
  const Lane s0 = clamp01((b * f - c * length2_sq) / max(denom, Lane::splat(1e-300)));
  const Lane t = clamp01((b * s0 + f) * inv_length2_sq);
  const Lane s = clamp01((b * t - c) * inv_length1_sq);
  const LaneVector<Lane> gap = sub(add(p1, scale(s, d1)), add(p2, scale(t, d2)));
  return dot(gap, gap);
}

// One packet's poses: link frames and body segments in W.
template <typename Lane>
struct PacketPoses {
  std::array<LaneFrame<Lane>, kNumLinkFrames> X_WL;
  std::array<LaneVector<Lane>, kMaxBodies> a_W;
  std::array<LaneVector<Lane>, kMaxBodies> b_W;
  std::array<LaneVector<Lane>, kMaxBodies> center_W;  // the segments' midpoints
  std::array<LaneVector<Lane>, kMaxBodies> lo_W;      // the bodies' world boxes
  std::array<LaneVector<Lane>, kMaxBodies> hi_W;
};

}  // namespace

// Inlined into each of Kernels' functions (below), with every lane operation in it.
template <typename Lane>
[[gnu::always_inline]] inline void BatchCollisionChecker::check_packet(const JointVector* states, int count,
                                                                       std::uint8_t* free_out) const noexcept {
  // Lanes past count and states that are not finite or outside the limits are posed at q = 0
  // and counted as colliding from the start.
  // hit[k]: lane k is decided (colliding); done is 0 for open lanes and +inf for decided ones,
  // so a gap + done whose minimum is positive says every open lane is clear.
  std::array<bool, kLanes> hit{};
  Lane done{};
  int open_lanes = kLanes;
  const auto decide = [&](int k) {
    hit[static_cast<std::size_t>(k)] = true;
    done.set(k, std::numeric_limits<double>::infinity());
    --open_lanes;
  };
  std::array<Lane, kNumJoints> theta;
  for (int k = 0; k < kLanes; ++k) {
    const bool valid = k < count && states[k].allFinite() && robot_.limits.contains(states[k]);
    if (!valid) decide(k);
    for (int j = 0; j < kNumJoints; ++j) {
      theta[static_cast<std::size_t>(j)].set(k, (valid ? states[k][j] : 0.0) + robot_.theta_offset_rad[j]);
    }
  }
  if (open_lanes == 0) {
    for (int k = 0; k < count; ++k) free_out[k] = 0;
    return;
  }

  // The DH chain as ur_dh_frames writes it (column products; the UR alphas are 0 and +-pi/2,
  // so their products are copies and sign changes).
  PacketPoses<Lane> pk;
  const lib::Isometry3 X_W0 = robot_.X_WB * robot_.X_B0;
  for (int c = 0; c < 3; ++c) {
    pk.X_WL[0].R[static_cast<std::size_t>(c)] = {Lane::splat(X_W0.linear()(0, c)), Lane::splat(X_W0.linear()(1, c)),
                                                 Lane::splat(X_W0.linear()(2, c))};
  }
  pk.X_WL[0].p = {Lane::splat(X_W0.translation().x()), Lane::splat(X_W0.translation().y()),
                  Lane::splat(X_W0.translation().z())};
  const std::array<double, 6> d = {robot_.dh.d1_m, 0.0, 0.0, robot_.dh.d4_m, robot_.dh.d5_m, robot_.dh.d6_m};
  const std::array<double, 6> a = {0.0, robot_.dh.a2_m, robot_.dh.a3_m, 0.0, 0.0, 0.0};
  constexpr std::array<int, 6> kSinAlpha = {1, 0, 0, 1, -1, 0};
  for (std::size_t i = 0; i < static_cast<std::size_t>(kNumJoints); ++i) {
    Lane s;
    Lane c;
    sincos_lanes(theta[i], s, c);
    const LaneFrame<Lane>& in = pk.X_WL[i];
    LaneFrame<Lane>& out = pk.X_WL[i + 1];
    const LaneVector<Lane> c0 = add(scale(c, in.R[0]), scale(s, in.R[1]));
    const LaneVector<Lane> perp = sub(scale(c, in.R[1]), scale(s, in.R[0]));
    out.R[0] = c0;
    if (kSinAlpha[i] == 0) {
      out.R[1] = perp;
      out.R[2] = in.R[2];
    } else if (kSinAlpha[i] == 1) {
      out.R[1] = in.R[2];
      out.R[2] = neg(perp);
    } else {
      out.R[1] = neg(in.R[2]);
      out.R[2] = perp;
    }
    out.p = add(add(in.p, scale(a[i], c0)), scale(d[i], in.R[2]));
  }
  const std::size_t n = bodies_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const LaneFrame<Lane>& X = pk.X_WL[static_cast<std::size_t>(bodies_[i].link)];
    pk.a_W[i] = transform(X, bodies_[i].a_L);
    pk.b_W[i] = transform(X, bodies_[i].b_L);
    pk.center_W[i] = scale(0.5, add(pk.a_W[i], pk.b_W[i]));
    const double r = bodies_[i].radius_m;
    pk.lo_W[i] = {min(pk.a_W[i].x, pk.b_W[i].x) - r, min(pk.a_W[i].y, pk.b_W[i].y) - r,
                  min(pk.a_W[i].z, pk.b_W[i].z) - r};
    pk.hi_W[i] = {max(pk.a_W[i].x, pk.b_W[i].x) + r, max(pk.a_W[i].y, pk.b_W[i].y) + r,
                  max(pk.a_W[i].z, pk.b_W[i].z) + r};
  }
  // Scalar shapes of one lane for the exact tests.
  const auto capsule_of = [&](std::size_t i, int k) {
    return detail::Capsule{lane_of(pk.a_W[i], k), lane_of(pk.b_W[i], k), bodies_[i].radius_m};
  };
  const auto box_of = [&](std::size_t i, int k) {
    const LaneFrame<Lane>& X = pk.X_WL[static_cast<std::size_t>(bodies_[i].link)];
    lib::Isometry3 X_WL_k = lib::Isometry3::Identity();
    for (int c = 0; c < 3; ++c) X_WL_k.linear().col(c) = lane_of(X.R[static_cast<std::size_t>(c)], k);
    X_WL_k.translation() = lane_of(X.p, k);
    return detail::Obb{X_WL_k * bodies_[i].X_LS.translation(), X_WL_k.linear() * bodies_[i].X_LS.linear(),
                       bodies_[i].half_m};
  };

  // Self pairs.
  for (const auto& [i_int, j_int] : self_pairs_) {
    const auto i = static_cast<std::size_t>(i_int);
    const auto j = static_cast<std::size_t>(j_int);
    // Bounding spheres first: most pairs of a state are far apart.
    const LaneVector<Lane> centers = sub(pk.center_W[i], pk.center_W[j]);
    const double spheres = bodies_[i].sphere_m + bodies_[j].sphere_m + kSlack_m;
    if (min_coeff(dot(centers, centers) + done) > spheres * spheres) continue;
    // Then the boxes in W.
    const Lane box_gap =
        max(max(max(pk.lo_W[i].x - pk.hi_W[j].x, pk.lo_W[j].x - pk.hi_W[i].x), pk.lo_W[i].y - pk.hi_W[j].y),
            max(max(pk.lo_W[j].y - pk.hi_W[i].y, pk.lo_W[i].z - pk.hi_W[j].z), pk.lo_W[j].z - pk.hi_W[i].z)) +
        done;
    if (min_coeff(box_gap) > kSlack_m) continue;
    const Lane dist_sq =
        segment_distance_sq(pk.a_W[i], pk.b_W[i], pk.a_W[j], pk.b_W[j], bodies_[i].length_sq_m2,
                            bodies_[j].length_sq_m2, bodies_[i].inv_length_sq_m2, bodies_[j].inv_length_sq_m2) +
        done;
    const double radii = bodies_[i].radius_m + bodies_[j].radius_m;
    const double outer_sq = (radii + kSlack_m) * (radii + kSlack_m);
    if (min_coeff(dist_sq) > outer_sq) continue;
    const bool capsules = bodies_[i].capsule && bodies_[j].capsule;
    const double inner = std::max(0.0, radii - kSlack_m);
    for (int k = 0; k < kLanes; ++k) {
      if (!(dist_sq[k] <= outer_sq)) continue;
      bool collides = false;
      if (capsules) {
        collides = dist_sq[k] < inner * inner || detail::capsule_capsule_overlap(capsule_of(i, k), capsule_of(j, k));
      } else if (bodies_[i].capsule) {
        collides = detail::capsule_obb_overlap(capsule_of(i, k), box_of(j, k));
      } else if (bodies_[j].capsule) {
        collides = detail::capsule_obb_overlap(capsule_of(j, k), box_of(i, k));
      } else {
        collides = detail::obb_obb_overlap(box_of(i, k), box_of(j, k));
      }
      if (collides) decide(k);
    }
    if (open_lanes == 0) break;
  }

  // Objects: the segment's separating-axis gap to the object's box along the box's three axes
  // (the segment's half extent along each axis plus the radius), then the exact tests.
  std::array<LaneVector<Lane>, kNumLinkFrames> ball_W;
  for (std::size_t link = 0; link < static_cast<std::size_t>(kNumLinkFrames); ++link) {
    ball_W[link] = transform(pk.X_WL[link], link_balls_[link].center_L);
  }
  for (const PairGroup& group : pair_groups_) {
    if (open_lanes == 0) break;
    const Object& o = objects_[static_cast<std::size_t>(group.object)];
    const LaneVector<Lane>& c = ball_W[static_cast<std::size_t>(group.link)];
    const Lane dx = max(max(o.lo_W.x() - c.x, c.x - o.hi_W.x()), Lane{});
    const Lane dy = max(max(o.lo_W.y() - c.y, c.y - o.hi_W.y()), Lane{});
    const Lane dz = max(max(o.lo_W.z() - c.z, c.z - o.hi_W.z()), Lane{});
    const double ball = link_balls_[static_cast<std::size_t>(group.link)].radius_m + kSlack_m;
    if (min_coeff(dx * dx + dy * dy + dz * dz + done) > ball * ball) continue;
    for (std::size_t pair = group.begin; pair < group.end && open_lanes > 0; ++pair) {
      const auto i = static_cast<std::size_t>(object_pairs_[pair].first);
      const Body& b = bodies_[i];
      // The boxes in W first (a few subtractions), then the gaps along the object's axes.
      const LaneVector<Lane>& lo = pk.lo_W[i];
      const LaneVector<Lane>& hi = pk.hi_W[i];
      const Lane box_gap =
          max(max(max(lo.x - o.hi_W.x(), o.lo_W.x() - hi.x), max(lo.y - o.hi_W.y(), o.lo_W.y() - hi.y)),
              max(lo.z - o.hi_W.z(), o.lo_W.z() - hi.z)) +
          done;
      if (min_coeff(box_gap) > kSlack_m) continue;
      const LaneVector<Lane>& mid = pk.center_W[i];
      const LaneVector<Lane> half = scale(0.5, sub(pk.b_W[i], pk.a_W[i]));
      Lane gap = box_gap;
      for (int axis = 0; axis < 3; ++axis) {
        const lib::Vector3 u = o.R_WO.col(axis);
        const Lane along =
            (u.x() * (mid.x - o.center_W.x()) + u.y() * (mid.y - o.center_W.y())) + u.z() * (mid.z - o.center_W.z());
        const Lane extent = abs(u.x() * half.x + u.y() * half.y + u.z() * half.z);
        gap = max(gap, abs(along) - extent - (o.half_m[axis] + b.radius_m));
      }
      if (min_coeff(gap) > kSlack_m) continue;
      for (int k = 0; k < kLanes; ++k) {
        if (!(gap[k] <= kSlack_m)) continue;
        bool collides = false;
        switch (o.object.shape) {
          case CollisionObject::Shape::kMesh: {  // the segment or the box taken into O
            if (b.capsule) {
              const detail::Capsule capsule = capsule_of(i, k);
              collides = o.mesh->capsule_overlap({o.X_OW * capsule.a, o.X_OW * capsule.b, capsule.radius_m});
            } else {
              const detail::Obb box = box_of(i, k);
              collides = o.mesh->obb_overlap({o.X_OW * box.center, o.X_OW.linear() * box.R, box.half_m});
            }
            break;
          }
          case CollisionObject::Shape::kBox: {
            const detail::Obb box{o.center_W, o.R_WO, o.half_m};
            collides = b.capsule ? detail::capsule_obb_overlap(capsule_of(i, k), box)
                                 : detail::obb_obb_overlap(box_of(i, k), box);
            break;
          }
          case CollisionObject::Shape::kSphere:
            collides = b.capsule ? detail::capsule_sphere_overlap(capsule_of(i, k), o.center_W, o.object.radius_m)
                                 : detail::obb_sphere_overlap(box_of(i, k), o.center_W, o.object.radius_m);
            break;
          case CollisionObject::Shape::kCylinder: {
            const detail::Cylinder cylinder{o.center_W, o.R_WO.col(2), o.object.radius_m, 0.5 * o.object.length_m};
            collides = b.capsule ? detail::capsule_cylinder_overlap(capsule_of(i, k), cylinder)
                                 : detail::obb_cylinder_overlap(box_of(i, k), cylinder);
            break;
          }
        }
        if (collides) decide(k);
      }
    }
  }
  for (int k = 0; k < count; ++k) free_out[k] = hit[static_cast<std::size_t>(k)] ? 0 : 1;
}

// One function per vector unit, each with check_packet inlined into it and compiled for that
// unit. motion/CMakeLists.txt builds this file with -ffp-contract=off on x86-64, so no unit
// fuses a multiply and an add that the scalar check, built for the baseline, rounds apart.
struct BatchCollisionChecker::Kernels {
  [[gnu::flatten]] static void baseline(const BatchCollisionChecker& checker, const JointVector* states, int count,
                                        std::uint8_t* free_out) noexcept {
    checker.check_packet<detail::Lanes<2>>(states, count, free_out);
  }
#if defined(__x86_64__)
  [[gnu::flatten, gnu::target("arch=x86-64-v3")]] static void avx2(const BatchCollisionChecker& checker,
                                                                   const JointVector* states, int count,
                                                                   std::uint8_t* free_out) noexcept {
    checker.check_packet<detail::Lanes<4>>(states, count, free_out);
  }
  [[gnu::flatten, gnu::target("arch=x86-64-v4")]] static void avx512(const BatchCollisionChecker& checker,
                                                                     const JointVector* states, int count,
                                                                     std::uint8_t* free_out) noexcept {
    checker.check_packet<detail::Lanes<8>>(states, count, free_out);
  }
#endif
};

bool BatchCollisionChecker::cpu_has(VectorUnit unit) noexcept {
  switch (unit) {
    case VectorUnit::kBaseline: return true;
#if defined(__x86_64__) && !defined(__clang__)
    case VectorUnit::kAvx2: return __builtin_cpu_supports("x86-64-v3") > 0;
    case VectorUnit::kAvx512: return __builtin_cpu_supports("x86-64-v4") > 0;
#elif defined(__x86_64__)
    // Clang names no x86-64 level here: the levels' vector features.
    case VectorUnit::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
    case VectorUnit::kAvx512:
      return cpu_has(VectorUnit::kAvx2) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
#else
    case VectorUnit::kAvx2:
    case VectorUnit::kAvx512: return false;
#endif
  }
  return false;
}

BatchCollisionChecker::VectorUnit BatchCollisionChecker::widest_vector_unit() noexcept {
  if (cpu_has(VectorUnit::kAvx512)) return VectorUnit::kAvx512;
  if (cpu_has(VectorUnit::kAvx2)) return VectorUnit::kAvx2;
  return VectorUnit::kBaseline;
}

const char* BatchCollisionChecker::name(VectorUnit unit) noexcept {
  switch (unit) {
    case VectorUnit::kBaseline: return "baseline";
    case VectorUnit::kAvx2: return "avx2";
    case VectorUnit::kAvx512: return "avx512";
  }
  return "unknown";
}

lib::Result<BatchCollisionChecker> BatchCollisionChecker::create(const RobotModel& robot, const CollisionModel& model,
                                                                 std::span<const CollisionObject> objects) {
  return create(robot, model, objects, widest_vector_unit());
}

lib::Result<BatchCollisionChecker> BatchCollisionChecker::create(const RobotModel& robot, const CollisionModel& model,
                                                                 std::span<const CollisionObject> objects,
                                                                 VectorUnit unit) {
  if (!cpu_has(unit)) {
    return lib::make_error(lib::ErrorCode::kUnavailable, "batch checker: this CPU has no %s vector unit", name(unit));
  }
  if (model.bodies.empty() || model.bodies.size() > static_cast<std::size_t>(kMaxBodies)) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "batch checker: collision model has %zu bodies, need 1..%d", model.bodies.size(),
                           kMaxBodies);
  }
  BatchCollisionChecker out;
  out.unit_ = unit;
  out.packet_check_ = &Kernels::baseline;
#if defined(__x86_64__)
  if (unit == VectorUnit::kAvx2) out.packet_check_ = &Kernels::avx2;
  if (unit == VectorUnit::kAvx512) out.packet_check_ = &Kernels::avx512;
#endif
  out.robot_ = robot.description();
  out.self_pairs_ = model.self_pairs;
  const double pad = model.padding_m;
  for (const CollisionBody& cb : model.bodies) {
    Body b;
    b.link = cb.link;
    b.capsule = cb.shape == CollisionBody::Shape::kCapsule;
    b.X_LS = cb.X_LS;
    if (b.capsule) {
      b.a_L = cb.X_LS * lib::Vector3(0, 0, -0.5 * cb.length_m);
      b.b_L = cb.X_LS * lib::Vector3(0, 0, 0.5 * cb.length_m);
      b.radius_m = cb.radius_m + pad;
    } else {
      // The enclosing capsule: the segment through the longest axis, the other half sizes'
      // hypotenuse as radius (every box point lies within it of the segment).
      b.half_m = 0.5 * cb.size_m.array() + pad;
      int axis = 0;
      b.half_m.maxCoeff(&axis);
      b.a_L = cb.X_LS * (-b.half_m[axis] * lib::Vector3::Unit(axis));
      b.b_L = cb.X_LS * (b.half_m[axis] * lib::Vector3::Unit(axis));
      b.radius_m = std::sqrt(b.half_m.squaredNorm() - b.half_m[axis] * b.half_m[axis]);
    }
    b.sphere_m = 0.5 * (b.b_L - b.a_L).norm() + b.radius_m;
    b.length_sq_m2 = (b.b_L - b.a_L).squaredNorm();
    // A ball (zero length) has no direction: its s or t stays 0.
    b.inv_length_sq_m2 = b.length_sq_m2 > 0.0 ? 1.0 / b.length_sq_m2 : 0.0;
    out.bodies_.push_back(b);
  }
  for (const CollisionObject& o : objects) {
    CGRASP_RETURN_IF_ERROR(o.validate());
    Object ob;
    ob.object = o;
    ob.center_W = o.X_WO.translation();
    ob.R_WO = o.shape == CollisionObject::Shape::kSphere ? lib::Matrix3(lib::Matrix3::Identity())
                                                         : lib::Matrix3(o.X_WO.linear());
    switch (o.shape) {
      case CollisionObject::Shape::kBox: ob.half_m = 0.5 * o.size_m; break;
      case CollisionObject::Shape::kCylinder: ob.half_m = {o.radius_m, o.radius_m, 0.5 * o.length_m}; break;
      case CollisionObject::Shape::kSphere: ob.half_m = lib::Vector3::Constant(o.radius_m); break;
      case CollisionObject::Shape::kMesh: {  // the culls see the box of its vertices
        const Eigen::AlignedBox3d local = o.local_bounds_O();
        ob.center_W = o.X_WO * local.center();
        ob.half_m = 0.5 * local.sizes();
        ob.mesh = std::make_shared<const detail::MeshTree>(detail::MeshTree::build(*o.mesh));
        ob.X_OW = o.X_WO.inverse();
        break;
      }
    }
    const lib::Vector3 extent = ob.R_WO.cwiseAbs() * ob.half_m;
    ob.lo_W = ob.center_W - extent;
    ob.hi_W = ob.center_W + extent;
    out.objects_.push_back(ob);
  }
  // Reach cull. Joint 1 turns about an axis through L1's origin, so that origin is fixed in W;
  // a body point on link k > 0 lies within the link origins' fixed steps from L1 to Lk plus its
  // distance from Lk's origin of it. A body on link 0 does not move.
  LinkPoses X_WL;
  robot.link_poses(JointVector::Zero(), X_WL, robot.X_WB());
  const lib::Vector3 shoulder_W = X_WL[1].translation();
  std::array<double, kNumLinkFrames> step{};
  for (int k = 2; k < kNumLinkFrames; ++k) step[k] = (X_WL[k].translation() - X_WL[k - 1].translation()).norm();
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    if (!model.bodies[i].check_world) continue;
    const Body& b = out.bodies_[i];
    double reach_m = 0.0;
    if (b.link == 0) {
      reach_m = std::max((X_WL[0] * b.a_L - shoulder_W).norm(), (X_WL[0] * b.b_L - shoulder_W).norm());
    } else {
      reach_m = std::max(b.a_L.norm(), b.b_L.norm());
      for (int k = 2; k <= b.link; ++k) reach_m += step[k];
    }
    reach_m += b.radius_m;
    for (std::size_t k = 0; k < out.objects_.size(); ++k) {
      const Object& o = out.objects_[k];
      const lib::Vector3 p_O = o.R_WO.transpose() * (shoulder_W - o.center_W);
      const double distance_m = (p_O - p_O.cwiseMax(-o.half_m).cwiseMin(o.half_m)).norm();
      if (distance_m <= reach_m + 1e-6) out.object_pairs_.emplace_back(static_cast<int>(i), static_cast<int>(k));
    }
  }
  // Per link, a ball about all its world bodies; the pairs grouped by object and link, so one
  // ball's gap to the object can skip every body of that link.
  for (int link = 0; link < kNumLinkFrames; ++link) {
    lib::Vector3 lo = lib::Vector3::Constant(std::numeric_limits<double>::infinity());
    lib::Vector3 hi = -lo;
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
      if (out.bodies_[i].link != link || !model.bodies[i].check_world) continue;
      lo = lo.cwiseMin(out.bodies_[i].a_L).cwiseMin(out.bodies_[i].b_L);
      hi = hi.cwiseMax(out.bodies_[i].a_L).cwiseMax(out.bodies_[i].b_L);
    }
    LinkBall& ball = out.link_balls_[static_cast<std::size_t>(link)];
    ball.center_L = 0.5 * (lo + hi);
    ball.radius_m = 0.0;
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
      if (out.bodies_[i].link != link || !model.bodies[i].check_world) continue;
      const Body& b = out.bodies_[i];
      ball.radius_m = std::max(ball.radius_m,
                               std::max((b.a_L - ball.center_L).norm(), (b.b_L - ball.center_L).norm()) + b.radius_m);
    }
  }
  std::sort(out.object_pairs_.begin(), out.object_pairs_.end(), [&out](const auto& x, const auto& y) {
    const auto key = [&out](const std::pair<int, int>& p) {
      return std::make_tuple(p.second, out.bodies_[static_cast<std::size_t>(p.first)].link, p.first);
    };
    return key(x) < key(y);
  });
  for (std::size_t k = 0; k < out.object_pairs_.size(); ++k) {
    const int object = out.object_pairs_[k].second;
    const int link = out.bodies_[static_cast<std::size_t>(out.object_pairs_[k].first)].link;
    if (out.pair_groups_.empty() || out.pair_groups_.back().object != object || out.pair_groups_.back().link != link) {
      out.pair_groups_.push_back({object, link, k, k});
    }
    out.pair_groups_.back().end = k + 1;
  }
  return out;
}

lib::Result<std::size_t> BatchCollisionChecker::check(std::span<const JointVector> states,
                                                      std::span<std::uint8_t> free_out) const noexcept {
  if (free_out.size() < states.size()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "batch check: %zu verdict slots for %zu states",
                           free_out.size(), states.size());
  }
  std::size_t free_count = 0;
  for (std::size_t base = 0; base < states.size(); base += kLanes) {
    const int count = static_cast<int>(std::min<std::size_t>(kLanes, states.size() - base));
    packet_check_(*this, states.data() + base, count, free_out.data() + base);
    for (int k = 0; k < count; ++k) free_count += free_out[base + static_cast<std::size_t>(k)];
  }
  return free_count;
}

std::size_t BatchCollisionChecker::object_count() const noexcept { return objects_.size(); }
std::size_t BatchCollisionChecker::object_pair_count() const noexcept { return object_pairs_.size(); }

bool BatchCollisionChecker::segment_free(const JointVector& a, const JointVector& b, int steps,
                                         std::size_t* states_checked) const noexcept {
  steps = std::max(steps, 1);
  const int stride = (steps + kLanes - 1) / kLanes;
  int bits = 0;
  while ((1 << bits) < stride) ++bits;
  std::array<JointVector, kLanes> packet;
  std::array<std::uint8_t, kLanes> free{};
  std::size_t checked = 0;
  bool all_free = true;
  // Offsets into the stride in bit-reversed order (0, half, quarters, ...): each packet lands
  // in the middle of the largest gaps the earlier ones left.
  for (int r = 0; r < (1 << bits) && all_free; ++r) {
    int offset = 0;
    for (int bit = 0; bit < bits; ++bit) offset |= ((r >> bit) & 1) << (bits - 1 - bit);
    if (offset >= stride) continue;
    int count = 0;
    for (int k = 0; k < kLanes; ++k) {
      const int i = steps - offset - k * stride;
      if (i < 1) break;
      packet[static_cast<std::size_t>(count++)] = segment_step(a, b, i, steps);
    }
    packet_check_(*this, packet.data(), count, free.data());
    checked += static_cast<std::size_t>(count);
    for (int k = 0; k < count; ++k) all_free = all_free && free[static_cast<std::size_t>(k)] != 0;
  }
  if (states_checked != nullptr) *states_checked += checked;
  return all_free;
}

}  // namespace cgrasp::motion
