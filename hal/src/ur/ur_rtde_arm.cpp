#include "cgrasp/hal/ur/ur_rtde_arm.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "cgrasp/hal/ur/robot_status.hpp"
#include "cgrasp/lib/cleanup_status.hpp"
#include "cgrasp/lib/log.hpp"

namespace cgrasp::hal::ur {
namespace {

using lib::ErrorCode;
using lib::Result;
using lib::Status;

constexpr std::size_t kRxCapacity = 2 * kRtdeMaxPackageBytes;
constexpr std::array<DataType, 9> kOutputTypes{DataType::kDouble,   DataType::kVector6d, DataType::kVector6d,
                                               DataType::kVector6d, DataType::kInt32,    DataType::kInt32,
                                               DataType::kUint32,   DataType::kInt32,    DataType::kVector6d};
constexpr std::array<DataType, 8> kInputTypes{DataType::kDouble, DataType::kDouble, DataType::kDouble,
                                              DataType::kDouble, DataType::kDouble, DataType::kDouble,
                                              DataType::kInt32,  DataType::kInt32};

std::int64_t steady_ns() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

void sleep_for_s(double s) noexcept {
  timespec t{};
  t.tv_sec = static_cast<time_t>(s);
  t.tv_nsec = static_cast<long>((s - static_cast<double>(t.tv_sec)) * 1e9);
  clock_nanosleep(CLOCK_MONOTONIC, 0, &t, nullptr);
}

// The i-th name of a comma-separated list (for error messages).
std::string_view csv_item(std::string_view csv, std::size_t index) noexcept {
  std::string_view found;
  std::size_t i = 0;
  for_each_csv_item(csv, [&](std::string_view item) {
    if (i++ == index) found = item;
  });
  return found;
}

bool safety_allows_motion(ArmSafety s) noexcept { return s == ArmSafety::kNormal || s == ArmSafety::kReduced; }

}  // namespace

Status validate(const UrRtdeConfig& c) noexcept {
  if (auto address = parse_ipv4(c.robot_address); !address.ok()) return address.status();
  if (!(c.frequency_hz > 0.0 && c.frequency_hz <= 500.0)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "ur: frequency_hz %g outside (0, 500]", c.frequency_hz);
  }
  CGRASP_RETURN_IF_ERROR(validate(c.limits));
  if (c.watchdog.hold_after_cycles < 1 || c.watchdog.stop_after_cycles <= c.watchdog.hold_after_cycles) {
    return Status(ErrorCode::kInvalidArgument, "ur: watchdog needs 1 <= hold_after_cycles < stop_after_cycles");
  }
  if (c.connection_timeout_cycles < 1) return Status(ErrorCode::kInvalidArgument, "ur: connection_timeout_cycles < 1");
  if (!(c.tcp_check_tolerance_m >= 0.0 && c.tcp_check_tolerance_m <= 1.0)) {
    return lib::make_error(ErrorCode::kInvalidArgument, "ur: tcp_check_tolerance_m %g outside [0, 1] m",
                           c.tcp_check_tolerance_m);
  }
  if (!c.tcp_in_flange.allFinite() || c.tcp_in_flange.head<3>().norm() > 1.0) {
    return Status(ErrorCode::kInvalidArgument, "ur: tcp_in_flange must be finite and within 1 m of the flange");
  }
  for (int i = 0; i < 6; ++i) {
    if (!(std::isfinite(c.dh.d_m[i]) && std::isfinite(c.dh.a_m[i]) && std::isfinite(c.dh.alpha_rad[i]) &&
          std::fabs(c.dh.d_m[i]) <= 2.0 && std::fabs(c.dh.a_m[i]) <= 2.0)) {
      return lib::make_error(ErrorCode::kInvalidArgument, "ur: DH row %d is not finite or longer than 2 m", i + 1);
    }
  }
  ServoProgramParams servo = c.servo;
  servo.period_s = 1.0 / c.frequency_hz;
  return validate(servo);
}

UrRtdeArm::UrRtdeArm(UrRtdeConfig config)
    : config_(std::move(config)), rx_(std::make_unique<std::uint8_t[]>(kRxCapacity)) {
  config_.servo.period_s = 1.0 / config_.frequency_hz;
  guard_ = JointLimitGuard(config_.limits, config_.servo.period_s);
  X_E_tcp_ = from_pose_vector(config_.tcp_in_flange);
  watchdog_ = TargetWatchdog(config_.watchdog);
}

UrRtdeArm::~UrRtdeArm() { disconnect(); }

Status UrRtdeArm::fail(Status status) noexcept {
  last_error_ = status;
  state_ = LifecycleState::kError;
  if (status.code() == ErrorCode::kUnavailable && socket_.valid()) {
    ++counters_.connection_losses;
    socket_.reset();
  }
  return status;
}

void UrRtdeArm::disconnect() noexcept {
  if (socket_.valid()) {
    // disconnect() cannot fail: a stop or pause that does not reach the controller is logged
    // (the servo program stops itself once its keepalive goes stale, servo_program.cpp).
    if (state_ == LifecycleState::kActive) {
      if (const Status s = send_command(kCommandStop, guard_.last_q_rad()); !s.ok()) {
        CGRASP_LOG_WARN("ur", "disconnect: the stop command was not sent: %.*s", static_cast<int>(s.message().size()),
                        s.message().data());
      }
    }
    // Wait briefly for the pause reply: a socket closed with data still unread is reset, and
    // the reset can discard the pause before the controller has read it.
    const auto n = encode_pause(tx_);
    const Status paused = n.ok() ? request(n.value(), PackageType::kPause, kPauseReplyTimeout).status() : n.status();
    if (!paused.ok()) {
      CGRASP_LOG_WARN("ur", "disconnect: no pause reply: %.*s", static_cast<int>(paused.message().size()),
                      paused.message().data());
    }
    socket_.reset();
  }
  state_ = LifecycleState::kUnconfigured;
}

Result<std::span<const std::uint8_t>> UrRtdeArm::request(std::size_t package_bytes, PackageType reply_type,
                                                         lib::Nanoseconds timeout) {
  CGRASP_RETURN_IF_ERROR(send_all(socket_.get(), {tx_.data(), package_bytes}));
  const lib::Deadline deadline = lib::Deadline::after(timeout);
  while (true) {
    // Handle every whole package buffered; return the first of the wanted type.
    std::size_t at = 0;
    while (true) {
      auto framed = frame_package({rx_.get() + at, rx_bytes_ - at});
      if (!framed.ok()) {
        if (framed.status().code() == ErrorCode::kUnavailable) break;
        return framed.status();
      }
      const Package p = framed.value();
      at += p.total_bytes;
      if (p.type == reply_type) {
        if (p.payload.size() > reply_.size()) return Status(ErrorCode::kCapacityExceeded, "rtde: reply too large");
        std::memcpy(reply_.data(), p.payload.data(), p.payload.size());
        const std::size_t n = p.payload.size();
        std::memmove(rx_.get(), rx_.get() + at, rx_bytes_ - at);
        rx_bytes_ -= at;
        return std::span<const std::uint8_t>(reply_.data(), n);
      }
      if (p.type == PackageType::kTextMessage) {
        if (auto m = parse_text_message(p.payload); m.ok()) {
          CGRASP_LOG_INFO("ur", "controller says: %.*s (%.*s)", static_cast<int>(m->message.size()), m->message.data(),
                          static_cast<int>(m->source.size()), m->source.data());
        }
      }
      CGRASP_RETURN_IF_ERROR(handle_package(p));  // a package of ours that does not parse, as in pump()
    }
    std::memmove(rx_.get(), rx_.get() + at, rx_bytes_ - at);
    rx_bytes_ -= at;
    const auto remaining_ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline.remaining()).count();
    if (remaining_ms <= 0) {
      return lib::make_error(
          ErrorCode::kTimeout, "rtde: no '%c' reply within %lld ms", static_cast<char>(reply_type),
          static_cast<long long>(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()));
    }
    pollfd pfd{socket_.get(), POLLIN, 0};
    if (::poll(&pfd, 1, static_cast<int>(remaining_ms)) <= 0) continue;
    auto received = receive_some(socket_.get(), {rx_.get() + rx_bytes_, kRxCapacity - rx_bytes_});
    if (!received.ok() && text_message_length_ > 0) {
      // A controller that refuses a client says why in a text message before it closes.
      return lib::make_error(received.status().code(), "rtde: %.*s, after the controller said: %.*s",
                             static_cast<int>(received.status().message().size()), received.status().message().data(),
                             static_cast<int>(text_message_length_), text_message_.data());
    }
    CGRASP_RETURN_IF_ERROR(received.status());
    rx_bytes_ += received.value();
  }
}

Status UrRtdeArm::setup_recipe(PackageType type, std::size_t package_bytes, std::string_view names,
                               std::span<const DataType> expected, RecipeSetup& recipe) {
  CGRASP_ASSIGN_OR_RETURN(const std::span<const std::uint8_t> payload,
                          request(package_bytes, type, config_.reply_timeout));
  CGRASP_ASSIGN_OR_RETURN(recipe, parse_setup_reply(payload));
  const char* what = type == PackageType::kSetupOutputs ? "output" : "input";
  if (recipe.field_count != expected.size()) {
    return lib::make_error(ErrorCode::kParseError, "rtde: %s recipe reply has %zu types for %zu names", what,
                           recipe.field_count, expected.size());
  }
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (recipe.types[i] == expected[i]) continue;
    const std::string_view name = csv_item(names, i);
    return lib::make_error(ErrorCode::kFailedPrecondition, "rtde: %s variable %.*s is %.*s on this controller%s", what,
                           static_cast<int>(name.size()), name.data(),
                           static_cast<int>(to_string(recipe.types[i]).size()), to_string(recipe.types[i]).data(),
                           recipe.types[i] == DataType::kInUse ? " (another RTDE client owns it)" : "");
  }
  if (recipe.recipe_id == 0) {
    return lib::make_error(ErrorCode::kFailedPrecondition, "rtde: controller refused the %s recipe (id 0): %.*s", what,
                           static_cast<int>(text_message_length_), text_message_.data());
  }
  return Status::ok_status();
}

Status UrRtdeArm::configure() {
  if (state_ == LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "ur: configure() while active");
  if (Status s = validate(config_); !s.ok()) return fail(s);
  disconnect();
  rx_bytes_ = 0;
  sample_ = JointState{};
  echo_ = 0;
  text_message_length_ = 0;

  auto connected = tcp_connect(config_.robot_address, config_.rtde_port, config_.connect_timeout);
  if (!connected.ok()) return fail(connected.status());
  socket_ = std::move(connected).value();

  auto run_setup = [&]() -> Status {
    CGRASP_ASSIGN_OR_RETURN(std::size_t n, encode_request_protocol_version(tx_, kRtdeProtocolVersion));
    CGRASP_ASSIGN_OR_RETURN(auto reply, request(n, PackageType::kRequestProtocolVersion, config_.reply_timeout));
    CGRASP_ASSIGN_OR_RETURN(const bool accepted, parse_accepted(reply));
    if (!accepted) return Status(ErrorCode::kFailedPrecondition, "rtde: controller refused protocol version 2");

    CGRASP_ASSIGN_OR_RETURN(n, encode_get_urcontrol_version(tx_));
    CGRASP_ASSIGN_OR_RETURN(reply, request(n, PackageType::kGetUrControlVersion, config_.reply_timeout));
    CGRASP_ASSIGN_OR_RETURN(version_, parse_urcontrol_version(reply));
    if (version_.major < 5 && config_.frequency_hz > 125.0) {
      return lib::make_error(ErrorCode::kInvalidArgument,
                             "ur: controller %u.%u is a CB-series (at most 125 Hz); frequency_hz is %g", version_.major,
                             version_.minor, config_.frequency_hz);
    }

    CGRASP_ASSIGN_OR_RETURN(n, encode_setup_outputs(tx_, config_.frequency_hz, kOutputNames));
    CGRASP_RETURN_IF_ERROR(setup_recipe(PackageType::kSetupOutputs, n, kOutputNames, kOutputTypes, output_recipe_));
    CGRASP_ASSIGN_OR_RETURN(n, encode_setup_inputs(tx_, kInputNames));
    CGRASP_RETURN_IF_ERROR(setup_recipe(PackageType::kSetupInputs, n, kInputNames, kInputTypes, input_recipe_));

    CGRASP_ASSIGN_OR_RETURN(n, encode_start(tx_));
    CGRASP_ASSIGN_OR_RETURN(reply, request(n, PackageType::kStart, config_.reply_timeout));
    CGRASP_ASSIGN_OR_RETURN(const bool started, parse_accepted(reply));
    if (!started) return Status(ErrorCode::kFailedPrecondition, "rtde: controller refused to start synchronisation");
    CGRASP_RETURN_IF_ERROR(set_nonblocking(socket_.get(), true));
    return wait_for([](const UrRtdeArm& a) { return a.sample_.sample > 0; }, config_.reply_timeout, false);
  };
  if (Status s = run_setup(); !s.ok()) {
    socket_.reset();
    return fail(s);
  }
  sample_at_last_read_ = sample_.sample;
  cycles_without_sample_ = 0;
  last_error_ = Status::ok_status();
  state_ = LifecycleState::kInactive;
  CGRASP_LOG_INFO("ur", "RTDE v2 to %s:%u, controller %u.%u.%u.%u, outputs at %g Hz (recipe %u), inputs recipe %u",
                  config_.robot_address.c_str(), config_.rtde_port, version_.major, version_.minor, version_.bugfix,
                  version_.build, config_.frequency_hz, output_recipe_.recipe_id, input_recipe_.recipe_id);
  return Status::ok_status();
}

Status UrRtdeArm::wait_for(bool (*done)(const UrRtdeArm&), lib::Nanoseconds timeout, bool keep_alive) {
  const lib::Deadline deadline = lib::Deadline::after(timeout);
  while (!deadline.expired()) {
    CGRASP_RETURN_IF_ERROR(pump());
    if (done(*this)) return Status::ok_status();
    if (keep_alive) CGRASP_RETURN_IF_ERROR(send_command(kCommandServo, held_q_));
    sleep_for_s(period_s());
  }
  return lib::make_error(ErrorCode::kTimeout, "ur: timed out after %.0f ms", lib::to_ms(timeout));
}

Status UrRtdeArm::activate() {
  if (state_ != LifecycleState::kInactive) {
    return lib::make_error(ErrorCode::kFailedPrecondition, "ur: activate() in state %s",
                           std::string(to_string(state_)).c_str());
  }
  if (Status s = pump(); !s.ok()) return fail(s);
  if (!safety_allows_motion(sample_.safety)) {
    return lib::make_error(ErrorCode::kDeviceFault, "ur: cannot activate, robot safety is %s",
                           std::string(to_string(sample_.safety)).c_str());
  }
  held_q_ = sample_.q_rad;
  guard_.reset(held_q_);
  sequence_ = std::max<std::int32_t>(echo_, 0) + 100;
  first_sequence_ = sequence_;
  // The registers hold the measured position before the program first reads them.
  if (Status s = send_command(kCommandServo, held_q_); !s.ok()) return fail(s);

  auto send_program = [&]() -> Status {
    CGRASP_ASSIGN_OR_RETURN(const std::size_t bytes, write_servo_program(config_.servo, script_));
    CGRASP_ASSIGN_OR_RETURN(UniqueFd script,
                            tcp_connect(config_.robot_address, config_.script_port, config_.connect_timeout));
    CGRASP_RETURN_IF_ERROR(send_all(script.get(), {reinterpret_cast<const std::uint8_t*>(script_.data()), bytes}));
    ::shutdown(script.get(), SHUT_WR);
    return Status::ok_status();
  };
  if (Status s = send_program(); !s.ok()) {
    return lib::with_cleanup(
        lib::make_error(s.code(), "ur: sending the servo program to %s:%u: %.*s", config_.robot_address.c_str(),
                        config_.script_port, static_cast<int>(s.message().size()), s.message().data()),
        "the stop command", send_command(kCommandStop, held_q_));
  }
  const Status started = wait_for(
      [](const UrRtdeArm& a) {
        return a.echo_ > a.first_sequence_ && a.runtime_state_ == static_cast<std::uint32_t>(RuntimeState::kPlaying);
      },
      config_.program_start_timeout, true);
  if (!started.ok()) {
    const Status stopped = send_command(kCommandStop, held_q_);
    if (started.code() != ErrorCode::kTimeout) return fail(lib::with_cleanup(started, "the stop command", stopped));
    return lib::with_cleanup(
        lib::make_error(ErrorCode::kTimeout, "ur: servo program did not start within %.0f ms (controller: %.*s)",
                        lib::to_ms(config_.program_start_timeout), static_cast<int>(text_message_length_),
                        text_message_.data()),
        "the stop command", stopped);
  }
  guard_.reset(held_q_);
  watchdog_.fed();
  cycles_without_sample_ = 0;
  sample_at_last_read_ = sample_.sample;
  state_ = LifecycleState::kActive;
  return Status::ok_status();
}

Status UrRtdeArm::deactivate() {
  if (state_ == LifecycleState::kInactive) return Status::ok_status();
  if (state_ != LifecycleState::kActive) {
    return lib::make_error(ErrorCode::kFailedPrecondition, "ur: deactivate() in state %s",
                           std::string(to_string(state_)).c_str());
  }
  if (Status s = send_command(kCommandStop, guard_.last_q_rad()); !s.ok()) return fail(s);
  const Status stopped = wait_for(
      [](const UrRtdeArm& a) {
        return a.echo_ == kEchoProgramEnded || a.runtime_state_ != static_cast<std::uint32_t>(RuntimeState::kPlaying);
      },
      config_.program_start_timeout, false);
  if (!stopped.ok()) return fail(stopped);
  state_ = LifecycleState::kInactive;
  return Status::ok_status();
}

Status UrRtdeArm::send_command(std::int32_t command, const lib::Vector6& q_rad) noexcept {
  if (!socket_.valid()) return Status(ErrorCode::kUnavailable, "rtde: not connected");
  ++sequence_;
  DataPackageWriter w(tx_, input_recipe_);
  for (int j = 0; j < kArmJoints; ++j) w.put_double(q_rad[j]);
  w.put_int32(command);
  w.put_int32(sequence_);
  CGRASP_ASSIGN_OR_RETURN(const std::size_t bytes, w.finish());
  CGRASP_ASSIGN_OR_RETURN(const std::size_t sent, send_some(socket_.get(), {tx_.data(), bytes}));
  if (sent != bytes) {
    // Half a package on the wire desynchronises the stream: the link is as good as lost.
    return lib::make_error(ErrorCode::kUnavailable, "rtde: send stalled (%zu of %zu bytes)", sent, bytes);
  }
  return Status::ok_status();
}

Status UrRtdeArm::pump() noexcept {
  if (!socket_.valid()) return Status(ErrorCode::kUnavailable, "rtde: not connected");
  while (true) {
    CGRASP_ASSIGN_OR_RETURN(const std::size_t n,
                            receive_some(socket_.get(), {rx_.get() + rx_bytes_, kRxCapacity - rx_bytes_}));
    if (n == 0) return Status::ok_status();
    rx_bytes_ += n;
    std::size_t at = 0;
    while (true) {
      auto framed = frame_package({rx_.get() + at, rx_bytes_ - at});
      if (!framed.ok()) {
        if (framed.status().code() == ErrorCode::kUnavailable) break;
        return framed.status();
      }
      at += framed->total_bytes;
      CGRASP_RETURN_IF_ERROR(handle_package(framed.value()));
    }
    std::memmove(rx_.get(), rx_.get() + at, rx_bytes_ - at);
    rx_bytes_ -= at;
  }
}

Status UrRtdeArm::handle_package(const Package& p) noexcept {
  switch (p.type) {
    case PackageType::kDataPackage: {
      DataPackageReader r(p.payload, output_recipe_);
      if (!r.status().ok()) {
        ++counters_.unexpected_packages;
        // Another recipe id is allowed (not ours); a wrong length for ours is a broken stream.
        return (!p.payload.empty() && p.payload[0] == output_recipe_.recipe_id) ? r.status() : Status::ok_status();
      }
      sample_.robot_time_s = r.get_double(0);
      sample_.q_rad = r.get_vector6d(1);
      sample_.qd_rad_s = r.get_vector6d(2);
      sample_.q_target_rad = r.get_vector6d(3);
      robot_mode_ = r.get_int32(4);
      safety_mode_ = r.get_int32(5);
      runtime_state_ = r.get_uint32(6);
      echo_ = r.get_int32(7);
      tcp_pose_ = r.get_vector6d(8);
      sample_.received_ns = steady_ns();
      sample_.safety = arm_safety_from(safety_mode_);
      sample_.program_running =
          echo_ != kEchoProgramEnded && runtime_state_ == static_cast<std::uint32_t>(RuntimeState::kPlaying);
      ++sample_.sample;
      ++counters_.samples;
      return Status::ok_status();
    }
    case PackageType::kTextMessage: {
      ++counters_.text_messages;
      if (auto m = parse_text_message(p.payload); m.ok()) {
        text_message_length_ = std::min(m->message.size(), text_message_.size());
        std::memcpy(text_message_.data(), m->message.data(), text_message_length_);
      }
      return Status::ok_status();
    }
    default: ++counters_.unexpected_packages; return Status::ok_status();
  }
}

Status UrRtdeArm::read(JointState& state) noexcept {
  if (state_ == LifecycleState::kUnconfigured) {
    state = sample_;
    return Status(ErrorCode::kFailedPrecondition, "ur: read() before configure()");
  }
  if (state_ == LifecycleState::kError) {
    state = sample_;
    return last_error_;
  }
  if (Status s = pump(); !s.ok()) {
    state = sample_;
    return fail(lib::make_error(s.code() == ErrorCode::kParseError ? ErrorCode::kParseError : ErrorCode::kUnavailable,
                                "rtde: connection lost: %.*s", static_cast<int>(s.message().size()),
                                s.message().data()));
  }
  if (sample_.sample == sample_at_last_read_) {
    ++counters_.missed_samples;
    ++cycles_without_sample_;
    // Samples are stamped when a read() decodes them, on the read grid; (N - 1/2) periods
    // since the last one means N reads in a row found nothing, with half a period of slack
    // for the reads' own jitter (and no false alarm for two reads close together).
    const double silent_s = static_cast<double>(steady_ns() - sample_.received_ns) * 1e-9;
    if (silent_s > (config_.connection_timeout_cycles - 0.5) * period_s()) {
      state = sample_;
      return fail(lib::make_error(ErrorCode::kUnavailable, "rtde: no data package for %d cycles (%.1f ms)",
                                  cycles_without_sample_, silent_s * 1e3));
    }
  } else {
    cycles_without_sample_ = 0;
    sample_at_last_read_ = sample_.sample;
  }
  state = sample_;
  if (!sample_.q_rad.allFinite() || !sample_.qd_rad_s.allFinite()) {
    return fail(Status(ErrorCode::kDeviceFault, "ur: the robot reports non-finite joint positions or velocities"));
  }
  if (!safety_allows_motion(sample_.safety)) {
    return fail(lib::make_error(ErrorCode::kDeviceFault, "ur: robot safety is %s (safety_mode %d)",
                                std::string_view(to_string(sample_.safety)).data(), safety_mode_));
  }
  // Both sides agree (see the header).
  const lib::Vector3 p_tcp_fk = (dh_frame(config_.dh, sample_.q_rad) * X_E_tcp_).translation();
  tcp_disagreement_m_ = (tcp_pose_.head<3>() - p_tcp_fk).norm();
  if (!std::isfinite(tcp_disagreement_m_)) tcp_disagreement_m_ = std::numeric_limits<double>::infinity();
  counters_.max_tcp_disagreement_m = std::max(counters_.max_tcp_disagreement_m, tcp_disagreement_m_);
  if (config_.tcp_check_tolerance_m > 0.0 && tcp_disagreement_m_ > config_.tcp_check_tolerance_m) {
    return fail(lib::make_error(
        ErrorCode::kDeviceFault,
        "ur: actual_TCP_pose (%.4f, %.4f, %.4f) m lies %.1f mm from the forward kinematics of "
        "actual_q (tolerance %.1f mm): the robot's kinematics or TCP are not the configured ones",
        tcp_pose_.x(), tcp_pose_.y(), tcp_pose_.z(), tcp_disagreement_m_ * 1e3, config_.tcp_check_tolerance_m * 1e3));
  }
  if (state_ != LifecycleState::kActive) return Status::ok_status();
  if (!sample_.program_running) {
    return fail(lib::make_error(ErrorCode::kDeviceFault, "ur: servo program stopped on the robot (runtime_state %u)",
                                runtime_state_));
  }
  switch (watchdog_.tick()) {
    case TargetWatchdog::Verdict::kFresh: return Status::ok_status();
    case TargetWatchdog::Verdict::kHold: {
      ++counters_.watchdog_holds;
      const lib::Vector6 q = guard_.braking_target();
      const lib::Vector6 hold = guard_.check(q).ok() ? q : guard_.last_q_rad();
      if (Status s = send_command(kCommandServo, hold); !s.ok()) return fail(s);
      guard_.accept(hold);
      return Status::ok_status();
    }
    case TargetWatchdog::Verdict::kStop:
      ++counters_.watchdog_stops;
      (void)send_command(kCommandStop, guard_.last_q_rad());
      return fail(lib::make_error(ErrorCode::kTimeout, "ur: watchdog: no target for %d cycles, arm stopped",
                                  watchdog_.cycles_since_fed()));
  }
  return Status::ok_status();
}

Status UrRtdeArm::write(const JointTarget& target) noexcept {
  if (state_ == LifecycleState::kError) return last_error_;
  if (state_ != LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "ur: write() while not active");
  if (Status s = guard_.check(target.q_rad); !s.ok()) {
    ++counters_.limit_refusals;
    return s;
  }
  if (Status s = send_command(kCommandServo, target.q_rad); !s.ok()) return fail(s);
  guard_.accept(target.q_rad);
  watchdog_.fed();
  ++counters_.targets_sent;
  return Status::ok_status();
}

}  // namespace cgrasp::hal::ur
