#include "skytrack/shared/udp.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace skytrack::link {

std::string UdpAddress::to_string() const {
  in_addr a{};
  a.s_addr = htonl(ip_host_order);
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &a, text, sizeof text);
  return std::string{text} + ":" + std::to_string(port);
}

sockaddr_in UdpAddress::to_sockaddr() const {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(port);
  sa.sin_addr.s_addr = htonl(ip_host_order);
  return sa;
}

UdpAddress UdpAddress::from_sockaddr(const sockaddr_in& sa) {
  return UdpAddress{ntohl(sa.sin_addr.s_addr), ntohs(sa.sin_port)};
}

expected<UdpAddress, LinkError> resolve_ipv4(const std::string& host, std::uint16_t port) {
  in_addr a{};
  if (::inet_pton(AF_INET, host.c_str(), &a) == 1) return UdpAddress{ntohl(a.s_addr), port};
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    return unexpected(LinkError{LinkErrc::resolve_failed, 0,
                                "resolve '" + host + "': " + std::string{::gai_strerror(rc)}});
  }
  sockaddr_in sa{};
  std::memcpy(&sa, found->ai_addr, sizeof sa);
  ::freeaddrinfo(found);
  return UdpAddress{ntohl(sa.sin_addr.s_addr), port};
}

expected<std::unique_ptr<UdpTransport>, LinkError> UdpTransport::open(const UdpOptions& options) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return unexpected(errno_error(LinkErrc::open_failed, "udp socket"));
  auto fail = [fd](LinkErrc code, std::string what) {
    LinkError e = errno_error(code, std::move(what));
    ::close(fd);
    return unexpected(std::move(e));
  };
  if (options.receive_buffer_bytes > 0 &&
      ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof(int)) != 0) {
    return fail(LinkErrc::configure_failed, "udp SO_RCVBUF");
  }
  const sockaddr_in bind_sa = options.bind.to_sockaddr();
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&bind_sa), sizeof bind_sa) != 0) {
    return fail(LinkErrc::configure_failed, "udp bind " + options.bind.to_string());
  }
  sockaddr_in local_sa{};
  socklen_t len = sizeof local_sa;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local_sa), &len) != 0) {
    return fail(LinkErrc::configure_failed, "udp getsockname");
  }
  return std::unique_ptr<UdpTransport>{new UdpTransport{fd, UdpAddress::from_sockaddr(local_sa), options.remote}};
}

UdpTransport::~UdpTransport() { close(); }

void UdpTransport::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

std::string UdpTransport::describe() const {
  const auto to = destination();
  return "udp " + local_.to_string() + " -> " + (to ? to->to_string() : std::string{"(the first authenticated sender)"});
}

bool UdpTransport::source_is_peer() const {
  const auto to = destination();
  return !last_source_ || (to && *to == *last_source_);
}

bool UdpTransport::adopt_source() {
  if (remote_ || !last_source_) return false;
  if (peer_ != last_source_) {
    peer_ = last_source_;
    ++peer_changes_;
  }
  return true;
}

expected<std::size_t, LinkError> UdpTransport::read(std::span<std::uint8_t> buffer) {
  if (fd_ < 0) return unexpected(LinkError{LinkErrc::closed, 0, "udp read"});
  for (;;) {
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n >= 0) {
      last_source_ = UdpAddress::from_sockaddr(from);
      return static_cast<std::size_t>(n);
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return std::size_t{0};
    // A previous send to a closed port reports ECONNREFUSED on the next call: not this read's fault.
    if (errno == ECONNREFUSED) continue;
    return unexpected(errno_error(LinkErrc::io_error, "udp read on " + local_.to_string()));
  }
}

expected<std::size_t, LinkError> UdpTransport::write(std::span<const std::uint8_t> bytes) {
  const auto to = destination();
  if (!to) return unexpected(LinkError{LinkErrc::no_peer, 0, "udp write on " + local_.to_string() + ": no authenticated sender yet"});
  return send_to(bytes, *to);
}

expected<std::size_t, LinkError> UdpTransport::send_to(std::span<const std::uint8_t> bytes, const UdpAddress& to) {
  if (fd_ < 0) return unexpected(LinkError{LinkErrc::closed, 0, "udp send"});
  const sockaddr_in sa = to.to_sockaddr();
  for (;;) {
    const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&sa), sizeof sa);
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) return std::size_t{0};
    // The port was closed at the far end: the datagram is gone, like any lost datagram.
    if (errno == ECONNREFUSED) return bytes.size();
    if (errno == EMSGSIZE) {
      return unexpected(errno_error(LinkErrc::too_large, "udp send " + std::to_string(bytes.size()) + " bytes"));
    }
    return unexpected(errno_error(LinkErrc::io_error, "udp send to " + to.to_string()));
  }
}

}  // namespace skytrack::link
