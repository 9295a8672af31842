// CanBus: one non-blocking endpoint on a classic CAN bus, with a lifecycle
// (configure -> activate -> deactivate) and two backends: SocketCanBus (Linux CAN_RAW) and
// VirtualCanEndpoint (in-process, same semantics, for tests where the kernel has no CAN).
//
// Semantics shared by both backends, those of a CAN_RAW socket:
//  - filters: a frame is received when any filter matches (none configured = receive all);
//    error frames are received when their class is in error_mask (0 = none);
//  - loopback: frames sent here are seen by the other endpoints of this host when loopback
//    is on (default), and by this endpoint itself only with receive_own_messages;
//  - send() never blocks: when the kernel (or virtual) transmit queue is full (ENOBUFS or
//    EAGAIN) the frame goes to a bounded TX queue that flush() retries in order; later
//    frames queue behind it, so order on the wire is send order. A full TX queue fails with
//    kCapacityExceeded and the frame is counted as dropped: nothing is lost silently.
//
// Real-time safety: after activate(), send/receive/flush/wait make no heap allocation; wait()
// blocks at most its timeout. Not thread-safe: one thread per endpoint.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cgrasp/hal/can/can_error.hpp"
#include "cgrasp/hal/can/can_frame.hpp"
#include "cgrasp/hal/lifecycle.hpp"
#include "cgrasp/lib/result.hpp"
#include "cgrasp/lib/status.hpp"
#include "cgrasp/lib/time.hpp"

namespace cgrasp::hal::can {

struct CanBusOptions {
  static constexpr std::size_t kMaxFilters = 16;
  std::array<CanFilter, kMaxFilters> filters{};
  std::size_t filter_count = 0;     // 0 = receive every data frame
  bool receive_data_frames = true;  // false: no data frames at all (CAN_RAW with zero filters)
  std::uint32_t error_mask = error_class::kAll;
  bool loopback = true;
  bool receive_own_messages = false;
  std::size_t tx_queue_capacity = 64;  // frames held while the kernel queue is full; >= 1

  // Adds a filter; kCapacityExceeded past kMaxFilters.
  lib::Status add_filter(CanFilter filter) noexcept;
  // kInvalidArgument unless tx_queue_capacity >= 1 and filter_count <= kMaxFilters; the
  // message starts with `backend` (e.g. "socketcan").
  [[nodiscard]] lib::Status validate(const char* backend) const noexcept;
};

struct CanBusStats {
  std::uint64_t tx_frames = 0;        // handed to the kernel / the virtual wire
  std::uint64_t tx_deferred = 0;      // sends that hit a full kernel queue and were queued
  std::uint64_t tx_dropped = 0;       // rejected because the TX queue was full
  std::uint64_t rx_frames = 0;        // data frames received
  std::uint64_t rx_error_frames = 0;  // error frames received
  std::uint64_t rx_dropped = 0;       // frames the receive queue lost (SO_RXQ_OVFL)
  std::size_t tx_queue_depth = 0;     // frames waiting in the TX queue now
  std::size_t tx_queue_high_water = 0;
};

class CanBus {
 public:
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;
  virtual ~CanBus() = default;

  // Checks and stores the options; kInvalidArgument on a bad option. From unconfigured,
  // inactive or error; leaves the endpoint inactive.
  virtual lib::Status configure(const CanBusOptions& options) = 0;
  // Opens the endpoint (socket, bind, options). kUnavailable when the bus does not exist.
  virtual lib::Status activate() = 0;
  // Closes the endpoint; queued TX frames are discarded (counted as dropped).
  virtual lib::Status deactivate() = 0;
  [[nodiscard]] virtual LifecycleState state() const noexcept = 0;

  // Sends (or queues behind earlier frames). Precondition: active. kCapacityExceeded when
  // the TX queue is full, kIoError on any other OS failure, kInvalidArgument for len > 8.
  virtual lib::Status send(const CanFrame& frame) noexcept = 0;
  // Next received frame into `out`: true if one was read, false if none is pending.
  virtual lib::Result<bool> receive(CanFrame& out) noexcept = 0;
  // Retries queued TX frames in order until the kernel queue is full again or all went out.
  virtual lib::Status flush() noexcept = 0;
  // Blocks until a frame can be received, or `timeout` passes (then ok, nothing pending).
  virtual lib::Status wait(lib::Nanoseconds timeout) noexcept = 0;

  // The fault-confinement state, tracked from received error frames.
  [[nodiscard]] virtual CanBusState bus_state() const noexcept = 0;
  [[nodiscard]] virtual CanBusStats stats() const noexcept = 0;
  // A pollable file descriptor for epoll integration, or -1 (virtual bus).
  [[nodiscard]] virtual int fd() const noexcept { return -1; }
  // The interface name ("vcan0") or the virtual bus name.
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
};

}  // namespace cgrasp::hal::can
