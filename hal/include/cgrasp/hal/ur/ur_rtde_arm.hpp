// UrRtdeArm: the Arm backend for Universal Robots controllers over RTDE (protocol v2).
//
// configure(): TCP to robot_address:rtde_port, negotiate version 2, read the controller
//   version, set up the output recipe (timestamp, actual_q, actual_qd, target_q, robot_mode,
//   safety_mode, runtime_state, output_int_register_0, actual_TCP_pose) at frequency_hz and the input recipe
//   (input_double_register_0..5, input_int_register_0..1), start, wait for the first sample.
// activate(): seeds the targets with the measured position, sends the servo program
//   (ur/servo_program.hpp) to robot_address:script_port and waits until it echoes the
//   keepalive sequence.
// read() / write(): one per control period (see Arm). A target is checked by the
//   JointLimitGuard before it is packed; the TargetWatchdog holds, then stops.
// Connection loss: EOF / reset at once, or a read() that finds no new data package when the
//   last one was decoded more than (connection_timeout_cycles - 1/2) periods ago, i.e. that
//   many read()s in a row on the control grid found none -> kError (kUnavailable).
//   Recovery: configure() reconnects.
// Protective / emergency / safeguard stop and faults read from safety_mode -> kError with
//   kDeviceFault; safety() tells which.
// Both sides agree: each sample's actual_TCP_pose is compared with this backend's forward
//   kinematics of its actual_q (ur_kinematics.hpp: dh, then tcp_in_flange);
//   tcp_disagreement_m() is the distance. Above tcp_check_tolerance_m -> kError with
//   kDeviceFault (a robot whose kinematics, calibration or TCP the configuration does not
//   describe is not driven); 0 turns the check off.
//
// Real-time safety: read() and write() use buffers sized in the constructor, make no heap
// allocation, never block (non-blocking socket, one recv / one send) and never log; the other
// members may block for their configured timeouts.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "cgrasp/hal/arm.hpp"
#include "cgrasp/hal/ur/rtde_protocol.hpp"
#include "cgrasp/hal/ur/servo_program.hpp"
#include "cgrasp/hal/ur/tcp_socket.hpp"
#include "cgrasp/hal/ur/ur_kinematics.hpp"
#include "cgrasp/lib/counters.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/lib/time.hpp"

namespace cgrasp::hal::ur {

struct UrRtdeConfig {
  std::string robot_address = "127.0.0.1";  // dotted IPv4 of the UR controller
  std::uint16_t rtde_port = kRtdeDefaultPort;
  std::uint16_t script_port = 30002;  // secondary interface: accepts URScript text
  double frequency_hz = 500.0;        // control and RTDE output rate: 500 e-Series, 125 CB3
  JointLimits limits = JointLimits::ur5();
  WatchdogConfig watchdog;
  int connection_timeout_cycles = 2;  // control periods without a new sample -> kError
  ServoProgramParams servo;           // period_s is set from frequency_hz
  lib::Nanoseconds connect_timeout = std::chrono::seconds(1);
  lib::Nanoseconds reply_timeout = std::chrono::seconds(1);  // each setup request
  lib::Nanoseconds program_start_timeout = std::chrono::seconds(2);
  UrDhTable dh = UrDhTable::ur5();
  lib::Vector6 tcp_in_flange = lib::Vector6::Zero();  // the TCP set on the robot, as a pose vector in E
  // A factory calibration moves the real TCP by up to a few mm from the nominal table.
  double tcp_check_tolerance_m = 0.005;
};

// kInvalidArgument naming the bad setting.
[[nodiscard]] lib::Status validate(const UrRtdeConfig& config) noexcept;

struct UrRtdeCounters {
  std::uint64_t samples = 0;         // data packages decoded
  std::uint64_t targets_sent = 0;    // input packages from write()
  std::uint64_t limit_refusals = 0;  // targets refused by the limit guard
  std::uint64_t watchdog_holds = 0;  // cycles the watchdog repeated the last target
  std::uint64_t watchdog_stops = 0;
  std::uint64_t missed_samples = 0;  // read()s that found no new data package
  std::uint64_t text_messages = 0;   // 'M' packages from the controller
  std::uint64_t unexpected_packages = 0;
  std::uint64_t connection_losses = 0;
  double max_tcp_disagreement_m = 0.0;  // over the samples since configure()
};

class UrRtdeArm final : public Arm {
 public:
  explicit UrRtdeArm(UrRtdeConfig config);
  ~UrRtdeArm() override;

  [[nodiscard]] lib::Status configure() override;
  [[nodiscard]] lib::Status activate() override;
  [[nodiscard]] lib::Status deactivate() override;
  [[nodiscard]] lib::Status read(JointState& state) noexcept override;
  [[nodiscard]] lib::Status write(const JointTarget& target) noexcept override;

  [[nodiscard]] LifecycleState state() const noexcept override { return state_; }
  [[nodiscard]] ArmSafety safety() const noexcept override { return sample_.safety; }
  [[nodiscard]] lib::Status last_error() const noexcept override { return last_error_; }
  [[nodiscard]] const JointLimits& limits() const noexcept override { return config_.limits; }
  [[nodiscard]] double period_s() const noexcept override { return 1.0 / config_.frequency_hz; }
  [[nodiscard]] std::string_view name() const noexcept override { return "ur_rtde"; }

  // Closes the RTDE connection -> kUnconfigured. When connected, sends 'P' first and waits up
  // to kPauseReplyTimeout for its reply.
  static constexpr lib::Nanoseconds kPauseReplyTimeout = std::chrono::milliseconds(100);
  void disconnect() noexcept;

  [[nodiscard]] const UrRtdeConfig& config() const noexcept { return config_; }
  [[nodiscard]] const ControllerVersion& controller_version() const noexcept { return version_; }
  [[nodiscard]] const UrRtdeCounters& counters() const noexcept { return counters_; }
  // The latest controller text message ('M'), truncated to 255 bytes.
  [[nodiscard]] std::string_view last_text_message() const noexcept {
    return {text_message_.data(), text_message_length_};
  }
  // The raw status fields of the latest sample.
  [[nodiscard]] std::int32_t robot_mode() const noexcept { return robot_mode_; }
  [[nodiscard]] std::int32_t safety_mode() const noexcept { return safety_mode_; }
  [[nodiscard]] std::uint32_t runtime_state() const noexcept { return runtime_state_; }
  // The latest sample's actual_TCP_pose (pose vector in B) and its distance from the forward
  // kinematics of its actual_q.
  [[nodiscard]] const lib::Vector6& tcp_pose() const noexcept { return tcp_pose_; }
  [[nodiscard]] double tcp_disagreement_m() const noexcept { return tcp_disagreement_m_; }

  // The exact output and input variable lists this backend requests (for docs and tests).
  static constexpr std::string_view kOutputNames =
      "timestamp,actual_q,actual_qd,target_q,robot_mode,safety_mode,runtime_state,output_int_register_0,actual_TCP_"
      "pose";
  static constexpr std::string_view kInputNames =
      "input_double_register_0,input_double_register_1,input_double_register_2,input_double_register_3,"
      "input_double_register_4,input_double_register_5,input_int_register_0,input_int_register_1";

 private:
  lib::Status fail(lib::Status status) noexcept;
  // Set-up path: sends one package, waits up to `timeout` for the reply of that type and
  // returns its payload (copied into reply_).
  lib::Result<std::span<const std::uint8_t>> request(std::size_t package_bytes, PackageType reply_type,
                                                     lib::Nanoseconds timeout);
  lib::Status setup_recipe(PackageType type, std::size_t package_bytes, std::string_view names,
                           std::span<const DataType> expected, RecipeSetup& recipe);
  lib::Status pump() noexcept;  // receives and decodes what arrived
  lib::Status handle_package(const Package& p) noexcept;
  lib::Status send_command(std::int32_t command, const lib::Vector6& q_rad) noexcept;
  lib::Status wait_for(bool (*done)(const UrRtdeArm&), lib::Nanoseconds timeout, bool keep_alive);

  UrRtdeConfig config_;
  LifecycleState state_ = LifecycleState::kUnconfigured;
  lib::Status last_error_;
  UniqueFd socket_;
  ControllerVersion version_;
  RecipeSetup output_recipe_;
  RecipeSetup input_recipe_;
  JointLimitGuard guard_;
  TargetWatchdog watchdog_;

  std::unique_ptr<std::uint8_t[]> rx_;  // kRtdeMaxPackageBytes * 2, sized at construction
  std::size_t rx_bytes_ = 0;
  std::array<std::uint8_t, 256> tx_{};
  std::array<std::uint8_t, 1024> reply_{};
  std::array<char, 4096> script_{};

  JointState sample_;
  std::uint64_t sample_at_last_read_ = 0;
  int cycles_without_sample_ = 0;
  std::int32_t robot_mode_ = 0;
  std::int32_t safety_mode_ = 0;
  std::uint32_t runtime_state_ = 0;
  lib::Vector6 tcp_pose_ = lib::Vector6::Zero();
  double tcp_disagreement_m_ = 0.0;
  lib::Isometry3 X_E_tcp_ = lib::Isometry3::Identity();
  std::int32_t echo_ = 0;
  std::int32_t sequence_ = 0;
  std::int32_t first_sequence_ = 0;
  lib::Vector6 held_q_ = lib::Vector6::Zero();
  UrRtdeCounters counters_;
  std::array<char, 256> text_message_{};
  std::size_t text_message_length_ = 0;
};

}  // namespace cgrasp::hal::ur
