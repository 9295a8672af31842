// SdoClient: the controller side of expedited SDO (CiA 301 7.2.4.3) to one node, with a
// response timeout and a bounded number of retries; on the last timeout it sends the abort
// 0x05040000 (SDO protocol timed out) as the standard asks.
//
// One transfer at a time: start_upload()/start_download() send the request, on_frame() (the
// receive path) only copies the server's answer and flags it, process() matches it to the
// request (index and sub-index, so a late answer to an earlier try is ignored) and runs the
// timer. Real-time safety: allocation-free, non-blocking.
#pragma once

#include <cstdint>

#include "cgrasp/firmware_bridge/canopen.hpp"
#include "cgrasp/hal/can/can_bus.hpp"

namespace cgrasp::firmware_bridge {

struct SdoClientConfig {
  std::uint32_t timeout_us = 100'000;
  std::uint8_t retries = 2;  // extra tries after the first
};

class SdoClient {
 public:
  enum class State : std::uint8_t { kIdle, kBusy, kDone, kAborted, kTimedOut };

  SdoClient(hal::can::CanBus& bus, std::uint8_t node_id, const SdoClientConfig& config) noexcept;

  // kFailedPrecondition while a transfer is busy; a send failure is returned as is.
  lib::Status start_upload(std::uint16_t index, std::uint8_t sub) noexcept;
  lib::Status start_download(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size) noexcept;
  // Receive path: copies a frame on 0x580+id and flags it.
  void on_frame(const hal::can::CanFrame& frame) noexcept;
  // Matches the answer and runs the timer. The failed send of a retry or of the timeout's abort
  // is returned; the transfer goes on as if it had been sent (a retry times out again, the
  // abort's transfer is kTimedOut all the same).
  lib::Status process(std::uint32_t elapsed_us) noexcept;
  // Back to kIdle after a result was read; also cancels a busy transfer (no abort sent).
  void reset() noexcept {
    state_ = State::kIdle;
    response_pending_ = false;
  }

  [[nodiscard]] State state() const noexcept { return state_; }
  [[nodiscard]] std::uint32_t value() const noexcept { return value_; }            // upload data when kDone
  [[nodiscard]] std::uint32_t abort_code() const noexcept { return abort_code_; }  // when kAborted
  [[nodiscard]] std::uint16_t index() const noexcept { return index_; }
  [[nodiscard]] std::uint8_t sub_index() const noexcept { return sub_; }
  [[nodiscard]] std::uint32_t timeouts() const noexcept { return timeouts_; }
  [[nodiscard]] std::uint32_t retries_sent() const noexcept { return retries_sent_; }

 private:
  lib::Status send_request() noexcept;

  hal::can::CanBus& bus_;
  std::uint8_t node_id_;
  SdoClientConfig config_;
  State state_ = State::kIdle;
  bool upload_ = false;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  std::uint32_t value_ = 0;
  std::uint8_t size_ = 0;
  std::uint32_t abort_code_ = 0;
  std::uint32_t waited_us_ = 0;
  std::uint8_t tries_ = 0;
  hal::can::CanFrame response_{};
  bool response_pending_ = false;
  std::uint32_t timeouts_ = 0;
  std::uint32_t retries_sent_ = 0;
};

}  // namespace cgrasp::firmware_bridge
