// A model of an under-actuated finger pair driven by one DC motor through a non-backdrivable
// gear, as in tendon-driven hands like the Lacquey Fetch: the fingers move at a commanded
// speed until they reach the target or touch the object; on contact they stall at the
// object's width while the motor current rises toward the current limit (first order, time
// constant stall_tau_s), and grip force follows the current above the no-load current.
//
// Units: metres, seconds, amperes, newtons. The object is a rigid body of width
// object_width_m centred between the fingers (0 = no object).
// Real-time safety: plain arithmetic, no allocation.
#pragma once

namespace cgrasp::firmware_bridge::firmware {

struct FingerModelParams {
  double max_width_m = 0.085;       // fully open
  double default_speed_mps = 0.05;  // finger opening rate
  double no_load_current_a = 0.25;  // current while moving freely
  double force_per_amp_n = 25.0;    // grip force per ampere above no-load
  double stall_tau_s = 0.03;        // current rise time constant at stall
  double position_tolerance_m = 0.0002;
  double detect_ratio = 0.9;  // object detected when force >= ratio * limit at stall
};

class FingerModel {
 public:
  explicit FingerModel(const FingerModelParams& params = {}) noexcept;

  // The object between the fingers (0 = none); may change at any time (e.g. a test).
  void set_object_width(double width_m) noexcept { object_width_m_ = width_m; }
  // Starts moving toward target_m (clamped to [0, max]) at speed_mps with the grip force
  // limited to force_limit_n.
  void command(double target_m, double speed_mps, double force_limit_n) noexcept;
  // Motor off (drive not enabled): no current, no force; the gear holds the fingers.
  void disable() noexcept;
  void step(double dt_s) noexcept;

  [[nodiscard]] double width_m() const noexcept { return width_m_; }
  [[nodiscard]] double current_a() const noexcept { return current_a_; }
  [[nodiscard]] double force_n() const noexcept { return force_n_; }
  [[nodiscard]] bool stalled() const noexcept { return stalled_; }
  [[nodiscard]] bool object_detected() const noexcept { return detected_; }
  // Target reached, or stopped on an object with the force built up.
  [[nodiscard]] bool motion_done() const noexcept { return done_; }
  [[nodiscard]] const FingerModelParams& params() const noexcept { return params_; }

 private:
  FingerModelParams params_;
  double object_width_m_ = 0.0;
  double width_m_;
  double target_m_;
  double speed_mps_;
  double force_limit_n_ = 0.0;
  double current_a_ = 0.0;
  double force_n_ = 0.0;
  bool enabled_ = false;
  bool stalled_ = false;
  bool detected_ = false;
  bool done_ = true;
};

}  // namespace cgrasp::firmware_bridge::firmware
