#include "cgrasp/firmware_bridge/sdo_client.hpp"

namespace cgrasp::firmware_bridge {

using lib::ErrorCode;
using lib::Status;

SdoClient::SdoClient(hal::can::CanBus& bus, std::uint8_t node_id, const SdoClientConfig& config) noexcept
    : bus_(bus), node_id_(node_id), config_(config) {}

Status SdoClient::send_request() noexcept {
  waited_us_ = 0;
  return bus_.send(upload_ ? canopen::encode_sdo_upload_request(node_id_, index_, sub_)
                           : canopen::encode_sdo_download(node_id_, index_, sub_, value_, size_));
}

Status SdoClient::start_upload(std::uint16_t index, std::uint8_t sub) noexcept {
  if (state_ == State::kBusy) return Status(ErrorCode::kFailedPrecondition, "sdo: a transfer is busy");
  upload_ = true;
  index_ = index;
  sub_ = sub;
  value_ = 0;
  size_ = 0;
  tries_ = 0;
  abort_code_ = 0;
  response_pending_ = false;
  state_ = State::kBusy;
  return send_request();
}

Status SdoClient::start_download(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                 std::uint8_t size) noexcept {
  if (state_ == State::kBusy) return Status(ErrorCode::kFailedPrecondition, "sdo: a transfer is busy");
  upload_ = false;
  index_ = index;
  sub_ = sub;
  value_ = value;
  size_ = size;
  tries_ = 0;
  abort_code_ = 0;
  response_pending_ = false;
  state_ = State::kBusy;
  return send_request();
}

void SdoClient::on_frame(const hal::can::CanFrame& frame) noexcept {
  response_ = frame;
  response_pending_ = true;
}

Status SdoClient::process(std::uint32_t elapsed_us) noexcept {
  if (state_ != State::kBusy) {
    response_pending_ = false;
    return Status::ok_status();
  }
  if (response_pending_) {
    response_pending_ = false;
    const auto msg = canopen::decode_sdo(response_, canopen::SdoDirection::kToClient);
    if (msg.ok() && msg->index == index_ && msg->sub_index == sub_) {
      using Kind = canopen::SdoMessage::Kind;
      if (msg->kind == Kind::kAbort) {
        abort_code_ = msg->value;
        state_ = State::kAborted;
        return Status::ok_status();
      }
      if (upload_ && msg->kind == Kind::kUploadResponse) {
        value_ = msg->value;
        state_ = State::kDone;
        return Status::ok_status();
      }
      if (!upload_ && msg->kind == Kind::kDownloadResponse) {
        state_ = State::kDone;
        return Status::ok_status();
      }
    }
    // Anything else (malformed, another object, wrong service) is not our answer.
  }
  waited_us_ += elapsed_us;
  if (waited_us_ < config_.timeout_us) return Status::ok_status();
  ++timeouts_;
  if (tries_ < config_.retries) {
    ++tries_;
    ++retries_sent_;
    return send_request();  // a failed send times out again and is retried
  }
  abort_code_ = canopen::sdo_abort::kTimeout;
  state_ = State::kTimedOut;
  return bus_.send(
      canopen::encode_sdo_abort(canopen::sdo_rx_cob_id(node_id_), index_, sub_, canopen::sdo_abort::kTimeout));
}

}  // namespace cgrasp::firmware_bridge
