#include "cgrasp/firmware_bridge/firmware/finger_model.hpp"

#include <algorithm>
#include <cmath>

namespace cgrasp::firmware_bridge::firmware {

FingerModel::FingerModel(const FingerModelParams& params) noexcept
    : params_(params),
      width_m_(params.max_width_m),
      target_m_(params.max_width_m),
      speed_mps_(params.default_speed_mps) {}

void FingerModel::command(double target_m, double speed_mps, double force_limit_n) noexcept {
  target_m_ = std::clamp(target_m, 0.0, params_.max_width_m);
  speed_mps_ = speed_mps > 0.0 ? speed_mps : params_.default_speed_mps;
  force_limit_n_ = std::max(0.0, force_limit_n);
  enabled_ = true;
  done_ = false;
  stalled_ = false;
  detected_ = false;
}

void FingerModel::disable() noexcept {
  enabled_ = false;
  current_a_ = 0.0;
  force_n_ = 0.0;
  stalled_ = false;
  detected_ = false;
}

void FingerModel::step(double dt_s) noexcept {
  if (!enabled_ || dt_s <= 0.0) return;
  const double contact_m = object_width_m_;
  const double error_m = target_m_ - width_m_;
  if (!stalled_ && std::abs(error_m) <= params_.position_tolerance_m) {
    width_m_ = target_m_;
    current_a_ = 0.0;  // holding: the gear carries the load
    force_n_ = 0.0;
    done_ = true;
    return;
  }
  if (!stalled_) {
    const double step_m = std::min(std::abs(error_m), speed_mps_ * dt_s);
    double next = width_m_ + (error_m > 0 ? step_m : -step_m);
    // Closing onto the object: the fingers stop at its width and stall there.
    if (error_m < 0 && contact_m > 0.0 && width_m_ >= contact_m && next <= contact_m) {
      next = contact_m;
      stalled_ = true;
    }
    width_m_ = next;
    current_a_ = stalled_ ? current_a_ : params_.no_load_current_a;
  }
  if (stalled_) {
    // Opening again (a new command) clears the stall in command(); here the current builds up.
    const double limit_a = params_.no_load_current_a + force_limit_n_ / params_.force_per_amp_n;
    current_a_ += (limit_a - current_a_) * std::min(1.0, dt_s / params_.stall_tau_s);
    force_n_ = std::max(0.0, (current_a_ - params_.no_load_current_a) * params_.force_per_amp_n);
    detected_ = force_n_ >= params_.detect_ratio * force_limit_n_ && force_limit_n_ > 0.0;
    done_ = detected_;
  } else {
    force_n_ = 0.0;
  }
}

}  // namespace cgrasp::firmware_bridge::firmware
