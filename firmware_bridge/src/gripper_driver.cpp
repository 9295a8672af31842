#include "cgrasp/firmware_bridge/gripper_driver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

namespace cgrasp::firmware_bridge {

using canopen::NmtState;
using cia402::DriveState;
using hal::GripperFault;
using hal::can::CanFrame;
using lib::ErrorCode;
using lib::Status;
namespace od = gripper::od;
namespace sw = cia402::statusword;
namespace cw = cia402::controlword;

std::string_view to_string(DriverPhase phase) noexcept {
  switch (phase) {
    case DriverPhase::kInactive: return "inactive";
    case DriverPhase::kResetting: return "resetting";
    case DriverPhase::kConfiguring: return "configuring";
    case DriverPhase::kStarting: return "starting";
    case DriverPhase::kEnabling: return "enabling";
    case DriverPhase::kReady: return "ready";
    case DriverPhase::kBusOff: return "bus_off";
    case DriverPhase::kRefused: return "refused";
  }
  return "unknown";
}

hal::can::CanBusOptions driver_bus_options(std::uint8_t node_id) noexcept {
  const std::array<std::uint32_t, 5> received_cob_ids = {
      canopen::emcy_cob_id(node_id), canopen::tpdo_cob_id(1, node_id), canopen::tpdo_cob_id(2, node_id),
      canopen::sdo_tx_cob_id(node_id), canopen::heartbeat_cob_id(node_id)};
  static_assert(std::tuple_size_v<decltype(received_cob_ids)> <= hal::can::CanBusOptions::kMaxFilters);
  hal::can::CanBusOptions o;
  for (const std::uint32_t id : received_cob_ids) o.filters[o.filter_count++] = hal::can::CanFilter::standard(id);
  o.error_mask = hal::can::error_class::kAll;
  return o;
}

GripperDriver::GripperDriver(hal::can::CanBus& bus, const GripperDriverConfig& config) noexcept
    : bus_(bus), config_(config), sdo_(bus, config.node_id, config.sdo) {}

Status GripperDriver::configure() {
  if (lifecycle_ == hal::LifecycleState::kActive) {
    return Status(ErrorCode::kFailedPrecondition, "gripper driver: configure() while active");
  }
  if (config_.node_id < canopen::kMinNodeId || config_.node_id > canopen::kMaxNodeId) {
    lifecycle_ = hal::LifecycleState::kError;
    return lib::make_error(ErrorCode::kInvalidArgument, "gripper driver: node id %u not in 1..127", config_.node_id);
  }
  if (config_.heartbeat_ms == 0 || config_.speed_mps <= 0 || config_.default_force_n <= 0 ||
      config_.default_force_n > config_.max_force_n || config_.max_force_n > 100.0) {
    lifecycle_ = hal::LifecycleState::kError;
    return Status(ErrorCode::kInvalidArgument,
                  "gripper driver: need heartbeat_ms > 0, speed > 0, 0 < default force <= max force <= 100 N");
  }
  if (config_.heartbeat_timeout_us == 0) config_.heartbeat_timeout_us = config_.heartbeat_ms * 2500U;
  if (config_.heartbeat_timeout_us > config_.heartbeat_ms * 3000U) {
    lifecycle_ = hal::LifecycleState::kError;
    return Status(ErrorCode::kInvalidArgument, "gripper driver: heartbeat timeout above 3 heartbeat periods");
  }
  if (bus_.state() == hal::LifecycleState::kActive) CGRASP_RETURN_IF_ERROR(bus_.deactivate());
  const Status s = bus_.configure(driver_bus_options(config_.node_id));
  if (!s.ok()) {
    lifecycle_ = hal::LifecycleState::kError;
    return s;
  }
  lifecycle_ = hal::LifecycleState::kInactive;
  return Status::ok_status();
}

Status GripperDriver::activate() {
  if (lifecycle_ != hal::LifecycleState::kInactive) {
    return Status(ErrorCode::kFailedPrecondition, "gripper driver: activate() needs configure() first");
  }
  const Status s = bus_.activate();
  if (!s.ok()) {
    lifecycle_ = hal::LifecycleState::kError;
    return s;
  }
  status_ = {};
  counters_ = {};
  now_us_ = 0;
  retry_after_us_ = 0;
  max_width_m_ = 0.0;
  identity_attempts_ = 0;
  boot_error_ = Status::ok_status();
  lifecycle_ = hal::LifecycleState::kActive;
  enter(DriverPhase::kResetting);
  return Status::ok_status();
}

Status GripperDriver::deactivate() {
  if (lifecycle_ != hal::LifecycleState::kActive) {
    return Status(ErrorCode::kFailedPrecondition, "gripper driver: deactivate() while not active");
  }
  // Leave the drive powerless and the node pre-operational, as a master does on shutdown.
  send_controlword(cw::kDisableVoltage);
  send(canopen::encode_nmt(canopen::NmtCommand::kEnterPreOperational, config_.node_id));
  const Status flushed = bus_.flush();
  phase_ = DriverPhase::kInactive;
  status_.ready = false;
  lifecycle_ = hal::LifecycleState::kInactive;
  CGRASP_RETURN_IF_ERROR(bus_.deactivate());
  // The bus goes down even when the shutdown frames did not all go out; the error says so.
  if (!flushed.ok()) {
    return lib::make_error(flushed.code(), "gripper driver: deactivated, but the shutdown frames were not sent: %.*s",
                           static_cast<int>(flushed.message().size()), flushed.message().data());
  }
  return Status::ok_status();
}

void GripperDriver::send(const CanFrame& frame) noexcept {
  if (!bus_.send(frame).ok()) ++counters_.send_failures;
}

void GripperDriver::send_controlword(std::uint16_t controlword) noexcept {
  const std::int32_t target = command_ == Command::kNone ? position_um_ : target_um_;
  send(gripper::encode_rpdo1(config_.node_id, {controlword, target}));
  last_controlword_ = controlword;
  last_controlword_us_ = now_us_;
}

void GripperDriver::raise_fault(GripperFault reason) noexcept {
  status_.fault = true;
  status_.fault_reason = reason;
  if (reason != GripperFault::kCommandRejected) {
    status_.ready = false;
    command_ = Command::kNone;
    queued_ = false;
    status_.motion_done = false;
  }
}

void GripperDriver::enter(DriverPhase phase) noexcept {
  phase_ = phase;
  phase_since_us_ = now_us_;
  switch (phase) {
    case DriverPhase::kResetting:
      status_.ready = false;
      status_.feedback_available = false;
      heartbeat_seen_ = false;
      tpdo1_seen_ = false;
      sdo_.reset();
      user_sdo_active_ = false;
      command_ = Command::kNone;
      queued_ = false;
      config_step_started_ = false;
      if (now_us_ >= retry_after_us_) {
        send(canopen::encode_nmt(canopen::NmtCommand::kResetCommunication, config_.node_id));
      } else {
        phase_since_us_ = retry_after_us_ - config_.boot_timeout_us;  // resend when the pause ends
      }
      break;
    case DriverPhase::kConfiguring:
      status_.ready = false;
      tpdo1_seen_ = false;
      sdo_.reset();
      user_sdo_active_ = false;
      config_step_ = 0;
      config_step_started_ = false;
      heartbeat_configured_ = false;
      break;
    case DriverPhase::kStarting: send(canopen::encode_nmt(canopen::NmtCommand::kStart, config_.node_id)); break;
    case DriverPhase::kEnabling:
      status_.ready = false;
      resend_controlword_ = true;
      command_ = Command::kNone;
      queued_ = false;
      break;
    case DriverPhase::kReady:
      status_.ready = true;
      if (status_.fault) {
        status_.fault = false;
        status_.fault_reason = GripperFault::kNone;
        ++status_.recoveries;
      }
      break;
    case DriverPhase::kBusOff:
    case DriverPhase::kInactive:
    case DriverPhase::kRefused: status_.ready = false; break;
  }
}

void GripperDriver::on_frame(const CanFrame& frame) noexcept {
  ++counters_.frames_received;
  if (frame.is_error()) return;  // the bus tracks its state from error frames
  const std::uint32_t id = frame.id();
  const std::uint8_t n = config_.node_id;
  if (id == canopen::heartbeat_cob_id(n)) {
    heartbeat_box_.frame = frame;
    heartbeat_box_.full = true;
    // A boot-up must not be overwritten by the heartbeat that follows it in the same cycle.
    if (frame.len == 1 && frame.data[0] == 0x00) boot_up_flag_ = true;
  } else if (id == canopen::tpdo_cob_id(1, n)) {
    tpdo1_box_.frame = frame;
    tpdo1_box_.full = true;
  } else if (id == canopen::tpdo_cob_id(2, n)) {
    tpdo2_box_.frame = frame;
    tpdo2_box_.full = true;
  } else if (id == canopen::sdo_tx_cob_id(n)) {
    sdo_.on_frame(frame);
  } else if (id == canopen::emcy_cob_id(n)) {
    if (emcy_count_ < kEmcyQueue)
      emcy_queue_[emcy_count_++] = frame;
    else
      ++counters_.emcy_overruns;
  }
}

void GripperDriver::handle_heartbeat() noexcept {
  if (phase_ == DriverPhase::kRefused) {  // not our device: nothing it sends is acted on
    boot_up_flag_ = heartbeat_box_.full = false;
    return;
  }
  if (boot_up_flag_) {
    boot_up_flag_ = false;
    if (phase_ != DriverPhase::kResetting) {
      ++counters_.unexpected_boot_ups;
      raise_fault(GripperFault::kNodeRestarted);
    }
    node_nmt_ = NmtState::kPreOperational;
    enter(DriverPhase::kConfiguring);
    // The boot-up is the node's first heartbeat message: the consumer starts here.
    heartbeat_seen_ = true;
    last_heartbeat_us_ = now_us_;
  }
  if (!heartbeat_box_.full) return;
  heartbeat_box_.full = false;
  const auto state = canopen::decode_heartbeat(heartbeat_box_.frame);
  if (!state.ok()) {
    ++counters_.malformed_frames;
    return;
  }
  if (*state == NmtState::kBootUp) return;  // handled above
  ++counters_.heartbeats;
  heartbeat_seen_ = true;
  last_heartbeat_us_ = now_us_;
  node_nmt_ = *state;
  if ((phase_ == DriverPhase::kEnabling || phase_ == DriverPhase::kReady) && node_nmt_ != NmtState::kOperational) {
    enter(DriverPhase::kStarting);  // someone stopped the node: start it again
  }
}

void GripperDriver::handle_pdos() noexcept {
  if (tpdo1_box_.full) {
    tpdo1_box_.full = false;
    const auto pdo = gripper::decode_tpdo1(tpdo1_box_.frame);
    if (pdo.ok()) {
      statusword_ = pdo->statusword;
      position_um_ = pdo->position_actual_um;
      drive_state_ = cia402::decode_statusword(statusword_);
      tpdo1_seen_ = true;
      status_.feedback_available = true;
      status_.width_m = position_um_ * 1e-6;
      status_.object_detected = (statusword_ & gripper::kStatuswordObjectDetected) != 0;
    } else {
      ++counters_.malformed_frames;
    }
  }
  if (tpdo2_box_.full) {
    tpdo2_box_.full = false;
    const auto pdo = gripper::decode_tpdo2(tpdo2_box_.frame);
    if (pdo.ok()) {
      status_.force_n = pdo->force_centinewton * 0.01;  // object detected comes with TPDO1
    } else {
      ++counters_.malformed_frames;
    }
  }
}

void GripperDriver::handle_emcy() noexcept {
  for (std::size_t i = 0; i < emcy_count_; ++i) {
    const auto emcy = canopen::decode_emcy(emcy_queue_[i]);
    if (!emcy.ok()) {
      ++counters_.malformed_frames;
      continue;
    }
    ++counters_.emcy_received;
    // The EMCY names the error; the statusword decides whether the drive is in fault.
    status_.device_error_code = emcy->error_code;
  }
  emcy_count_ = 0;
}

void GripperDriver::step_configuring() noexcept {
  struct Step {
    bool upload;
    std::uint16_t index;
    std::uint8_t sub;
    std::uint32_t value;
    std::uint8_t size;
  };
  const Step steps[] = {
      {true, od::kDeviceType, 0, 0, 0},
      {true, od::kIdentity, 1, 0, 0},
      {true, od::kIdentity, 2, 0, 0},
      {true, od::kIdentity, 3, 0, 0},
      {true, od::kIdentity, 4, 0, 0},
      {true, od::kMaxWidth, 0, 0, 0},
      {false, od::kHeartbeatTime, 0, config_.heartbeat_ms, 2},
      {false, od::kModesOfOperation, 0, static_cast<std::uint8_t>(cia402::kProfilePositionMode), 1},
      {false, od::kProfileVelocity, 0, static_cast<std::uint32_t>(std::lround(config_.speed_mps * 1e6)), 4},
      {false, od::kForceLimit, 0, static_cast<std::uint32_t>(std::lround(config_.default_force_n * 100.0)), 2},
  };
  constexpr std::size_t kSteps = sizeof(steps) / sizeof(steps[0]);
  const Step& step = steps[config_step_];
  const bool boot_check = step.index == od::kDeviceType || step.index == od::kIdentity;
  if (step.index == od::kIdentity && step.sub == 4 && config_.expected_identity.serial == 0) {
    ++config_step_;  // the serial number is read only when one is expected
    return;
  }
  if (!config_step_started_) {
    if (now_us_ < retry_after_us_) return;  // the pause before a boot-up check is repeated
    const Status s = step.upload ? sdo_.start_upload(step.index, step.sub)
                                 : sdo_.start_download(step.index, step.sub, step.value, step.size);
    if (!s.ok()) ++counters_.send_failures;  // the SDO timeout retries it
    config_step_started_ = true;
    return;
  }
  switch (sdo_.state()) {
    case SdoClient::State::kBusy:
    case SdoClient::State::kIdle: return;
    case SdoClient::State::kAborted:
      if (boot_check) {
        // A CiA 301 node answers 0x1000 and 0x1018:1; an abort there (or of an object the
        // configuration expects) means it is not the configured device.
        ++counters_.sdo_aborts;
        refuse(lib::make_error(ErrorCode::kNotFound, "gripper node %u: reading 0x%04X:%u aborted (0x%08X)",
                               config_.node_id, step.index, step.sub, sdo_.abort_code()));
        return;
      }
      [[fallthrough]];
    case SdoClient::State::kTimedOut:
      if (sdo_.state() == SdoClient::State::kAborted)
        ++counters_.sdo_aborts;
      else
        ++counters_.sdo_timeouts;
      raise_fault(GripperFault::kProtocolError);
      retry_after_us_ = now_us_ + config_.fault_retry_us;
      enter(DriverPhase::kResetting);
      return;
    case SdoClient::State::kDone: break;
  }
  if (boot_check && !check_identity(step.index, step.sub, sdo_.value())) return;
  if (step.index == od::kMaxWidth) max_width_m_ = sdo_.value() * 1e-6;
  if (step.index == od::kForceLimit) node_force_cn_ = static_cast<std::uint16_t>(step.value);
  if (step.index == od::kHeartbeatTime) {
    heartbeat_configured_ = true;
    last_heartbeat_us_ = now_us_;  // the producer's first period starts now
  }
  sdo_.reset();
  config_step_started_ = false;
  if (++config_step_ == kSteps) enter(DriverPhase::kStarting);
}

bool GripperDriver::check_identity(std::uint16_t index, std::uint8_t sub, std::uint32_t value) noexcept {
  const gripper::Identity& want = config_.expected_identity;
  const unsigned node = config_.node_id;
  if (index == od::kDeviceType) {
    if ((value & 0xFFFFU) != gripper::kCia402Profile) {
      refuse(lib::make_error(ErrorCode::kNotFound,
                             "gripper node %u: 0x1000 device type 0x%08X is not CiA 402 (low word 0x%04X)", node, value,
                             gripper::kCia402Profile));
      return false;
    }
    if (want.device_type != 0 && value != want.device_type) {
      refuse(lib::make_error(ErrorCode::kNotFound, "gripper node %u: 0x1000 device type 0x%08X, expected 0x%08X", node,
                             value, want.device_type));
      return false;
    }
    return true;
  }
  static constexpr const char* kNames[] = {"", "vendor id", "product code", "revision", "serial number"};
  const std::uint32_t expected[] = {0, want.vendor_id, want.product_code, want.revision, want.serial};
  if (sub < 1 || sub > 4 || expected[sub] == 0 || value == expected[sub]) return true;
  refuse(lib::make_error(ErrorCode::kNotFound, "gripper node %u: 0x1018:%u %s 0x%08X, expected 0x%08X", node, sub,
                         kNames[sub], value, expected[sub]));
  return false;
}

void GripperDriver::refuse(const Status& reason) noexcept {
  ++counters_.identity_mismatches;
  sdo_.reset();
  config_step_ = 0;
  config_step_started_ = false;
  if (identity_attempts_ < config_.identity_retries) {
    // Read the identity again after a pause (a frame may have been corrupted); the node
    // stays as it is: resetting it would not change whom it reports.
    ++identity_attempts_;
    raise_fault(GripperFault::kWrongDevice);
    retry_after_us_ = now_us_ + config_.fault_retry_us;
    return;
  }
  boot_error_ = reason;
  raise_fault(GripperFault::kWrongDevice);
  enter(DriverPhase::kRefused);
}

void GripperDriver::step_enabling() noexcept {
  if (!tpdo1_seen_) return;
  std::uint16_t want = 0;
  std::uint64_t resend_us = config_.state_timeout_us;
  switch (drive_state_) {
    case DriveState::kOperationEnabled: enter(DriverPhase::kReady); return;
    case DriveState::kSwitchOnDisabled: want = cw::kShutdown; break;
    case DriveState::kReadyToSwitchOn: want = cw::kSwitchOn; break;
    case DriveState::kSwitchedOn: want = cw::kEnableOperation; break;
    case DriveState::kQuickStopActive: want = cw::kDisableVoltage; break;
    case DriveState::kFault:
      if (!status_.fault) raise_fault(GripperFault::kDeviceFault);
      if (!config_.auto_recover) return;
      // Fault reset acts on the rising edge of bit 7: clear it first, then set it.
      want = (last_controlword_ & cw::kFaultReset) != 0 ? cw::kDisableVoltage : cw::kFaultReset;
      resend_us = config_.fault_retry_us / 2;
      break;
    default: return;  // not ready to switch on / fault reaction: the drive moves on by itself
  }
  const bool due = resend_controlword_ || now_us_ - last_controlword_us_ >= resend_us;
  const bool changed = want != last_controlword_;
  // A fault reset (bit 7 rising) goes at once; the bit-7 clear before a retry waits.
  if (changed ? (drive_state_ != DriveState::kFault || want == cw::kFaultReset || due) : due) {
    if (want == cw::kFaultReset) ++counters_.fault_resets;
    resend_controlword_ = false;
    send_controlword(want);
  }
}

Status GripperDriver::request(std::int32_t target_um, std::uint16_t force_cn) noexcept {
  if (lifecycle_ != hal::LifecycleState::kActive || phase_ != DriverPhase::kReady) {
    return lib::make_error(ErrorCode::kFailedPrecondition, "gripper driver: not ready (%.*s)",
                           static_cast<int>(to_string(phase_).size()), to_string(phase_).data());
  }
  ++status_.commands_sent;
  status_.command_acknowledged = false;
  status_.motion_done = false;
  if (command_ == Command::kSetPoint || command_ == Command::kForceSdo || user_sdo_active_ ||
      (command_ == Command::kRunning && (statusword_ & sw::kSetPointAcknowledge) != 0)) {
    queued_ = true;  // latest wins; started once the present set-point handshake is over
    queued_target_um_ = target_um;
    queued_force_cn_ = force_cn;
    return Status::ok_status();
  }
  queued_ = false;
  target_um_ = target_um;
  force_cn_ = force_cn;
  command_tries_ = 0;
  command_since_us_ = now_us_;
  if (force_cn_ != node_force_cn_) {
    // A failed send leaves the transfer busy: its timeout retries it, so the command goes on.
    if (!sdo_.start_download(od::kForceLimit, 0, force_cn_, 2).ok()) ++counters_.send_failures;
    command_ = Command::kForceSdo;
    return Status::ok_status();
  }
  command_ = Command::kSetPoint;
  send_controlword(cw::kEnableOperation | cw::kNewSetPoint | cw::kChangeSetImmediately);
  return Status::ok_status();
}

void GripperDriver::step_command() noexcept {
  switch (command_) {
    case Command::kNone:
      if (queued_ && !user_sdo_active_) {
        queued_ = false;
        --status_.commands_sent;  // counted when queued
        // A queued command that cannot start is rejected, as one the node refuses.
        if (!request(queued_target_um_, queued_force_cn_).ok()) raise_fault(GripperFault::kCommandRejected);
      }
      return;
    case Command::kForceSdo:
      if (sdo_.state() == SdoClient::State::kBusy) return;
      if (sdo_.state() == SdoClient::State::kDone) {
        node_force_cn_ = force_cn_;
        sdo_.reset();
        command_ = Command::kSetPoint;
        command_since_us_ = now_us_;
        send_controlword(cw::kEnableOperation | cw::kNewSetPoint | cw::kChangeSetImmediately);
        return;
      }
      if (sdo_.state() == SdoClient::State::kAborted)
        ++counters_.sdo_aborts;
      else
        ++counters_.sdo_timeouts;
      sdo_.reset();
      command_ = Command::kNone;
      raise_fault(GripperFault::kCommandRejected);
      return;
    case Command::kSetPoint:
      if ((statusword_ & sw::kSetPointAcknowledge) != 0) {
        status_.command_acknowledged = true;
        if (status_.fault && status_.fault_reason == GripperFault::kCommandRejected) {
          status_.fault = false;
          status_.fault_reason = GripperFault::kNone;
        }
        command_ = Command::kRunning;
        send_controlword(cw::kEnableOperation);  // end the handshake: bit 4 back to 0
        return;
      }
      if (now_us_ - command_since_us_ < config_.command_timeout_us) return;
      if (command_tries_ < config_.command_retries) {
        ++command_tries_;
        ++counters_.set_point_retries;
        command_since_us_ = now_us_;
        send_controlword(cw::kEnableOperation | cw::kNewSetPoint | cw::kChangeSetImmediately);
        return;
      }
      command_ = Command::kNone;
      send_controlword(cw::kEnableOperation);
      raise_fault(GripperFault::kCommandRejected);
      return;
    case Command::kRunning:
      if ((statusword_ & sw::kSetPointAcknowledge) != 0) {
        // The node has not seen bit 4 drop: that RPDO may be lost (PDOs are unconfirmed).
        if (now_us_ - last_controlword_us_ >= config_.command_timeout_us) {
          ++counters_.set_point_retries;
          send_controlword(cw::kEnableOperation);
        }
        return;
      }
      if (queued_) {
        command_ = Command::kNone;
        step_command();
        return;
      }
      if ((statusword_ & sw::kTargetReached) != 0) {
        status_.motion_done = true;
        command_ = Command::kNone;
      }
      return;
  }
}

Status GripperDriver::open() noexcept {
  return request(static_cast<std::int32_t>(std::lround(max_width_m_ * 1e6)), node_force_cn_);
}

Status GripperDriver::close(double force_n) noexcept {
  if (!(force_n > 0.0) || force_n > config_.max_force_n) {
    return lib::make_error(ErrorCode::kOutOfRange, "gripper driver: force %.2f N not in (0, %.1f]", force_n,
                           config_.max_force_n);
  }
  return request(0, static_cast<std::uint16_t>(std::lround(force_n * 100.0)));
}

Status GripperDriver::move(double width_m) noexcept {
  if (!(width_m >= 0.0) || width_m > max_width_m_ + 1e-9) {
    return lib::make_error(ErrorCode::kOutOfRange, "gripper driver: width %.4f m not in [0, %.4f]", width_m,
                           max_width_m_);
  }
  return request(static_cast<std::int32_t>(std::lround(width_m * 1e6)), node_force_cn_);
}

Status GripperDriver::start_user_upload(std::uint16_t index, std::uint8_t sub) noexcept {
  if (phase_ != DriverPhase::kReady || user_sdo_active_ || command_ == Command::kForceSdo) {
    return Status(ErrorCode::kFailedPrecondition, "gripper driver: user SDO needs ready and an idle SDO channel");
  }
  CGRASP_RETURN_IF_ERROR(sdo_.start_upload(index, sub));
  user_sdo_active_ = true;
  user_sdo_state_ = SdoClient::State::kBusy;
  return Status::ok_status();
}

Status GripperDriver::start_user_download(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                          std::uint8_t size) noexcept {
  if (phase_ != DriverPhase::kReady || user_sdo_active_ || command_ == Command::kForceSdo) {
    return Status(ErrorCode::kFailedPrecondition, "gripper driver: user SDO needs ready and an idle SDO channel");
  }
  CGRASP_RETURN_IF_ERROR(sdo_.start_download(index, sub, value, size));
  user_sdo_active_ = true;
  user_sdo_state_ = SdoClient::State::kBusy;
  return Status::ok_status();
}

Status GripperDriver::drain_bus() noexcept {
  CanFrame frame;
  for (;;) {
    CGRASP_ASSIGN_OR_RETURN(const bool got, bus_.receive(frame));
    if (!got) break;
    on_frame(frame);
  }
  return bus_.flush();
}

bool GripperDriver::track_bus_off() noexcept {
  const hal::can::CanBusState bus_state = bus_.bus_state();
  if (bus_state == hal::can::CanBusState::kBusOff) {
    if (phase_ != DriverPhase::kBusOff) {
      ++counters_.bus_off_events;
      raise_fault(GripperFault::kBusOff);
      enter(DriverPhase::kBusOff);
    }
    heartbeat_box_.full = tpdo1_box_.full = tpdo2_box_.full = false;
    return true;
  }
  if (phase_ == DriverPhase::kBusOff) {
    // The controller restarted: what the node did meanwhile is unknown, so start over.
    enter(DriverPhase::kResetting);
  }
  return false;
}

void GripperDriver::check_heartbeat_timeout() noexcept {
  // While configuring, the consumer waits for 0x1017 to be written: before it, the node (a CiA
  // 301 default is 0, off) need not produce heartbeats, e.g. while the boot-up check pauses.
  const bool consuming = (phase_ == DriverPhase::kConfiguring && heartbeat_configured_) ||
                         phase_ == DriverPhase::kStarting || phase_ == DriverPhase::kEnabling ||
                         phase_ == DriverPhase::kReady;
  if (consuming && heartbeat_seen_ && now_us_ - last_heartbeat_us_ > config_.heartbeat_timeout_us) {
    ++counters_.heartbeat_losses;
    raise_fault(GripperFault::kHeartbeatLost);
    enter(DriverPhase::kResetting);
  }
}

void GripperDriver::step_resetting() noexcept {
  if (now_us_ - phase_since_us_ >= config_.boot_timeout_us && now_us_ >= retry_after_us_) {
    if (!status_.fault) raise_fault(GripperFault::kNotResponding);
    send(canopen::encode_nmt(canopen::NmtCommand::kResetCommunication, config_.node_id));
    phase_since_us_ = now_us_;
  }
}

void GripperDriver::step_starting() noexcept {
  if (tpdo1_seen_ || node_nmt_ == NmtState::kOperational) {
    enter(DriverPhase::kEnabling);
    step_enabling();
  } else if (now_us_ - phase_since_us_ >= config_.state_timeout_us) {
    send(canopen::encode_nmt(canopen::NmtCommand::kStart, config_.node_id));
    phase_since_us_ = now_us_;
  }
}

void GripperDriver::step_ready() noexcept {
  if (user_sdo_active_ && sdo_.state() != SdoClient::State::kBusy) {
    user_sdo_state_ = sdo_.state();
    user_sdo_value_ = sdo_.value();
    user_sdo_abort_ = sdo_.abort_code();
    sdo_.reset();
    user_sdo_active_ = false;
  }
  if (drive_state_ != DriveState::kOperationEnabled) {
    if (drive_state_ == DriveState::kFault || drive_state_ == DriveState::kFaultReactionActive) {
      raise_fault(GripperFault::kDeviceFault);
    }
    enter(DriverPhase::kEnabling);
    return;
  }
  step_command();
}

void GripperDriver::step_phase() noexcept {
  switch (phase_) {
    case DriverPhase::kResetting: step_resetting(); break;
    case DriverPhase::kConfiguring: step_configuring(); break;
    case DriverPhase::kStarting: step_starting(); break;
    case DriverPhase::kEnabling: step_enabling(); break;
    case DriverPhase::kReady: step_ready(); break;
    case DriverPhase::kInactive:
    case DriverPhase::kBusOff:
    case DriverPhase::kRefused: break;
  }
}

Status GripperDriver::process(std::uint32_t elapsed_us) noexcept {
  if (lifecycle_ != hal::LifecycleState::kActive) {
    return Status(ErrorCode::kFailedPrecondition, "gripper driver: not active");
  }
  now_us_ += elapsed_us;
  CGRASP_RETURN_IF_ERROR(drain_bus());
  if (track_bus_off()) return Status::ok_status();  // a bus-off controller sends nothing
  handle_heartbeat();
  handle_emcy();
  if (!sdo_.process(elapsed_us).ok()) ++counters_.send_failures;
  handle_pdos();
  check_heartbeat_timeout();
  step_phase();
  return bus_.flush();
}

}  // namespace cgrasp::firmware_bridge
