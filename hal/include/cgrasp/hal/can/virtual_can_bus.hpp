// VirtualCanBus: an in-process CAN bus whose endpoints (VirtualCanEndpoint, a CanBus) behave
// like CAN_RAW sockets on one vcan interface: the same filters and error mask, the same
// loopback rules (others see a frame when the sender has loopback on; the sender sees it only
// with receive_own_messages), a bounded receive queue per endpoint that drops and counts on
// overflow, and a bounded TX queue for when the wire "refuses" frames.
//
// Faults a test can inject: drop frames on the wire (the next N, or every Nth, optionally only
// one identifier), delay delivery, make the next N transmit attempts fail as ENOBUFS would,
// and inject frames from outside (error frames such as bus-off, or any foreign node's frame).
//
// Clock: kSteady (real time; wait() blocks on a condition variable, for threads) or kManual
// (advance() moves time, for deterministic stepped co-simulation; wait() never blocks).
// Thread-safety: all calls are serialised by one mutex, so endpoints may live on different
// threads. Real-time safety: endpoint() and the constructor allocate; everything else is
// allocation-free (std::mutex does not allocate). The bus must outlive its endpoints.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "cgrasp/hal/can/can_bus.hpp"
#include "cgrasp/hal/can/frame_ring.hpp"

namespace cgrasp::hal::can {

class VirtualCanEndpoint;

struct VirtualCanBusOptions {
  enum class Clock { kSteady, kManual };
  std::string name = "virtual";
  Clock clock = Clock::kSteady;
  std::size_t max_endpoints = 8;
  std::size_t rx_queue_capacity = 256;    // per endpoint, like a socket receive buffer
  std::size_t in_flight_capacity = 1024;  // delayed frames on the wire
};

struct VirtualCanBusStats {
  std::uint64_t wire_frames = 0;          // frames that went onto the wire (after drops)
  std::uint64_t dropped_frames = 0;       // frames the injected drop rule removed
  std::uint64_t refused_transmits = 0;    // transmit attempts refused as ENOBUFS
  std::uint64_t in_flight_overflows = 0;  // delayed frames lost because the wire was full
};

class VirtualCanBus {
 public:
  static constexpr std::uint32_t kAnyId = 0xFFFFFFFFU;

  explicit VirtualCanBus(VirtualCanBusOptions options = {});
  VirtualCanBus(const VirtualCanBus&) = delete;
  VirtualCanBus& operator=(const VirtualCanBus&) = delete;
  ~VirtualCanBus();

  // A new endpoint (unconfigured). Allocates; nullptr once max_endpoints exist.
  [[nodiscard]] std::unique_ptr<VirtualCanEndpoint> endpoint();

  // Fault injection. An id of kAnyId matches every frame; ids are full can_id values.
  void drop_next(std::size_t frames, std::uint32_t can_id = kAnyId) noexcept;
  void drop_every(std::size_t nth, std::uint32_t can_id = kAnyId) noexcept;  // 0 = off
  void set_delay(lib::Nanoseconds delay) noexcept;
  void refuse_next_transmits(std::size_t attempts) noexcept;
  // Delivers a frame from a foreign node to every endpoint that accepts it (filters / error
  // mask); the timestamp is set to now.
  void inject(const CanFrame& frame) noexcept;

  // Manual clock only: moves time forward and delivers frames that came due.
  void advance(lib::Nanoseconds dt) noexcept;
  [[nodiscard]] std::int64_t now_ns() const noexcept;
  [[nodiscard]] VirtualCanBusStats stats() const noexcept;
  [[nodiscard]] std::string_view name() const noexcept { return options_.name; }

 private:
  friend class VirtualCanEndpoint;
  struct InFlight {
    CanFrame frame;
    const VirtualCanEndpoint* sender;
    std::int64_t deliver_at_ns;
  };

  std::int64_t now_locked() const noexcept;
  // Puts one frame on the wire: false when the transmit is refused (ENOBUFS).
  bool transmit_locked(const CanFrame& frame, const VirtualCanEndpoint* sender) noexcept;
  void deliver_locked(const CanFrame& frame, const VirtualCanEndpoint* sender) noexcept;
  void pump_locked() noexcept;
  bool drop_locked(const CanFrame& frame) noexcept;
  void detach(VirtualCanEndpoint* endpoint) noexcept;

  VirtualCanBusOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable delivered_;
  std::vector<VirtualCanEndpoint*> endpoints_;  // reserved at construction
  std::vector<InFlight> in_flight_;             // reserved at construction; kept in time order
  std::int64_t manual_now_ns_ = 0;
  lib::Nanoseconds delay_{0};
  std::size_t drop_next_ = 0;
  std::uint32_t drop_next_id_ = kAnyId;
  std::size_t drop_every_ = 0;
  std::uint32_t drop_every_id_ = kAnyId;
  std::size_t drop_every_counter_ = 0;
  std::size_t refuse_next_ = 0;
  VirtualCanBusStats stats_{};
};

class VirtualCanEndpoint final : public CanBus {
 public:
  ~VirtualCanEndpoint() override;

  lib::Status configure(const CanBusOptions& options) override;
  lib::Status activate() override;
  lib::Status deactivate() override;
  [[nodiscard]] LifecycleState state() const noexcept override;

  lib::Status send(const CanFrame& frame) noexcept override;
  lib::Result<bool> receive(CanFrame& out) noexcept override;
  lib::Status flush() noexcept override;
  lib::Status wait(lib::Nanoseconds timeout) noexcept override;

  [[nodiscard]] CanBusState bus_state() const noexcept override;
  [[nodiscard]] CanBusStats stats() const noexcept override;
  [[nodiscard]] std::string_view name() const noexcept override { return bus_.name(); }

 private:
  friend class VirtualCanBus;
  explicit VirtualCanEndpoint(VirtualCanBus& bus) noexcept : bus_(bus) {}
  bool accepts_locked(const CanFrame& frame, bool own) const noexcept;
  lib::Status flush_locked() noexcept;

  VirtualCanBus& bus_;
  CanBusOptions options_{};
  LifecycleState state_ = LifecycleState::kUnconfigured;
  FrameRing rx_queue_;
  FrameRing tx_queue_;
  CanBusStats stats_{};
  CanBusState bus_state_ = CanBusState::kErrorActive;
};

}  // namespace cgrasp::hal::can
