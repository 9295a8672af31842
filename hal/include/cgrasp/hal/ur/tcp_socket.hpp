// TCP sockets for the UR interfaces (RTDE client, script sender, the simulated controller's
// listeners): IPv4 only, numeric addresses only (no DNS on a controller), Nagle off.
//
// Security: listeners bind to one given address (loopback by default, never INADDR_ANY unless
// the caller passes "0.0.0.0" explicitly) and PeerFilter rejects connections from any address
// but the configured one.
// Real-time safety: set-up calls (connect, listen) block and are for init; send_some /
// receive_some on a non-blocking socket are one syscall each, allocation-free.
#pragma once

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "cgrasp/lib/result.hpp"
#include "cgrasp/lib/time.hpp"

namespace cgrasp::hal::ur {

// Owns a file descriptor; closes it on destruction. Move-only.
class UniqueFd {
 public:
  UniqueFd() noexcept = default;
  explicit UniqueFd(int fd) noexcept : fd_(fd) {}
  UniqueFd(UniqueFd&& o) noexcept : fd_(o.release()) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() { reset(); }

  [[nodiscard]] int get() const noexcept { return fd_; }
  [[nodiscard]] bool valid() const noexcept { return fd_ >= 0; }
  int release() noexcept;
  void reset() noexcept;

 private:
  int fd_ = -1;
};

// A dotted IPv4 address, kInvalidArgument otherwise ("localhost" is not resolved).
[[nodiscard]] lib::Result<in_addr> parse_ipv4(std::string_view address) noexcept;

// Connects to address:port within timeout; optional source_address binds the local end first
// (tests use it to connect from 127.0.0.2). The socket is returned blocking with TCP_NODELAY.
// kUnavailable when refused or timed out.
[[nodiscard]] lib::Result<UniqueFd> tcp_connect(std::string_view address, std::uint16_t port, lib::Nanoseconds timeout,
                                                std::string_view source_address = {}) noexcept;

// A listening socket bound to bind_address:port (port 0 = an ephemeral port), non-blocking.
[[nodiscard]] lib::Result<UniqueFd> tcp_listen(std::string_view bind_address, std::uint16_t port,
                                               int backlog = 4) noexcept;

// The local port a socket is bound to (to learn an ephemeral port), 0 on error.
[[nodiscard]] std::uint16_t local_port(int fd) noexcept;

[[nodiscard]] lib::Status set_nonblocking(int fd, bool nonblocking) noexcept;

// Sends as much of data as the socket takes now: bytes sent (possibly 0 on EAGAIN), or
// kUnavailable when the peer is gone. MSG_NOSIGNAL: a dead peer never raises SIGPIPE.
[[nodiscard]] lib::Result<std::size_t> send_some(int fd, std::span<const std::uint8_t> data) noexcept;
// Sends all of data on a blocking socket (set-up path), or kUnavailable.
[[nodiscard]] lib::Status send_all(int fd, std::span<const std::uint8_t> data) noexcept;
// Receives what is there: bytes read (0 on EAGAIN), kUnavailable on EOF or reset.
[[nodiscard]] lib::Result<std::size_t> receive_some(int fd, std::span<std::uint8_t> buffer) noexcept;

// Which peers a listener accepts: exactly one IPv4 address, or any when built from "0.0.0.0".
class PeerFilter {
 public:
  [[nodiscard]] static lib::Result<PeerFilter> only(std::string_view address) noexcept;
  [[nodiscard]] bool allows(const sockaddr_in& peer) const noexcept;

 private:
  in_addr allowed_{};
  bool any_ = false;
};

// Accepts one pending connection on a non-blocking listener: the socket (non-blocking,
// TCP_NODELAY) if its peer passes the filter; a refused peer is closed at once and reported
// as kFailedPrecondition naming the address; kUnavailable when nothing is pending.
[[nodiscard]] lib::Result<UniqueFd> accept_filtered(int listener, const PeerFilter& filter) noexcept;

}  // namespace cgrasp::hal::ur
