#include "cgrasp/motion/mbm_benchmark.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "cgrasp/lib/cpu_time.hpp"
#include "cgrasp/lib/time.hpp"

namespace cgrasp::motion {
namespace {

// "start: in self-collision (forearm - wrist_2)", "goal: against a collision object (wrist_3 -
// Cube_2)", for the first of start and goal that is not free; objects are named from the
// checker that found them (null: not named).
std::string describe(const CollisionModel& model, const CheckResult& start, const CheckResult& goal,
                     const CollisionChecker* objects = nullptr) {
  const CheckResult& bad = !start.free() ? start : goal;
  std::string out = std::string(!start.free() ? "start: " : "goal: ") + to_string(bad.verdict);
  const auto name = [&model](int body) { return model.bodies[static_cast<std::size_t>(body)].name; };
  if (bad.body >= 0 && static_cast<std::size_t>(bad.body) < model.bodies.size()) {
    out += " (" + name(bad.body);
    if (bad.verdict == StateVerdict::kSelfCollision && bad.other >= 0 &&
        static_cast<std::size_t>(bad.other) < model.bodies.size()) {
      out += " - " + name(bad.other);
    } else if (bad.verdict == StateVerdict::kStaticObstacle && objects != nullptr && bad.other >= 0 &&
               static_cast<std::size_t>(bad.other) < objects->static_obstacle_count()) {
      out += " - " + objects->object(static_cast<std::size_t>(bad.other)).name;
    }
    out += ")";
  }
  return out;
}

}  // namespace

lib::Result<CollisionChecker> exact_checker(const RobotModel& robot, const CollisionModel& model,
                                            const MbmScene& scene) {
  CGRASP_ASSIGN_OR_RETURN(CollisionChecker checker, CollisionChecker::create(robot, model, OctreeObstacles{}));
  for (const ScenePrimitive& p : scene.primitives) CGRASP_RETURN_IF_ERROR(checker.add_object(to_collision_object(p)));
  return checker;
}

CollisionModel with_open_fingers(const CollisionModel& model, double pad_m) {
  const int fingers = model.find("fingers");
  if (fingers < 0) return model;
  const CollisionBody block = model.bodies[static_cast<std::size_t>(fingers)];
  if (block.shape != CollisionBody::Shape::kBox || block.size_m.x() <= 2.0 * pad_m) return model;
  CollisionModel out = model;
  CollisionBody& left = out.bodies[static_cast<std::size_t>(fingers)];
  left.name = "finger_left";
  left.size_m.x() = pad_m;
  const lib::Vector3 offset = block.X_LS.linear().col(0) * (0.5 * (block.size_m.x() - pad_m));
  left.X_LS.translation() = block.X_LS.translation() + offset;
  CollisionBody right = block;
  right.name = "finger_right";
  right.size_m.x() = pad_m;
  right.X_LS.translation() = block.X_LS.translation() - offset;
  out.bodies.push_back(right);
  const int right_index = static_cast<int>(out.bodies.size()) - 1;
  for (const auto& [a, b] : model.self_pairs) {
    if (a == fingers) out.self_pairs.emplace_back(std::min(b, right_index), std::max(b, right_index));
    if (b == fingers) out.self_pairs.emplace_back(std::min(a, right_index), std::max(a, right_index));
  }
  return out;
}

lib::Result<std::unique_ptr<MbmRunner>> MbmRunner::create(const RobotModel& robot, const CollisionModel& model,
                                                          const MbmRunConfig& config) {
  std::unique_ptr<MbmRunner> runner(
      new MbmRunner(robot, config.open_fingers ? with_open_fingers(model) : model, config));
  MbmRunner* self = runner.get();
  PlannerConfig planner_config = config.planner;
  const bool range_given = std::any_of(planner_config.params.begin(), planner_config.params.end(),
                                       [](const auto& p) { return p.first == "range"; });
  if (planner_config.planner == "RRTConnect" && !range_given && config.rrtconnect_range_rad > 0.0) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", config.rrtconnect_range_rad);
    planner_config.params.emplace_back("range", text);
  }
  const bool takes_flat = planner_config.planner == "BiTRRT" || planner_config.planner == "RRTConnect";
  if (takes_flat && config.flat_nearest_neighbors && planner_config.nearest_neighbors == NearestNeighbors::kGnat) {
    planner_config.nearest_neighbors = NearestNeighbors::kFlat;
  }
  if (config.sweep_steps || config.margin_checks) {
    // The sweep radii depend on the robot and its bodies only, not on the scene.
    CGRASP_ASSIGN_OR_RETURN(CollisionChecker bare, CollisionChecker::create(robot, runner->model_, OctreeObstacles{}));
    planner_config.sweep_radius_m = bare.sweep_radius_m();
  }
  const bool batch_segments = config.batch_segments && !config.voxel && !config.margin_checks;
  if (batch_segments) {
    planner_config.segment_free = [self](const JointVector& a, const JointVector& b, int steps,
                                         std::size_t* states_checked) {
      if (!self->plain_fcl_) return self->current_batch_->segment_free(a, b, steps, states_checked);
      for (int i = steps; i >= 1; --i) {
        ++*states_checked;
        if (!self->current_->is_valid_plain_fcl(segment_step(a, b, i, steps))) return false;
      }
      return true;
    };
  } else if (config.free_stretches && !config.margin_checks) {
    // The plain FCL baseline has no distance bounds: each state certifies only itself.
    planner_config.free_stretch = [self](const JointVector& q, const JointVector& delta, double cap, double floor) {
      if (self->plain_fcl_) return self->current_->is_valid_plain_fcl(q) ? 0.0 : -1.0;
      return self->current_->free_stretch(q, delta, cap, floor);
    };
  }
  if (config.margin_checks) {
    planner_config.margin.max_margin_m = config.max_margin_m;
    planner_config.margin.free_within = [self](const JointVector& q, const JointVector& reach_rad) {
      return !self->plain_fcl_ && self->current_->is_free_within(q, reach_rad);
    };
  }
  CGRASP_ASSIGN_OR_RETURN(runner->planner_, Planner::create(
                                                robot.limits(),
                                                [self](const JointVector& q) {
                                                  return self->plain_fcl_ ? self->current_->is_valid_plain_fcl(q)
                                                                          : self->current_->is_valid(q);
                                                },
                                                planner_config));
  return runner;
}

lib::Result<MbmOutcome> MbmRunner::run(const MbmProblem& problem) { return run_with(problem, false); }
lib::Result<MbmOutcome> MbmRunner::run_plain_fcl(const MbmProblem& problem) { return run_with(problem, true); }

lib::Result<MbmOutcome> MbmRunner::run_with(const MbmProblem& problem, bool plain_fcl) {
  MbmOutcome out;
  out.name = problem.name;
  const lib::TimePoint t0 = lib::SteadyClock::now();
  std::unique_ptr<PlanningScene> scene;
  std::optional<CollisionChecker> objects;
  std::optional<BatchCollisionChecker> batch;
  if (config_.voxel) {
    CGRASP_ASSIGN_OR_RETURN(scene, PlanningScene::create(robot_, model_, problem.scene.primitives, config_.scene));
  } else {
    CGRASP_ASSIGN_OR_RETURN(CollisionChecker c, exact_checker(robot_, model_, problem.scene));
    objects.emplace(std::move(c));
    if (config_.batch_segments && !config_.margin_checks) {
      std::vector<CollisionObject> scene_objects;
      for (const ScenePrimitive& p : problem.scene.primitives) scene_objects.push_back(to_collision_object(p));
      CGRASP_ASSIGN_OR_RETURN(BatchCollisionChecker b, BatchCollisionChecker::create(robot_, model_, scene_objects));
      batch.emplace(std::move(b));
    }
  }
  out.scene_build_s = std::chrono::duration<double>(lib::SteadyClock::now() - t0).count();
  const CollisionChecker& checker = config_.voxel ? scene->checker() : *objects;
  const CheckResult start = checker.check(problem.request.start_rad);
  const CheckResult goal = checker.check(problem.request.goal_rad);
  if (!config_.voxel && (!start.free() || !goal.free())) {
    out.invalid_reason = describe(model_, start, goal, &checker);
    out.invalid_exact = true;
    return out;
  }
  if (!start.free() || !goal.free()) {
    out.invalid_reason = describe(model_, start, goal);
    // The same states against the primitives themselves: separates what the voxels' growth
    // blocks from what the robot model blocks.
    CGRASP_ASSIGN_OR_RETURN(CollisionChecker exact, exact_checker(robot_, model_, problem.scene));
    const CheckResult exact_start = exact.check(problem.request.start_rad);
    const CheckResult exact_goal = exact.check(problem.request.goal_rad);
    out.invalid_exact = !exact_start.free() || !exact_goal.free();
    out.invalid_reason += out.invalid_exact ? "; exact primitives: " + describe(model_, exact_start, exact_goal, &exact)
                                            : "; free against the exact primitives (voxel growth)";
    return out;
  }
  out.valid = true;
  current_ = &checker;
  current_batch_ = batch ? &*batch : nullptr;
  plain_fcl_ = plain_fcl;
  // The CPU of every thread: racing searches (PlannerConfig::parallel_searches) run on their own.
  const double cpu0_ms = lib::process_cpu_ms();
  const lib::TimePoint w0 = lib::SteadyClock::now();
  auto result = planner_->plan(problem.request.start_rad, problem.request.goal_rad, config_.plan);
  out.call_wall_s = std::chrono::duration<double>(lib::SteadyClock::now() - w0).count();
  out.call_cpu_s = 1e-3 * (lib::process_cpu_ms() - cpu0_ms);
  current_ = nullptr;
  current_batch_ = nullptr;
  if (!result.ok()) {
    out.status = result.status();
    return out;
  }
  out.plan_time_s = result->plan_time_s;
  out.simplify_time_s = result->simplify_time_s;
  out.length_rad = result->length_rad;
  out.checks = result->validity_checks;
  out.simplify_checks = result->simplify_checks;
  out.peak_states = result->peak_states;
  out.waypoints = result->path.size();
  out.path = std::move(result->path);
  out.direct = result->direct;
  return out;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p * static_cast<double>(values.size()));
  const auto index = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size()))) - 1;
  return values[index];
}

MbmSummary summarize(const std::vector<MbmOutcome>& outcomes) {
  MbmSummary s;
  s.problems = outcomes.size();
  std::vector<double> plan_ms;
  std::vector<double> total_ms;
  std::vector<double> call_wall_ms;
  std::vector<double> call_cpu_ms;
  std::vector<double> checks;
  std::vector<double> simplify_checks;
  std::vector<double> length;
  for (const MbmOutcome& o : outcomes) {
    if (!o.valid) continue;
    ++s.valid;
    if (!o.status.ok()) continue;
    ++s.solved;
    plan_ms.push_back(o.plan_time_s * 1e3);
    total_ms.push_back((o.plan_time_s + o.simplify_time_s) * 1e3);
    call_wall_ms.push_back(o.call_wall_s * 1e3);
    call_cpu_ms.push_back(o.call_cpu_s * 1e3);
    checks.push_back(double(o.checks));
    simplify_checks.push_back(double(o.simplify_checks));
    length.push_back(o.length_rad);
  }
  s.call_wall_median_ms = percentile(call_wall_ms, 0.5);
  s.call_cpu_median_ms = percentile(call_cpu_ms, 0.5);
  s.call_cpu_p95_ms = percentile(call_cpu_ms, 0.95);
  s.checks_median = percentile(checks, 0.5);
  s.simplify_checks_median = percentile(simplify_checks, 0.5);
  s.length_median_rad = percentile(length, 0.5);
  s.plan_median_ms = percentile(plan_ms, 0.5);
  s.plan_p95_ms = percentile(plan_ms, 0.95);
  s.total_median_ms = percentile(total_ms, 0.5);
  s.total_p95_ms = percentile(total_ms, 0.95);
  return s;
}

}  // namespace cgrasp::motion
