#include "cgrasp/hal/ur/tcp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace cgrasp::hal::ur {
namespace {

using lib::ErrorCode;
using lib::Result;
using lib::Status;

sockaddr_in make_address(in_addr a, std::uint16_t port) noexcept {
  sockaddr_in s{};
  s.sin_family = AF_INET;
  s.sin_port = htons(port);
  s.sin_addr = a;
  return s;
}

void set_nodelay(int fd) noexcept {
  const int one = 1;
  (void)setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

}  // namespace

UniqueFd& UniqueFd::operator=(UniqueFd&& o) noexcept {
  if (this != &o) {
    reset();
    fd_ = o.release();
  }
  return *this;
}

int UniqueFd::release() noexcept {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

void UniqueFd::reset() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Result<in_addr> parse_ipv4(std::string_view address) noexcept {
  std::array<char, INET_ADDRSTRLEN> text{};
  if (address.empty() || address.size() >= text.size()) {
    return lib::make_error(ErrorCode::kInvalidArgument, "'%.*s' is not an IPv4 address",
                           static_cast<int>(address.size() > 40 ? 40 : address.size()), address.data());
  }
  std::memcpy(text.data(), address.data(), address.size());
  in_addr a{};
  if (inet_pton(AF_INET, text.data(), &a) != 1) {
    return lib::make_error(ErrorCode::kInvalidArgument, "'%s' is not a dotted IPv4 address", text.data());
  }
  return a;
}

Status set_nonblocking(int fd, bool nonblocking) noexcept {
  const int flags = fcntl(fd, F_GETFL, 0);
  if (flags < 0) return lib::make_error(ErrorCode::kIoError, "fcntl: %s", std::strerror(errno));
  const int wanted = nonblocking ? (flags | O_NONBLOCK) : (flags & ~O_NONBLOCK);
  if (fcntl(fd, F_SETFL, wanted) < 0) return lib::make_error(ErrorCode::kIoError, "fcntl: %s", std::strerror(errno));
  return Status::ok_status();
}

Result<UniqueFd> tcp_connect(std::string_view address, std::uint16_t port, lib::Nanoseconds timeout,
                             std::string_view source_address) noexcept {
  CGRASP_ASSIGN_OR_RETURN(const in_addr remote, parse_ipv4(address));
  UniqueFd fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!fd.valid()) return lib::make_error(ErrorCode::kIoError, "socket: %s", std::strerror(errno));
  if (!source_address.empty()) {
    CGRASP_ASSIGN_OR_RETURN(const in_addr local, parse_ipv4(source_address));
    const sockaddr_in s = make_address(local, 0);
    if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&s), sizeof s) != 0) {
      return lib::make_error(ErrorCode::kIoError, "bind to source %.*s: %s", static_cast<int>(source_address.size()),
                             source_address.data(), std::strerror(errno));
    }
  }
  CGRASP_RETURN_IF_ERROR(set_nonblocking(fd.get(), true));
  const sockaddr_in s = make_address(remote, port);
  if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&s), sizeof s) != 0) {
    if (errno != EINPROGRESS) {
      return lib::make_error(ErrorCode::kUnavailable, "connect to %.*s:%u: %s", static_cast<int>(address.size()),
                             address.data(), port, std::strerror(errno));
    }
    pollfd p{fd.get(), POLLOUT, 0};
    const auto timeout_ms = std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count();
    const int n = ::poll(&p, 1, static_cast<int>(timeout_ms));
    if (n == 0) {
      return lib::make_error(ErrorCode::kUnavailable, "connect to %.*s:%u: no answer within %lld ms",
                             static_cast<int>(address.size()), address.data(), port,
                             static_cast<long long>(timeout_ms));
    }
    int error = 0;
    socklen_t len = sizeof error;
    (void)getsockopt(fd.get(), SOL_SOCKET, SO_ERROR, &error, &len);
    if (n < 0 || error != 0) {
      return lib::make_error(ErrorCode::kUnavailable, "connect to %.*s:%u: %s", static_cast<int>(address.size()),
                             address.data(), port, std::strerror(n < 0 ? errno : error));
    }
  }
  CGRASP_RETURN_IF_ERROR(set_nonblocking(fd.get(), false));
  set_nodelay(fd.get());
  return fd;
}

Result<UniqueFd> tcp_listen(std::string_view bind_address, std::uint16_t port, int backlog) noexcept {
  CGRASP_ASSIGN_OR_RETURN(const in_addr local, parse_ipv4(bind_address));
  UniqueFd fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (!fd.valid()) return lib::make_error(ErrorCode::kIoError, "socket: %s", std::strerror(errno));
  const int one = 1;
  (void)setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  const sockaddr_in s = make_address(local, port);
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&s), sizeof s) != 0) {
    return lib::make_error(ErrorCode::kIoError, "bind %.*s:%u: %s", static_cast<int>(bind_address.size()),
                           bind_address.data(), port, std::strerror(errno));
  }
  if (::listen(fd.get(), backlog) != 0) return lib::make_error(ErrorCode::kIoError, "listen: %s", std::strerror(errno));
  return fd;
}

std::uint16_t local_port(int fd) noexcept {
  sockaddr_in s{};
  socklen_t len = sizeof s;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&s), &len) != 0) return 0;
  return ntohs(s.sin_port);
}

Result<std::size_t> send_some(int fd, std::span<const std::uint8_t> data) noexcept {
  const ssize_t n = ::send(fd, data.data(), data.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  if (n >= 0) return static_cast<std::size_t>(n);
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::size_t{0};
  return lib::make_error(ErrorCode::kUnavailable, "send: %s", std::strerror(errno));
}

Status send_all(int fd, std::span<const std::uint8_t> data) noexcept {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd, POLLOUT, 0};
      (void)::poll(&p, 1, 100);
      continue;
    }
    if (n <= 0) return lib::make_error(ErrorCode::kUnavailable, "send: %s", std::strerror(errno));
    sent += static_cast<std::size_t>(n);
  }
  return Status::ok_status();
}

Result<std::size_t> receive_some(int fd, std::span<std::uint8_t> buffer) noexcept {
  if (buffer.empty()) return std::size_t{0};
  const ssize_t n = ::recv(fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n == 0) return Status(ErrorCode::kUnavailable, "peer closed the connection");
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::size_t{0};
  return lib::make_error(ErrorCode::kUnavailable, "recv: %s", std::strerror(errno));
}

Result<PeerFilter> PeerFilter::only(std::string_view address) noexcept {
  CGRASP_ASSIGN_OR_RETURN(const in_addr a, parse_ipv4(address));
  PeerFilter f;
  f.allowed_ = a;
  f.any_ = a.s_addr == htonl(INADDR_ANY);
  return f;
}

bool PeerFilter::allows(const sockaddr_in& peer) const noexcept {
  return any_ || peer.sin_addr.s_addr == allowed_.s_addr;
}

Result<UniqueFd> accept_filtered(int listener, const PeerFilter& filter) noexcept {
  sockaddr_in peer{};
  socklen_t len = sizeof peer;
  UniqueFd fd(::accept4(listener, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_NONBLOCK | SOCK_CLOEXEC));
  if (!fd.valid()) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNABORTED) {
      return Status(ErrorCode::kUnavailable, "no pending connection");
    }
    return lib::make_error(ErrorCode::kIoError, "accept: %s", std::strerror(errno));
  }
  if (!filter.allows(peer)) {
    std::array<char, INET_ADDRSTRLEN> text{};
    inet_ntop(AF_INET, &peer.sin_addr, text.data(), text.size());
    return lib::make_error(ErrorCode::kFailedPrecondition, "refused connection from %s:%u (not the configured peer)",
                           text.data(), ntohs(peer.sin_port));
  }
  set_nodelay(fd.get());
  return fd;
}

}  // namespace cgrasp::hal::ur
