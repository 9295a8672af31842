#include "cgrasp/firmware_bridge/firmware/gripper_node.hpp"

#include <algorithm>
#include <cmath>

#include "cgrasp/firmware_bridge/gripper_protocol.hpp"

namespace cgrasp::firmware_bridge::firmware {

using canopen::NmtState;
using cia402::DriveState;
using hal::can::CanFrame;
namespace od = gripper::od;
namespace sw = cia402::statusword;
namespace cw = cia402::controlword;

GripperNode::GripperNode(const GripperNodeConfig& config, FirmwarePort& port) noexcept
    : node_id_(std::clamp(config.node_id, canopen::kMinNodeId, canopen::kMaxNodeId)),
      port_(port),
      model_(config.model) {
  values_.device_type = config.identity.device_type;
  values_.vendor_id = config.identity.vendor_id;
  values_.product_code = config.identity.product_code;
  values_.revision = config.identity.revision;
  values_.serial = config.identity.serial;
}

void GripperNode::send(const CanFrame& frame) noexcept {
  if (!port_.transmit(frame)) ++counters_.transmit_failures;
}

void GripperNode::send_emcy(std::uint16_t code, std::uint8_t error_register) noexcept {
  canopen::Emcy e;
  e.error_code = code;
  e.error_register = error_register;
  send(canopen::encode_emcy(node_id_, e));
  ++counters_.emcy_sent;
}

void GripperNode::reset_communication() noexcept {
  const ObjectValues defaults{};
  values_.heartbeat_ms = defaults.heartbeat_ms;
  values_.tpdo1_event_ms = defaults.tpdo1_event_ms;
  values_.tpdo2_event_ms = defaults.tpdo2_event_ms;
  values_.rpdo1_cob_id = canopen::rpdo_cob_id(1, node_id_);
  values_.tpdo1_cob_id = canopen::tpdo_cob_id(1, node_id_);
  values_.tpdo2_cob_id = canopen::tpdo_cob_id(2, node_id_);
  values_.error_register = 0;
  nmt_box_.full = false;
  sdo_box_.full = false;
  rpdo_box_.full = false;
  heartbeat_elapsed_us_ = tpdo1_elapsed_us_ = tpdo2_elapsed_us_ = 0;
  last_tpdo1_statusword_ = 0xFFFF;
  last_tpdo2_detected_ = 0xFF;
  // Boot-up message, then pre-operational (CiA 301 7.3.2.2.1).
  send(canopen::encode_heartbeat(node_id_, NmtState::kBootUp));
  ++counters_.boot_ups;
  nmt_state_ = NmtState::kPreOperational;
}

void GripperNode::reset_application() noexcept {
  const ObjectValues defaults{};
  values_.controlword = 0;
  values_.modes_of_operation = defaults.modes_of_operation;
  values_.profile_velocity_um_s = static_cast<std::uint32_t>(std::lround(model_.params().default_speed_mps * 1e6));
  values_.force_limit_cn = defaults.force_limit_cn;
  values_.max_width_um = static_cast<std::uint32_t>(std::lround(model_.params().max_width_m * 1e6));
  model_.disable();
  values_.target_position_um = static_cast<std::int32_t>(std::lround(model_.width_m() * 1e6));
  drive_state_ = DriveState::kNotReadyToSwitchOn;
  evaluated_controlword_ = 0;
  set_point_acknowledged_ = false;
  target_clamped_ = false;
  update_objects();
}

void GripperNode::start() noexcept {
  reset_application();
  reset_communication();
}

void GripperNode::inject_fault(std::uint16_t emcy_code) noexcept {
  fault_active_ = true;
  fault_code_ = emcy_code;
}

void GripperNode::on_frame(const CanFrame& frame) noexcept {
  ++counters_.frames_received;
  if (frame.is_error() || frame.is_extended() || frame.is_remote()) {
    ++counters_.frames_ignored;
    return;
  }
  Mailbox* box = nullptr;
  const std::uint32_t id = frame.id();
  if (id == canopen::kNmtCobId)
    box = &nmt_box_;
  else if (id == canopen::sdo_rx_cob_id(node_id_))
    box = &sdo_box_;
  else if (id == canopen::rpdo_cob_id(1, node_id_))
    box = &rpdo_box_;
  if (box == nullptr) {
    ++counters_.frames_ignored;
    return;
  }
  if (box->full) {
    ++counters_.mailbox_overruns;
    if (box == &sdo_box_) return;  // one SDO request at a time: the client will retry
  }
  box->frame = frame;
  box->full = true;
}

void GripperNode::handle_nmt(const CanFrame& frame) noexcept {
  const auto msg = canopen::decode_nmt(frame);
  if (!msg.ok() || (msg->node_id != 0 && msg->node_id != node_id_)) return;
  switch (msg->command) {
    case canopen::NmtCommand::kStart: nmt_state_ = NmtState::kOperational; break;
    case canopen::NmtCommand::kStop: nmt_state_ = NmtState::kStopped; break;
    case canopen::NmtCommand::kEnterPreOperational: nmt_state_ = NmtState::kPreOperational; break;
    case canopen::NmtCommand::kResetNode:
      reset_application();
      reset_communication();
      break;
    case canopen::NmtCommand::kResetCommunication: reset_communication(); break;
  }
}

void GripperNode::after_write(std::uint16_t index) noexcept {
  if (index == od::kHeartbeatTime) heartbeat_elapsed_us_ = 0;
  if (index == od::kForceLimit && drive_state_ == DriveState::kOperationEnabled && !model_.motion_done()) {
    // The new limit applies to the motion under way.
    model_.command(values_.target_position_um * 1e-6, values_.profile_velocity_um_s * 1e-6,
                   values_.force_limit_cn * 0.01);
  }
}

void GripperNode::handle_sdo(const CanFrame& frame) noexcept {
  const auto msg = canopen::decode_sdo(frame, canopen::SdoDirection::kToServer);
  if (!msg.ok()) {
    ++counters_.sdo_malformed;  // wrong DLC: not an SDO request we may answer
    return;
  }
  ++counters_.sdo_requests;
  const std::uint32_t tx = canopen::sdo_tx_cob_id(node_id_);
  std::uint32_t abort_code = 0;
  switch (msg->kind) {
    case canopen::SdoMessage::Kind::kDownloadRequest:
      abort_code = od_write(values_, msg->index, msg->sub_index, msg->value, msg->size);
      if (abort_code == 0) {
        after_write(msg->index);
        send(canopen::encode_sdo_download_response(node_id_, msg->index, msg->sub_index));
      }
      break;
    case canopen::SdoMessage::Kind::kUploadRequest: {
      std::uint32_t value = 0;
      std::uint8_t size = 0;
      abort_code = od_read(values_, msg->index, msg->sub_index, &value, &size);
      if (abort_code == 0) send(canopen::encode_sdo_upload_response(node_id_, msg->index, msg->sub_index, value, size));
      break;
    }
    case canopen::SdoMessage::Kind::kAbort: return;  // expedited only: no transfer to cancel
    default: abort_code = canopen::sdo_abort::kCommandSpecifier; break;
  }
  if (abort_code != 0) {
    send(canopen::encode_sdo_abort(tx, msg->index, msg->sub_index, abort_code));
    ++counters_.sdo_aborts_sent;
  }
}

void GripperNode::handle_rpdo(const CanFrame& frame) noexcept {
  if (nmt_state_ != NmtState::kOperational) return;  // PDOs only in operational
  const auto pdo = gripper::decode_rpdo1(frame);
  if (!pdo.ok()) {
    ++counters_.rpdo_length_errors;
    send_emcy(canopen::emcy_code::kPdoLength,
              static_cast<std::uint8_t>(values_.error_register | canopen::error_register::kCommunication));
    return;
  }
  if (frame.len > gripper::kRpdo1Bytes) {
    ++counters_.rpdo_length_errors;
    send_emcy(canopen::emcy_code::kPdoLengthExceeded,
              static_cast<std::uint8_t>(values_.error_register | canopen::error_register::kCommunication));
  }
  ++counters_.rpdo_received;
  values_.controlword = pdo->controlword;
  values_.target_position_um = pdo->target_position_um;
}

void GripperNode::step_drive(double dt_s) noexcept {
  const DriveState before = drive_state_;
  // Up to three evaluations so "switch on + enable operation" passes through switched on.
  for (int i = 0; i < 3; ++i) {
    const cia402::Command command = cia402::decode_controlword(values_.controlword, evaluated_controlword_);
    evaluated_controlword_ = values_.controlword;
    // The non-backdrivable gear stops the fingers at once: fault reaction and quick stop end
    // in the same evaluation.
    const DriveState next = cia402::next_state(drive_state_, command, fault_active_, /*reaction_done=*/true);
    if (next == drive_state_) break;
    if (next == DriveState::kFaultReactionActive) {
      values_.error_register |= canopen::error_register::kGeneric | canopen::error_register::kCurrent;
      send_emcy(fault_code_, values_.error_register);
    }
    if (drive_state_ == DriveState::kFault && next == DriveState::kSwitchOnDisabled) {
      values_.error_register = 0;
      send_emcy(canopen::emcy_code::kNoError, 0);
    }
    if (next == DriveState::kOperationEnabled) {
      // Enabled: hold the present opening until a set-point arrives.
      model_.command(model_.width_m(), values_.profile_velocity_um_s * 1e-6, values_.force_limit_cn * 0.01);
      values_.target_position_um = static_cast<std::int32_t>(std::lround(model_.width_m() * 1e6));
    }
    drive_state_ = next;
  }
  if (before == DriveState::kOperationEnabled && drive_state_ != DriveState::kOperationEnabled) model_.disable();

  if (drive_state_ == DriveState::kOperationEnabled) {
    const bool new_set_point = (values_.controlword & cw::kNewSetPoint) != 0;
    if (new_set_point && !set_point_acknowledged_) {
      const std::int32_t max_um = static_cast<std::int32_t>(values_.max_width_um);
      const std::int32_t target = std::clamp<std::int32_t>(values_.target_position_um, 0, max_um);
      target_clamped_ = target != values_.target_position_um;
      model_.command(target * 1e-6, values_.profile_velocity_um_s * 1e-6, values_.force_limit_cn * 0.01);
      set_point_acknowledged_ = true;
    } else if (!new_set_point) {
      set_point_acknowledged_ = false;
    }
    model_.step(dt_s);
  } else {
    set_point_acknowledged_ = false;
  }
}

void GripperNode::update_objects() noexcept {
  const std::int32_t width_um = static_cast<std::int32_t>(std::lround(model_.width_m() * 1e6));
  values_.position_actual_um = width_um;
  values_.opening_width_um = static_cast<std::uint32_t>(std::max(0, width_um));
  values_.current_actual_ma = static_cast<std::int16_t>(std::lround(std::min(model_.current_a(), 30.0) * 1000.0));
  values_.force_actual_cn = static_cast<std::uint16_t>(std::lround(std::min(model_.force_n(), 600.0) * 100.0));
  values_.object_detected = model_.object_detected() ? 1 : 0;
  values_.modes_display = values_.modes_of_operation;
  std::uint16_t s = cia402::statusword_state_bits(drive_state_) | sw::kRemote;
  if (drive_state_ == DriveState::kReadyToSwitchOn || drive_state_ == DriveState::kSwitchedOn ||
      drive_state_ == DriveState::kOperationEnabled || drive_state_ == DriveState::kQuickStopActive) {
    s |= sw::kVoltageEnabled;
  }
  if (model_.motion_done()) s |= sw::kTargetReached;
  if (set_point_acknowledged_) s |= sw::kSetPointAcknowledge;
  if (target_clamped_) s |= sw::kInternalLimit;
  if (model_.object_detected()) s |= gripper::kStatuswordObjectDetected;
  values_.statusword = s;
}

void GripperNode::produce(std::uint32_t elapsed_us) noexcept {
  if (values_.heartbeat_ms > 0) {
    heartbeat_elapsed_us_ += elapsed_us;
    if (heartbeat_elapsed_us_ >= values_.heartbeat_ms * 1000U) {
      heartbeat_elapsed_us_ = 0;
      send(canopen::encode_heartbeat(node_id_, nmt_state_));
    }
  }
  if (nmt_state_ != NmtState::kOperational) return;
  tpdo1_elapsed_us_ += elapsed_us;
  tpdo2_elapsed_us_ += elapsed_us;
  const bool timer1 = values_.tpdo1_event_ms > 0 && tpdo1_elapsed_us_ >= values_.tpdo1_event_ms * 1000U;
  if (values_.statusword != last_tpdo1_statusword_ || timer1) {
    send(gripper::encode_tpdo1(node_id_, {values_.statusword, values_.position_actual_um}));
    last_tpdo1_statusword_ = values_.statusword;
    tpdo1_elapsed_us_ = 0;
  }
  const bool timer2 = values_.tpdo2_event_ms > 0 && tpdo2_elapsed_us_ >= values_.tpdo2_event_ms * 1000U;
  if (values_.object_detected != last_tpdo2_detected_ || timer2) {
    send(
        gripper::encode_tpdo2(node_id_, {values_.force_actual_cn, values_.current_actual_ma, values_.object_detected}));
    last_tpdo2_detected_ = values_.object_detected;
    tpdo2_elapsed_us_ = 0;
  }
}

void GripperNode::process(std::uint32_t elapsed_us) noexcept {
  if (nmt_box_.full) {
    const CanFrame f = nmt_box_.frame;
    nmt_box_.full = false;
    handle_nmt(f);
  }
  if (sdo_box_.full) {
    const CanFrame f = sdo_box_.frame;
    sdo_box_.full = false;
    if (nmt_state_ != NmtState::kStopped) handle_sdo(f);
  }
  if (rpdo_box_.full) {
    const CanFrame f = rpdo_box_.frame;
    rpdo_box_.full = false;
    handle_rpdo(f);
  }
  step_drive(elapsed_us * 1e-6);
  update_objects();
  produce(elapsed_us);
}

}  // namespace cgrasp::firmware_bridge::firmware
