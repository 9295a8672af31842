#include "cgrasp/motion/planner.hpp"

#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/multiplan/ParallelPlan.h>

#include "cgrasp/lib/time.hpp"
#include "cgrasp/motion/flat_nearest_neighbors.hpp"
#include "cgrasp/motion/planner_registry.hpp"

namespace cgrasp::motion {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using lib::ErrorCode;
using lib::make_error;

// RealVectorStateSpace that counts live states: the planner's memory, whatever the algorithm.
class CountingStateSpace final : public ob::RealVectorStateSpace {
 public:
  CountingStateSpace() : ob::RealVectorStateSpace(kNumJoints) {}
  ob::State* allocState() const override {
    const std::size_t now = live_.fetch_add(1, std::memory_order_relaxed) + 1;
    std::size_t peak = peak_.load(std::memory_order_relaxed);
    while (now > peak && !peak_.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
    }
    return ob::RealVectorStateSpace::allocState();
  }
  void freeState(ob::State* state) const override {
    live_.fetch_sub(1, std::memory_order_relaxed);
    ob::RealVectorStateSpace::freeState(state);
  }
  std::size_t live() const noexcept { return live_.load(std::memory_order_relaxed); }
  std::size_t peak() const noexcept { return peak_.load(std::memory_order_relaxed); }
  void reset_peak() noexcept { peak_.store(live(), std::memory_order_relaxed); }

 private:
  mutable std::atomic<std::size_t> live_{0};
  mutable std::atomic<std::size_t> peak_{0};
};

JointVector to_joints(const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) q[j] = v[j];
  return q;
}

void from_joints(const JointVector& q, ob::State* s) {
  double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int j = 0; j < kNumJoints; ++j) v[j] = q[j];
}

class ValidityChecker final : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, StateValidityFn fn)
      : ob::StateValidityChecker(si), fn_(std::move(fn)) {}
  bool isValid(const ob::State* state) const override {
    calls_.fetch_add(1, std::memory_order_relaxed);
    return fn_(to_joints(state));
  }
  std::size_t calls() const noexcept { return calls_.load(std::memory_order_relaxed); }

 private:
  StateValidityFn fn_;
  mutable std::atomic<std::size_t> calls_{0};
};

// Checks a straight segment at a fixed joint-space step, whatever OMPL's longest valid segment
// is (that length also scales planners: BiTRRT connects its trees only within 10 times it, so
// tying it to a fine collision resolution would keep the trees from ever meeting).
// Order: the end state, then breadth-first bisection (midpoints first), which finds a
// collision early. With margin checks, a stretch (lo, hi) of the n steps is first tried at its
// midpoint grown by the arm's largest displacement from there within the stretch; a pass
// proves the whole stretch, otherwise the midpoint is checked exactly and both halves follow.
class JointMotionValidator final : public ob::MotionValidator {
 public:
  JointMotionValidator(const ob::SpaceInformationPtr& si, double step_rad, const JointVector& sweep_radius_m,
                       MarginValidity margin, FreeStretchFn free_stretch, SegmentFreeFn segment_free)
      : ob::MotionValidator(si),
        step_rad_(step_rad),
        sweep_radius_m_(sweep_radius_m),
        margin_(std::move(margin)),
        free_stretch_(std::move(free_stretch)),
        segment_free_(std::move(segment_free)) {
    sweep_norm_m_ = sweep_radius_m_.norm();
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (segment_free_) {
      std::size_t states = 0;
      const bool ok = segment_free_(to_joints(s1), to_joints(s2), segments(s1, s2), &states);
      segment_states_.fetch_add(states, std::memory_order_relaxed);
      return count(ok);
    }
    if (free_stretch_) return count(check_with_stretches(s1, s2));
    if (!si_->isValid(s2)) return count(false);
    const int n = segments(s1, s2);
    if (n < 2) return count(true);
    return count(margin_.enabled() ? check_with_margins(s1, s2, n) : check_bisection(s1, s2, n));
  }

  std::size_t margin_checks() const noexcept { return margin_checks_.load(std::memory_order_relaxed); }
  std::size_t stretch_checks() const noexcept { return stretch_checks_.load(std::memory_order_relaxed); }
  std::size_t segment_states() const noexcept { return segment_states_.load(std::memory_order_relaxed); }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const int n = segments(s1, s2);
    ob::State* test = si_->allocState();
    bool ok = true;
    for (int i = 1; i <= n; ++i) {
      si_->getStateSpace()->interpolate(s1, s2, static_cast<double>(i) / n, test);
      if (!si_->isValid(test)) {
        const double t = static_cast<double>(i - 1) / n;
        if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
        last_valid.second = t;
        ok = false;
        break;
      }
    }
    si_->freeState(test);
    return count(ok);
  }

 private:
  // OMPL's plain counters of valid and invalid motions, updated atomically: racing searches
  // (PlannerConfig::parallel_searches) share this validator.
  bool count(bool ok) const noexcept {
    std::atomic_ref<unsigned int>(ok ? valid_ : invalid_).fetch_add(1, std::memory_order_relaxed);
    return ok;
  }

  int segments(const ob::State* s1, const ob::State* s2) const {
    if (sweep_norm_m_ > 0.0) {
      const double moved_m = sweep_radius_m_.dot((to_joints(s2) - to_joints(s1)).cwiseAbs());
      return std::max(1, static_cast<int>(std::ceil(moved_m / (sweep_norm_m_ * step_rad_))));
    }
    return std::max(1, static_cast<int>(std::ceil(si_->distance(s1, s2) / step_rad_)));
  }

  // Bisection over indices 1..n-1 without a queue: visit by decreasing power-of-two stride.
  bool check_bisection(const ob::State* s1, const ob::State* s2, int n) const {
    ob::State* test = si_->allocState();
    bool ok = true;
    int stride = 1;
    while (stride * 2 < n) stride *= 2;
    for (; stride >= 1 && ok; stride /= 2) {
      for (int i = stride; i < n; i += 2 * stride) {
        si_->getStateSpace()->interpolate(s1, s2, static_cast<double>(i) / n, test);
        if (!si_->isValid(test)) {
          ok = false;
          break;
        }
      }
    }
    si_->freeState(test);
    return ok;
  }

  bool check_with_margins(const ob::State* s1, const ob::State* s2, int n) const {
    const JointVector a = to_joints(s1);
    const JointVector b = to_joints(s2);
    const JointVector span = (b - a).cwiseAbs();
    const double sweep_m = sweep_radius_m_.dot(span);  // farthest any point moves, whole segment
    // Breadth first, so that coarse midpoints (likely collisions) come first; a stretch is
    // (lo, hi) with both ends already known free.
    std::vector<std::pair<int, int>> queue;
    queue.reserve(64);
    queue.emplace_back(0, n);
    ob::State* test = si_->allocState();
    bool ok = true;
    std::size_t margin_calls = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const auto [lo, hi] = queue[head];
      if (hi - lo < 2) continue;
      const int mid = lo + (hi - lo) / 2;
      const JointVector q = a + (b - a) * (static_cast<double>(mid) / n);
      const double fraction = static_cast<double>(std::max(mid - lo, hi - mid)) / n;
      if (sweep_m * fraction <= margin_.max_margin_m) {
        ++margin_calls;
        if (margin_.free_within(q, span * fraction)) continue;
      }
      from_joints(q, test);
      if (!si_->isValid(test)) {
        ok = false;
        break;
      }
      queue.emplace_back(lo, mid);
      queue.emplace_back(mid, hi);
    }
    si_->freeState(test);
    margin_checks_.fetch_add(margin_calls, std::memory_order_relaxed);
    return ok;
  }

  // Gaps (lo, hi) in the segment parameter between states known free, breadth first (coarse
  // midpoints, the likely collisions, first). The middle of a gap is checked and the stretch
  // it certifies is taken out; a gap no longer than one step of the n steps is done (its ends
  // are within the resolution of each other). s1 is checked too: its stretch starts the cover.
  bool check_with_stretches(const ob::State* s1, const ob::State* s2) const {
    const JointVector a = to_joints(s1);
    const JointVector b = to_joints(s2);
    const JointVector delta = b - a;
    const double step = 1.0 / std::max(1, segments(s1, s2));
    std::size_t calls = 1;
    const double floor = 0.5 * step;
    const double tau_b = free_stretch_(b, delta, 1.0, floor);
    if (tau_b < 0.0) {
      stretch_checks_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    // s1 is valid by OMPL's contract: its own stretch is needed only for what b's leaves, and
    // only that much of it.
    double tau_a = 0.0;
    if (tau_b < 1.0 - step) {
      ++calls;
      tau_a = free_stretch_(a, delta, 1.0 - tau_b, floor);
    }
    bool ok = tau_a >= 0.0;
    if (ok && tau_a + tau_b < 1.0 - step) {
      std::vector<std::pair<double, double>> queue;
      queue.reserve(64);
      queue.emplace_back(tau_a, 1.0 - tau_b);
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const auto [lo, hi] = queue[head];
        if (hi - lo <= step) continue;
        const double mid = 0.5 * (lo + hi);
        ++calls;
        const double tau = free_stretch_(a + delta * mid, delta, 0.5 * (hi - lo), floor);
        if (tau < 0.0) {
          ok = false;
          break;
        }
        if (mid - tau > lo) queue.emplace_back(lo, mid - tau);
        if (mid + tau < hi) queue.emplace_back(mid + tau, hi);
      }
    }
    stretch_checks_.fetch_add(calls, std::memory_order_relaxed);
    return ok;
  }

  double step_rad_;
  JointVector sweep_radius_m_;
  double sweep_norm_m_ = 0.0;
  MarginValidity margin_;
  FreeStretchFn free_stretch_;
  SegmentFreeFn segment_free_;
  mutable std::atomic<std::size_t> margin_checks_{0};
  mutable std::atomic<std::size_t> stretch_checks_{0};
  mutable std::atomic<std::size_t> segment_states_{0};
};

// Numeric values compare as numbers (OMPL prints them its own way), others as text.
bool same_value(const std::string& wanted, const std::string& got) {
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double a = std::strtod(wanted.c_str(), &end_a);
  const double b = std::strtod(got.c_str(), &end_b);
  if (end_a != wanted.c_str() && *end_a == '\0' && end_b != got.c_str() && *end_b == '\0') {
    if (std::isinf(a) || std::isinf(b)) return a == b;
    return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
  }
  return wanted == got;
}

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

lib::Status set_checked(ob::Planner& planner, const std::string& name, const std::string& value) {
  ob::ParamSet& params = planner.params();
  if (!params.hasParam(name)) {
    return make_error(ErrorCode::kInvalidArgument, "planner %s has no parameter '%s'", planner.getName().c_str(),
                      name.c_str());
  }
  bool took = false;
  try {
    took = params.setParam(name, value);
  } catch (const std::exception& e) {  // OMPL's number parsing throws on text it cannot read
    return make_error(ErrorCode::kInvalidArgument, "planner %s: %s = %s: %s", planner.getName().c_str(), name.c_str(),
                      value.c_str(), e.what());
  }
  if (!took) {
    return make_error(ErrorCode::kInvalidArgument, "planner %s refused %s = %s", planner.getName().c_str(),
                      name.c_str(), value.c_str());
  }
  std::string read_back;
  if (!params.getParam(name, read_back) || !same_value(value, read_back)) {
    return make_error(ErrorCode::kInvalidArgument, "planner %s: %s set to %s reads back as %s",
                      planner.getName().c_str(), name.c_str(), value.c_str(), read_back.c_str());
  }
  return lib::Status::ok_status();
}

const char* joint_problem(const JointVector& q, const JointLimits& limits, int& joint) {
  for (joint = 0; joint < kNumJoints; ++joint) {
    if (!std::isfinite(q[joint])) return "is not finite";
  }
  for (joint = 0; joint < kNumJoints; ++joint) {
    if (q[joint] < limits.position_min_rad[joint] || q[joint] > limits.position_max_rad[joint]) {
      return "is outside the joint limits";
    }
  }
  return nullptr;
}

// The BiTRRT parameters, then the named ones, each read back (set_checked).
lib::Status configure_planner(ob::Planner& planner, const std::string& name, const BiTrrtParams& bitrrt,
                              const std::vector<std::pair<std::string, std::string>>& params) {
  if (name == "BiTRRT") {
    const std::pair<const char*, double> values[] = {
        {"range", bitrrt.range},
        {"temp_change_factor", bitrrt.temp_change_factor},
        {"init_temperature", bitrrt.init_temperature},
        {"frontier_threshold", bitrrt.frontier_threshold},
        {"frontier_node_ratio", bitrrt.frontier_node_ratio},
        {"cost_threshold", bitrrt.cost_threshold},
    };
    for (const auto& [key, value] : values) {
      if (std::isinf(value)) {  // OMPL cannot parse "inf": use the typed setter, then read back
        auto* bitrrt_planner = static_cast<og::BiTRRT*>(&planner);
        bitrrt_planner->setCostThreshold(value);
        if (bitrrt_planner->getCostThreshold() != value) {
          return make_error(ErrorCode::kInvalidArgument, "planner BiTRRT: %s did not take inf", key);
        }
        continue;
      }
      CGRASP_RETURN_IF_ERROR(set_checked(planner, key, number_text(value)));
    }
  }
  for (const auto& [key, value] : params) CGRASP_RETURN_IF_ERROR(set_checked(planner, key, value));
  return lib::Status::ok_status();
}

// The planner's nearest-neighbour structure (PlannerConfig::nearest_neighbors).
lib::Status configure_nearest_neighbors(ob::Planner& planner, const std::string& name, NearestNeighbors kind) {
  if (kind == NearestNeighbors::kGnat) return lib::Status::ok_status();
  if (name == "BiTRRT") {
    static_cast<og::BiTRRT&>(planner).setNearestNeighbors<FlatNearestNeighbors>();
    return lib::Status::ok_status();
  }
  if (name == "RRTConnect") {
    static_cast<og::RRTConnect&>(planner).setNearestNeighbors<FlatNearestNeighbors>();
    return lib::Status::ok_status();
  }
  return make_error(ErrorCode::kInvalidArgument, "planner: %s takes no nearest-neighbour choice (only GNAT)",
                    name.c_str());
}

}  // namespace

struct Planner::Impl {
  JointLimits limits;
  PlannerConfig config;
  std::shared_ptr<CountingStateSpace> space;
  std::shared_ptr<ValidityChecker> checker;
  std::shared_ptr<JointMotionValidator> motion_validator;
  std::unique_ptr<og::SimpleSetup> setup;
  // Further instances of the planner that race the setup's own (parallel_searches - 1).
  std::vector<ob::PlannerPtr> racers;
  std::string planner_name;

  struct Counts;
  [[nodiscard]] Counts counts() const;
  // The validity, stretch and margin checks since before into result.
  void fill_counts(const Counts& before, PlanResult& result) const;
};

Planner::Planner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Planner::~Planner() = default;

lib::Result<std::unique_ptr<Planner>> Planner::create(const JointLimits& limits, StateValidityFn is_valid,
                                                      const PlannerConfig& config) {
  CGRASP_RETURN_IF_ERROR(validate(limits));
  if (!is_valid) return make_error(ErrorCode::kInvalidArgument, "planner: no state validity function");
  if (!(config.motion_resolution_rad > 0.0) || !std::isfinite(config.motion_resolution_rad)) {
    return make_error(ErrorCode::kInvalidArgument, "planner: motion_resolution_rad %g must be > 0",
                      config.motion_resolution_rad);
  }
  if (config.max_states < 16) {
    return make_error(ErrorCode::kInvalidArgument, "planner: max_states %zu is below 16", config.max_states);
  }
  if (config.parallel_searches < 1 || config.parallel_searches > kMaxParallelSearches) {
    return make_error(ErrorCode::kInvalidArgument, "planner: parallel_searches %d must lie in 1..%d",
                      config.parallel_searches, kMaxParallelSearches);
  }
  auto impl = std::make_unique<Impl>();
  impl->limits = limits;
  impl->config = config;
  impl->space = std::make_shared<CountingStateSpace>();
  ob::RealVectorBounds bounds(kNumJoints);
  for (int j = 0; j < kNumJoints; ++j) {
    bounds.setLow(static_cast<unsigned>(j), limits.position_min_rad[j]);
    bounds.setHigh(static_cast<unsigned>(j), limits.position_max_rad[j]);
  }
  impl->space->setBounds(bounds);
  impl->setup = std::make_unique<og::SimpleSetup>(impl->space);
  const ob::SpaceInformationPtr& si = impl->setup->getSpaceInformation();
  impl->checker = std::make_shared<ValidityChecker>(si, std::move(is_valid));
  impl->setup->setStateValidityChecker(impl->checker);
  const double fraction = config.segment_length_rad / impl->space->getMaximumExtent();
  if (!(fraction > 0.0 && fraction < 1.0)) {
    return make_error(ErrorCode::kInvalidArgument, "planner: segment_length_rad %g must lie in (0, %g)",
                      config.segment_length_rad, impl->space->getMaximumExtent());
  }
  si->setStateValidityCheckingResolution(fraction);
  if (!config.sweep_radius_m.allFinite() || config.sweep_radius_m.minCoeff() < 0.0) {
    return make_error(ErrorCode::kInvalidArgument, "planner: sweep radii must be finite and >= 0");
  }
  if (config.margin.enabled() && (!(config.sweep_radius_m.minCoeff() > 0.0) || !(config.margin.max_margin_m >= 0.0))) {
    return make_error(ErrorCode::kInvalidArgument, "planner: margin checks need sweep radii > 0 and a max margin >= 0");
  }
  if (config.margin.enabled() && config.free_stretch) {
    return make_error(ErrorCode::kInvalidArgument, "planner: margin checks and free stretches are exclusive");
  }
  if (config.segment_free && (config.margin.enabled() || config.free_stretch)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "planner: batch segment checks exclude margin checks and free stretches");
  }
  impl->motion_validator = std::make_shared<JointMotionValidator>(
      si, config.motion_resolution_rad, config.sweep_radius_m, config.margin, config.free_stretch, config.segment_free);
  si->setMotionValidator(impl->motion_validator);
  si->setup();
  std::unique_ptr<Planner> planner(new Planner(std::move(impl)));
  CGRASP_RETURN_IF_ERROR(planner->set_planner(config.planner, config.bitrrt, config.params));
  return planner;
}

lib::Status Planner::set_planner(const std::string& name, const BiTrrtParams& bitrrt,
                                 const std::vector<std::pair<std::string, std::string>>& params) {
  std::vector<ob::PlannerPtr> instances;
  for (int k = 0; k < impl_->config.parallel_searches; ++k) {
    CGRASP_ASSIGN_OR_RETURN(ob::PlannerPtr planner, make_planner(name, impl_->setup->getSpaceInformation()));
    CGRASP_RETURN_IF_ERROR(configure_planner(*planner, name, bitrrt, params));
    CGRASP_RETURN_IF_ERROR(configure_nearest_neighbors(*planner, name, impl_->config.nearest_neighbors));
    instances.push_back(std::move(planner));
  }
  impl_->setup->setPlanner(instances.front());
  impl_->racers.assign(instances.begin() + 1, instances.end());
  impl_->planner_name = name;
  impl_->config.planner = name;
  return lib::Status::ok_status();
}

const std::string& Planner::planner_name() const noexcept { return impl_->planner_name; }
const JointLimits& Planner::limits() const noexcept { return impl_->limits; }
const PlannerConfig& Planner::config() const noexcept { return impl_->config; }
std::size_t Planner::live_states() const noexcept { return impl_->space->live(); }
og::SimpleSetup& Planner::simple_setup() noexcept { return *impl_->setup; }

std::vector<std::pair<std::string, std::string>> Planner::planner_params() const {
  std::map<std::string, std::string> values;
  impl_->setup->getPlanner()->params().getParams(values);
  return {values.begin(), values.end()};
}

bool Planner::is_valid(const JointVector& q) const {
  int joint = 0;
  if (joint_problem(q, impl_->limits, joint) != nullptr) return false;
  ob::ScopedState<> s(impl_->space);
  from_joints(q, s.get());
  return impl_->checker->isValid(s.get());
}

bool Planner::check_motion(const JointVector& a, const JointVector& b) const {
  if (!is_valid(a) || !is_valid(b)) return false;
  ob::ScopedState<> sa(impl_->space);
  ob::ScopedState<> sb(impl_->space);
  from_joints(a, sa.get());
  from_joints(b, sb.get());
  return impl_->setup->getSpaceInformation()->checkMotion(sa.get(), sb.get());
}

ompl::base::PlannerStatus Planner::solve_restarting(const ompl::base::PlannerTerminationCondition& ptc,
                                                    double first_attempt_s, int& restarts) {
  og::SimpleSetup& ss = *impl_->setup;
  double attempt_s = first_attempt_s;
  while (true) {
    const ob::PlannerStatus status =
        ss.solve(ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(attempt_s)));
    if (ob::PlannerStatus::StatusType(status) == ob::PlannerStatus::EXACT_SOLUTION || ptc()) return status;
    ss.getPlanner()->clear();  // an empty tree, the same start and goals
    ss.getProblemDefinition()->clearSolutionPaths();
    ++restarts;
    attempt_s *= 2.0;
  }
}

ompl::base::PlannerStatus Planner::solve_racing(const ompl::base::PlannerTerminationCondition& ptc) {
  og::SimpleSetup& ss = *impl_->setup;
  ss.setup();
  const ob::ProblemDefinitionPtr& pdef = ss.getProblemDefinition();
  ompl::tools::ParallelPlan race(pdef);
  race.addPlanner(ss.getPlanner());
  for (const ob::PlannerPtr& racer : impl_->racers) {
    racer->setProblemDefinition(pdef);
    if (!racer->isSetup()) racer->setup();
    race.addPlanner(racer);
  }
  // The first exact solution stops every search (no hybridisation).
  return race.solve(ptc, 1, impl_->racers.size() + 1, false);
}

namespace {

lib::Status check_options(const PlanOptions& options) {
  if (!(options.time_limit_s > 0.0) || !std::isfinite(options.time_limit_s)) {
    return make_error(ErrorCode::kInvalidArgument, "plan: time limit %g s must be > 0", options.time_limit_s);
  }
  if (!(options.restart_after_s >= 0.0) || !std::isfinite(options.restart_after_s)) {
    return make_error(ErrorCode::kInvalidArgument, "plan: restart time %g s must be >= 0", options.restart_after_s);
  }
  if (options.simplify && (!(options.simplify_time_limit_s >= 0.0) || !std::isfinite(options.simplify_time_limit_s))) {
    return make_error(ErrorCode::kInvalidArgument, "plan: simplify time limit %g s must be >= 0",
                      options.simplify_time_limit_s);
  }
  return lib::Status::ok_status();
}

// The error of a solve that did not end with an exact solution.
lib::Status solve_error(const ob::PlannerStatus& status, const std::string& planner, const og::SimpleSetup& ss,
                        bool cap_hit, std::size_t cap, bool expired, double plan_time_s, double time_limit_s,
                        std::size_t goal_count) {
  switch (ob::PlannerStatus::StatusType(status)) {
    case ob::PlannerStatus::APPROXIMATE_SOLUTION:
      return make_error(ErrorCode::kNoSolution,
                        "plan: %s found only an approximate path (%.3g rad from the goal) in %.3f s", planner.c_str(),
                        ss.getProblemDefinition()->getSolutionDifference(), plan_time_s);
    case ob::PlannerStatus::TIMEOUT:
      if (cap_hit) {
        return make_error(ErrorCode::kCapacityExceeded, "plan: %s reached the cap of %zu states after %.3f s",
                          planner.c_str(), cap, plan_time_s);
      }
      if (!expired) {
        return make_error(ErrorCode::kNoSolution, "plan: %s ended without a path after %.3f s", planner.c_str(),
                          plan_time_s);
      }
      return make_error(ErrorCode::kTimeout, "plan: %s found no path within %.3f s", planner.c_str(), time_limit_s);
    case ob::PlannerStatus::INVALID_START:
      return make_error(ErrorCode::kInvalidArgument, "plan: OMPL rejected the start state");
    case ob::PlannerStatus::INVALID_GOAL:
      return make_error(ErrorCode::kInvalidArgument, "plan: OMPL rejected the goal");
    case ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE:
      return make_error(ErrorCode::kInvalidArgument, "plan: %s cannot plan to %zu goal states at once", planner.c_str(),
                        goal_count);
    default:
      return make_error(ErrorCode::kInternal, "plan: %s ended with status %s", planner.c_str(),
                        status.asString().c_str());
  }
}

// Shortcuts and vertex reduction until a pass changes nothing or the time is up, then an
// optional B-spline smoothing. A shortcut joins two states interpolated on checked segments, and
// the pieces of those segments it keeps were checked at the segment's steps, not at their own:
// so every segment of the result is checked again as a motion. When one fails, the path is the
// planner's (planned, the states path held on entry) with vertex reductions only (each new
// segment is the motion it checked). Returns whether it fell back.
bool simplify_path(const ob::SpaceInformationPtr& si, og::PathGeometric& path, const JointPath& planned,
                   const PlanOptions& options) {
  const ob::PlannerTerminationCondition simplify_ptc =
      ob::timedPlannerTerminationCondition(options.simplify_time_limit_s);
  og::PathSimplifier simplifier(si);
  // Each pass tries as many shortcuts as the path has states; stop when a pass changes nothing.
  for (int pass = 0; pass < options.simplify_passes && !simplify_ptc(); ++pass) {
    const bool reduced = simplifier.reduceVertices(path);
    const bool shortened = !simplify_ptc() && simplifier.shortcutPath(path);
    if (!reduced && !shortened) break;
  }
  if (options.smooth && !simplify_ptc()) simplifier.smoothBSpline(path);
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    if (si->checkMotion(path.getState(i - 1), path.getState(i))) continue;
    path.clear();
    ob::State* state = si->allocState();
    for (const JointVector& q : planned) {
      from_joints(q, state);
      path.append(state);
    }
    si->freeState(state);
    for (int pass = 0; pass < options.simplify_passes && !simplify_ptc(); ++pass) {
      if (!simplifier.reduceVertices(path)) break;
    }
    return true;
  }
  return false;
}

JointPath joints_of(const og::PathGeometric& path) {
  JointPath out;
  out.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(to_joints(path.getState(i)));
  return out;
}

}  // namespace

// The checkers' counters at one moment, so a query reports its own counts.
struct Planner::Impl::Counts {
  std::size_t checks = 0, margin = 0, stretch = 0, segment = 0;
};

Planner::Impl::Counts Planner::Impl::counts() const {
  return {checker->calls(), motion_validator->margin_checks(), motion_validator->stretch_checks(),
          motion_validator->segment_states()};
}

void Planner::Impl::fill_counts(const Counts& before, PlanResult& result) const {
  const Counts now = counts();
  result.stretch_checks = now.stretch - before.stretch;
  result.segment_states = now.segment - before.segment;
  result.validity_checks = now.checks - before.checks + result.stretch_checks + result.segment_states;
  result.margin_checks = now.margin - before.margin;
}

lib::Status Planner::collect_goals(std::span<const JointVector> goals, ob::GoalStates& goal_states,
                                   std::vector<std::size_t>& goal_ids) const {
  std::size_t outside = 0;
  std::size_t colliding = 0;
  lib::Status first_problem;
  int joint = 0;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    if (const char* why = joint_problem(goals[i], impl_->limits, joint)) {
      ++outside;
      if (first_problem.ok()) {
        first_problem =
            make_error(std::isfinite(goals[i][joint]) ? ErrorCode::kOutOfRange : ErrorCode::kInvalidArgument,
                       "plan: goal %zu joint %d = %g %s", i, joint, goals[i][joint], why);
      }
      continue;
    }
    if (!is_valid(goals[i])) {
      ++colliding;
      continue;
    }
    ob::ScopedState<> g(impl_->space);
    from_joints(goals[i], g.get());
    goal_states.addState(g);
    goal_ids.push_back(i);
  }
  if (!goal_ids.empty()) return lib::Status::ok_status();
  if (colliding == 0) return first_problem;
  return make_error(ErrorCode::kInvalidArgument, "plan: goal in collision (%zu of %zu goals; %zu outside limits)",
                    colliding, goals.size(), outside);
}

std::optional<PlanResult> Planner::plan_direct(const JointVector& start, std::span<const JointVector> goals,
                                               std::span<const std::size_t> goal_ids) {
  // A free straight segment is a plan in the time of one motion check.
  const Impl::Counts before = impl_->counts();
  const lib::TimePoint t0 = lib::SteadyClock::now();
  const ob::SpaceInformationPtr& si = impl_->setup->getSpaceInformation();
  ob::ScopedState<> a(impl_->space);
  ob::ScopedState<> b(impl_->space);
  from_joints(start, a.get());
  for (const std::size_t id : goal_ids) {
    from_joints(goals[id], b.get());
    if (!si->checkMotion(a.get(), b.get())) continue;
    PlanResult result;
    result.direct = true;
    result.goal_index = id;
    result.raw_path = {start, goals[id]};
    result.path = result.raw_path;
    result.raw_length_rad = result.length_rad = path_length_rad(result.path);
    result.plan_time_s = std::chrono::duration<double>(lib::SteadyClock::now() - t0).count();
    impl_->fill_counts(before, result);
    result.peak_states = impl_->space->live();
    return result;
  }
  return std::nullopt;
}

namespace {
// The goal reached: the nearest to end of the goals handed to OMPL (goal_ids); fallback when
// none is nearer than infinity.
std::size_t nearest_goal(std::span<const JointVector> goals, const std::vector<std::size_t>& goal_ids,
                         const JointVector& end, std::size_t fallback) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t nearest = fallback;
  for (const std::size_t id : goal_ids) {
    const double d = (goals[id] - end).norm();
    if (d < best) {
      best = d;
      nearest = id;
    }
  }
  return nearest;
}
}  // namespace

lib::Result<PlanResult> Planner::plan(const JointVector& start, std::span<const JointVector> goals,
                                      const PlanOptions& options) {
  CGRASP_RETURN_IF_ERROR(check_options(options));
  if (goals.empty()) return make_error(ErrorCode::kInvalidArgument, "plan: no goal");
  int joint = 0;
  if (const char* why = joint_problem(start, impl_->limits, joint)) {
    return make_error(std::isfinite(start[joint]) ? ErrorCode::kOutOfRange : ErrorCode::kInvalidArgument,
                      "plan: start joint %d = %g %s", joint, start[joint], why);
  }
  if (!is_valid(start)) return make_error(ErrorCode::kInvalidArgument, "plan: start in collision");

  og::SimpleSetup& ss = *impl_->setup;
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  auto goal_states = std::make_shared<ob::GoalStates>(si);
  std::vector<std::size_t> goal_ids;
  CGRASP_RETURN_IF_ERROR(collect_goals(goals, *goal_states, goal_ids));

  ss.clear();  // frees the previous query's tree
  for (const ob::PlannerPtr& racer : impl_->racers) racer->clear();
  impl_->space->reset_peak();
  const Impl::Counts before = impl_->counts();
  if (options.try_direct) {
    if (std::optional<PlanResult> direct = plan_direct(start, goals, goal_ids)) return std::move(*direct);
  }

  ob::ScopedState<> s(impl_->space);
  from_joints(start, s.get());
  ss.setStartState(s);
  if (goal_states->getStateCount() == 1) {
    // One goal as a GoalState: some planners (pSBL) take no other goal type.
    auto single = std::make_shared<ob::GoalState>(si);
    single->setState(goal_states->getState(0));
    ss.setGoal(single);
  } else {
    ss.setGoal(goal_states);
  }

  const std::size_t cap = impl_->config.max_states;
  CountingStateSpace* space = impl_->space.get();
  std::atomic<bool> cap_hit{false};
  const lib::Deadline deadline = lib::Deadline::after(
      std::chrono::duration_cast<lib::Nanoseconds>(std::chrono::duration<double>(options.time_limit_s)));
  const ob::PlannerTerminationCondition ptc([&] {
    if (space->live() > cap) {
      cap_hit.store(true, std::memory_order_relaxed);
      return true;
    }
    return deadline.expired();
  });
  const lib::TimePoint t0 = lib::SteadyClock::now();
  int restarts = 0;
  const ob::PlannerStatus status = !impl_->racers.empty() ? solve_racing(ptc)
                                   : options.restart_after_s > 0.0
                                       ? solve_restarting(ptc, options.restart_after_s, restarts)
                                       : ss.solve(ptc);
  PlanResult result;
  result.restarts = restarts;
  result.plan_time_s = std::chrono::duration<double>(lib::SteadyClock::now() - t0).count();
  result.peak_states = space->peak();
  if (ob::PlannerStatus::StatusType(status) != ob::PlannerStatus::EXACT_SOLUTION) {
    return solve_error(status, impl_->planner_name, ss, cap_hit.load(), cap, deadline.expired(), result.plan_time_s,
                       options.time_limit_s, goal_ids.size());
  }

  og::PathGeometric& path = ss.getSolutionPath();
  result.raw_path = joints_of(path);
  result.raw_length_rad = path_length_rad(result.raw_path);
  const Impl::Counts searched = impl_->counts();
  const std::size_t search_checks =
      searched.checks - before.checks + searched.stretch - before.stretch + searched.segment - before.segment;
  if (options.simplify && path.getStateCount() > 2) {
    const lib::TimePoint s0 = lib::SteadyClock::now();
    result.simplify_fell_back = simplify_path(si, path, result.raw_path, options);
    result.simplify_time_s = std::chrono::duration<double>(lib::SteadyClock::now() - s0).count();
  }
  result.path = joints_of(path);
  result.length_rad = path_length_rad(result.path);
  impl_->fill_counts(before, result);
  result.simplify_checks = result.validity_checks - search_checks;

  result.goal_index = nearest_goal(goals, goal_ids, result.path.back(), result.goal_index);
  return result;
}

}  // namespace cgrasp::motion
