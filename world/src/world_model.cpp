#include "cgrasp/world/world_model.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "cgrasp/lib/time.hpp"

#include "bt_file.hpp"
#include "collision_tree.hpp"
#include "frame_voxels.hpp"
#include "key_set.hpp"
#include "known_mesh_tree.hpp"
#include "known_object_filter.hpp"
#include "octree_batch.hpp"
#include "voxel_ray.hpp"
#include "worker_pair.hpp"

namespace cgrasp::world {

using detail::CapsuleF;
using detail::KeyBox;
using lib::ErrorCode;

namespace {

constexpr std::size_t kChunkPoints = 2048;

struct ThreadCounts {
  std::uint64_t nan = 0, infinite = 0, behind_camera = 0, self_filtered = 0, known_object_filtered = 0,
                beyond_range = 0, outside_workspace = 0, endpoints = 0, endpoint_voxels = 0, rays = 0,
                shadow_voxels = 0;
};

// Entry and exit parameters of the segment o + t (e - o), t in [0, 1], in an axis-aligned box.
bool clip_segment(const Eigen::Vector3f& o, const Eigen::Vector3f& e, const Eigen::AlignedBox3f& box, float& t0,
                  float& t1) noexcept {
  t0 = 0.0f;
  t1 = 1.0f;
  for (int a = 0; a < 3; ++a) {
    const float d = e[a] - o[a];
    if (std::fabs(d) < 1e-12f) {
      if (o[a] < box.min()[a] || o[a] > box.max()[a]) return false;
      continue;
    }
    float ta = (box.min()[a] - o[a]) / d;
    float tb = (box.max()[a] - o[a]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

double elapsed_ms(lib::TimePoint since) { return lib::to_ms(lib::SteadyClock::now() - since); }

// The octree keys of a box in W; `what` names the box in the error (kInvalidArgument when the
// box is empty, not finite or outside the tree's key range).
lib::Status keys_of_box(const octomap::OcTree& tree, const Eigen::AlignedBox3d& box_W, const char* what, KeyBox& keys) {
  if (box_W.isEmpty() || !box_W.min().allFinite() || !box_W.max().allFinite())
    return lib::make_error(ErrorCode::kInvalidArgument, "%s is empty or not finite", what);
  const octomap::point3d lo(float(box_W.min().x()), float(box_W.min().y()), float(box_W.min().z()));
  const octomap::point3d hi(float(box_W.max().x()), float(box_W.max().y()), float(box_W.max().z()));
  if (!tree.coordToKeyChecked(lo, keys.min) || !tree.coordToKeyChecked(hi, keys.max))
    return lib::make_error(ErrorCode::kInvalidArgument, "%s outside the octree's key range", what);
  return lib::Status::ok_status();
}

}  // namespace

struct WorldModel::Impl {
  explicit Impl(bool two_threads) : workers(two_threads) {}

  detail::FrameVoxels voxels;
  detail::KeySet ends[2];
  detail::WorkerPair workers;
  KeyBox workspace_keys;
  Eigen::AlignedBox3f workspace_f;  // the workspace box, for endpoint tests
  Eigen::AlignedBox3f clip_f;       // slightly inside it, for clipping ray starts
  std::size_t inner_nodes = 0;
  std::vector<CapsuleF> capsules;           // capacity max_robot_shapes, reserved at create()
  std::vector<detail::KnownObjectF> known;  // capacity max_known_objects, reserved at create()
  detail::KnownMeshTree known_meshes;       // the known meshes' triangles, max_known_triangles
  std::optional<KeyBox> target_keys;
  Eigen::AlignedBox3d target_box_W;
  std::optional<KeyBox> shadow_keys;  // unknown voxels here are the target's hidden part
  std::shared_ptr<const fcl::OcTree<double>> live_geometry;
  // Collision view cache (rebuilt when the generation moved on).
  // One cached view per TargetInView (index = the enum's value).
  mutable std::uint64_t view_generation[3] = {0, 0, 0};
  mutable OctreeCollisionView view[3];

  // Per-frame job data, filled by integrate() before the threads run.
  struct Job {
    const octomap::OcTree* tree = nullptr;
    std::span<const Eigen::Vector3f> points;
    Eigen::Matrix3f R_WC;
    Eigen::Vector3f p_WC;
    octomap::OcTreeKey origin_key;
    bool origin_inside = false;
    float max_range = 0.0f;
    float shadow_depth = 0.0f;  // 0: no shadows marked
    bool outside_clear = true;
    std::atomic<std::size_t> next{0};
    ThreadCounts counts[2];
  } job;

  void cast_ray(const octomap::OcTree& tree, const Eigen::Vector3f& end, const octomap::OcTreeKey& end_key,
                bool end_inside) {
    Eigen::Vector3f start = job.p_WC;
    octomap::OcTreeKey start_key = job.origin_key;
    Eigen::Vector3f stop = end;
    octomap::OcTreeKey stop_key = end_key;
    if (!job.origin_inside || !end_inside) {
      float t0 = 0.0f, t1 = 1.0f;
      if (!clip_segment(job.p_WC, end, clip_f, t0, t1)) return;
      if (t0 > 0.0f) {
        start = job.p_WC + t0 * (end - job.p_WC);
        start_key = tree.coordToKey(octomap::point3d(start.x(), start.y(), start.z()));
      }
      if (t1 < 1.0f) {
        stop = job.p_WC + t1 * (end - job.p_WC);
        stop_key = tree.coordToKey(octomap::point3d(stop.x(), stop.y(), stop.z()));
        // The clipped end's own voxel is crossed by the ray (not its end): free too.
        if (voxels.contains(stop_key)) voxels.claim_free(voxels.bit_of(stop_key));
      }
    }
    detail::for_each_ray_voxel(tree, start, start_key, stop, stop_key, [&](const octomap::OcTreeKey& k) {
      if (voxels.contains(k)) voxels.claim_free(voxels.bit_of(k));
    });
  }

  // Marks the voxels within job.shadow_depth behind an observed point (a voxel centre inside
  // the workspace), away from the sensor, clipped to the workspace.
  void mark_shadow(const octomap::OcTree& tree, const Eigen::Vector3f& end, const octomap::OcTreeKey& end_key,
                   ThreadCounts& n) {
    const Eigen::Vector3f ray = end - job.p_WC;
    const float length = ray.norm();
    if (!(length > 0.0f)) return;
    Eigen::Vector3f stop = end + ray * (job.shadow_depth / length);
    float t0 = 0.0f, t1 = 1.0f;
    if (!clip_segment(end, stop, clip_f, t0, t1)) return;
    if (t1 < 1.0f) stop = end + t1 * (stop - end);
    const octomap::OcTreeKey stop_key = tree.coordToKey(octomap::point3d(stop.x(), stop.y(), stop.z()));
    detail::for_each_ray_voxel(tree, end, end_key, stop, stop_key, [&](const octomap::OcTreeKey& k) {
      if (voxels.contains(k) && voxels.claim_shadow(voxels.bit_of(k))) ++n.shadow_voxels;
    });
  }

  bool self_filtered(const Eigen::Vector3f& p) const noexcept {
    for (const CapsuleF& c : capsules) {
      if (c.contains(p)) return true;
    }
    return false;
  }

  bool on_known_object(const Eigen::Vector3f& p) const noexcept {
    for (const detail::KnownObjectF& k : known) {
      if (k.contains(p)) return true;
    }
    return false;
  }

  void run_cast(int ti) {
    const octomap::OcTree& tree = *job.tree;
    ThreadCounts& n = job.counts[ti];
    detail::KeySet& seen_ends = ends[ti];
    const float range_sq = job.max_range * job.max_range;
    const std::size_t count = job.points.size();
    for (;;) {
      const std::size_t begin = job.next.fetch_add(kChunkPoints, std::memory_order_relaxed);
      if (begin >= count) break;
      const std::size_t end = std::min(count, begin + kChunkPoints);
      for (std::size_t i = begin; i < end; ++i) {
        const Eigen::Vector3f& p_C = job.points[i];
        if (!std::isfinite(p_C.x()) || !std::isfinite(p_C.y()) || !std::isfinite(p_C.z())) {
          ++(p_C.hasNaN() ? n.nan : n.infinite);
          continue;
        }
        if (p_C.z() <= 0.0f) {
          ++n.behind_camera;
          continue;
        }
        Eigen::Vector3f p_W = job.R_WC * p_C + job.p_WC;
        const float r_sq = p_C.squaredNorm();
        const bool beyond = r_sq > range_sq;
        const bool self = !capsules.empty() && self_filtered(p_W);
        const bool inside = workspace_f.contains(p_W);
        // A known object's own point: cleared up to like the robot's, but no obstacle of the map.
        const bool known_point = inside && !beyond && !self && !known.empty() && on_known_object(p_W);
        if (beyond) ++n.beyond_range;
        if (self) ++n.self_filtered;
        if (known_point) ++n.known_object_filtered;
        if (!inside && !beyond && !self) ++n.outside_workspace;
        if (inside && !beyond && !self && !known_point) {
          ++n.endpoints;
          const octomap::OcTreeKey key = tree.coordToKey(octomap::point3d(p_W.x(), p_W.y(), p_W.z()));
          if (!voxels.contains(key)) continue;  // rounding at the box face
          if (!voxels.claim_occupied(voxels.bit_of(key))) continue;
          ++n.endpoint_voxels;
          ++n.rays;
          const octomap::point3d c = tree.keyToCoord(key);
          cast_ray(tree, Eigen::Vector3f(c.x(), c.y(), c.z()), key, true);
          if (job.shadow_depth > 0.0f) mark_shadow(tree, Eigen::Vector3f(c.x(), c.y(), c.z()), key, n);
          continue;
        }
        if (!job.outside_clear && !self && !known_point) continue;  // stock bounding-box behaviour: ray dropped
        if (beyond) p_W = job.p_WC + (p_W - job.p_WC) * (job.max_range / std::sqrt(r_sq));
        octomap::OcTreeKey key;
        if (!tree.coordToKeyChecked(octomap::point3d(p_W.x(), p_W.y(), p_W.z()), key)) continue;
        if (!seen_ends.insert(detail::morton_encode(key))) continue;
        ++n.rays;
        const octomap::point3d c = tree.keyToCoord(key);
        const bool end_inside = voxels.contains(key) && !beyond;
        cast_ray(tree, Eigen::Vector3f(c.x(), c.y(), c.z()), key, end_inside);
        // The robot hides what is behind it as any surface does.
        if (self && end_inside && job.shadow_depth > 0.0f)
          mark_shadow(tree, Eigen::Vector3f(c.x(), c.y(), c.z()), key, n);
      }
    }
  }

  static void cast_entry(void* self, int ti) { static_cast<Impl*>(self)->run_cast(ti); }
};

WorldModel::WorldModel(const WorldConfig& config) : config_(config) {}
WorldModel::~WorldModel() = default;

lib::Result<std::unique_ptr<WorldModel>> WorldModel::create(const WorldConfig& config) {
  CGRASP_RETURN_IF_ERROR(validate(config));
  std::unique_ptr<WorldModel> model(new WorldModel(config));
  model->tree_ = std::make_shared<octomap::OcTree>(config.resolution_m);
  octomap::OcTree& tree = *model->tree_;
  tree.setProbHit(config.prob_hit);
  tree.setProbMiss(config.prob_miss);
  tree.setClampingThresMin(config.clamping_min);
  tree.setClampingThresMax(config.clamping_max);
  tree.setOccupancyThres(config.occupancy_threshold);
  model->impl_ = std::make_unique<Impl>(config.threads == 2);
  Impl& impl = *model->impl_;
  const auto to_point = [](const lib::Vector3& v) {
    return octomap::point3d(float(v.x()), float(v.y()), float(v.z()));
  };
  if (!tree.coordToKeyChecked(to_point(config.workspace_min_W), impl.workspace_keys.min) ||
      !tree.coordToKeyChecked(to_point(config.workspace_max_W), impl.workspace_keys.max))
    return lib::make_error(ErrorCode::kInvalidArgument, "workspace outside the octree's key range");
  impl.workspace_f = Eigen::AlignedBox3f(config.workspace_min_W.cast<float>(), config.workspace_max_W.cast<float>());
  const float inset = static_cast<float>(config.resolution_m * 1e-3);
  impl.clip_f = Eigen::AlignedBox3f(impl.workspace_f.min().array() + inset, impl.workspace_f.max().array() - inset);

  // Size the buffers before allocating them, so an impossible cap fails without the allocation.
  std::size_t voxels = 1;
  std::size_t blocks = 1;
  for (int a = 0; a < 3; ++a) {
    blocks *= (impl.workspace_keys.max[a] >> detail::FrameVoxels::kBlockBits) -
              (impl.workspace_keys.min[a] >> detail::FrameVoxels::kBlockBits) + 1;
    voxels *= std::size_t(impl.workspace_keys.max[a] - impl.workspace_keys.min[a]) + 1;
  }
  const bool shadows = config.unknown_policy == UnknownPolicy::kOccupiedInShadows;
  const std::size_t bitmap_bytes =
      (shadows ? 3 : 2) * detail::FrameVoxels::bitmap_bytes(impl.workspace_keys.min, impl.workspace_keys.max);
  const std::size_t end_sets =
      config.outside_points_clear || config.max_robot_shapes > 0 || config.max_known_objects > 0
          ? std::size_t(config.threads)
          : 0;
  std::size_t planned = bitmap_bytes +
                        end_sets * detail::KeySet::slots_for(config.max_points_per_frame) * sizeof(std::uint64_t) +
                        config.max_robot_shapes * sizeof(CapsuleF) +
                        config.max_known_objects * sizeof(detail::KnownObjectF) + detail::octree_bytes(0, 0);
  planned += detail::KnownMeshTree::bytes_for(config.max_known_triangles);
  if (planned > config.memory_cap_bytes)
    return lib::make_error(
        ErrorCode::kCapacityExceeded,
        "memory_cap_bytes %zu is below the model's own buffers (%zu bytes for a %zu-voxel workspace)",
        config.memory_cap_bytes, planned, voxels);
  impl.voxels.init(impl.workspace_keys.min, impl.workspace_keys.max, shadows);
  for (std::size_t t = 0; t < end_sets; ++t) impl.ends[t].init(config.max_points_per_frame);
  impl.capsules.reserve(config.max_robot_shapes);
  impl.known.reserve(config.max_known_objects);
  impl.known_meshes.reserve(config.max_known_triangles);
  impl.live_geometry =
      std::make_shared<const fcl::OcTree<double>>(std::static_pointer_cast<const octomap::OcTree>(model->tree_));
  model->buffer_bytes_ = impl.voxels.bytes() + impl.ends[0].bytes() + impl.ends[1].bytes() +
                         impl.capsules.capacity() * sizeof(CapsuleF) +
                         impl.known.capacity() * sizeof(detail::KnownObjectF) + sizeof(Impl);
  model->buffer_bytes_ += impl.known_meshes.bytes();
  model->tree_bytes_ = detail::octree_bytes(tree.size(), 0);
  if (model->memory_usage_bytes() > config.memory_cap_bytes)
    return lib::make_error(ErrorCode::kCapacityExceeded, "memory_cap_bytes %zu is below the model's buffers (%zu)",
                           config.memory_cap_bytes, model->memory_usage_bytes());
  return model;
}

lib::Status WorldModel::integrate(std::span<const Eigen::Vector3f> points_C, const lib::Isometry3& X_WC) {
  const lib::TimePoint t_start = lib::SteadyClock::now();
  stats_ = IntegrationStats{};
  stats_.points_in = points_C.size();
  if (points_C.size() > config_.max_points_per_frame)
    return lib::make_error(ErrorCode::kCapacityExceeded, "frame of %zu points exceeds max_points_per_frame %zu",
                           points_C.size(), config_.max_points_per_frame);
  auto rigid = lib::rigid_transform_from_matrix(X_WC.matrix());
  if (!rigid.ok())
    return lib::make_error(ErrorCode::kInvalidArgument, "X_WC: %.*s", int(rigid.status().message().size()),
                           rigid.status().message().data());
  Impl& impl = *impl_;
  Impl::Job& job = impl.job;
  job.tree = tree_.get();
  job.points = points_C;
  job.R_WC = X_WC.linear().cast<float>();
  job.p_WC = X_WC.translation().cast<float>();
  if (!tree_->coordToKeyChecked(octomap::point3d(job.p_WC.x(), job.p_WC.y(), job.p_WC.z()), job.origin_key))
    return lib::make_error(ErrorCode::kInvalidArgument, "camera origin (%g, %g, %g) outside the octree's key range",
                           X_WC.translation().x(), X_WC.translation().y(), X_WC.translation().z());
  job.origin_inside = impl.clip_f.contains(job.p_WC);
  job.max_range = static_cast<float>(config_.max_range_m);
  job.shadow_depth = impl.voxels.has_shadows() ? static_cast<float>(config_.shadow_depth_m) : 0.0f;
  job.outside_clear = config_.outside_points_clear;
  job.next.store(0, std::memory_order_relaxed);
  job.counts[0] = ThreadCounts{};
  job.counts[1] = ThreadCounts{};
  impl.ends[0].next_frame();
  impl.ends[1].next_frame();
  if (!points_C.empty()) impl.workers.run(&Impl::cast_entry, &impl);
  for (const ThreadCounts& n : job.counts) {
    stats_.nan += n.nan;
    stats_.infinite += n.infinite;
    stats_.behind_camera += n.behind_camera;
    stats_.self_filtered += n.self_filtered;
    stats_.known_object_filtered += n.known_object_filtered;
    stats_.beyond_range += n.beyond_range;
    stats_.outside_workspace += n.outside_workspace;
    stats_.endpoints += n.endpoints;
    stats_.endpoint_voxels += n.endpoint_voxels;
    stats_.rays += n.rays;
    stats_.shadow_voxels += n.shadow_voxels;
  }
  stats_.cast_ms = elapsed_ms(t_start);
  const lib::Status applied = apply_marked();
  stats_.total_ms = elapsed_ms(t_start);
  return applied;
}

lib::Status WorldModel::insert_occupied(std::span<const Eigen::Vector3f> points_W) {
  const lib::TimePoint t_start = lib::SteadyClock::now();
  stats_ = IntegrationStats{};
  stats_.points_in = points_W.size();
  Impl& impl = *impl_;
  for (const Eigen::Vector3f& p : points_W) {
    if (!p.allFinite()) {
      ++(p.hasNaN() ? stats_.nan : stats_.infinite);
      continue;
    }
    if (!impl.workspace_f.contains(p)) {
      ++stats_.outside_workspace;
      continue;
    }
    ++stats_.endpoints;
    const octomap::OcTreeKey key = tree_->coordToKey(octomap::point3d(p.x(), p.y(), p.z()));
    if (impl.voxels.contains(key) && impl.voxels.claim_occupied(impl.voxels.bit_of(key))) ++stats_.endpoint_voxels;
  }
  stats_.cast_ms = elapsed_ms(t_start);
  const lib::Status applied = apply_marked();
  stats_.total_ms = elapsed_ms(t_start);
  return applied;
}

lib::Status WorldModel::apply_marked() {
  Impl& impl = *impl_;
  lib::TimePoint t = lib::SteadyClock::now();
  detail::GrowthPredictor predictor(*tree_);
  impl.voxels.for_each([&](std::uint64_t m, const octomap::OcTreeKey&, bool occ) { predictor.add(m, occ); },
                       /*clear_after=*/false);
  stats_.predicted_bytes = predictor.bytes();
  stats_.predict_ms = elapsed_ms(t);
  if (memory_usage_bytes() + predictor.bytes() > config_.memory_cap_bytes) {
    impl.voxels.clear();
    return lib::make_error(ErrorCode::kCapacityExceeded,
                           "update refused: %zu bytes in use + up to %zu new would pass memory_cap_bytes %zu; "
                           "map unchanged",
                           memory_usage_bytes(), predictor.bytes(), config_.memory_cap_bytes);
  }
  t = lib::SteadyClock::now();
  const std::size_t bytes_before = tree_bytes_;
  detail::BatchUpdater updater(*tree_, /*prune=*/true);
  std::uint64_t free_voxels = 0;
  impl.voxels.for_each(
      [&](std::uint64_t m, const octomap::OcTreeKey& key, bool occ) {
        free_voxels += occ ? 0 : 1;
        updater.add(m, key, occ);
      },
      /*clear_after=*/true);
  updater.finish();
  stats_.free_voxels = free_voxels;
  stats_.octree_allocations = updater.allocations();
  impl.inner_nodes = static_cast<std::size_t>(static_cast<std::int64_t>(impl.inner_nodes) + updater.inner_delta());
  tree_bytes_ = detail::octree_bytes(tree_->size(), impl.inner_nodes);
  stats_.tree_bytes_delta = static_cast<std::int64_t>(tree_bytes_) - static_cast<std::int64_t>(bytes_before);
  stats_.apply_ms = elapsed_ms(t);
  if (free_voxels > 0 || stats_.endpoint_voxels > 0 || stats_.shadow_voxels > 0) ++generation_;
  return lib::Status::ok_status();
}

lib::Status WorldModel::set_self_filter(std::span<const Capsule> shapes_W) {
  if (shapes_W.size() > config_.max_robot_shapes)
    return lib::make_error(ErrorCode::kCapacityExceeded, "%zu robot shapes exceed max_robot_shapes %zu",
                           shapes_W.size(), config_.max_robot_shapes);
  for (const Capsule& s : shapes_W) {
    if (!s.a_W.allFinite() || !s.b_W.allFinite() || !std::isfinite(s.radius_m) || s.radius_m < 0.0)
      return lib::make_error(ErrorCode::kInvalidArgument, "robot shape with non-finite point or bad radius %g",
                             s.radius_m);
  }
  impl_->capsules.clear();
  for (const Capsule& s : shapes_W) {
    CapsuleF c;
    c.a = s.a_W.cast<float>();
    c.ab = (s.b_W - s.a_W).cast<float>();
    c.ab_squared = c.ab.squaredNorm();
    c.radius = static_cast<float>(s.radius_m + config_.self_filter_padding_m);
    c.bounds =
        Eigen::AlignedBox3f(c.a.cwiseMin(c.a + c.ab).array() - c.radius, c.a.cwiseMax(c.a + c.ab).array() + c.radius);
    impl_->capsules.push_back(c);  // within the capacity reserved at create(): no allocation
  }
  ++generation_;
  return lib::Status::ok_status();
}

void WorldModel::clear_self_filter() noexcept {
  impl_->capsules.clear();
  ++generation_;
}

namespace {

// "known object 2 ('bracket')", or its index alone when unnamed.
std::string known_object_label(std::size_t k, const KnownObject& o) {
  return o.name.empty() ? "known object " + std::to_string(k)
                        : "known object " + std::to_string(k) + " ('" + o.name + "')";
}

// The limits of set_known_objects() on a mesh (world_model.hpp), the first offender named.
lib::Status check_known_mesh(std::size_t k, const KnownObject& o, double max_m) {
  const KnownMesh* mesh = o.mesh.get();
  if (mesh == nullptr || mesh->triangles.empty())
    return lib::make_error(ErrorCode::kInvalidArgument, "%s: mesh missing or without triangles",
                           known_object_label(k, o).c_str());
  for (std::size_t i = 0; i < mesh->vertices_O.size(); ++i) {
    const lib::Vector3& v = mesh->vertices_O[i];
    if (!v.allFinite() || !(v.cwiseAbs().maxCoeff() <= max_m))
      return lib::make_error(ErrorCode::kInvalidArgument, "%s: mesh vertex %zu is not finite or beyond %g m of O",
                             known_object_label(k, o).c_str(), i, max_m);
  }
  bool area = false;
  for (std::size_t t = 0; t < mesh->triangles.size(); ++t) {
    for (const std::uint32_t index : mesh->triangles[t]) {
      if (index >= mesh->vertices_O.size())
        return lib::make_error(ErrorCode::kInvalidArgument, "%s: mesh triangle %zu names vertex %u of %zu",
                               known_object_label(k, o).c_str(), t, index, mesh->vertices_O.size());
    }
    area = area || detail::has_area(*mesh, mesh->triangles[t]);
  }
  if (!area)
    return lib::make_error(ErrorCode::kInvalidArgument, "%s: mesh has no triangle of area above %g m^2",
                           known_object_label(k, o).c_str(), detail::kMinKnownTriangleAreaM2);
  return lib::Status::ok_status();
}

}  // namespace

lib::Status WorldModel::set_known_objects(std::span<const KnownObject> objects_W) {
  if (objects_W.size() > config_.max_known_objects)
    return lib::make_error(ErrorCode::kCapacityExceeded, "%zu known objects exceed max_known_objects %zu",
                           objects_W.size(), config_.max_known_objects);
  constexpr double kMaxSizeM = 1000.0;
  const auto size_ok = [](double s) { return s > 0.0 && s <= kMaxSizeM; };
  std::size_t triangles = 0;
  for (std::size_t k = 0; k < objects_W.size(); ++k) {
    const KnownObject& o = objects_W[k];
    bool sizes = false;
    switch (o.shape) {
      case KnownObject::Shape::kBox:
        sizes = size_ok(o.size_m.x()) && size_ok(o.size_m.y()) && size_ok(o.size_m.z());
        break;
      case KnownObject::Shape::kCylinder: sizes = size_ok(o.radius_m) && size_ok(o.length_m); break;
      case KnownObject::Shape::kSphere: sizes = size_ok(o.radius_m); break;
      case KnownObject::Shape::kMesh:
        CGRASP_RETURN_IF_ERROR(check_known_mesh(k, o, kMaxSizeM));
        sizes = true;
        triangles += o.mesh->triangles.size();
        if (triangles > config_.max_known_triangles)
          return lib::make_error(
              ErrorCode::kCapacityExceeded,
              "%s: its mesh brings the known meshes to %zu triangles, beyond max_known_triangles %zu",
              known_object_label(k, o).c_str(), triangles, config_.max_known_triangles);
        break;
    }
    if (!sizes)
      return lib::make_error(ErrorCode::kInvalidArgument, "%s: sizes must lie in (0, %g] m",
                             known_object_label(k, o).c_str(), kMaxSizeM);
    if (!lib::rigid_transform_from_matrix(o.X_WO.matrix()).ok() || !(o.X_WO.translation().norm() <= kMaxSizeM))
      return lib::make_error(ErrorCode::kInvalidArgument,
                             "%s: pose must be rigid, finite and within %g m of W's origin",
                             known_object_label(k, o).c_str(), kMaxSizeM);
  }
  impl_->known.clear();
  impl_->known_meshes.clear();
  // Within the reserves made at create(): no allocation.
  for (const KnownObject& o : objects_W) {
    if (o.shape == KnownObject::Shape::kMesh) {
      const std::uint32_t root = impl_->known_meshes.add(*o.mesh, o.X_WO);
      impl_->known.push_back(detail::KnownObjectF::mesh(impl_->known_meshes, root, config_.known_object_margin_m));
    } else {
      impl_->known.push_back(detail::KnownObjectF::from(o, config_.known_object_margin_m));
    }
  }
  ++generation_;
  return lib::Status::ok_status();
}

void WorldModel::clear_known_objects() noexcept {
  impl_->known.clear();
  impl_->known_meshes.clear();
  ++generation_;
}

lib::Status WorldModel::set_target_box(const Eigen::AlignedBox3d& box_W) {
  KeyBox keys;
  CGRASP_RETURN_IF_ERROR(keys_of_box(*tree_, box_W, "target box", keys));
  impl_->target_keys = keys;
  impl_->target_box_W = box_W;
  ++generation_;
  return lib::Status::ok_status();
}

lib::Status WorldModel::set_target_points(std::span<const Eigen::Vector3f> points_W, double margin_m) {
  if (!std::isfinite(margin_m) || margin_m < 0.0)
    return lib::make_error(ErrorCode::kInvalidArgument, "target margin %g must be >= 0", margin_m);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& p : points_W) {
    if (p.allFinite()) box.extend(p.cast<double>());
  }
  if (box.isEmpty()) return lib::make_error(ErrorCode::kInvalidArgument, "target points: no finite point");
  box.min().array() -= margin_m;
  box.max().array() += margin_m;
  return set_target_box(box);
}

lib::Status WorldModel::set_target_shadow_box(const Eigen::AlignedBox3d& box_W) {
  KeyBox keys;
  CGRASP_RETURN_IF_ERROR(keys_of_box(*tree_, box_W, "target shadow box", keys));
  impl_->shadow_keys = keys;
  ++generation_;
  return lib::Status::ok_status();
}

void WorldModel::clear_target() noexcept {
  impl_->target_keys.reset();
  impl_->shadow_keys.reset();
  ++generation_;
}

bool WorldModel::in_target(const lib::Vector3& p_W) const noexcept {
  return impl_->target_keys.has_value() && impl_->target_box_W.contains(p_W);
}

Occupancy WorldModel::occupancy(const lib::Vector3& p_W) const noexcept {
  octomap::OcTreeKey key;
  if (!p_W.allFinite() ||
      !tree_->coordToKeyChecked(octomap::point3d(float(p_W.x()), float(p_W.y()), float(p_W.z())), key))
    return Occupancy::kUnknown;
  const octomap::OcTreeNode* node = tree_->search(key);
  if (node == nullptr) return Occupancy::kUnknown;
  return tree_->isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
}

namespace {

template <typename Fn>
void for_each_key_in(const octomap::OcTree& tree, const KeyBox& ws, const Eigen::AlignedBox3d& box, Fn&& fn) {
  if (box.isEmpty() || !box.min().allFinite() || !box.max().allFinite()) return;
  KeyBox k;
  const Eigen::Vector3d lo = box.min().cwiseMax(
      Eigen::Vector3d(tree.keyToCoord(ws.min[0]), tree.keyToCoord(ws.min[1]), tree.keyToCoord(ws.min[2])) -
      Eigen::Vector3d::Constant(tree.getResolution()));
  const Eigen::Vector3d hi = box.max().cwiseMin(
      Eigen::Vector3d(tree.keyToCoord(ws.max[0]), tree.keyToCoord(ws.max[1]), tree.keyToCoord(ws.max[2])) +
      Eigen::Vector3d::Constant(tree.getResolution()));
  if ((lo.array() > hi.array()).any()) return;
  if (!tree.coordToKeyChecked(octomap::point3d(float(lo.x()), float(lo.y()), float(lo.z())), k.min) ||
      !tree.coordToKeyChecked(octomap::point3d(float(hi.x()), float(hi.y()), float(hi.z())), k.max))
    return;
  for (unsigned x = k.min[0]; x <= k.max[0]; ++x) {
    for (unsigned y = k.min[1]; y <= k.max[1]; ++y) {
      for (unsigned z = k.min[2]; z <= k.max[2]; ++z) {
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                                     static_cast<octomap::key_type>(z));
        const octomap::point3d c = tree.keyToCoord(key);
        if (!box.contains(Eigen::Vector3d(c.x(), c.y(), c.z()))) continue;
        if (!fn(key)) return;
      }
    }
  }
}

}  // namespace

BoxOccupancy WorldModel::occupancy_in_box(const Eigen::AlignedBox3d& box_W) const noexcept {
  BoxOccupancy counts;
  for_each_key_in(*tree_, impl_->workspace_keys, box_W, [&](const octomap::OcTreeKey& key) {
    const octomap::OcTreeNode* node = tree_->search(key);
    if (node == nullptr) {
      ++counts.unknown;
    } else if (tree_->isNodeOccupied(node)) {
      ++counts.occupied;
    } else {
      ++counts.free;
    }
    return true;
  });
  return counts;
}

bool WorldModel::any_occupied_in_box(const Eigen::AlignedBox3d& box_W) const noexcept {
  bool found = false;
  for_each_key_in(*tree_, impl_->workspace_keys, box_W, [&](const octomap::OcTreeKey& key) {
    const octomap::OcTreeNode* node = tree_->search(key);
    found = node != nullptr && tree_->isNodeOccupied(node);
    return !found;
  });
  return found;
}

OctreeCollisionView WorldModel::collision_view(TargetInView target) const {
  Impl& impl = *impl_;
  const auto slot = static_cast<std::size_t>(target);
  if (impl.view_generation[slot] == generation_ && impl.view[slot].geometry) return impl.view[slot];
  const bool observed_only = target == TargetInView::kLeftOutObservedOnly;
  const bool leave_target_out = target != TargetInView::kObstacle;
  const bool shadows = !observed_only && impl.voxels.has_shadows();
  OctreeCollisionView view;
  view.resolution_m = config_.resolution_m;
  view.map_generation = generation_;
  view.unknown_is_occupied = !observed_only && config_.unknown_policy == UnknownPolicy::kOccupiedInWorkspace;
  if (!view.unknown_is_occupied && !shadows && (!impl.target_keys || !leave_target_out) && impl.capsules.empty()) {
    view.octree = tree_;
    view.geometry = impl.live_geometry;
    view.occupied_bounds_W = detail::occupied_bounds(*tree_);
  } else {
    auto derived = std::make_shared<detail::BuildableOcTree>(config_.resolution_m);
    derived->setClampingThresMax(config_.clamping_max);
    derived->setOccupancyThres(config_.occupancy_threshold);
    detail::CollisionTreeSpec spec;
    spec.map = tree_.get();
    spec.workspace = impl.workspace_keys;
    spec.unknown_occupied = view.unknown_is_occupied;
    if (leave_target_out) {
      spec.target = impl.target_keys;
      spec.unknown_target = impl.shadow_keys;
    }
    spec.capsules = impl.capsules;
    if (shadows) spec.shadows = &impl.voxels;
    view.occupied_bounds_W = detail::build_collision_tree(spec, *derived);
    view.octree = derived;
    view.geometry =
        std::make_shared<const fcl::OcTree<double>>(std::static_pointer_cast<const octomap::OcTree>(derived));
  }
  impl.view[slot] = view;
  impl.view_generation[slot] = generation_;
  return view;
}

lib::Status WorldModel::save_bt(const std::filesystem::path& file) const {
  // OctoMap's own file variant reports success when the stream fails mid-write (a full disk):
  // the stream is checked here after it is closed.
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return lib::make_error(ErrorCode::kIoError, "%s: cannot open the .bt file for writing", file.c_str());
  tree_->writeBinaryConst(out);
  out.close();
  if (!out) return lib::make_error(ErrorCode::kIoError, "%s: writing the .bt file failed (disk full?)", file.c_str());
  return lib::Status::ok_status();
}

lib::Status WorldModel::load_bt(const std::filesystem::path& file) {
  CGRASP_ASSIGN_OR_RETURN(detail::BtSummary summary, detail::check_bt_file(file));
  if (std::fabs(summary.resolution_m - config_.resolution_m) > 1e-9)
    return lib::make_error(ErrorCode::kInvalidArgument, "%s: resolution %g m, the model's is %g m", file.c_str(),
                           summary.resolution_m, config_.resolution_m);
  const std::size_t loaded_bytes = detail::octree_bytes(summary.nodes, summary.inner_nodes);
  if (loaded_bytes + buffer_bytes_ > config_.memory_cap_bytes)
    return lib::make_error(ErrorCode::kCapacityExceeded, "%s: %zu bytes of tree + %zu of buffers exceed the cap %zu",
                           file.c_str(), loaded_bytes, buffer_bytes_, config_.memory_cap_bytes);
  octomap::OcTree loaded(config_.resolution_m);
  loaded.setClampingThresMin(config_.clamping_min);
  loaded.setClampingThresMax(config_.clamping_max);
  std::ifstream in(file, std::ios::binary);
  if (!in || !loaded.readBinary(in))
    return lib::make_error(ErrorCode::kParseError, "%s: OctoMap could not read the .bt data", file.c_str());
  tree_->swapContent(loaded);
  impl_->voxels.clear_shadows();  // a .bt holds no sensor origins
  impl_->inner_nodes = detail::count_inner_nodes(*tree_);
  tree_bytes_ = detail::octree_bytes(tree_->size(), impl_->inner_nodes);
  ++generation_;
  return lib::Status::ok_status();
}

void WorldModel::clear() noexcept {
  tree_->clear();
  impl_->voxels.clear_shadows();
  impl_->inner_nodes = 0;
  tree_bytes_ = detail::octree_bytes(0, 0);
  ++generation_;
}

const char* to_string(Occupancy occupancy) noexcept {
  switch (occupancy) {
    case Occupancy::kFree: return "free";
    case Occupancy::kOccupied: return "occupied";
    case Occupancy::kUnknown: return "unknown";
  }
  return "unknown";
}

}  // namespace cgrasp::world
