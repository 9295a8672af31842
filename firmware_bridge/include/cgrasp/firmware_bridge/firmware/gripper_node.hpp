// GripperNode: the gripper's CANopen firmware (CiA 301 slave + CiA 402 drive in profile
// position mode) driving a FingerModel, written as it would run on the gripper's MCU: static
// object dictionary, fixed mailboxes, no heap, no exceptions, no OS calls (all I/O through
// FirmwarePort), stepped by process(elapsed_us) from the main loop.
//
// Receive path (CANopenNode style): on_frame() runs in the CAN receive interrupt; it only
// copies the frame into the mailbox of its service (NMT, SDO request, RPDO1) and sets a flag;
// process() does the protocol work. A mailbox that is still full when the next frame comes
// counts an overrun (the SDO request is dropped, the RPDO replaced: latest value wins).
//
// Behaviour (docs/gripper-can-protocol.md): boot-up message on start(); NMT start / stop /
// pre-operational / reset node / reset communication; heartbeat producer (0x1017); expedited
// SDO server with CiA 301 abort codes (SDO frames whose DLC is not 8 are ignored and counted);
// RPDO1 (controlword, target) only in operational, EMCY 0x8210 when shorter than its mapping
// and 0x8220 when longer (then the first 6 bytes are used); TPDO1/TPDO2 on change and by
// event timer; EMCY on drive faults and 0x0000 after a fault reset.
#pragma once

#include <array>
#include <cstdint>

#include "cgrasp/firmware_bridge/canopen.hpp"
#include "cgrasp/firmware_bridge/cia402.hpp"
#include "cgrasp/firmware_bridge/firmware/finger_model.hpp"
#include "cgrasp/firmware_bridge/firmware/object_dictionary.hpp"
#include "cgrasp/firmware_bridge/firmware/port.hpp"

namespace cgrasp::firmware_bridge::firmware {

struct GripperNodeConfig {
  std::uint8_t node_id = gripper::kDefaultNodeId;  // 1..127
  FingerModelParams model{};
  // 0x1000 and 0x1018:1..4 as the node reports them. Set vendor_id to the integrator's
  // CiA-assigned id (0 is none); the driver's expected_identity must match.
  gripper::Identity identity = gripper::kFirmwareIdentity;
};

struct GripperNodeCounters {
  std::uint32_t frames_received = 0;
  std::uint32_t frames_ignored = 0;  // not addressed to this node
  std::uint32_t mailbox_overruns = 0;
  std::uint32_t sdo_requests = 0;
  std::uint32_t sdo_aborts_sent = 0;
  std::uint32_t sdo_malformed = 0;  // DLC != 8: ignored
  std::uint32_t rpdo_received = 0;
  std::uint32_t rpdo_length_errors = 0;
  std::uint32_t emcy_sent = 0;
  std::uint32_t transmit_failures = 0;
  std::uint32_t boot_ups = 0;
};

class GripperNode {
 public:
  GripperNode(const GripperNodeConfig& config, FirmwarePort& port) noexcept;

  // Power-on: resets the application and communication, sends the boot-up message and
  // enters pre-operational.
  void start() noexcept;
  // Receive interrupt: copy and flag only.
  void on_frame(const hal::can::CanFrame& frame) noexcept;
  // Main loop step.
  void process(std::uint32_t elapsed_us) noexcept;

  // A hardware fault (over-current, encoder loss...) raised by the plant or a test, with its
  // EMCY code; it persists until clear_fault(), then a fault reset recovers the drive.
  void inject_fault(std::uint16_t emcy_code) noexcept;
  void clear_fault() noexcept { fault_active_ = false; }

  [[nodiscard]] FingerModel& model() noexcept { return model_; }
  [[nodiscard]] canopen::NmtState nmt_state() const noexcept { return nmt_state_; }
  [[nodiscard]] cia402::DriveState drive_state() const noexcept { return drive_state_; }
  [[nodiscard]] const ObjectValues& objects() const noexcept { return values_; }
  [[nodiscard]] const GripperNodeCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] std::uint8_t node_id() const noexcept { return node_id_; }

 private:
  struct Mailbox {
    hal::can::CanFrame frame{};
    volatile bool full = false;
  };

  void reset_communication() noexcept;
  void reset_application() noexcept;
  void send(const hal::can::CanFrame& frame) noexcept;
  void send_emcy(std::uint16_t code, std::uint8_t error_register) noexcept;
  void handle_nmt(const hal::can::CanFrame& frame) noexcept;
  void handle_sdo(const hal::can::CanFrame& frame) noexcept;
  void handle_rpdo(const hal::can::CanFrame& frame) noexcept;
  void after_write(std::uint16_t index) noexcept;
  void step_drive(double dt_s) noexcept;
  void update_objects() noexcept;
  void produce(std::uint32_t elapsed_us) noexcept;

  const std::uint8_t node_id_;
  FirmwarePort& port_;
  FingerModel model_;
  ObjectValues values_{};
  GripperNodeCounters counters_{};
  Mailbox nmt_box_, sdo_box_, rpdo_box_;

  canopen::NmtState nmt_state_ = canopen::NmtState::kBootUp;
  cia402::DriveState drive_state_ = cia402::DriveState::kNotReadyToSwitchOn;
  std::uint16_t evaluated_controlword_ = 0;  // controlword seen by the last evaluation
  bool fault_active_ = false;
  std::uint16_t fault_code_ = 0;
  bool set_point_acknowledged_ = false;
  bool target_clamped_ = false;
  std::uint32_t heartbeat_elapsed_us_ = 0;
  std::uint32_t tpdo1_elapsed_us_ = 0;
  std::uint32_t tpdo2_elapsed_us_ = 0;
  std::uint16_t last_tpdo1_statusword_ = 0xFFFF;
  std::uint8_t last_tpdo2_detected_ = 0xFF;
};

}  // namespace cgrasp::firmware_bridge::firmware
