// Planner: single-query joint-space planning for a 6-axis arm with OMPL (Sucan, Moll, Kavraki,
// "The Open Motion Planning Library", IEEE RA Magazine 2012), BiTRRT by default (Devaurs,
// Simeon, Cortes, "Enhancing the transition-based RRT to deal with complex cost spaces",
// ICRA 2013), the planner the paper picked for grasp execution (section II.B).
//
// Space: ompl::base::RealVectorStateSpace(6) bounded by the joint position limits (rad), no
// wrap-around. State validity: the StateValidityFn (CollisionChecker::is_valid). Motion
// validation: a discrete validator that checks states along a straight segment no further
// apart than motion_resolution_rad in the Euclidean joint-space norm (end state first, then
// breadth-first bisection); with PlannerConfig::sweep_radius_m known, the steps are scaled by
// how far the arm moves instead (never more steps, the same bound |r| x motion_resolution_rad
// on how far any arm point moves between checked states: 2.1 cm for the UR5 with its gripper
// at 0.01 rad, under the capsules' radii). OMPL's own "longest valid segment"
// (segment_length_rad) is kept separate: planners use it as a length scale (BiTRRT tries to
// connect its trees only within 10 times it; at 0.01 rad the trees of a BiTRRT never meet),
// so it is not the collision resolution here. At 0.5 rad BiTRRT tries a connection whenever
// the trees are within 5 rad: with certified free stretches a long free connection costs a
// few checks, and on the paper's scenes the search needs 3-4x fewer checks than at 0.1 rad.
// With PlannerConfig::free_stretch (CollisionChecker::free_stretch), every checked state also
// certifies a stretch of the segment around it as free (from distance bounds), so states far
// from obstacles cover long stretches with one check; what is left between known-free states
// is never longer than the resolution step, so the guarantee above still holds.
// Straight segment first (PlanOptions::try_direct): a free start-goal segment is returned as
// the plan without searching.
// Simplification: PathSimplifier's reduceVertices and shortcutPath, repeated while they
// shorten the path, within simplify_time_limit_s; B-spline smoothing is off by default
// because time_parameterization.hpp stops the arm at each waypoint, so fewer waypoints
// beat rounder corners (PlanOptions::smooth turns it on).
// Memory: every OMPL state of this planner is counted as it is allocated and freed; planning
// stops with kCapacityExceeded when more than max_states are alive (a state is 48 bytes plus
// the planner's per-node overhead, so the cap bounds the tree).
// Status mapping (ompl::base::PlannerStatus -> lib::ErrorCode): EXACT_SOLUTION -> ok;
// APPROXIMATE_SOLUTION -> kNoSolution; TIMEOUT -> kTimeout (kCapacityExceeded if the state
// cap stopped it, kNoSolution if the planner gave up before its time limit); INVALID_START,
// INVALID_GOAL -> kInvalidArgument; others -> kInternal. Checked before OMPL runs, with
// their own messages: a non-finite start or goal (kInvalidArgument), outside the limits
// (kOutOfRange), in collision (kInvalidArgument "start in collision" / "goal in collision"),
// a time limit that is not > 0 (kInvalidArgument).
//
// Threads and real-time: not thread-safe (one query at a time; the validity function must be
// thread-safe for the parallel planners pRRT, pSBL, CForest). Planning allocates (OMPL's
// tree, bounded by max_states): a per-request path, never a control cycle. The SimpleSetup,
// space and motion validator are built once and reused by every query.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cgrasp/lib/result.hpp"
#include "cgrasp/motion/joint_types.hpp"
#include "cgrasp/motion/trajectory.hpp"

namespace ompl::base {
class GoalStates;
class PlannerTerminationCondition;
struct PlannerStatus;
}  // namespace ompl::base
namespace ompl::geometric {
class SimpleSetup;
}

namespace cgrasp::motion {

// True when q is collision free (and within limits). Must be thread-safe for parallel planners.
using StateValidityFn = std::function<bool(const JointVector& q)>;

// BiTRRT's parameters, by their OMPL names. 0 for range / frontier_threshold = OMPL's automatic
// choice (0.2 and 0.01 of the space's maximum extent). Devaurs et al.'s defaults otherwise.
// With no optimization objective every state costs the same, so the temperature test always
// passes and BiTRRT behaves as a bidirectional RRT with frontier/refinement control.
struct BiTrrtParams {
  double range = 0.0;  // rad, maximum extension step
  double temp_change_factor = 0.1;
  double init_temperature = 100.0;
  double frontier_threshold = 0.0;  // rad
  double frontier_node_ratio = 0.1;
  double cost_threshold = std::numeric_limits<double>::infinity();
};

// Optional margin checks for motion validation: free_within(q, reach) true means every state
// q' with |q'_j - q_j| <= reach_j for every joint is free (CollisionChecker::is_free_within);
// they need PlannerConfig::sweep_radius_m. One such check at the middle of a stretch of a segment,
// with reach = half the stretch, proves the whole stretch free (continuously, not just at the
// resolution's steps); stretches it cannot prove are bisected, their midpoints checked
// exactly, down to the motion resolution. A stretch whose largest body displacement
// (sweep_radius_m . reach) exceeds max_margin_m is not tried (such margins almost never pass
// in clutter and cost a check each).
struct MarginValidity {
  std::function<bool(const JointVector& q, const JointVector& reach_rad)> free_within;
  double max_margin_m = 0.05;
  [[nodiscard]] bool enabled() const noexcept { return static_cast<bool>(free_within); }
};

// Optional certified stretches for motion validation (CollisionChecker::free_stretch): -1 when
// q is not valid (the verdict of the StateValidityFn), otherwise tau in [0, cap] such that
// every state q + t delta_rad with |t| <= tau is free; a tau below floor may be answered as 0.
// The motion validator then checks a segment as a set of gaps between states known free: it
// checks the middle of a gap and drops the certified stretch around it, until every gap is at
// most one resolution step long (floor: half a step, less would barely shorten a gap).
using FreeStretchFn =
    std::function<double(const JointVector& q, const JointVector& delta_rad, double cap, double floor)>;

// Optional batch motion validation (BatchCollisionChecker::segment_free): true when every state
// a + (b - a) i / steps, i = 1..steps, is free, adding the states it checked to states_checked.
// The validator asks it once per segment with the steps of motion_resolution_rad (the sweep's
// when sweep_radius_m is known), so the guarantee is that of the exact checks at every step.
using SegmentFreeFn =
    std::function<bool(const JointVector& a, const JointVector& b, int steps, std::size_t* states_checked)>;

inline constexpr int kMaxParallelSearches = 8;

enum class NearestNeighbors : std::uint8_t { kGnat, kFlat };

struct PlannerConfig {
  std::string planner = "BiTRRT";       // any name of planner_registry.hpp
  double motion_resolution_rad = 0.01;  // longest unchecked step along a segment (rad)
  // Per joint, how far its motion moves any arm point per radian (m/rad,
  // CollisionChecker::sweep_radius_m); zero = unknown. When known, a segment a-b is checked in
  // n = ceil(r . |b - a| / (|r| motion_resolution_rad)) steps instead of
  // ceil(|b - a| / motion_resolution_rad): never more, and the same bound, |r| x
  // motion_resolution_rad, on how far any arm point moves between checked states (the wrist
  // joints move the arm less than the shoulder, so their steps may be longer).
  JointVector sweep_radius_m = JointVector::Zero();
  double segment_length_rad = 0.5;  // OMPL's longest valid segment (a planner length scale)
  std::size_t max_states = 200000;  // cap on live OMPL states (about 10 MB for BiTRRT)
  // Independent searches of the same planner racing on their own threads; the first exact
  // solution stops the others (ompl::tools::ParallelPlan, no hybridisation). 1 = one search
  // on the calling thread. The validity function, free stretches and margins must then be
  // thread-safe (CollisionChecker's are). Run times are heavy-tailed: on a 2-core machine two
  // searches cut MotionBenchMaker's tail but raise its median (each runs slower beside the
  // other; docs/benchmarks.md, "Motion planning runs"). The CPU is that of every search. max_states
  // caps them together. Per query it starts and joins the threads.
  int parallel_searches = 1;
  MarginValidity margin;       // off when empty: exact checks at every step
  FreeStretchFn free_stretch;  // off when empty; not together with margin
  SegmentFreeFn segment_free;  // off when empty; not together with margin or free_stretch
  BiTrrtParams bitrrt;         // applied when planner == "BiTRRT"
  // The trees' nearest-neighbour structure: OMPL's GNAT, or (BiTRRT and RRTConnect only)
  // flat_nearest_neighbors.hpp's exact scan of packed coordinates.
  NearestNeighbors nearest_neighbors = NearestNeighbors::kGnat;
  // Further parameters by OMPL name ("range", "goal_bias", ...), applied after the above; an
  // unknown name or a value that does not read back is an error at create().
  std::vector<std::pair<std::string, std::string>> params;
};

struct PlanOptions {
  double time_limit_s = 1.0;  // for the planner's search
  bool simplify = true;
  double simplify_time_limit_s = 0.2;  // for shortcutting (stops earlier when nothing improves)
  int simplify_passes = 64;            // at most this many reduceVertices + shortcutPath passes
  bool smooth = false;                 // also B-spline smoothing (adds waypoints)
  // Before searching, try the straight segment from the start to each goal: when it is free
  // that segment is the plan (PlanResult::direct) and the planner does not run.
  bool try_direct = true;
  // Restarts: when > 0, a search that has found nothing after this long starts again from an
  // empty tree with twice the time, and so on until time_limit_s (one search; racing searches
  // do not restart). Sampling planners' run times are heavy-tailed on some queries: a fresh
  // tree often finds in a few milliseconds what a stuck one keeps missing.
  double restart_after_s = 0.0;
};

struct PlanResult {
  JointPath path;              // simplified (or raw when simplify is off); path.front() = start
  JointPath raw_path;          // as the planner returned it
  std::size_t goal_index = 0;  // which of the goals the path reaches
  double plan_time_s = 0.0;
  double simplify_time_s = 0.0;
  double raw_length_rad = 0.0;
  double length_rad = 0.0;
  std::size_t peak_states = 0;      // live OMPL states at the end of the search
  std::size_t validity_checks = 0;  // exact state checks (validity calls, free stretches, batches)
  std::size_t stretch_checks = 0;   // of which free stretches (FreeStretchFn calls)
  std::size_t segment_states = 0;   // of which states checked in batches (SegmentFreeFn)
  std::size_t simplify_checks = 0;  // of validity_checks, those made by the simplification
  std::size_t margin_checks = 0;    // margin checks of motion validation (MarginValidity)
  bool direct = false;              // the straight segment start-goal was free (no search)
  // A shortcut's segment failed its own check: path has the planner's states less vertex
  // reductions only (planner.cpp simplify_path).
  bool simplify_fell_back = false;
  int restarts = 0;  // PlanOptions::restart_after_s: how often the search started again
};

class Planner {
 public:
  // kInvalidArgument for bad limits or resolution, kNotFound for an unknown planner,
  // kInvalidArgument for a parameter OMPL does not take (name unknown, value not read back).
  static lib::Result<std::unique_ptr<Planner>> create(const JointLimits& limits, StateValidityFn is_valid,
                                                      const PlannerConfig& config = {});
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  // A path from start to any of goals (the first valid goal reached wins), see the header
  // comment for the errors. Goals that are in collision or outside limits are dropped when
  // others remain.
  lib::Result<PlanResult> plan(const JointVector& start, std::span<const JointVector> goals,
                               const PlanOptions& options = {});
  lib::Result<PlanResult> plan(const JointVector& start, const JointVector& goal, const PlanOptions& options = {}) {
    return plan(start, std::span<const JointVector>(&goal, 1), options);
  }

  // Whether the straight segment a-b is free at the motion resolution (both ends included).
  [[nodiscard]] bool check_motion(const JointVector& a, const JointVector& b) const;
  [[nodiscard]] bool is_valid(const JointVector& q) const;

  // Replaces the planner (same space, validity and motion validator); errors as create().
  lib::Status set_planner(const std::string& name, const BiTrrtParams& bitrrt = {},
                          const std::vector<std::pair<std::string, std::string>>& params = {});
  [[nodiscard]] const std::string& planner_name() const noexcept;
  // The planner's parameters as OMPL reports them (name -> value), to log what took effect.
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> planner_params() const;

  [[nodiscard]] const JointLimits& limits() const noexcept;
  [[nodiscard]] const PlannerConfig& config() const noexcept;
  // Live OMPL states right now (start/goal copies included).
  [[nodiscard]] std::size_t live_states() const noexcept;
  // The OMPL setup, for ompl::tools::Benchmark (planner_benchmark.hpp). Its state-space
  // bounds, validity checker and motion validator must not be replaced.
  [[nodiscard]] ompl::geometric::SimpleSetup& simple_setup() noexcept;

 private:
  struct Impl;
  explicit Planner(std::unique_ptr<Impl> impl);
  ompl::base::PlannerStatus solve_racing(const ompl::base::PlannerTerminationCondition& ptc);
  // One search, started again from an empty tree after first_attempt_s, then twice as long,
  // ... (PlanOptions::restart_after_s); restarts counts the new starts.
  ompl::base::PlannerStatus solve_restarting(const ompl::base::PlannerTerminationCondition& ptc, double first_attempt_s,
                                             int& restarts);
  // plan()'s steps: the goals within the limits and free into goal_states (their indices in
  // goal_ids), or why none is; a free straight segment from start to one of them.
  lib::Status collect_goals(std::span<const JointVector> goals, ompl::base::GoalStates& goal_states,
                            std::vector<std::size_t>& goal_ids) const;
  std::optional<PlanResult> plan_direct(const JointVector& start, std::span<const JointVector> goals,
                                        std::span<const std::size_t> goal_ids);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cgrasp::motion
