// Arm: the interface every 6-joint arm backend implements (UR over RTDE in ur/), after
// ros2_control's hardware components: a small non-copyable device with a lifecycle and a
// cyclic read() / write() pair, plus the two safety pieces every backend shares:
//   JointLimitGuard  refuses a target beyond the joint position, velocity or acceleration
//                    limits before anything leaves the process (never clamps silently);
//   TargetWatchdog   counts cycles without a fresh target: hold the last target, then stop.
//
// Units: joint angles rad, velocities rad/s, accelerations rad/s^2, times s. Joint order is
// the UR order: base, shoulder, elbow, wrist 1, wrist 2, wrist 3.
// Lifecycle (hal/lifecycle.hpp): constructed kUnconfigured; configure() connects and sizes
// buffers -> kInactive; activate() starts motion control -> kActive; deactivate() stops the
// arm -> kInactive; any failure (connection loss, protective or emergency stop, watchdog
// stop) -> kError with last_error() saying why, until configure() again.
// Real-time safety: read(), write(), JointLimitGuard and TargetWatchdog make no heap
// allocation and do not block; configure/activate/deactivate may block and allocate.
#pragma once

#include <cstdint>
#include <string_view>

#include "cgrasp/hal/lifecycle.hpp"
#include "cgrasp/lib/frames.hpp"
#include "cgrasp/lib/joint_limits.hpp"
#include "cgrasp/lib/status.hpp"

namespace cgrasp::hal {

inline constexpr int kArmJoints = 6;

// What the robot's safety system says; protective and emergency stops are never hidden:
// read() returns kDeviceFault and the arm goes to kError while they last.
enum class ArmSafety : std::uint8_t {
  kNormal,
  kReduced,
  kProtectiveStop,  // a collision or limit violation stopped the arm; clear it at the robot
  kSafeguardStop,   // a safeguard input stopped the arm
  kEmergencyStop,   // e-stop pressed (robot or system)
  kFault,           // violation or fault: the robot needs a restart
  kUnknown,         // no data (not connected)
};
[[nodiscard]] std::string_view to_string(ArmSafety s) noexcept;

// The joint limits are lib's (lib/joint_limits.hpp), the same type as a robot description's
// (motion/robot_model.hpp): a cell sets its arm's guard from its description by assignment.
using lib::JointLimits;

// One cycle's joint state as read from the arm (all in the robot's joint space).
struct JointState {
  lib::Vector6 q_rad = lib::Vector6::Zero();         // measured positions
  lib::Vector6 qd_rad_s = lib::Vector6::Zero();      // measured velocities
  lib::Vector6 q_target_rad = lib::Vector6::Zero();  // what the robot's controller tracks
  double robot_time_s = 0.0;                         // the controller's clock at this sample
  std::int64_t received_ns = 0;                      // steady clock when this sample arrived here
  std::uint64_t sample = 0;                          // counts samples since configure(); unchanged = no news
  ArmSafety safety = ArmSafety::kUnknown;
  bool program_running = false;  // the motion program on the robot is consuming targets
};

// One cycle's command: joint positions to reach one control period from now.
struct JointTarget {
  lib::Vector6 q_rad = lib::Vector6::Zero();
};

// Refuses targets beyond the limits. Velocity and acceleration are the finite differences
// of successive accepted targets at the control period: v_k = (q_k - q_{k-1}) / dt,
// a_k = (v_k - v_{k-1}) / dt. reset(q) seeds it (at activate(), from the measured position,
// with zero velocity); check() does not change state, accept() records a target sent.
class JointLimitGuard {
 public:
  JointLimitGuard() = default;
  JointLimitGuard(const JointLimits& limits, double period_s) noexcept : limits_(limits), period_s_(period_s) {}

  void reset(const lib::Vector6& q_rad) noexcept;
  // kOutOfRange naming the joint, the quantity, the value and the limit; kInvalidArgument
  // for a non-finite target; kFailedPrecondition before reset().
  [[nodiscard]] lib::Status check(const lib::Vector6& q_rad) const noexcept;
  void accept(const lib::Vector6& q_rad) noexcept;
  // The next target of a stop from the last accepted one: each joint's velocity reduced
  // toward zero by at most its acceleration limit for one period (what a hold sends, so a
  // missed cycle never asks for an impossible halt).
  [[nodiscard]] lib::Vector6 braking_target() const noexcept;
  [[nodiscard]] const lib::Vector6& last_q_rad() const noexcept { return last_q_; }
  [[nodiscard]] const JointLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] double period_s() const noexcept { return period_s_; }

 private:
  JointLimits limits_;
  double period_s_ = 0.002;
  lib::Vector6 last_q_ = lib::Vector6::Zero();
  lib::Vector6 last_v_ = lib::Vector6::Zero();
  bool seeded_ = false;
};

// Counted in read() calls since the last accepted write(): 1 in a healthy loop (read, write,
// read, ...), 2 once a cycle went by without a target.
struct WatchdogConfig {
  int hold_after_cycles = 2;   // from this count: repeat the last target (the arm holds)
  int stop_after_cycles = 25;  // from this count: stop the arm (50 ms at 500 Hz) -> kError
};

// Counts control cycles since the last fresh target. Call fed() when write() accepted one and
// tick() once per cycle (in read()); the verdict says what the backend must send.
class TargetWatchdog {
 public:
  enum class Verdict : std::uint8_t { kFresh, kHold, kStop };
  TargetWatchdog() = default;
  explicit TargetWatchdog(const WatchdogConfig& config) noexcept : config_(config) {}
  void fed() noexcept { cycles_since_fed_ = 0; }
  Verdict tick() noexcept;
  [[nodiscard]] int cycles_since_fed() const noexcept { return cycles_since_fed_; }
  [[nodiscard]] const WatchdogConfig& config() const noexcept { return config_; }

 private:
  WatchdogConfig config_;
  int cycles_since_fed_ = 0;
};

class Arm {
 public:
  Arm() = default;
  Arm(const Arm&) = delete;
  Arm& operator=(const Arm&) = delete;
  virtual ~Arm() = default;

  // Connects and negotiates (may block for the configured connect timeout); from
  // kUnconfigured or kError (this is the recovery after a connection loss) -> kInactive.
  [[nodiscard]] virtual lib::Status configure() = 0;
  // Starts the motion program holding the measured position -> kActive. Refused unless
  // kInactive with safety kNormal or kReduced.
  [[nodiscard]] virtual lib::Status activate() = 0;
  // Stops the arm (decelerating within the limits) and the motion program -> kInactive.
  [[nodiscard]] virtual lib::Status deactivate() = 0;

  // Once per control cycle: takes in what arrived, runs the watchdog, checks connection
  // freshness (no sample for the configured number of periods -> kError). Fills state
  // with the latest sample. Errors: kUnavailable (connection lost), kDeviceFault (protective
  // or emergency stop), kTimeout (watchdog stop). Non-blocking, allocation-free.
  [[nodiscard]] virtual lib::Status read(JointState& state) noexcept = 0;
  // Once per control cycle, after read(): a target one period ahead. Checked against the
  // limits first; a refused target sends nothing and returns kOutOfRange (the arm keeps
  // holding the last accepted target). Requires kActive. Non-blocking, allocation-free.
  [[nodiscard]] virtual lib::Status write(const JointTarget& target) noexcept = 0;

  [[nodiscard]] virtual LifecycleState state() const noexcept = 0;
  [[nodiscard]] virtual ArmSafety safety() const noexcept = 0;
  // Why the arm last failed (ok while it has not).
  [[nodiscard]] virtual lib::Status last_error() const noexcept = 0;
  [[nodiscard]] virtual const JointLimits& limits() const noexcept = 0;
  // The control period the arm expects read()/write() at, s.
  [[nodiscard]] virtual double period_s() const noexcept = 0;
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
};

}  // namespace cgrasp::hal
