#include "cgrasp/grasp/grasp_planner.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "cgrasp/lib/cpu_time.hpp"
#include "cgrasp/lib/invariant.hpp"

namespace cgrasp::grasp {

namespace {
// The hand moves back along its approach to clear a table plane only when the approach runs
// into the plane at least this steeply (cosine to the plane's normal, 60 deg): nearer parallel,
// backing off lifts it little and mostly takes the fingers off the object.
constexpr float kMinTableLiftCos = 0.5f;
// A plane normal closer than this (sin of the angle) to the approach gives no table axis.
constexpr float kMinTiltForTableAxis = 0.05f;
// A table axis within this of a rotation of the series is that rotation.
constexpr float kSameAxisRad = 0.0175f;

double ms_since(lib::TimePoint t0) noexcept { return lib::to_ms(lib::SteadyClock::now() - t0); }

using lib::thread_cpu_ms;

// Wall and CPU time of consecutive stages: lap() stores the time since the last lap (or
// restart) and starts the next stage. The laps tile plan() without gaps: the CPU clock is a
// system call, where a loaded machine often preempts the thread, and a restart() after a lap
// would drop that wait from every stage's wall time.
class StageClock {
 public:
  StageClock() noexcept { restart(); }
  void restart() noexcept {
    wall_ = lib::SteadyClock::now();
    cpu_ = thread_cpu_ms();
  }
  void lap(double& wall_ms, double& cpu_ms) noexcept {
    const lib::TimePoint wall = lib::SteadyClock::now();
    const double cpu = thread_cpu_ms();
    wall_ms = lib::to_ms(wall - wall_);
    cpu_ms = cpu - cpu_;
    wall_ = wall;
    cpu_ = cpu;
  }

 private:
  lib::TimePoint wall_;
  double cpu_ = 0.0;
};

std::uint64_t next(std::uint64_t& s) noexcept {  // xorshift64*
  s ^= s >> 12;
  s ^= s << 25;
  s ^= s >> 27;
  return s * 0x2545F4914F6CDD1DULL;
}

// Extents of the points along their principal axes, largest first.
Eigen::Vector3f principal_extents(std::span<const Eigen::Vector3f> pts) noexcept {
  if (pts.size() < 2) return Eigen::Vector3f::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  const Eigen::Matrix3f axes = es.eigenvectors().cast<float>();
  for (const auto& p : pts) {
    const Eigen::Vector3f s = axes.transpose() * p;
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  }
  const Eigen::Vector3f e = hi - lo;
  return Eigen::Vector3f(e(2), e(1), e(0));  // eigenvalues ascend
}

}  // namespace

double ranking_score(const Grasp& g, SigmaPreference preference) noexcept {
  return preference == SigmaPreference::kLargest ? g.score_sigma : -g.score_sigma;
}

bool distinct_grasps(const Grasp& a, const Grasp& b, const GraspConfig& config) noexcept {
  const double cos_angle = std::clamp(a.approach_F.dot(b.approach_F), -1.0, 1.0);
  if (std::acos(cos_angle) > config.ranked_min_angle_rad) return true;
  return (a.X_FG.translation() - b.X_FG.translation()).norm() > config.ranked_min_separation_m;
}

lib::Result<std::unique_ptr<GraspPlanner>> GraspPlanner::create(const GraspConfig& config) {
  CGRASP_RETURN_IF_ERROR(validate(config));
  return std::unique_ptr<GraspPlanner>(new GraspPlanner(config));
}

namespace {
// The obstacles: the object's points and unseen part, its neighbours' points and unseen part.
std::size_t obstacle_capacity(const GraspConfig& c) noexcept {
  return c.max_object_points + 2 * c.max_unseen_points + c.max_neighbour_points;
}

// The hand as the search sees it: grown by the clearance on every side.
CShape inflated(const GraspConfig& c) noexcept {
  GripperDescription g = c.gripper;
  g.r1_m -= c.clearance_m;
  g.r2_m += c.clearance_m;
  g.width_m += 2.0 * c.clearance_m;
  if (g.body_length_m > 0.0) g.body_length_m += c.clearance_m;
  if (g.body_half_width_m > 0.0) g.body_half_width_m += c.clearance_m;
  g.body_half_depth_m += c.clearance_m;
  g.body_front_m = std::max(0.0, g.body_front_m - c.clearance_m);
  if (g.wrist_radius_m > 0.0) {
    g.wrist_radius_m += c.clearance_m;
    g.wrist_front_m = std::max(0.0, g.wrist_front_m - c.clearance_m);
    g.wrist_back_m += c.clearance_m;
  }
  return CShape::from(g);
}
}  // namespace

GraspPlanner::GraspPlanner(const GraspConfig& c)
    : config_(c),
      shape_(inflated(c)),
      object_(c),
      unseen_(c),
      neighbours_unseen_(c),
      normals_(c),
      object_grid_(c.max_object_points),
      obstacle_x_(obstacle_capacity(c)),
      obstacle_y_(obstacle_capacity(c)),
      obstacle_z_(obstacle_capacity(c)),
      obstacle_grid_(std::max({c.max_object_points, c.max_unseen_points, c.max_neighbour_points})),
      obstacle_cells_(obstacle_capacity(c)),
      local_x_(obstacle_capacity(c)),
      local_y_(obstacle_capacity(c)),
      local_z_(obstacle_capacity(c)),
      centre_x_(c.max_object_points + c.max_unseen_points),
      centre_y_(c.max_object_points + c.max_unseen_points),
      centre_z_(c.max_object_points + c.max_unseen_points),
      near_(c.max_object_points),
      enveloped_xy_(c.max_object_points + 1),  // + 1: the slot that takes rejected writes
      enveloped_F_(c.max_object_points),
      order_(c.max_candidates),
      ranked_entries_(static_cast<std::size_t>(c.max_ranked_grasps)),
      rejected_entries_(kMaxFilterRejects),
      ranked_(static_cast<std::size_t>(c.max_ranked_grasps)),
      objects_(c.max_clusters) {
  const CShape& g = shape_;
  // Every hand point lies within this distance of the approach point: the centre sits at most
  // r1 in front of or behind it (eq. 6 and the pull-back rule), the hand spans |x| <= half_x,
  // |y| <= half_y and z from -back to r2 around the centre.
  const float half_x = g.half_x_m(), half_y = g.half_y_m();
  reach_xy_m_ = std::sqrt(half_x * half_x + half_y * half_y) + 1e-3f;
  reach_z_min_m_ = -(g.r1_m + g.back_m()) - 1e-3f;
  reach_z_max_m_ = g.r1_m + g.r2_m + 1e-3f;
  hand_reach_m_ = std::sqrt(reach_xy_m_ * reach_xy_m_ +
                            std::max(-reach_z_min_m_, reach_z_max_m_) * std::max(-reach_z_min_m_, reach_z_max_m_));
  // Eq. 6 uses a point only where |x| <= w/2 and |y| <= r1, so only where x^2 + y^2 =
  // x_N^2 + y_N^2 <= w^2/4 + r1^2 (a rotation keeps it; the margin covers float rounding).
  centre_reach_xy2_ = (0.25f * g.width_m * g.width_m + g.r1_m * g.r1_m) * 1.001f + 1e-8f;
  // Hand outline in G for the table test: the outer circle where the C is solid, and the body.
  // The nominal hand: the removed plane is a least-squares fit, not down-sampled points, so
  // its margin is table_clearance_m alone (the clearance_m inflation is for point gaps).
  const CShape h = CShape::from(c.gripper);
  constexpr int kArc = 24;
  for (int side = -1; side <= 1; side += 2) {
    const float x = 0.5f * h.width_m * static_cast<float>(side);
    for (int a = 0; a < kArc; ++a) {
      const float phi = 2.f * std::numbers::pi_v<float> * static_cast<float>(a) / kArc;
      const float y = h.r2_m * std::cos(phi), z = h.r2_m * std::sin(phi);
      if (std::fabs(y) <= h.r1_m && z >= 0.f) continue;  // the opening
      hand_samples_G_[hand_sample_count_++] = Eigen::Vector3f(x, y, z);
    }
    // Fingertips: the ends of the C at the opening.
    const float tip_z = std::sqrt(h.r2_m * h.r2_m - h.r1_m * h.r1_m);
    hand_samples_G_[hand_sample_count_++] = Eigen::Vector3f(x, h.r1_m, tip_z);
    hand_samples_G_[hand_sample_count_++] = Eigen::Vector3f(x, -h.r1_m, tip_z);
  }
  // The body's corners (a box's lowest point against a plane is a corner).
  if (h.body_length_m > 0.f && h.body_half_width_m > 0.f) {
    for (const float x : {-h.body_half_depth_m, h.body_half_depth_m}) {
      for (const float y : {-h.body_half_width_m, h.body_half_width_m}) {
        for (const float z : {-h.body_front_m, -(h.r2_m + h.body_length_m)})
          hand_samples_G_[hand_sample_count_++] = {x, y, z};
      }
    }
  }
  // The wrist's two end circles, every 30 deg (at most r (1 - cos 15 deg), 1.5 mm for a 45 mm
  // wrist, between samples: within the table clearance).
  if (h.wrist_radius_m > 0.f) {
    constexpr int kWristSamples = 12;
    for (const float z : {-h.wrist_front_m, -h.wrist_back_m}) {
      for (int a = 0; a < kWristSamples; ++a) {
        const float phi = 2.f * std::numbers::pi_v<float> * static_cast<float>(a) / kWristSamples;
        hand_samples_G_[hand_sample_count_++] = {h.wrist_radius_m * std::cos(phi), h.wrist_radius_m * std::sin(phi), z};
      }
    }
  }
}

lib::Status GraspPlanner::index_obstacles(std::span<const Eigen::Vector3f> object,
                                          std::span<const Eigen::Vector3f> unseen,
                                          std::span<const Eigen::Vector3f> neighbours,
                                          std::span<const Eigen::Vector3f> neighbours_unseen,
                                          lib::Deadline deadline) noexcept {
  // The obstacles as arrays of x, y and z (capacity = the parts' maxima), grouped by cells of
  // kObstacleCellM (the object's cells first, then its unseen part's, then the neighbours'),
  // each cell with a sphere that holds its points.
  const std::size_t count = object.size() + unseen.size() + neighbours.size() + neighbours_unseen.size();
  CGRASP_INVARIANT(obstacle_x_.resize(count).ok(), "buffers are sized for every point at create()");
  CGRASP_INVARIANT(obstacle_y_.resize(count).ok(), "buffers are sized for every point at create()");
  CGRASP_INVARIANT(obstacle_z_.resize(count).ok(), "buffers are sized for every point at create()");
  obstacle_cells_.clear();
  std::size_t k = 0;
  int part_index = 0;
  for (const std::span<const Eigen::Vector3f> part : {object, unseen, neighbours, neighbours_unseen}) {
    CGRASP_RETURN_IF_ERROR(obstacle_grid_.build(part, kObstacleCellM, deadline));
    for (std::uint32_t c = 0; c < obstacle_grid_.cell_count(); ++c) {
      detail::ObstacleCell cell;
      cell.begin = static_cast<std::uint32_t>(k);
      Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
      for (const std::uint32_t i : obstacle_grid_.cell_points(c)) {
        const Eigen::Vector3f& q = part[i];
        obstacle_x_[k] = q.x();
        obstacle_y_[k] = q.y();
        obstacle_z_[k] = q.z();
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
        ++k;
      }
      cell.end = static_cast<std::uint32_t>(k);
      cell.centre = 0.5f * (lo + hi);
      float r2 = 0.f;
      for (std::uint32_t j = cell.begin; j < cell.end; ++j) {
        r2 =
            std::max(r2, (Eigen::Vector3f(obstacle_x_[j], obstacle_y_[j], obstacle_z_[j]) - cell.centre).squaredNorm());
      }
      cell.radius = std::sqrt(r2) + 1e-4f;  // + float rounding of the transforms that use it
      CGRASP_INVARIANT(obstacle_cells_.push_back(cell).ok(),
                       "buffers are sized for every point at create()");  // cells <= points: capacity suffices
    }
    if (part_index == 0) object_cells_ = obstacle_cells_.size();
    if (part_index == 1) target_cells_ = obstacle_cells_.size();
    ++part_index;
  }
  return lib::Status::ok_status();
}

// About 90 lines: the gather's vectorized block loop reads the rotation and the reach bounds
// hoisted into scalars once per approach, and writes two prefix-compacted copies whose counts
// the cell walk below also reads (local_observed_, local_target_); split up, each piece would
// take a dozen of those by reference in the search's inner loop.
void GraspPlanner::load_local(std::uint32_t idx, Eigen::Matrix3f& R_NF) noexcept {
  const std::span<const Eigen::Vector3f> object = object_.object();
  const Eigen::Vector3f p = object[idx];
  const Eigen::Vector3f z = -normals_.normals()[idx];
  // III.E: principal axis of the object points within r1 of the approach point.
  // Hot loops fill buffers by index (capacity covers every point) and set the size once.
  std::size_t n = 0;
  Eigen::Vector3f* near = near_.data();
  object_grid_.for_each_within(p, shape_.r1_m, [&](std::uint32_t j, float) { near[n++] = object[j]; });
  const Eigen::Vector3f x = principal_axis(std::span<const Eigen::Vector3f>(near, n), z);
  const Eigen::Vector3f y = z.cross(x);
  R_NF.row(0) = x.transpose();
  R_NF.row(1) = y.transpose();
  R_NF.row(2) = z.transpose();
  // Only points inside the cylinder about the approach axis that the hand sweeps over all
  // rotations (radius reach_xy, z from reach_z_min to reach_z_max) can ever touch it. Blocks of
  // kBlock obstacles: first transformed and tested (a loop that vectorizes; each sum grouped as
  // Eigen's 3x3 product groups it, a0 + (a1 + a2), so the values equal R_NF * (o - p)), then the
  // kept ones copied (branch-free: each is written, and kept by advancing the count). The
  // object's points come first, so the observed local points are a prefix. A second copy keeps
  // the points eq. 6 can use at some rotation (see centre_reach_xy2_).
  const float r00 = R_NF(0, 0), r01 = R_NF(0, 1), r02 = R_NF(0, 2);
  const float r10 = R_NF(1, 0), r11 = R_NF(1, 1), r12 = R_NF(1, 2);
  const float r20 = R_NF(2, 0), r21 = R_NF(2, 1), r22 = R_NF(2, 2);
  const float px = p.x(), py = p.y(), pz = p.z();
  const float reach_xy2 = reach_xy_m_ * reach_xy_m_, z_min = reach_z_min_m_, z_max = reach_z_max_m_;
  const float centre_xy2 = centre_reach_xy2_, r1 = shape_.r1_m;
  const float* ox = obstacle_x_.data();
  const float* oy = obstacle_y_.data();
  const float* oz = obstacle_z_.data();
  float* lx = local_x_.data();
  float* ly = local_y_.data();
  float* lz = local_z_.data();
  float* cx = centre_x_.data();
  float* cy = centre_y_.data();
  float* cz = centre_z_.data();
  std::size_t nc = 0;
  constexpr std::size_t kBlock = 256;
  std::array<float, kBlock> tx, ty, tz;
  std::array<int, kBlock> keep, keep_centre;
  n = 0;
  auto gather = [&](std::size_t from, std::size_t to, int centre_allowed) {
    for (std::size_t begin = from; begin < to; begin += kBlock) {
      const std::size_t count = std::min(kBlock, to - begin);
#pragma omp simd
      for (std::size_t k = 0; k < count; ++k) {
        const float dx = ox[begin + k] - px, dy = oy[begin + k] - py, dz = oz[begin + k] - pz;
        const float qx = r00 * dx + (r01 * dy + r02 * dz);
        const float qy = r10 * dx + (r11 * dy + r12 * dz);
        const float qz = r20 * dx + (r21 * dy + r22 * dz);
        tx[k] = qx;
        ty[k] = qy;
        tz[k] = qz;
        const float rho2 = qx * qx + qy * qy;
        const int in_z = qz >= z_min ? (qz <= z_max ? 1 : 0) : 0;
        keep[k] = rho2 <= reach_xy2 ? in_z : 0;
        keep_centre[k] = rho2 <= centre_xy2 ? (qz <= r1 ? in_z & centre_allowed : 0) : 0;  // a subset of keep
      }
      for (std::size_t k = 0; k < count; ++k) {
        lx[n] = tx[k];
        ly[n] = ty[k];
        lz[n] = tz[k];
        n += static_cast<std::size_t>(keep[k]);
        cx[nc] = tx[k];
        cy[nc] = ty[k];
        cz[nc] = tz[k];
        nc += static_cast<std::size_t>(keep_centre[k]);
      }
    }
  };
  // Whole cells whose sphere misses the swept cylinder are skipped; the others' points are
  // tested one by one, so the points kept are the same as over every obstacle.
  for (std::size_t c = 0; c < obstacle_cells_.size(); ++c) {
    if (c == object_cells_) local_observed_ = n;
    if (c == target_cells_) local_target_ = n;
    const detail::ObstacleCell& cell = obstacle_cells_[c];
    const Eigen::Vector3f q = R_NF * (cell.centre - p);
    const float reach = reach_xy_m_ + cell.radius;
    if (q.x() * q.x() + q.y() * q.y() > reach * reach || q.z() < z_min - cell.radius || q.z() > z_max + cell.radius)
      continue;
    gather(cell.begin, cell.end, c < target_cells_ ? 1 : 0);  // eq. 6 on the object alone
  }
  if (object_cells_ == obstacle_cells_.size()) local_observed_ = n;
  if (target_cells_ == obstacle_cells_.size()) local_target_ = n;
  CGRASP_INVARIANT(local_x_.resize(n).ok(), "buffers are sized for every point at create()");
  CGRASP_INVARIANT(local_y_.resize(n).ok(), "buffers are sized for every point at create()");
  CGRASP_INVARIANT(local_z_.resize(n).ok(), "buffers are sized for every point at create()");
  CGRASP_INVARIANT(centre_x_.resize(nc).ok(), "buffers are sized for every point at create()");
  CGRASP_INVARIANT(centre_y_.resize(nc).ok(), "buffers are sized for every point at create()");
  CGRASP_INVARIANT(centre_z_.resize(nc).ok(), "buffers are sized for every point at create()");
  last_hit_block_ = 0;
}

float GraspPlanner::first_contact_centre(float c, float s) const noexcept {
  // III.F: points of the slab |x| <= w/2 within the opening's half-width, projected on YOZ;
  // eq. 6 is their smallest contact_z. A point deeper than r1 cannot be the first contact (the
  // approach point itself, at the origin, gives z_c <= r1), so only the nearer points count;
  // load_local() kept those that can lie in the slab and the opening at some rotation.
  const float half_w = 0.5f * shape_.width_m;
  const float r1 = shape_.r1_m;
  float zc = std::numeric_limits<float>::infinity();
  const std::size_t nc = centre_x_.size();
  const float* cx = centre_x_.data();
  const float* cy = centre_y_.data();
  const float* cz = centre_z_.data();
#pragma omp simd reduction(min : zc)
  for (std::size_t i = 0; i < nc; ++i) {
    const float x = c * cx[i] + s * cy[i];
    const float y = -s * cx[i] + c * cy[i];
    // Selects of values computed for every point (not a '&' of the conditions, not a call
    // under a condition): GCC if-converts and vectorizes these.
    const float v = contact_z(y, cz[i], r1);
    const float near = cz[i] <= r1 ? v : std::numeric_limits<float>::infinity();
    zc = std::min(zc, std::fabs(x) <= half_w ? near : std::numeric_limits<float>::infinity());
  }
  return zc;
}

bool GraspPlanner::clear_of_planes(float c, float s, std::span<const Plane> planes_N, float& zc) noexcept {
  // The hand stays table_clearance_m clear of every removed table plane. Not in the paper: when
  // the fingers at the first contact would reach past a plane the approach runs into (an object
  // lower than the fingers are long), the hand stops short along the approach, fingertips just
  // above the table, as a robot would; what it then envelops is judged as for any grasp.
  const float clearance = static_cast<float>(config_.table_clearance_m);
  std::array<float, kMaxPlanes> lowest{};  // per plane: the hand's lowest sample at zc = 0
  bool lifted = false;
  for (std::size_t p = 0; p < planes_N.size(); ++p) {
    const Eigen::Vector3f& pn = planes_N[p].n_F;
    lowest[p] = std::numeric_limits<float>::infinity();
    for (std::size_t k = 0; k < hand_sample_count_; ++k) {
      const Eigen::Vector3f& g = hand_samples_G_[k];
      lowest[p] = std::min(lowest[p], pn.x() * (c * g.x() - s * g.y()) + pn.y() * (s * g.x() + c * g.y()) +
                                          pn.z() * g.z() + planes_N[p].d);
    }
    if (lowest[p] + pn.z() * zc >= clearance) continue;
    if (!(pn.z() < -kMinTableLiftCos)) return false;  // moving back along the approach does not lift the hand off it
    zc = (clearance - lowest[p]) / pn.z();
    lifted = true;
  }
  if (!lifted) return true;
  // The obstacles are loaded for a centre within r1 of the approach point (load_local); and
  // moving back lifts the hand off one plane but may bring it nearer another (a wall).
  if (!(zc >= -shape_.r1_m)) return false;
  for (std::size_t p = 0; p < planes_N.size(); ++p) {
    if (lowest[p] + planes_N[p].n_F.z() * zc < clearance - kContactToleranceM) return false;
  }
  ++last_.search.table_lifts;
  return true;
}

bool GraspPlanner::hits_object(float c, float s, float zc) noexcept {
  // III.G: no observed or unseen point may fall inside the hand. Blocks of kBlock points end
  // the test at the first block with a collision; the scan starts at the block that hit the
  // previous rotation of this normal (neighbouring points, often in the hand again), which
  // changes how soon a collision is found, not whether.
  const float* lx = local_x_.data();
  const float* ly = local_y_.data();
  const float* lz = local_z_.data();
  const std::size_t n_target = local_target_;
  const std::size_t blocks = (n_target + kHitBlock - 1) / kHitBlock;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t block = (last_hit_block_ + b) % blocks;
    const std::size_t begin = block * kHitBlock;
    const std::size_t end = std::min(n_target, begin + kHitBlock);
    int hit = 0;
#pragma omp simd reduction(| : hit)
    for (std::size_t i = begin; i < end; ++i) {
      const float x = c * lx[i] + s * ly[i];
      const float y = -s * lx[i] + c * ly[i];
      hit |= static_cast<int>(shape_.collides(x, y, lz[i] - zc));
    }
    if (hit != 0) {
      last_hit_block_ = block;
      return true;
    }
  }
  return false;
}

bool GraspPlanner::hits_neighbour(float c, float s, float zc) const noexcept {
  // A neighbour's point may not even lie between the fingers: they would close on it too.
  const float* lx = local_x_.data();
  const float* ly = local_y_.data();
  const float* lz = local_z_.data();
  const std::size_t n = local_x_.size();
  for (std::size_t begin = local_target_; begin < n; begin += kHitBlock) {
    const std::size_t end = std::min(n, begin + kHitBlock);
    int hit = 0;
#pragma omp simd reduction(| : hit)
    for (std::size_t i = begin; i < end; ++i) {
      const float x = c * lx[i] + s * ly[i];
      const float y = -s * lx[i] + c * ly[i];
      hit |= static_cast<int>(shape_.occupies_closed(x, y, lz[i] - zc));
    }
    if (hit != 0) return true;
  }
  return false;
}

void GraspPlanner::gather_enveloped(float c, float s, float zc) noexcept {
  // The observed points between the fingers, for III.H and III.I.
  const float* lx = local_x_.data();
  const float* ly = local_y_.data();
  const float* lz = local_z_.data();
  std::size_t e = 0;
  Eigen::Vector2f* enveloped = enveloped_xy_.data();
  const std::size_t e_max = enveloped_xy_.capacity() - 1;  // the last slot takes rejected writes
  for (std::size_t i = 0; i < local_observed_; ++i) {
    const float x = c * lx[i] + s * ly[i];
    const float y = -s * lx[i] + c * ly[i];
    enveloped[e] = Eigen::Vector2f(x, y);
    e += static_cast<std::size_t>(shape_.envelops(x, y, lz[i] - zc) & (e < e_max));
  }
  CGRASP_INVARIANT(enveloped_xy_.resize(e).ok(), "buffers are sized for every point at create()");
}

GraspPlanner::Rotation GraspPlanner::evaluate(float c, float s, std::span<const Plane> planes_N) noexcept {
  Rotation out;
  float zc = first_contact_centre(c, s);
  if (!(zc >= -shape_.r1_m)) {
    out.zc = zc;
    ++last_.search.pulled_back;  // something sticks out toward the hand: the centre leaves the gathered ball
    return out;
  }
  const bool clear = clear_of_planes(c, s, planes_N, zc);
  out.zc = zc;
  if (!clear) {
    ++last_.search.table_hits;
    return out;
  }
  if (hits_object(c, s, zc)) {
    ++last_.search.collisions;
    return out;
  }
  if (hits_neighbour(c, s, zc)) {
    ++last_.search.neighbour_hits;
    return out;
  }
  gather_enveloped(c, s, zc);
  out.enveloped = static_cast<int>(enveloped_xy_.size());
  if (out.enveloped < config_.min_enveloped_points) {
    ++last_.search.too_few_points;
    return out;
  }
  // III.H and III.I.
  out.sides = analyse_sides(enveloped_xy_.span(), 0.5f * shape_.width_m, static_cast<float>(config_.side_bin_m),
                            config_.min_side_bins);
  if (!out.sides.valid) {
    ++last_.search.too_few_points;
    return out;
  }
  if (out.sides.width_m > config_.gripper.max_opening_m || out.sides.width_m < config_.gripper.min_object_width_m) {
    ++last_.search.width_rejects;
    return out;
  }
  if (out.sides.variance_m > config_.max_side_variance_m) {
    ++last_.search.variance_rejects;
    return out;
  }
  out.valid = true;
  return out;
}

bool GraspPlanner::near_held_approach(std::uint32_t idx) const noexcept {
  const std::span<const Eigen::Vector3f> object = object_.object();
  const Eigen::Vector3f approach = -normals_.normals()[idx];
  const float cos_limit = static_cast<float>(std::cos(config_.ranked_min_angle_rad));
  const float d2_limit = static_cast<float>(config_.ranked_min_separation_m * config_.ranked_min_separation_m);
  const auto near = [&](const detail::RankedEntry& e) {
    return approach.dot(e.grasp.approach_F.cast<float>()) >= cos_limit &&
           (object[idx] - object[e.idx]).squaredNorm() <= d2_limit;
  };
  return std::any_of(ranked_entries_.begin(), ranked_entries_.end(), near) ||
         std::any_of(rejected_entries_.begin(), rejected_entries_.end(), near);
}

void GraspPlanner::rank(const detail::RankedEntry& candidate) noexcept {
  // A candidate that is not distinct from a better-or-equal held grasp adds nothing; otherwise
  // it replaces every held grasp it is not distinct from.
  for (const detail::RankedEntry& e : ranked_entries_) {
    if (e.score >= candidate.score && !distinct_grasps(e.grasp, candidate.grasp, config_)) return;
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < ranked_entries_.size(); ++i) {
    if (distinct_grasps(ranked_entries_[i].grasp, candidate.grasp, config_))
      ranked_entries_[kept++] = ranked_entries_[i];
  }
  CGRASP_INVARIANT(ranked_entries_.resize(kept).ok(), "buffers are sized for every point at create()");
  if (ranked_entries_.full()) {
    if (ranked_entries_.back().score >= candidate.score) return;
    ranked_entries_.pop_back();
  }
  // Sorted insert, best first; equal scores keep the order found.
  std::size_t pos = ranked_entries_.size();
  while (pos > 0 && ranked_entries_[pos - 1].score < candidate.score) --pos;
  CGRASP_INVARIANT(ranked_entries_.resize(ranked_entries_.size() + 1).ok(),
                   "buffers are sized for every point at create()");
  for (std::size_t i = ranked_entries_.size() - 1; i > pos; --i) ranked_entries_[i] = ranked_entries_[i - 1];
  ranked_entries_[pos] = candidate;
}

void GraspPlanner::shuffle_candidates(std::span<const std::uint32_t> candidates) noexcept {
  // The paper takes "another random normal": a seeded shuffle keeps runs repeatable.
  order_.clear();
  for (std::uint32_t c : candidates)
    CGRASP_INVARIANT(order_.push_back(c).ok(), "buffers are sized for every point at create()");
  std::uint64_t rng = config_.seed * 0xD1B54A32D192ED03ULL + 7;
  for (std::size_t i = order_.size(); i > 1; --i) std::swap(order_[i - 1], order_[next(rng) % i]);
}

int GraspPlanner::table_axis_angles(std::span<const Plane> planes_N,
                                    std::array<float, kMaxPlanes>& angles) const noexcept {
  // Beside the delta series from the principal axis, one C-shape axis per removed plane: the
  // plane's normal projected on the tangent plane. With x_G along it the fingers sweep parallel
  // to the table, the only attitude in which a hand reaches round a low object (a ball) without
  // entering the table; the series hits it only by chance where the principal axis is noise.
  int count = 0;
  for (const Plane& plane : planes_N) {
    const Eigen::Vector3f& n_N = plane.n_F;
    if (n_N.head<2>().norm() < kMinTiltForTableAxis) continue;  // approach along the plane normal
    float t = std::atan2(n_N.y(), n_N.x());
    if (t < 0.f) t += std::numbers::pi_v<float>;  // the C is symmetric under a half turn about z
    const float off = std::fmod(t, static_cast<float>(config_.delta_rad));
    if (std::min(off, static_cast<float>(config_.delta_rad) - off) < kSameAxisRad) continue;  // in the series
    angles[static_cast<std::size_t>(count++)] = t;
  }
  return count;
}

bool GraspPlanner::best_rotation(std::span<const Plane> planes_N, lib::Deadline deadline, Rotation& best,
                                 float& best_angle, bool& expired) noexcept {
  const int rotations = std::max(1, static_cast<int>(std::ceil(std::numbers::pi / config_.delta_rad - 1e-9)));
  const bool prefer_largest = config_.sigma_preference == SigmaPreference::kLargest;
  std::array<float, kMaxPlanes> table_angles{};
  const int table_angle_count = table_axis_angles(planes_N, table_angles);
  bool found = false;
  for (int j = 0; j < rotations + table_angle_count; ++j) {
    if (deadline.expired()) {
      expired = true;
      break;
    }
    ++last_.search.rotations;
    const float angle = j < rotations ? static_cast<float>(j * config_.delta_rad)
                                      : table_angles[static_cast<std::size_t>(j - rotations)];
    const Rotation r = evaluate(std::cos(angle), std::sin(angle), planes_N);
    if (!r.valid) continue;
    ++last_.search.valid;
    const bool better =
        !found || (prefer_largest ? r.sides.sigma > best.sides.sigma : r.sides.sigma < best.sides.sigma);
    found = true;
    if (better) {
      best = r;
      best_angle = angle;
    }
  }
  return found;
}

detail::RankedEntry GraspPlanner::ranked_entry(std::uint32_t idx, const Eigen::Matrix3f& R_NF, const Rotation& best,
                                               float angle) const noexcept {
  const float c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3f R_NG;
  R_NG << c, -s, 0.f, s, c, 0.f, 0.f, 0.f, 1.f;
  const Eigen::Matrix3f R_FG = R_NF.transpose() * R_NG;
  detail::RankedEntry e;
  e.grasp.X_FG = lib::Isometry3::Identity();
  e.grasp.X_FG.linear() = R_FG.cast<double>();
  e.grasp.X_FG.translation() = (object_.object()[idx] + R_FG.col(2) * best.zc).cast<double>();
  e.grasp.approach_F = R_FG.col(2).cast<double>();
  e.grasp.closing_F = R_FG.col(1).cast<double>();
  e.grasp.width_m = best.sides.width_m;
  e.grasp.score_sigma = best.sides.sigma;
  e.grasp.variance_m = best.sides.variance_m;
  e.grasp.enveloped_points = best.enveloped;
  e.score = ranking_score(e.grasp, config_.sigma_preference);
  e.idx = idx;
  e.angle = angle;
  e.zc = best.zc;
  return e;
}

lib::Status GraspPlanner::no_grasp_error(bool expired) const noexcept {
  if (expired) {
    return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: %zu of %zu normals tried",
                           last_.search.normals_tried, order_.size());
  }
  if (last_.search.filter_rejects > 0 && last_.search.valid > 0) {
    return lib::make_error(lib::ErrorCode::kNoSolution,
                           "%zu grasps on %zu normals, all rejected by the caller's GraspInput::filter",
                           last_.search.filter_rejects, last_.search.normals_tried);
  }
  // Why the rotations were rejected, for either error below.
  char rejects[192];
  std::snprintf(rejects, sizeof rejects,
                "%zu collisions, %zu neighbour, %zu table, %zu too few points, %zu width, %zu variance",
                last_.search.collisions, last_.search.neighbour_hits, last_.search.table_hits,
                last_.search.too_few_points, last_.search.width_rejects, last_.search.variance_rejects);
  const Eigen::Vector3f e = principal_extents(object_.object());
  if (e(1) > static_cast<float>(config_.gripper.max_opening_m)) {
    return lib::make_error(
        lib::ErrorCode::kOutOfRange,
        "object %.3f x %.3f m across its visible faces is wider than '%s' opens (%.3f m); no grasp on %zu normals (%s)",
        static_cast<double>(e(0)), static_cast<double>(e(1)), config_.gripper.name.c_str(),
        config_.gripper.max_opening_m, order_.size(), rejects);
  }
  return lib::make_error(lib::ErrorCode::kNoSolution, "no C-shape grasp on %zu normals (%s)",
                         last_.search.normals_tried, rejects);
}

void GraspPlanner::collect_enveloped_of_best() noexcept {
  // The enveloped points of the best C-shape, in F, for the caller's picture.
  const detail::RankedEntry& top = ranked_entries_[0];
  Eigen::Matrix3f R_NF;
  load_local(top.idx, R_NF);
  const float c = std::cos(top.angle), s = std::sin(top.angle);
  Eigen::Matrix3f R_NG;
  R_NG << c, -s, 0.f, s, c, 0.f, 0.f, 0.f, 1.f;
  const Eigen::Matrix3f R_FG = top.grasp.X_FG.linear().cast<float>();
  const Eigen::Vector3f p_FG = top.grasp.X_FG.translation().cast<float>();
  enveloped_F_.clear();
  for (std::size_t i = 0; i < local_observed_; ++i) {
    const Eigen::Vector3f g =
        R_NG.transpose() * Eigen::Vector3f(local_x_[i], local_y_[i], local_z_[i]) - Eigen::Vector3f(0.f, 0.f, top.zc);
    if (shape_.envelops(g.x(), g.y(), g.z())) {
      CGRASP_INVARIANT(enveloped_F_.push_back(p_FG + R_FG * g).ok(), "buffers are sized for every point at create()");
    }
  }
}

lib::Result<GraspResult> GraspPlanner::search(std::span<const std::uint32_t> candidates,
                                              lib::Deadline deadline) noexcept {
  const std::span<const Eigen::Vector3f> object = object_.object();
  shuffle_candidates(candidates);
  std::array<Plane, kMaxPlanes> planes_N{};
  const std::span<const Plane> planes_F = config_.avoid_planes ? object_.planes() : std::span<const Plane>();
  ranked_entries_.clear();
  rejected_entries_.clear();
  ranked_.clear();
  int successful_normals = 0;
  int extra_normals = -1;  // normals tried after the paper's stop rule fired; -1: not yet
  bool expired = false;
  Eigen::Matrix3f R_NF;
  for (std::uint32_t idx : order_) {
    if (extra_normals >= config_.ranked_extra_normals || (extra_normals >= 0 && ranked_entries_.full())) break;
    if (deadline.expired()) {
      expired = true;
      break;
    }
    // III.D.1 here rather than for every candidate up front: most plans stop after a few of them.
    if (!normals_.normal(idx).allFinite()) {
      ++last_.search.degenerate_normals;  // too few or collinear neighbours: no approach
      continue;
    }
    if (extra_normals >= 0 || !rejected_entries_.empty()) {
      // Collecting alternatives: a normal at a held (or rejected) grasp's approach point (same
      // limits as distinct_grasps) would mostly give that grasp again; skipping it halves the cost.
      if (near_held_approach(idx)) continue;
      if (extra_normals >= 0) ++extra_normals;
    }
    ++last_.search.normals_tried;
    load_local(idx, R_NF);
    const Eigen::Vector3f& p = object[idx];
    for (std::size_t k = 0; k < planes_F.size(); ++k) {
      planes_N[k].n_F = R_NF * planes_F[k].n_F;  // the plane in N (n_F holds N's components here)
      planes_N[k].d = planes_F[k].d + planes_F[k].n_F.dot(p);
    }
    Rotation best;  // of this normal: its rotations share the approach, so only one is ranked
    float best_angle = 0.f;
    bool normal_success =
        best_rotation(std::span<const Plane>(planes_N.data(), planes_F.size()), deadline, best, best_angle, expired);
    if (normal_success) {
      const detail::RankedEntry entry = ranked_entry(idx, R_NF, best, best_angle);
      if (filter_ == nullptr || filter_->accepts(entry.grasp)) {
        rank(entry);
      } else {
        normal_success = false;
        ++last_.search.filter_rejects;
        if (!rejected_entries_.push_back(entry).ok()) break;  // kMaxFilterRejects: this object's search ends
      }
    }
    if (expired) break;
    if (normal_success && extra_normals < 0 && ++successful_normals >= config_.successful_normals_to_compare)
      extra_normals = 0;
  }
  if (ranked_entries_.empty()) return no_grasp_error(expired);
  for (const detail::RankedEntry& e : ranked_entries_)
    CGRASP_INVARIANT(ranked_.push_back(e.grasp).ok(), "buffers are sized for every point at create()");
  collect_enveloped_of_best();
  GraspResult& r = last_;
  r.grasp = ranked_entries_[0].grasp;
  r.budget_expired = expired;
  r.enveloped_F = enveloped_F_.span();
  r.ranked = ranked_.span();
  return r;
}

lib::Result<GraspResult> GraspPlanner::plan(const GraspInput& in, lib::Deadline deadline) noexcept {
  const lib::TimePoint t_start = lib::SteadyClock::now();
  const double cpu_start = thread_cpu_ms();
  last_ = GraspResult{};
  last_.points.input = in.points_F.size();
  struct TotalTimer {  // the totals are filled on every return path
    GraspResult& r;
    lib::TimePoint t0;
    double cpu0;
    bool stopped = false;
    void stop() noexcept {
      r.times.total_ms = ms_since(t0);
      r.cpu_times.total_ms = thread_cpu_ms() - cpu0;
      stopped = true;
    }
    ~TotalTimer() {
      if (!stopped) stop();
    }
  } total{last_, t_start, cpu_start};
  filter_ = in.filter;
  CGRASP_RETURN_IF_ERROR(check_input(in));
  CGRASP_RETURN_IF_ERROR(segment(in, deadline));
  const Eigen::Vector3f view = last_.viewpoint.p_camera_F.cast<float>();
  CGRASP_ASSIGN_OR_RETURN(const std::size_t chosen, search_objects(in, view, deadline));
  last_.grasp = objects_[chosen].best;
  total.stop();  // the copy returned is made before ~TotalTimer would run
  return last_;
}

lib::Status GraspPlanner::check_input(const GraspInput& in) const noexcept {
  if (in.points_F.empty()) return lib::make_error(lib::ErrorCode::kInvalidArgument, "empty cloud");
  const std::size_t expected =
      in.width == 0 ? in.points_F.size() : static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height);
  if (in.width < 0 || in.height < 1 || expected != in.points_F.size()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "cloud of %zu points is not %d x %d", in.points_F.size(),
                           in.width, in.height);
  }
  if (!in.p_camera_F.allFinite())
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "camera position is not finite");
  if (in.target_F && !in.target_F->allFinite())
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "target point is not finite");
  return lib::Status::ok_status();
}

lib::Status GraspPlanner::segment(const GraspInput& in, lib::Deadline deadline) noexcept {
  const Eigen::Vector3f cam = in.p_camera_F.cast<float>();
  // Each stage's times are recorded before its error return, so a timeout shows where it hit.
  StageClock clock;
  auto cropped = object_.crop(in.points_F, cam, deadline);
  last_.points.finite = object_.finite_points();
  clock.lap(last_.times.crop_ms, last_.cpu_times.crop_ms);
  if (!cropped.ok()) return cropped.status();
  last_.points.cropped = *cropped;

  auto voxels = object_.downsample();
  clock.lap(last_.times.voxel_ms, last_.cpu_times.voxel_ms);
  if (!voxels.ok()) return voxels.status();
  last_.points.voxels = *voxels;

  // A viewpoint from a file that the points surround cannot be the sensor (checked before the
  // planes, which orient by it when it is measured).
  const bool surrounded = !in.camera_is_measured && object_.view_cone_resultant(cam) < kMinViewConeResultant;
  auto planes = object_.remove_planes(cam, in.camera_is_measured, deadline);
  clock.lap(last_.times.planes_ms, last_.cpu_times.planes_ms);
  last_.points.planes = static_cast<int>(object_.planes().size());
  if (!planes.ok()) return planes.status();
  CGRASP_RETURN_IF_ERROR(resolve_viewpoint(in, surrounded));

  auto objects = object_.cluster(deadline);
  clock.lap(last_.times.cluster_ms, last_.cpu_times.cluster_ms);
  return objects.status();
}

lib::Result<std::size_t> GraspPlanner::search_objects(const GraspInput& in, const Eigen::Vector3f& view,
                                                      lib::Deadline deadline) noexcept {
  StageClock clock;
  // The objects in the order searched: the one nearest to the target alone, or all of them.
  objects_.clear();
  const std::span<const Cluster> clusters = object_.clusters();
  const std::size_t first = in.target_F ? object_.nearest_cluster(in.target_F->cast<float>()) : 0;
  const std::size_t count = in.target_F ? 1 : clusters.size();
  for (std::size_t k = 0; k < count; ++k) {
    ObjectOutcome o;
    o.cluster = clusters[first + k];
    CGRASP_RETURN_IF_ERROR(objects_.push_back(o));  // capacity max_clusters, as clusters()
  }
  last_.objects = objects_.span();
  const std::size_t start = in.target_F ? 0 : in.first_object;
  if (start >= count) {
    return lib::make_error(lib::ErrorCode::kNotFound,
                           "no object left to search: the scene has %zu, the search starts at object %zu", count,
                           start);
  }
  std::optional<std::size_t> chosen;
  lib::Status first_failure;
  for (std::size_t k = start; k < count; ++k) {
    if (chosen && !in.search_every_object) break;
    auto result = search_object(first + k, view, deadline);
    double wall_ms = 0.0, cpu_ms = 0.0;
    clock.lap(wall_ms, cpu_ms);  // unseen, normals and search: split below
    last_.times.search_ms += wall_ms;
    last_.cpu_times.search_ms += cpu_ms;
    ObjectOutcome& o = objects_[k];
    o.searched = true;
    o.status = result.status();
    if (result.ok()) {
      o.best = result->grasp;
      o.ranked = result->ranked.size();
      if (!chosen) chosen = k;
    } else if (first_failure.ok()) {
      first_failure = result.status();
    }
    if (o.status.code() == lib::ErrorCode::kTimeout || deadline.expired()) break;
  }
  // search_object() recorded its own stage times; the laps above hold them all once.
  last_.times.search_ms = std::max(0.0, last_.times.search_ms - last_.times.unseen_ms - last_.times.normals_ms);
  last_.cpu_times.search_ms =
      std::max(0.0, last_.cpu_times.search_ms - last_.cpu_times.unseen_ms - last_.cpu_times.normals_ms);
  if (!chosen) {
    if (count - start == 1) return first_failure;
    return lib::make_error(first_failure.code(), "no grasp on any of %zu objects; the first: %.*s", count - start,
                           static_cast<int>(first_failure.message().size()), first_failure.message().data());
  }
  last_.object_index = *chosen;
  if (in.search_every_object && *chosen + 1 != count) {
    // The views (object, unseen, enveloped, ranked) are the last object's: search the grasp's
    // object again (the search is seeded, so the same grasp comes back).
    auto again = search_object(first + *chosen, view, deadline);
    if (!again.ok()) {
      return lib::make_error(again.status().code(),
                             "object %zu has a grasp, but searching it again for its views failed: %.*s", *chosen,
                             static_cast<int>(again.status().message().size()), again.status().message().data());
    }
  }
  return *chosen;
}

lib::Status GraspPlanner::resolve_viewpoint(const GraspInput& in, bool surrounded) noexcept {
  ViewpointUsed& v = last_.viewpoint;
  v = ViewpointUsed{};
  v.p_camera_F = in.p_camera_F;
  const Eigen::Vector3d& p = in.p_camera_F;
  const std::span<const Plane> planes = object_.planes();
  const double height = planes.empty() ? 0.0 : static_cast<double>(planes[0].signed_distance(p.cast<float>()));
  if (in.camera_is_measured) {
    if (!planes.empty() && height < config_.min_camera_height_m) {
      return lib::make_error(
          lib::ErrorCode::kInvalidArgument,
          "camera position (%.3f, %.3f, %.3f) lies %.3f m from the support plane: no sensor sees the table from there",
          p.x(), p.y(), p.z(), height);
    }
    return lib::Status::ok_status();
  }
  if (!planes.empty() && height < config_.min_camera_height_m) {
    v.why_not_sensor = lib::make_error(lib::ErrorCode::kInvalidArgument,
                                       "viewpoint (%.3f, %.3f, %.3f) lies %.3f m %s the support plane", p.x(), p.y(),
                                       p.z(), std::fabs(height), height < 0.0 ? "below" : "from");
  } else if (surrounded) {
    v.why_not_sensor =
        lib::make_error(lib::ErrorCode::kInvalidArgument,
                        "viewpoint (%.3f, %.3f, %.3f) is surrounded by the points (view cone resultant %.2f < %.2f)",
                        p.x(), p.y(), p.z(), static_cast<double>(object_.view_cone_resultant(p.cast<float>())),
                        static_cast<double>(kMinViewConeResultant));
  } else {
    return lib::Status::ok_status();
  }
  if (planes.empty()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument,
                           "%.*s and no support plane tells up from down: give the sensor position",
                           static_cast<int>(v.why_not_sensor.message().size()), v.why_not_sensor.message().data());
  }
  v.estimated = true;
  v.p_camera_F =
      (object_.remaining_centroid() + planes[0].n_F * static_cast<float>(config_.estimated_camera_distance_m))
          .cast<double>();
  return lib::Status::ok_status();
}

lib::Result<GraspResult> GraspPlanner::search_object(std::size_t k, const Eigen::Vector3f& cam,
                                                     lib::Deadline deadline) noexcept {
  last_.search = SearchCounts{};
  StageClock clock;
  double wall_ms = 0.0, cpu_ms = 0.0;
  CGRASP_ASSIGN_OR_RETURN(const std::span<const Eigen::Vector3f> object, object_.select(k));
  last_.points.object = object.size();
  last_.object_F = object;
  object_count_ = object.size();
  if (deadline.expired())
    return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired after clustering");

  auto neighbours = object_.gather_neighbours(k, hand_reach_m_);
  lib::Status unseen = neighbours.status();
  if (unseen.ok()) unseen = unseen_.generate(object, cam, deadline);
  std::span<const Eigen::Vector3f> neighbours_unseen;
  if (unseen.ok() && !neighbours->empty()) {
    unseen = neighbours_unseen_.generate(*neighbours, cam, deadline);
    neighbours_unseen = neighbours_unseen_.points();
  }
  if (unseen.ok()) {
    last_.points.unseen = unseen_.points().size();
    last_.points.boundary = unseen_.boundary().size();
    last_.unseen_F = unseen_.points();
    unseen = index_obstacles(object, last_.unseen_F, *neighbours, neighbours_unseen, deadline);
  }
  clock.lap(wall_ms, cpu_ms);
  last_.times.unseen_ms += wall_ms;
  last_.cpu_times.unseen_ms += cpu_ms;
  if (!unseen.ok()) return unseen;
  if (filter_ != nullptr) CGRASP_RETURN_IF_ERROR(filter_->begin_object(object, last_.unseen_F));
  if (deadline.expired())
    return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired before the normals");

  lib::Status grid = object_grid_.build(object, static_cast<float>(config_.normal_radius_m), deadline);
  lib::Result<std::span<const std::uint32_t>> candidates = grid;
  if (grid.ok()) candidates = normals_.candidates(object, object_grid_, cam, deadline);
  clock.lap(wall_ms, cpu_ms);
  last_.times.normals_ms += wall_ms;
  last_.cpu_times.normals_ms += cpu_ms;
  if (!candidates.ok()) return candidates.status();
  last_.points.candidates = candidates->size();
  if (deadline.expired())
    return lib::make_error(lib::ErrorCode::kTimeout, "no grasp within budget: expired after the normals");
  return search(*candidates, deadline);
}

}  // namespace cgrasp::grasp
