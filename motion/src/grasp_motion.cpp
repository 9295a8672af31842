#include "cgrasp/motion/grasp_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace cgrasp::motion {
namespace {

using lib::ErrorCode;
using lib::make_error;
using lib::Status;

// How one view checks states and segments and says why no IK solution of a pose is valid.
struct ViewOps {
  std::function<bool(const JointVector&)> valid;
  std::function<bool(const JointVector&, const JointVector&)> segment_free;
  // Why none of solutions[0, n) of the `what` pose is valid (called when none is).
  std::function<Status(const IkSolutions& solutions, int n, const char* what)> explain;
  // What meets what at the first invalid state of the segment a-b ("" when none is known).
  std::function<std::string(const JointVector& a, const JointVector& b)> segment_contact;
};

// kNoSolution with the verdict counts (map, collision objects, self) over the n solutions and, for one that meets the
// map (preferred) or else the first, its body and what it meets there.
Status explain_with_checker(const GraspCheckView& view, const IkSolutions& solutions, int n, const char* what) {
  int against_map = 0, against_objects = 0, self = 0, shown = -1;
  CheckResult shown_why;
  for (int i = 0; i < n; ++i) {
    const CheckResult why = view.checker->check(solutions[static_cast<std::size_t>(i)]);
    if (why.free()) return Status::ok_status();
    if (why.verdict == StateVerdict::kOctree) ++against_map;
    if (why.verdict == StateVerdict::kStaticObstacle) ++against_objects;
    if (why.verdict == StateVerdict::kSelfCollision) ++self;
    if (shown < 0 || (why.verdict == StateVerdict::kOctree && shown_why.verdict != StateVerdict::kOctree)) {
      shown = i;
      shown_why = why;
    }
  }
  const CollisionModel& model = view.checker->model();
  const std::string attached =
      shown_why.attached >= 0
          ? "attached '" + view.checker->attached(static_cast<std::size_t>(shown_why.attached)).object.name + "'"
          : std::string();
  const char* body = shown_why.attached >= 0 ? attached.c_str()
                     : shown_why.body >= 0   ? model.bodies[static_cast<std::size_t>(shown_why.body)].name.c_str()
                                             : "-";
  std::string contact;
  if (view.describe_contact && shown_why.verdict == StateVerdict::kOctree && shown_why.body >= 0 &&
      shown_why.attached < 0) {
    contact = ": " + view.describe_contact(solutions[static_cast<std::size_t>(shown)], shown_why);
  }
  if (shown_why.verdict == StateVerdict::kStaticObstacle && shown_why.other >= 0) {
    contact = " '" + view.checker->object(static_cast<std::size_t>(shown_why.other)).name + "'";
  }
  if (shown_why.verdict == StateVerdict::kOctree && shown_why.attached >= 0 &&
      !view.checker->attached_octree_name().empty()) {
    contact = " (" + view.checker->attached_octree_name() + ")";
  }
  return make_error(ErrorCode::kNoSolution,
                    "%s: all %d IK solutions invalid (%d map, %d objects, %d self; e.g. %s %s%s)", what, n, against_map,
                    against_objects, self, body, to_string(shown_why.verdict), contact.c_str());
}

// The nearest of candidates to q within max_jump (max-norm) that accept(candidate) takes,
// nullptr when none; accept is asked only of candidates nearer than the best so far.
template <typename Accept>
const JointVector* nearest_on_branch(std::span<const JointVector> candidates, const JointVector& q, double max_jump,
                                     Accept accept) {
  const JointVector* best = nullptr;
  double best_d = max_jump;
  for (const JointVector& c : candidates) {
    const double d = (c - q).cwiseAbs().maxCoeff();
    if (d <= best_d && accept(c)) {
      best_d = d;
      best = &c;
    }
  }
  return best;
}

// The lift solutions within max_jump of the grasp state q (max-norm), nearest first.
std::vector<JointVector> lift_goals_on_branch(std::span<const JointVector> lift_q, const JointVector& q,
                                              double max_jump) {
  std::vector<JointVector> goals;
  for (const JointVector& l : lift_q) {
    if ((l - q).cwiseAbs().maxCoeff() <= max_jump) goals.push_back(l);
  }
  std::sort(goals.begin(), goals.end(), [&q](const JointVector& x, const JointVector& y) {
    return (x - q).cwiseAbs().maxCoeff() < (y - q).cwiseAbs().maxCoeff();
  });
  return goals;
}

// The goals one pre-grasp distance gives, or why it gives none.
struct DistanceOutcome {
  std::vector<GraspGoal> goals;
  Status why;
};

DistanceOutcome goals_at(const RobotModel& robot, const ViewOps& transit, const ViewOps& approach_view,
                         const ViewOps& lift_view, const JointVector& start, const lib::Isometry3& X_WT,
                         const GraspApproach& a, std::span<const JointVector> grasp_q,
                         std::span<const JointVector> lift_q, double distance_m) {
  DistanceOutcome out;
  const lib::Isometry3 X_BW = robot.X_WB().inverse();
  const lib::Isometry3 X_WT_pre = X_WT * Eigen::Translation3d(0, 0, -distance_m);
  IkSolutions pre_q;
  const int n_pre = robot.inverse_kinematics(X_BW * X_WT_pre, pre_q, start);
  if (n_pre == 0) {
    out.why =
        make_error(ErrorCode::kNoSolution, "grasp: pre-grasp %.3f m back unreachable (no IK solution)", distance_m);
    return out;
  }
  const bool lifting = a.lift_height_m > 0.0;
  std::vector<GraspGoal> planned;  // branches whose straight lift is blocked (plan_blocked_lift)
  int pre_free = 0, no_branch = 0, approach_hits = 0, deviating = 0, no_lift = 0;
  std::string lift_contact;  // of the first branch without a free lift: what its nearest lift meets
  for (int i = 0; i < n_pre; ++i) {
    const JointVector& p = pre_q[static_cast<std::size_t>(i)];
    if (!transit.valid(p)) continue;
    ++pre_free;
    const JointVector* g =
        nearest_on_branch(grasp_q, p, a.max_branch_jump_rad, [](const JointVector&) { return true; });
    if (g == nullptr) {
      ++no_branch;
      continue;
    }
    if (!approach_view.segment_free(p, *g)) {
      ++approach_hits;
      continue;
    }
    const double deviation = approach_deviation_m(robot, p, *g);
    if (deviation > a.max_approach_deviation_m) {
      ++deviating;
      continue;
    }
    // The lift on the same branch: the nearest lift solution with a free straight segment.
    const JointVector* l = g;
    if (lifting) {
      l = nearest_on_branch(lift_q, *g, a.max_branch_jump_rad,
                            [&](const JointVector& q) { return lift_view.segment_free(*g, q); });
      if (l == nullptr) {
        const JointVector* nearest =
            nearest_on_branch(lift_q, *g, a.max_branch_jump_rad, [](const JointVector&) { return true; });
        std::string contact;
        if (nearest != nullptr && lift_view.segment_contact) contact = lift_view.segment_contact(*g, *nearest);
        if (no_lift++ == 0) lift_contact = contact;
        if (a.plan_blocked_lift && nearest != nullptr) {
          planned.push_back(GraspGoal{p, *g, *nearest, deviation,
                                      lift_goals_on_branch(lift_q, *g, a.max_branch_jump_rad), std::move(contact)});
        }
        continue;
      }
    }
    out.goals.push_back(GraspGoal{p, *g, *l, deviation, {}, {}});
  }
  // Straight lifts first: a planned lift only where no branch of this distance has one.
  if (out.goals.empty()) out.goals = std::move(planned);
  if (!out.goals.empty()) return out;
  if (pre_free == 0) {
    char what[48];
    std::snprintf(what, sizeof what, "%.3f m pre-grasp", distance_m);
    out.why = transit.explain(pre_q, n_pre, what);
    return out;
  }
  if (!lift_contact.empty()) lift_contact = ": " + lift_contact;
  out.why = make_error(ErrorCode::kNoSolution,
                       "grasp: %.3f m pre-grasp: %d free IK solutions, none with a free straight approach%s "
                       "(%d other branch, %d approach collides, %d approach bends, %d no free lift%s)",
                       distance_m, pre_free, lifting ? " and lift" : "", no_branch, approach_hits, deviating, no_lift,
                       lift_contact.c_str());
  return out;
}

lib::Result<GraspGoals> find_goals(const RobotModel& robot, const ViewOps& transit, const ViewOps& approach_view,
                                   const ViewOps& lift_view, const JointVector& start, const lib::Isometry3& X_WT,
                                   const GraspApproach& a) {
  if (!X_WT.matrix().allFinite()) return make_error(ErrorCode::kInvalidArgument, "grasp: pose is not finite");
  CGRASP_RETURN_IF_ERROR(lib::rigid_transform_from_matrix(X_WT.matrix()).status());
  if (a.pre_grasp_distances_m.empty()) {
    return make_error(ErrorCode::kInvalidArgument, "grasp: at least one pre-grasp distance is needed");
  }
  for (double d : a.pre_grasp_distances_m) {
    if (!(d >= 0.0) || !std::isfinite(d)) {
      return make_error(ErrorCode::kInvalidArgument, "grasp: pre-grasp distance %g m must be >= 0", d);
    }
  }
  if (!(a.lift_height_m >= 0.0) || !std::isfinite(a.lift_height_m)) {
    return make_error(ErrorCode::kInvalidArgument, "grasp: lift height %g m must be >= 0", a.lift_height_m);
  }
  if (!(a.max_approach_deviation_m >= 0.0) || !(a.max_branch_jump_rad >= 0.0)) {
    return make_error(ErrorCode::kInvalidArgument, "grasp: approach deviation and branch jump must be >= 0");
  }
  const lib::Isometry3 X_BW = robot.X_WB().inverse();
  IkSolutions grasp_all;
  const int n_grasp = robot.inverse_kinematics(X_BW * X_WT, grasp_all, start);
  if (n_grasp == 0) {
    return make_error(ErrorCode::kNoSolution, "grasp pose unreachable: no IK solution within the joint limits");
  }
  std::vector<JointVector> grasp_q;
  for (int i = 0; i < n_grasp; ++i) {
    const JointVector& q = grasp_all[static_cast<std::size_t>(i)];
    if (approach_view.valid(q)) grasp_q.push_back(q);
  }
  if (grasp_q.empty()) return approach_view.explain(grasp_all, n_grasp, "grasp");
  std::vector<JointVector> lift_q;
  if (a.lift_height_m > 0.0) {
    // The lift's end states are the lift view's (which holds what the hand carries); with none
    // valid the failure says what meets what.
    IkSolutions lift_all;
    const lib::Isometry3 X_WT_lift = Eigen::Translation3d(0, 0, a.lift_height_m) * X_WT;
    const int n_lift = robot.inverse_kinematics(X_BW * X_WT_lift, lift_all, start);
    if (n_lift == 0) {
      return make_error(ErrorCode::kNoSolution, "grasp: lift pose %.3f m up unreachable (no IK solution)",
                        a.lift_height_m);
    }
    for (int i = 0; i < n_lift; ++i) {
      const JointVector& q = lift_all[static_cast<std::size_t>(i)];
      if (lift_view.valid(q)) lift_q.push_back(q);
    }
    if (lift_q.empty()) return lift_view.explain(lift_all, n_lift, "lift");
  }

  Status first_why;
  for (double distance_m : a.pre_grasp_distances_m) {
    DistanceOutcome at =
        goals_at(robot, transit, approach_view, lift_view, start, X_WT, a, grasp_q, lift_q, distance_m);
    if (!at.goals.empty()) return GraspGoals{std::move(at.goals), distance_m};
    if (first_why.ok()) first_why = at.why;
  }
  return first_why;
}

ViewOps checker_ops(const GraspCheckView& v, double segment_step_m) {
  ViewOps o;
  const CollisionChecker* checker = v.checker;
  o.valid = [checker](const JointVector& q) { return checker->is_valid(q); };
  o.segment_free = [checker, segment_step_m](const JointVector& a, const JointVector& b) {
    return segment_free(*checker, a, b, segment_step_m);
  };
  o.explain = [&v](const IkSolutions& s, int n, const char* what) { return explain_with_checker(v, s, n, what); };
  o.segment_contact = [checker, segment_step_m](const JointVector& a, const JointVector& b) {
    const int n = std::max(1, static_cast<int>(std::ceil(checker->displacement_bound_m(a, b) / segment_step_m)));
    for (int i = 0; i <= n; ++i) {
      const CheckResult why = checker->check(a + (b - a) * (static_cast<double>(i) / n));
      if (!why.free()) return describe(*checker, why);
    }
    return std::string();
  };
  return o;
}

Status check_views(const GraspMotionViews& views) {
  if (views.transit.checker == nullptr || views.approach.checker == nullptr) {
    return make_error(ErrorCode::kInvalidArgument, "grasp: both views need a collision checker");
  }
  if (!(views.segment_step_m > 0.0) || !std::isfinite(views.segment_step_m)) {
    return make_error(ErrorCode::kInvalidArgument, "grasp: segment step %g m must be > 0", views.segment_step_m);
  }
  return Status::ok_status();
}

}  // namespace

double approach_deviation_m(const RobotModel& robot, const JointVector& a, const JointVector& b) {
  const lib::Vector3 pa = robot.forward_kinematics(a).translation();
  const lib::Vector3 pb = robot.forward_kinematics(b).translation();
  const lib::Vector3 d = pb - pa;
  const double len2 = d.squaredNorm();
  double worst = 0.0;
  constexpr int kSamples = 16;
  for (int i = 1; i < kSamples; ++i) {
    const lib::Vector3 p = robot.forward_kinematics(a + (b - a) * (static_cast<double>(i) / kSamples)).translation();
    const double s = len2 > 0 ? std::clamp((p - pa).dot(d) / len2, 0.0, 1.0) : 0.0;
    worst = std::max(worst, (p - (pa + s * d)).norm());
  }
  return worst;
}

bool segment_free(const CollisionChecker& checker, const JointVector& a, const JointVector& b, double step_m) noexcept {
  const int n = std::max(1, static_cast<int>(std::ceil(checker.displacement_bound_m(a, b) / step_m)));
  for (int i = 0; i <= n; ++i) {
    if (!checker.is_valid(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

lib::Result<GraspMotion> plan_to_grasp_goals(Planner& planner, const GraspGoals& goals, const JointVector& start,
                                             const PlanOptions& options) {
  if (goals.goals.empty()) return make_error(ErrorCode::kInvalidArgument, "grasp: no goal to plan to");
  std::vector<JointVector> pre;
  pre.reserve(goals.goals.size());
  for (const GraspGoal& g : goals.goals) pre.push_back(g.pre_grasp);
  CGRASP_ASSIGN_OR_RETURN(PlanResult plan, planner.plan(start, pre, options));
  const GraspGoal& chosen = goals.goals[plan.goal_index];
  GraspMotion out;
  out.pre_grasp = chosen.pre_grasp;
  out.grasp = chosen.grasp;
  out.lift = chosen.lift;
  out.pre_grasp_distance_m = goals.pre_grasp_distance_m;
  out.approach_deviation_m = chosen.approach_deviation_m;
  out.path = plan.path;
  out.path.push_back(chosen.grasp);
  out.transit = std::move(plan);
  out.lift_goals = chosen.lift_goals;
  out.straight_lift_contact = chosen.straight_lift_contact;
  return out;
}

lib::Result<PlanResult> plan_lift(Planner& lift_planner, const GraspMotion& motion, const PlanOptions& options) {
  if (motion.lift_goals.empty()) {
    return make_error(ErrorCode::kInvalidArgument, "lift: no lift goals to plan to (the straight lift is free)");
  }
  auto lift = lift_planner.plan(motion.grasp, motion.lift_goals, options);
  if (lift.ok()) return lift;
  const lib::Status& why = lift.status();
  return make_error(why.code(), "lift: the straight lift collides (%s) and the planner found no way around: %.*s",
                    motion.straight_lift_contact.empty() ? "-" : motion.straight_lift_contact.c_str(),
                    static_cast<int>(why.message().size()), why.message().data());
}

lib::Result<GraspMotion> plan_to_grasp(Planner& planner, const RobotModel& robot, const JointVector& start,
                                       const lib::Isometry3& X_WT, const GraspApproach& approach,
                                       const PlanOptions& options) {
  ViewOps view;
  view.valid = [&planner](const JointVector& q) { return planner.is_valid(q); };
  view.segment_free = [&planner](const JointVector& a, const JointVector& b) { return planner.check_motion(a, b); };
  view.explain = [](const IkSolutions&, int n, const char* what) {
    return make_error(ErrorCode::kInvalidArgument, "grasp: %s in collision for all %d IK solutions", what, n);
  };
  CGRASP_ASSIGN_OR_RETURN(GraspGoals goals, find_goals(robot, view, view, view, start, X_WT, approach));
  return plan_to_grasp_goals(planner, goals, start, options);
}

lib::Result<GraspGoals> find_grasp_goals(const RobotModel& robot, const GraspMotionViews& views,
                                         const JointVector& start, const lib::Isometry3& X_WT,
                                         const GraspApproach& approach) {
  CGRASP_RETURN_IF_ERROR(check_views(views));
  const GraspCheckView& lift = views.lift.checker != nullptr ? views.lift : views.approach;
  return find_goals(robot, checker_ops(views.transit, views.segment_step_m),
                    checker_ops(views.approach, views.segment_step_m), checker_ops(lift, views.segment_step_m), start,
                    X_WT, approach);
}

lib::Result<GraspMotion> plan_to_grasp(Planner& planner, const RobotModel& robot, const GraspMotionViews& views,
                                       const JointVector& start, const lib::Isometry3& X_WT,
                                       const GraspApproach& approach, const PlanOptions& options) {
  CGRASP_ASSIGN_OR_RETURN(GraspGoals goals, find_grasp_goals(robot, views, start, X_WT, approach));
  return plan_to_grasp_goals(planner, goals, start, options);
}

}  // namespace cgrasp::motion
