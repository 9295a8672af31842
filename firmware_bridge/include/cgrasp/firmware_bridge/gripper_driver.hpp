// GripperDriver: the controller side of the gripper's CANopen protocol, a hal::Gripper over
// any hal::can::CanBus. A non-blocking, self-resetting state machine stepped by
// process(elapsed_us) (CANopenNode style: the receive path only copies frames into mailboxes
// and flags them; process() does the work):
//
//   resetting --boot-up--> configuring --SDO list done--> starting --heartbeat 0x05-->
//   enabling --statusword "operation enabled"--> ready
//
//  - resetting: NMT reset communication to the node, wait for its boot-up (resent every
//    boot_timeout_us; fault kNotResponding after the first timeout, still retrying);
//  - configuring: expedited SDO (timeout and retry). First CiA 302-2's boot-up check: 0x1000
//    must be a CiA 402 device (low word 0x0192) and equal expected_identity.device_type, and
//    0x1018:1 vendor id, :2 product code, :3 revision and :4 serial must equal
//    expected_identity's (an expected 0 is not checked; :4 is not read then). A mismatch or
//    an abort of these reads is re-read identity_retries times fault_retry_us apart (no NMT
//    reset), then latched: phase refused, fault kWrongDevice, boot_error() naming the object,
//    the value read and the value expected; only deactivate() and activate() leave it. Then
//    read the stroke 0x2005, write heartbeat time 0x1017, mode 0x6060 = 1, speed 0x6081 and
//    force limit 0x2001; an abort or timeout is fault kProtocolError, retried;
//  - starting: NMT start, wait for heartbeat state operational;
//  - enabling: CiA 402 controlword sequence on RPDO1 from the statusword on TPDO1: shutdown
//    0x06, switch on 0x07, enable operation 0x0F; in fault, fault reset (bit 7 edge 0 -> 1);
//  - ready: commands. move/open/close write the target (and, for close, the force limit by
//    SDO first) and raise "new set-point" (controlword bit 4); the node's set-point
//    acknowledge (statusword bit 12) confirms the command, target reached (bit 10) ends it.
//    A set-point not acknowledged within command_timeout_us is resent, then kCommandRejected.
//
// Faults, each leaving a defined state: heartbeat consumer timeout (kHeartbeatLost, within
// heartbeat_timeout_us <= 3 heartbeat periods) and an unexpected boot-up -> resetting;
// statusword fault / EMCY (kDeviceFault) -> enabling with fault reset when auto_recover;
// bus-off (kBusOff) -> silent until the controller restarts, then resetting. Every recovery
// back to ready counts in status().recoveries; the command in progress is not resumed.
//
// Real-time safety: no heap after construction; process() and the commands never block.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "cgrasp/firmware_bridge/canopen.hpp"
#include "cgrasp/firmware_bridge/cia402.hpp"
#include "cgrasp/firmware_bridge/gripper_protocol.hpp"
#include "cgrasp/firmware_bridge/sdo_client.hpp"
#include "cgrasp/hal/can/can_bus.hpp"
#include "cgrasp/hal/gripper.hpp"

namespace cgrasp::firmware_bridge {

struct GripperDriverConfig {
  std::uint8_t node_id = gripper::kDefaultNodeId;
  std::uint16_t heartbeat_ms = gripper::kDefaultHeartbeatMs;  // written to the node's 0x1017
  std::uint32_t heartbeat_timeout_us = 0;                     // consumer time; 0 = 2.5 heartbeat periods
  std::uint32_t boot_timeout_us = 500'000;
  std::uint32_t state_timeout_us = 200'000;    // NMT start / each CiA 402 step, then resent
  std::uint32_t command_timeout_us = 100'000;  // set-point acknowledge, then resent
  std::uint8_t command_retries = 3;
  std::uint32_t fault_retry_us = 500'000;  // pause before a recovery attempt
  // Whom the driver expects on node_id (defaults: this repository's firmware node, its serial
  // not checked). The Lacquey Fetch adapter (fetch_gripper.hpp) speaks raw PWM frames, not
  // CANopen, and has no identity objects to check.
  gripper::Identity expected_identity{gripper::kDeviceTypeValue, gripper::kVendorId, gripper::kProductCode,
                                      gripper::kRevision, 0};
  std::uint8_t identity_retries = 2;
  SdoClientConfig sdo{};
  double speed_mps = 0.05;
  double default_force_n = 20.0;
  double max_force_n = 100.0;
  bool auto_recover = true;
};

enum class DriverPhase : std::uint8_t {
  kInactive,
  kResetting,
  kConfiguring,
  kStarting,
  kEnabling,
  kReady,
  kBusOff,
  kRefused
};
[[nodiscard]] std::string_view to_string(DriverPhase phase) noexcept;

struct GripperDriverCounters {
  std::uint32_t frames_received = 0;
  std::uint32_t heartbeats = 0;
  std::uint32_t heartbeat_losses = 0;
  std::uint32_t unexpected_boot_ups = 0;
  std::uint32_t emcy_received = 0;
  std::uint32_t emcy_overruns = 0;
  std::uint32_t sdo_aborts = 0;
  std::uint32_t sdo_timeouts = 0;
  std::uint32_t set_point_retries = 0;
  std::uint32_t malformed_frames = 0;
  std::uint32_t bus_off_events = 0;
  std::uint32_t send_failures = 0;
  std::uint32_t fault_resets = 0;
  std::uint32_t identity_mismatches = 0;  // boot-up checks that failed (each attempt)
};

class GripperDriver final : public hal::Gripper {
 public:
  // The driver configures and activates `bus` itself (filters for its node's COB-IDs, all
  // error frames). Precondition: bus outlives the driver.
  GripperDriver(hal::can::CanBus& bus, const GripperDriverConfig& config) noexcept;

  lib::Status configure() override;
  lib::Status activate() override;
  lib::Status deactivate() override;
  [[nodiscard]] hal::LifecycleState state() const noexcept override { return lifecycle_; }

  lib::Status open() noexcept override;
  lib::Status close(double force_n) noexcept override;
  lib::Status move(double width_m) noexcept override;
  lib::Status process(std::uint32_t elapsed_us) noexcept override;
  [[nodiscard]] hal::GripperStatus status() const noexcept override { return status_; }

  // A user SDO transfer (only in ready, while the driver's own SDO is idle); its outcome in
  // user_sdo_state() / user_sdo_value() / user_sdo_abort().
  lib::Status start_user_upload(std::uint16_t index, std::uint8_t sub) noexcept;
  lib::Status start_user_download(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                  std::uint8_t size) noexcept;
  [[nodiscard]] SdoClient::State user_sdo_state() const noexcept { return user_sdo_state_; }
  [[nodiscard]] std::uint32_t user_sdo_value() const noexcept { return user_sdo_value_; }
  [[nodiscard]] std::uint32_t user_sdo_abort() const noexcept { return user_sdo_abort_; }

  [[nodiscard]] DriverPhase phase() const noexcept { return phase_; }
  // Why the boot-up check refused the node (phase refused), e.g. "gripper node 16: 0x1018:2
  // product code 0x00001234, expected 0x43475250"; ok otherwise.
  [[nodiscard]] const lib::Status& boot_error() const noexcept { return boot_error_; }
  [[nodiscard]] cia402::DriveState drive_state() const noexcept { return drive_state_; }
  [[nodiscard]] canopen::NmtState node_nmt_state() const noexcept { return node_nmt_; }
  [[nodiscard]] const GripperDriverCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] double max_width_m() const noexcept { return max_width_m_; }
  [[nodiscard]] const hal::can::CanBus& bus() const noexcept { return bus_; }

 private:
  enum class Command : std::uint8_t { kNone, kForceSdo, kSetPoint, kRunning };
  struct Mailbox {
    hal::can::CanFrame frame{};
    bool full = false;
  };
  static constexpr std::size_t kEmcyQueue = 4;

  void on_frame(const hal::can::CanFrame& frame) noexcept;
  lib::Status drain_bus() noexcept;
  // True while the controller is bus-off (nothing else runs this cycle).
  bool track_bus_off() noexcept;
  void check_heartbeat_timeout() noexcept;
  void step_phase() noexcept;
  void step_resetting() noexcept;
  void step_starting() noexcept;
  void step_ready() noexcept;
  void enter(DriverPhase phase) noexcept;
  void raise_fault(hal::GripperFault reason) noexcept;
  void send(const hal::can::CanFrame& frame) noexcept;
  void send_controlword(std::uint16_t controlword) noexcept;
  void handle_heartbeat() noexcept;
  void handle_pdos() noexcept;
  void handle_emcy() noexcept;
  void step_configuring() noexcept;
  // Compares one boot-up read with expected_identity; false (and the refusal handled) on a mismatch.
  bool check_identity(std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept;
  void refuse(const lib::Status& reason) noexcept;
  void step_enabling() noexcept;
  void step_command() noexcept;
  lib::Status request(std::int32_t target_um, std::uint16_t force_cn) noexcept;

  hal::can::CanBus& bus_;
  GripperDriverConfig config_;
  SdoClient sdo_;
  hal::LifecycleState lifecycle_ = hal::LifecycleState::kUnconfigured;
  DriverPhase phase_ = DriverPhase::kInactive;
  hal::GripperStatus status_{};
  GripperDriverCounters counters_{};

  Mailbox heartbeat_box_, tpdo1_box_, tpdo2_box_;
  bool boot_up_flag_ = false;
  std::array<hal::can::CanFrame, kEmcyQueue> emcy_queue_{};
  std::size_t emcy_count_ = 0;

  std::uint64_t now_us_ = 0;
  std::uint64_t phase_since_us_ = 0;
  std::uint64_t last_heartbeat_us_ = 0;
  bool heartbeat_seen_ = false;
  bool tpdo1_seen_ = false;
  canopen::NmtState node_nmt_ = canopen::NmtState::kBootUp;
  cia402::DriveState drive_state_ = cia402::DriveState::kUnknown;
  std::uint16_t statusword_ = 0;
  std::int32_t position_um_ = 0;
  std::uint16_t last_controlword_ = 0;
  std::uint64_t last_controlword_us_ = 0;
  bool resend_controlword_ = true;
  std::size_t config_step_ = 0;
  bool config_step_started_ = false;
  double max_width_m_ = 0.0;
  bool recovering_ = false;
  std::uint8_t identity_attempts_ = 0;
  bool heartbeat_configured_ = false;
  lib::Status boot_error_;
  std::uint64_t retry_after_us_ = 0;

  Command command_ = Command::kNone;
  std::int32_t target_um_ = 0;
  std::uint16_t force_cn_ = 0;
  std::uint16_t node_force_cn_ = 0;  // the limit the node holds
  std::uint8_t command_tries_ = 0;
  std::uint64_t command_since_us_ = 0;
  bool queued_ = false;
  std::int32_t queued_target_um_ = 0;
  std::uint16_t queued_force_cn_ = 0;

  bool user_sdo_active_ = false;
  SdoClient::State user_sdo_state_ = SdoClient::State::kIdle;
  std::uint32_t user_sdo_value_ = 0;
  std::uint32_t user_sdo_abort_ = 0;
};

// CAN_RAW options the driver needs for node_id: EMCY, TPDO1, TPDO2, SDO response, heartbeat,
// and every error frame.
[[nodiscard]] hal::can::CanBusOptions driver_bus_options(std::uint8_t node_id) noexcept;

}  // namespace cgrasp::firmware_bridge
