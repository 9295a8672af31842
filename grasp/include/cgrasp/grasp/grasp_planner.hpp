// GraspPlanner: the fast C-shape grasp search of Lei, Meijer and Wisse, "Fast C-shape grasping
// for unknown objects", IEEE AIM 2017 (sections III.A-III.I), on one single-view point cloud.
//
// plan() runs, in order: object cloud (III.B: crop, voxel grid, RANSAC table removal,
// Euclidean clusters; object_cloud.hpp), then per object in ObjectCloud's order (or only the
// object nearest to GraspInput::target_F) until one has a grasp: unseen part (III.C.2;
// unseen_part.hpp) of the object and of its neighbours (the other points above the planes
// within the hand's reach), normals and
// their down-sampling (III.D; normals.hpp), then the search (III.C.1, III.E-I): down-sampled
// normals in a seeded random order; for each, the C-shape approaches along -n (z_G = -n), its
// axis x_G turned around z_G in steps of delta_rad starting at the local principal axis
// (III.E), plus one axis along each removed plane's normal projected on the tangent plane (the
// attitude that keeps the fingers parallel to a table; not in the paper); the centre from
// the projected points (III.F, eq. 6: the same value as over their convex hull, see
// c_shape.hpp); rejection when any observed or unseen point of the object (or a removed table
// plane) meets the hand, or a neighbour's observed or unseen point lies in the hand or between
// its fingers (III.G, eq. 1; c_shape.hpp); rejection when the grasp sides' variance exceeds the threshold (III.H); the
// force-balance sigma ranks the rest (III.I; grasp_sides.hpp). The search stops after
// successful_normals_to_compare normals produced grasps (1 = the paper), then tries up to
// ranked_extra_normals more to collect distinct alternatives (GraspResult::ranked). A
// caller's GraspFilter (GraspInput::filter) may reject grasps before they are ranked, for what
// the search cannot see (a pick's arm reach); the search then goes on past them.
//
// Viewpoint: the unseen part and the normals' orientation need the sensor position. A measured
// one (GraspInput::camera_is_measured) is used as given, and one that lies within
// min_camera_height_m of the support plane is a kInvalidArgument. One read from a file header
// may be a frame origin instead: when it lies on or below the support plane (the plane's upper
// side is the one holding more points) or the points surround it (view_cone_resultant below
// kMinViewConeResultant), the planner puts an estimated sensor estimated_camera_distance_m
// above the centroid of the points above the support plane, along its normal, and says so in
// GraspResult::viewpoint; with no support plane to tell up from down that is a
// kInvalidArgument asking for the sensor position.
//
// Frames (monogram notation, lib/frames.hpp): F is the frame of the input cloud (the camera's
// own optical frame for a raw capture, or any frame the cloud was transformed to); G is the
// C-shape frame defined in c_shape.hpp: origin at the C-shape centre, x_G the C-shape axis,
// y_G the closing direction, z_G the approach (the hand moves along +z_G into the object).
// X_FG is G's pose in F. The palm's inner surface touches the object at
// p_FG + X_FG.linear() * (0, 0, -r1).
//
// Anytime: plan() checks the deadline between stages, in every loop over points (every few
// thousand simple steps, every 32 candidate normals, every 64 points a cluster grows, between
// the passes of a grid build or a plane fit) and before every C-shape rotation, the ranked
// alternatives included, so it spends well under 1 ms of CPU past the deadline
// (bench_grasp_speed measures it); then it returns the best grasp found so far
// (budget_expired = true) or kTimeout. On a
// loaded machine the wall time past the deadline also holds the time the thread waits for a
// core, which no check in the code can bound. Errors: kInvalidArgument (empty input, size not
// width*height, no finite point, non-finite camera or target), kCapacityExceeded (input or an
// intermediate set larger than its configured capacity: never truncated), kNotFound (nothing in
// the workspace, nothing left after table removal, no cluster), kOutOfRange (no grasp and the
// object is wider than the hand opens in every visible direction), kNoSolution (no grasp),
// kTimeout.
// Real-time safety: create() allocates every buffer; plan() makes no heap allocation.
// Thread safety: one planner per thread.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "cgrasp/grasp/c_shape.hpp"
#include "cgrasp/grasp/grasp_config.hpp"
#include "cgrasp/grasp/grasp_sides.hpp"
#include "cgrasp/grasp/normals.hpp"
#include "cgrasp/grasp/object_cloud.hpp"
#include "cgrasp/grasp/point_grid.hpp"
#include "cgrasp/grasp/unseen_part.hpp"
#include "cgrasp/lib/fixed_vector.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/time.hpp"

namespace cgrasp::grasp {

struct Grasp;

// A caller's test of the grasps the search finds, for what the search cannot see (e.g. whether
// the arm reaches a grasp). begin_object() is told each object before its normals are searched
// (its points and its unseen part, in F; an error is that object's outcome, as "no grasp"
// would be); accepts() is asked of
// every grasp the search would rank. A rejected grasp is not ranked, does not count for the
// stop rule, and normals near its approach are skipped (as near a held one), so the search
// goes on to other normals and then to the next object; after kMaxFilterRejects rejects on one
// object the object's search ends. The calls run inside plan() and count against its
// deadline; they may allocate (plan() itself does not).
class GraspFilter {
 public:
  GraspFilter() = default;
  GraspFilter(const GraspFilter&) = delete;
  GraspFilter& operator=(const GraspFilter&) = delete;
  virtual ~GraspFilter() = default;
  virtual lib::Status begin_object(std::span<const Eigen::Vector3f> object_F,
                                   std::span<const Eigen::Vector3f> unseen_F) = 0;
  virtual bool accepts(const Grasp& grasp) = 0;
};

inline constexpr std::size_t kMaxFilterRejects = 32;

struct GraspInput {
  std::span<const Eigen::Vector3f> points_F;  // NaN allowed (holes of an organized cloud)
  int width = 0;                              // 0: unorganized (points_F.size() x 1)
  int height = 1;
  lib::Vector3 p_camera_F = lib::Vector3::Zero();  // sensor position in F
  // true: p_camera_F is the sensor (calibration, a user's value); false: it comes from a file
  // header and may be a frame origin (see Viewpoint above).
  bool camera_is_measured = true;
  std::optional<lib::Vector3> target_F;  // search only the object nearest to this point
  // Search every object (GraspResult::objects then holds each one's grasp or reason), not
  // only up to the first that has a grasp; the grasp's object is then searched again for the
  // views, and the deadline covers it all (a deadline that cuts that repeat is an error).
  bool search_every_object = false;
  // Without target_F: objects before this index of the search order are listed but not
  // searched (a pick whose earlier objects had no reachable grasp); kNotFound past the last.
  std::size_t first_object = 0;
  GraspFilter* filter = nullptr;  // optional, not owned (GraspFilter above)
};

// The view the search used.
struct ViewpointUsed {
  lib::Vector3 p_camera_F = lib::Vector3::Zero();
  bool estimated = false;
  lib::Status why_not_sensor;  // when estimated: why the given position could not be the sensor
};

inline constexpr float kMinViewConeResultant = 0.5f;  // a 120 deg field of view gives about 0.75

struct Grasp {
  lib::Isometry3 X_FG = lib::Isometry3::Identity();
  lib::Vector3 approach_F = lib::Vector3::UnitZ();  // z_G in F: direction of the hand's motion
  lib::Vector3 closing_F = lib::Vector3::UnitY();   // y_G in F: direction the fingers close along
  double width_m = 0.0;                             // extent of the enveloped points along y_G (opening needed)
  double score_sigma = 0.0;                         // III.I: |atan k1| + |atan k2|, radians
  double variance_m = 0.0;                          // III.H: sum of side point distances to their lines
  int enveloped_points = 0;
};

// Higher is better: sigma for kLargest (the paper), -sigma for kSmallest.
[[nodiscard]] double ranking_score(const Grasp& g, SigmaPreference preference) noexcept;
// True when a motion planner gets a real alternative: the approaches differ by more than
// config.ranked_min_angle_rad or the centres lie more than ranked_min_separation_m apart.
[[nodiscard]] bool distinct_grasps(const Grasp& a, const Grasp& b, const GraspConfig& config) noexcept;

// Per-stage durations of one plan(), ms. crop = the one walk over the cloud that crops it and
// sums the kept points into their voxels; voxel = the voxels' centroids; normals = the III.D.2
// down-sampling (the grid and the candidate points); search = everything after it, the III.D.1
// normal of each candidate the search tries included.
struct StageTimes {
  double crop_ms = 0, voxel_ms = 0, planes_ms = 0, cluster_ms = 0, unseen_ms = 0, normals_ms = 0, search_ms = 0,
         total_ms = 0;
};

struct PointCounts {
  std::size_t input = 0, finite = 0, cropped = 0, voxels = 0, object = 0, unseen = 0, boundary = 0, candidates = 0;
  int planes = 0;
};

struct SearchCounts {
  // table_lifts: rotations whose hand stopped short of the first contact to clear the table.
  std::size_t normals_tried = 0, rotations = 0, collisions = 0, neighbour_hits = 0, table_hits = 0, table_lifts = 0,
              pulled_back = 0, too_few_points = 0, width_rejects = 0, variance_rejects = 0, valid = 0,
              degenerate_normals = 0;  // candidates skipped: no normal (III.D.1 degenerate)
  std::size_t filter_rejects = 0;      // grasps GraspInput::filter rejected
};

// One object of the scene and what the search made of it.
struct ObjectOutcome {
  Cluster cluster;
  bool searched = false;  // false: an earlier object in the order had a grasp (or the deadline)
  lib::Status status;     // ok: best is its best grasp; else why it has none
  Grasp best;
  std::size_t ranked = 0;  // distinct grasps found on it
};

struct GraspResult {
  Grasp grasp;
  bool budget_expired = false;  // the deadline cut the search; grasp is the best so far
  StageTimes times;             // wall (steady clock)
  StageTimes cpu_times;         // the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID): what each
                                // stage cost while it held a core, whatever the machine's load
  PointCounts points;           // object, unseen, boundary, candidates: of the grasp's object
  SearchCounts search;          // of the last object searched
  ViewpointUsed viewpoint;
  // Every object above the support plane(s), in the order searched (the one nearest to
  // GraspInput::target_F alone when given); objects[object_index] is the grasp's. Valid until
  // the next plan().
  std::span<const ObjectOutcome> objects;
  std::size_t object_index = 0;
  // Views into the planner's buffers, valid until the next plan(): the object cloud, the
  // unseen points and the points enveloped by the returned grasp, all in F.
  std::span<const Eigen::Vector3f> object_F;
  std::span<const Eigen::Vector3f> unseen_F;
  std::span<const Eigen::Vector3f> enveloped_F;
  // The best pairwise distinct valid grasps (distinct_grasps), best ranking_score first,
  // ranked[0] == grasp, at most config.max_ranked_grasps; valid until the next plan().
  std::span<const Grasp> ranked;
};

namespace detail {
struct RankedEntry {  // the planner's bookkeeping for one ranked grasp
  Grasp grasp;
  double score = 0.0;
  std::uint32_t idx = 0;  // approach point (object point index)
  float angle = 0.f;      // rotation of x_G about the approach from the principal axis
  float zc = 0.f;         // centre along the approach from the approach point (eq. 6)
};
struct ObstacleCell {                // a cell of the planner's obstacles
  std::uint32_t begin = 0, end = 0;  // range in the obstacle arrays
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  float radius = 0.f;  // every point of the range lies within radius of centre
};
}  // namespace detail

class GraspPlanner {
 public:
  // kInvalidArgument for an invalid config (validate()); allocates every buffer.
  static lib::Result<std::unique_ptr<GraspPlanner>> create(const GraspConfig& config);
  GraspPlanner(const GraspPlanner&) = delete;
  GraspPlanner& operator=(const GraspPlanner&) = delete;

  [[nodiscard]] lib::Result<GraspResult> plan(const GraspInput& in, lib::Deadline deadline) noexcept;

  // Times, counts and views of the last plan(), also when it failed.
  [[nodiscard]] const GraspResult& last() const noexcept { return last_; }
  [[nodiscard]] const GraspConfig& config() const noexcept { return config_; }
  // The planes the last plan() removed (the support plane first, its upper side positive),
  // valid until the next plan().
  [[nodiscard]] std::span<const Plane> planes() const noexcept { return object_.planes(); }
  // The last plan()'s object cloud stages (points above the planes, their cluster labels).
  [[nodiscard]] const ObjectCloud& object_cloud() const noexcept { return object_; }

 private:
  explicit GraspPlanner(const GraspConfig& config);

  struct Rotation {
    bool valid = false;
    float zc = 0.f;
    GraspSides sides;
    int enveloped = 0;
  };
  // Loads the obstacles the hand can reach from object point idx into local_x_/y_/z_, in the
  // normal frame N (origin at the point, z_N = -normal, x_N = local principal axis); R_NF
  // receives N's rotation.
  void load_local(std::uint32_t idx, Eigen::Matrix3f& R_NF) noexcept;
  // Fills obstacle_x_/y_/z_ with the object's points, its unseen points, then the
  // neighbours' observed and unseen points, grouped by cell.
  lib::Status index_obstacles(std::span<const Eigen::Vector3f> object, std::span<const Eigen::Vector3f> unseen,
                              std::span<const Eigen::Vector3f> neighbours,
                              std::span<const Eigen::Vector3f> neighbours_unseen, lib::Deadline deadline) noexcept;
  // plan()'s steps: the input's shape and finiteness; the object cloud stages (crop, voxels,
  // planes, the viewpoint, clusters); the objects searched in order, returning the index in
  // last_.objects of the grasp's.
  [[nodiscard]] lib::Status check_input(const GraspInput& in) const noexcept;
  lib::Status segment(const GraspInput& in, lib::Deadline deadline) noexcept;
  lib::Result<std::size_t> search_objects(const GraspInput& in, const Eigen::Vector3f& view,
                                          lib::Deadline deadline) noexcept;
  // The sensor position for the search (Viewpoint above) into last_.viewpoint.
  lib::Status resolve_viewpoint(const GraspInput& in, bool surrounded) noexcept;
  // Unseen parts, normals and search on object k of object_.clusters().
  lib::Result<GraspResult> search_object(std::size_t k, const Eigen::Vector3f& cam, lib::Deadline deadline) noexcept;
  // One rotation of the C about the approach (cos_t, sin_t of its angle), in the normal frame
  // N of the last load_local(): the steps below, in order, each ending the test when it fails.
  Rotation evaluate(float cos_t, float sin_t, std::span<const Plane> planes_N) noexcept;
  // Eq. 6: the centre along the approach at the first contact (+infinity when none).
  [[nodiscard]] float first_contact_centre(float cos_t, float sin_t) const noexcept;
  // False when the hand cannot stay table_clearance_m above every plane; may move zc back
  // along the approach to lift it off one (see the definition).
  bool clear_of_planes(float cos_t, float sin_t, std::span<const Plane> planes_N, float& zc) noexcept;
  // An object point (observed or unseen) inside the hand at centre zc.
  bool hits_object(float cos_t, float sin_t, float zc) noexcept;
  // A neighbour's point in the hand or between its closed fingers.
  [[nodiscard]] bool hits_neighbour(float cos_t, float sin_t, float zc) const noexcept;
  // The observed object points between the fingers into enveloped_xy_.
  void gather_enveloped(float cos_t, float sin_t, float zc) noexcept;
  static constexpr std::size_t kHitBlock = 64;  // points per early-exit block of the collision tests
  lib::Result<GraspResult> search(std::span<const std::uint32_t> candidates, lib::Deadline deadline) noexcept;
  // search()'s steps: the candidates in a seeded random order (order_); the table axes of one
  // normal (returns how many); its best valid rotation (false: none; expired set when the
  // deadline cut it); the ranked entry of that rotation; the error when no normal had a grasp;
  // the points the best grasp envelops, in F (enveloped_F_).
  void shuffle_candidates(std::span<const std::uint32_t> candidates) noexcept;
  int table_axis_angles(std::span<const Plane> planes_N, std::array<float, kMaxPlanes>& angles) const noexcept;
  bool best_rotation(std::span<const Plane> planes_N, lib::Deadline deadline, Rotation& best, float& best_angle,
                     bool& expired) noexcept;
  [[nodiscard]] detail::RankedEntry ranked_entry(std::uint32_t idx, const Eigen::Matrix3f& R_NF, const Rotation& best,
                                                 float angle) const noexcept;
  [[nodiscard]] lib::Status no_grasp_error(bool expired) const noexcept;
  void collect_enveloped_of_best() noexcept;
  // Inserts the best grasp of one normal into ranked_entries_ (sorted, pairwise distinct).
  void rank(const detail::RankedEntry& candidate) noexcept;
  // True when object point idx and its approach lie within the distinctness limits of the
  // approach point and approach of a held grasp.
  [[nodiscard]] bool near_held_approach(std::uint32_t idx) const noexcept;

  const GraspConfig config_;
  const CShape shape_;
  ObjectCloud object_;
  UnseenPart unseen_;
  UnseenPart neighbours_unseen_;
  Normals normals_;
  PointGrid object_grid_;
  // Structure of arrays, so that the loops over points vectorize: the obstacles (object then
  // unseen points) in F, and those the hand can reach from the current approach point in N.
  lib::FixedVector<float> obstacle_x_, obstacle_y_, obstacle_z_;
  // The obstacles' cells: load_local() skips a cell whose sphere the hand cannot reach.
  static constexpr float kObstacleCellM = 0.025f;
  PointGrid obstacle_grid_;
  lib::FixedVector<detail::ObstacleCell> obstacle_cells_;
  std::size_t object_cells_ = 0;  // obstacle_cells_[0, object_cells_) hold object points,
  std::size_t target_cells_ = 0;  // [object_cells_, target_cells_) its unseen points, the rest neighbours
  lib::FixedVector<float> local_x_, local_y_, local_z_;
  std::size_t local_observed_ = 0;                          // local points [0, local_observed_) are observed,
  std::size_t local_target_ = 0;                            // [0, local_target_) the object's, the rest neighbours
  lib::FixedVector<float> centre_x_, centre_y_, centre_z_;  // the local points eq. 6 can use
  std::size_t last_hit_block_ = 0;                          // evaluate(): where the last collision was found
  lib::FixedVector<Eigen::Vector3f> near_;                  // object points within r1 of the approach point
  lib::FixedVector<Eigen::Vector2f> enveloped_xy_;
  lib::FixedVector<Eigen::Vector3f> enveloped_F_;
  lib::FixedVector<std::uint32_t> order_;
  lib::FixedVector<detail::RankedEntry> ranked_entries_;
  lib::FixedVector<detail::RankedEntry> rejected_entries_;  // of the filter, this object's
  GraspFilter* filter_ = nullptr;                           // GraspInput::filter during plan()
  lib::FixedVector<Grasp> ranked_;
  lib::FixedVector<ObjectOutcome> objects_;
  std::array<Eigen::Vector3f, 96> hand_samples_G_{};  // outline of the hand, for the table test
  std::size_t hand_sample_count_ = 0;
  std::size_t object_count_ = 0;
  float reach_xy_m_ = 0.f;
  float hand_reach_m_ = 0.f;  // every hand point lies this close to the approach point
  float reach_z_min_m_ = 0.f;
  float reach_z_max_m_ = 0.f;
  float centre_reach_xy2_ = 0.f;
  GraspResult last_;
};

}  // namespace cgrasp::grasp
