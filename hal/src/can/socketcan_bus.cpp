#include "cgrasp/hal/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace cgrasp::hal::can {

// Our frame and filter words are Linux's; these make sure of it.
static_assert(kExtendedFlag == CAN_EFF_FLAG && kRemoteFlag == CAN_RTR_FLAG && kErrorFlag == CAN_ERR_FLAG);
static_assert(kInvertFilter == CAN_INV_FILTER && error_class::kAll == CAN_ERR_MASK);
static_assert(error_class::kBusOff == CAN_ERR_BUSOFF && error_class::kController == CAN_ERR_CRTL &&
              error_class::kRestarted == CAN_ERR_RESTARTED && error_class::kProtocol == CAN_ERR_PROT);
static_assert(controller_state::kTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
              controller_state::kActive == CAN_ERR_CRTL_ACTIVE);

using lib::ErrorCode;
using lib::make_error;
using lib::Status;

SocketCanBus::SocketCanBus(std::string_view interface_name) noexcept {
  name_too_long_ = interface_name.size() > kMaxInterfaceNameBytes;
  name_length_ = std::min(interface_name.size(), kMaxInterfaceNameBytes);
  std::memcpy(name_.data(), interface_name.data(), name_length_);
  name_[name_length_] = '\0';
}

SocketCanBus::~SocketCanBus() { close_socket(); }

Status SocketCanBus::configure(const CanBusOptions& options) {
  if (state_ == LifecycleState::kActive) {
    return Status(ErrorCode::kFailedPrecondition, "socketcan: configure() while active");
  }
  if (name_too_long_ || name_length_ == 0) {
    state_ = LifecycleState::kError;
    return make_error(ErrorCode::kInvalidArgument, "socketcan: interface name must be 1..%zu bytes",
                      kMaxInterfaceNameBytes);
  }
  if (Status valid = options.validate("socketcan"); !valid.ok()) {
    state_ = LifecycleState::kError;
    return valid;
  }
  options_ = options;
  tx_queue_.reset(options.tx_queue_capacity);
  state_ = LifecycleState::kInactive;
  return Status::ok_status();
}

Status SocketCanBus::activate() {
  if (state_ != LifecycleState::kInactive) {
    return Status(ErrorCode::kFailedPrecondition, "socketcan: activate() needs a configured, inactive bus");
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    state_ = LifecycleState::kError;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
      return make_error(ErrorCode::kUnavailable,
                        "socketcan: this kernel has no CAN support (socket(AF_CAN): %s); load can, "
                        "can-raw and vcan, or use --bus virtual",
                        std::strerror(err));
    }
    return make_error(ErrorCode::kIoError, "socketcan: socket(AF_CAN): %s", std::strerror(err));
  }
  auto fail = [&](ErrorCode code, const char* what) {
    const int err = errno;
    ::close(fd);
    state_ = LifecycleState::kError;
    return make_error(code, "socketcan %s: %s: %s", name_.data(), what, std::strerror(err));
  };
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, name_.data(), name_length_ + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) return fail(ErrorCode::kNotFound, "no such interface");

  if (!options_.receive_data_frames) {
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) < 0)
      return fail(ErrorCode::kIoError, "CAN_RAW_FILTER");
  } else if (options_.filter_count > 0) {
    can_filter filters[CanBusOptions::kMaxFilters];
    for (std::size_t i = 0; i < options_.filter_count; ++i) {
      filters[i].can_id = options_.filters[i].can_id;
      filters[i].can_mask = options_.filters[i].can_mask;
    }
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                     static_cast<socklen_t>(sizeof(can_filter) * options_.filter_count)) < 0) {
      return fail(ErrorCode::kIoError, "CAN_RAW_FILTER");
    }
  }
  const can_err_mask_t err_mask = options_.error_mask;
  const int loopback = options_.loopback ? 1 : 0;
  const int own = options_.receive_own_messages ? 1 : 0;
  const int on = 1;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
    return fail(ErrorCode::kIoError, "CAN_RAW_ERR_FILTER");
  }
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, sizeof(loopback)) < 0) {
    return fail(ErrorCode::kIoError, "CAN_RAW_LOOPBACK");
  }
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) < 0) {
    return fail(ErrorCode::kIoError, "CAN_RAW_RECV_OWN_MSGS");
  }
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) < 0) {
    return fail(ErrorCode::kIoError, "SO_TIMESTAMPNS");
  }
  if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) < 0) {
    return fail(ErrorCode::kIoError, "SO_RXQ_OVFL");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) return fail(ErrorCode::kIoError, "bind");

  fd_ = fd;
  tx_queue_.clear();
  last_rx_drop_count_ = 0;
  bus_state_ = CanBusState::kErrorActive;
  state_ = LifecycleState::kActive;
  return Status::ok_status();
}

void SocketCanBus::close_socket() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Status SocketCanBus::deactivate() {
  if (state_ != LifecycleState::kActive) {
    return Status(ErrorCode::kFailedPrecondition, "socketcan: deactivate() while not active");
  }
  stats_.tx_dropped += tx_queue_.size();
  tx_queue_.clear();
  close_socket();
  state_ = LifecycleState::kInactive;
  return Status::ok_status();
}

lib::Result<int> SocketCanBus::write_frame(const CanFrame& frame) noexcept {
  can_frame raw{};
  raw.can_id = frame.can_id;
  raw.len = frame.len;
  std::memcpy(raw.data, frame.data.data(), frame.len);
  const ssize_t n = ::write(fd_, &raw, sizeof(raw));
  if (n == static_cast<ssize_t>(sizeof(raw))) {
    ++stats_.tx_frames;
    return 1;
  }
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) return 0;  // kernel queue full: retry later
  if (n >= 0) return Status(ErrorCode::kIoError, "socketcan: short write");
  return make_error(ErrorCode::kIoError, "socketcan %s: write: %s", name_.data(), std::strerror(errno));
}

Status SocketCanBus::flush() noexcept {
  if (state_ != LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "socketcan: not active");
  while (!tx_queue_.empty()) {
    CGRASP_ASSIGN_OR_RETURN(const int sent, write_frame(tx_queue_.front()));
    if (sent == 0) break;
    tx_queue_.pop();
  }
  return Status::ok_status();
}

Status SocketCanBus::send(const CanFrame& frame) noexcept {
  if (state_ != LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "socketcan: not active");
  if (frame.len > kMaxDataBytes) return Status(ErrorCode::kInvalidArgument, "socketcan: len > 8");
  CGRASP_RETURN_IF_ERROR(flush());
  if (tx_queue_.empty()) {
    CGRASP_ASSIGN_OR_RETURN(const int sent, write_frame(frame));
    if (sent == 1) return Status::ok_status();
  }
  // Queue behind the frames already waiting so the wire order stays the send order.
  if (!tx_queue_.push(frame)) {
    ++stats_.tx_dropped;
    return make_error(ErrorCode::kCapacityExceeded, "socketcan %s: TX queue full (%zu frames)", name_.data(),
                      tx_queue_.capacity());
  }
  ++stats_.tx_deferred;
  stats_.tx_queue_high_water = std::max(stats_.tx_queue_high_water, tx_queue_.size());
  return Status::ok_status();
}

lib::Result<bool> SocketCanBus::receive(CanFrame& out) noexcept {
  if (state_ != LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "socketcan: not active");
  can_frame raw{};
  iovec iov{&raw, sizeof(raw)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return false;
    return make_error(ErrorCode::kIoError, "socketcan %s: recvmsg: %s", name_.data(), std::strerror(errno));
  }
  if (n != static_cast<ssize_t>(sizeof(raw))) return Status(ErrorCode::kIoError, "socketcan: short frame");
  out.can_id = raw.can_id;
  out.len = std::min<std::uint8_t>(raw.len, kMaxDataBytes);
  out.data = {};
  std::memcpy(out.data.data(), raw.data, out.len);
  out.timestamp_ns = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      out.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t dropped = 0;
      std::memcpy(&dropped, CMSG_DATA(c), sizeof(dropped));
      // The kernel counter is cumulative per socket; count the increase.
      stats_.rx_dropped += static_cast<std::uint32_t>(dropped - last_rx_drop_count_);
      last_rx_drop_count_ = dropped;
    }
  }
  if (out.is_error()) {
    ++stats_.rx_error_frames;
    bus_state_ = next_bus_state(bus_state_, decode_error_frame(out));
  } else {
    ++stats_.rx_frames;
  }
  return true;
}

Status SocketCanBus::wait(lib::Nanoseconds timeout) noexcept {
  if (state_ != LifecycleState::kActive) return Status(ErrorCode::kFailedPrecondition, "socketcan: not active");
  pollfd p{fd_, POLLIN, 0};
  // With frames waiting to go out, also wake when the socket can take them.
  if (!tx_queue_.empty()) p.events |= POLLOUT;
  const std::int64_t ns = std::max<std::int64_t>(0, timeout.count());
  const timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  if (r < 0 && errno != EINTR) {
    return make_error(ErrorCode::kIoError, "socketcan %s: poll: %s", name_.data(), std::strerror(errno));
  }
  if (r > 0 && (p.revents & POLLOUT) != 0) return flush();
  return Status::ok_status();
}

CanBusStats SocketCanBus::stats() const noexcept {
  CanBusStats s = stats_;
  s.tx_queue_depth = tx_queue_.size();
  return s;
}

}  // namespace cgrasp::hal::can
