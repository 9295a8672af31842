#include "cgrasp/pipeline/pick_config.hpp"

#include <cmath>
#include <string>

namespace cgrasp::pipeline {
namespace {
// A stage budget: 1 us to one hour (a Deadline holds it in nanoseconds).
constexpr double kMinBudgetMs = 1e-3;
constexpr double kMaxBudgetMs = 3.6e6;
}  // namespace

lib::Isometry3 PickConfig::default_X_GT() noexcept {
  lib::Isometry3 X = lib::Isometry3::Identity();
  // Columns: x_T = y_G, y_T = -x_G, z_T = z_G (a quarter turn about z).
  X.linear() << 0.0, -1.0, 0.0,  //
      1.0, 0.0, 0.0,             //
      0.0, 0.0, 1.0;
  return X;
}

lib::Status validate(const PickConfig& c) noexcept {
  const StageBudgetsMs& b = c.budgets_ms;
  const double budgets[] = {b.perceive, b.integrate, b.grasp, b.plan,   b.parameterise,
                            b.execute,  b.close,     b.lift,  b.release};
  for (double budget : budgets) {
    if (!(budget > 0.0) || !std::isfinite(budget)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "pick: every stage budget must be > 0 ms (got %g)",
                             budget);
    }
  }
  if (c.pregrasp_distances_m.empty()) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "pick: pregrasp_distances_m needs at least one distance");
  }
  for (double d : c.pregrasp_distances_m) {
    if (!(d > 0.0) || !std::isfinite(d)) {
      return lib::make_error(lib::ErrorCode::kInvalidArgument, "pick: pre-grasp distance %g m must be > 0", d);
    }
  }
  if (!(c.lift_height_m >= 0.0) || !(c.target_margin_m >= 0.0) || !(c.grasp_crop_margin_m >= 0.0) ||
      !std::isfinite(c.grasp_crop_margin_m)) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "pick: distances must be >= 0");
  }
  if (!(c.close_force_n > 0.0)) return lib::Status(lib::ErrorCode::kInvalidArgument, "pick: close_force_n must be > 0");
  if (!(c.velocity_scaling > 0.0 && c.velocity_scaling <= 1.0) ||
      !(c.acceleration_scaling > 0.0 && c.acceleration_scaling <= 1.0)) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "pick: scalings must lie in (0, 1]");
  }
  if (c.gripper_step_us == 0) return lib::Status(lib::ErrorCode::kInvalidArgument, "pick: gripper_step_us must be > 0");
  if (!(c.clearance_cell_m > 0.0) || !std::isfinite(c.clearance_cell_m) || !(c.clearance_margin_m >= 0.0) ||
      !std::isfinite(c.clearance_margin_m)) {
    return lib::Status(lib::ErrorCode::kInvalidArgument,
                       "pick: clearance_cell_m must be > 0 and clearance_margin_m >= 0");
  }
  if (!(c.simplify_time_limit_s >= 0.0)) {
    return lib::Status(lib::ErrorCode::kInvalidArgument, "pick: simplify_time_limit_s must be >= 0");
  }
  return lib::Status::ok_status();
}

lib::Status read_pick_config(lib::ConfigReader& r, PickConfig& c) {
  std::string policy = c.overrun_policy == OverrunPolicy::kAbort ? "abort" : "keep_best_so_far";
  r.section(
       "budgets_ms",
       [&](lib::ConfigReader& s) {
         s.optional_in("perceive", c.budgets_ms.perceive, kMinBudgetMs, kMaxBudgetMs)
             .optional_in("integrate", c.budgets_ms.integrate, kMinBudgetMs, kMaxBudgetMs)
             .optional_in("grasp", c.budgets_ms.grasp, kMinBudgetMs, kMaxBudgetMs)
             .optional_in("plan", c.budgets_ms.plan, kMinBudgetMs, kMaxBudgetMs)
             .optional_in("parameterise", c.budgets_ms.parameterise, kMinBudgetMs, kMaxBudgetMs)
             .optional_in("execute", c.budgets_ms.execute, kMinBudgetMs, kMaxBudgetMs)
             .optional_in("close", c.budgets_ms.close, kMinBudgetMs, kMaxBudgetMs)
             .optional_in("lift", c.budgets_ms.lift, kMinBudgetMs, kMaxBudgetMs)
             .optional_in("release", c.budgets_ms.release, kMinBudgetMs, kMaxBudgetMs);
       },
       false)
      .optional("overrun_policy", policy)
      .check(policy == "abort" || policy == "keep_best_so_far", "overrun_policy", "must be abort or keep_best_so_far")
      .optional_in("pregrasp_distances_m", c.pregrasp_distances_m, 1e-3, 1.0)
      .optional_in("lift_height_m", c.lift_height_m, 0.0, 2.0)
      .optional_in("close_force_n", c.close_force_n, 0.1, 1000.0)
      .optional_in("target_margin_m", c.target_margin_m, 0.0, 1.0)
      .optional("target_shadow", c.target_shadow)
      .optional("attach_target", c.attach_target)
      .optional("held_object_contacts", c.held_object_contacts)
      .check(!r.has("held_object_contacts") || !c.held_object_contacts.empty(), "held_object_contacts",
             "must name at least one body (leave the key out for the bodies on the tool link)")
      .optional("release_after_lift", c.release_after_lift)
      .optional("grasp_crop_to_workspace", c.grasp_crop_to_workspace)
      .optional_in("grasp_crop_margin_m", c.grasp_crop_margin_m, 0.0, 1.0)
      .optional_in("simplify_time_limit_s", c.simplify_time_limit_s, 0.0, 60.0)
      .optional("free_stretches", c.free_stretches)
      .optional_in("clearance_cell_m", c.clearance_cell_m, 1e-3, 1.0)
      .optional_in("clearance_margin_m", c.clearance_margin_m, 0.0, 1.0)
      .optional_in("velocity_scaling", c.velocity_scaling, 1e-3, 1.0)
      .optional_in("acceleration_scaling", c.acceleration_scaling, 1e-3, 1.0)
      .optional_in("gripper_step_us", c.gripper_step_us, 100u, 1'000'000u);
  c.overrun_policy = policy == "abort" ? OverrunPolicy::kAbort : OverrunPolicy::kKeepBestSoFar;
  CGRASP_RETURN_IF_ERROR(r.finish());
  const lib::Status valid = validate(c);
  if (!valid.ok()) {
    return lib::make_error(lib::ErrorCode::kInvalidArgument, "%s: %.*s", r.source().c_str(),
                           static_cast<int>(valid.message().size()), valid.message().data());
  }
  return lib::Status::ok_status();
}

}  // namespace cgrasp::pipeline
