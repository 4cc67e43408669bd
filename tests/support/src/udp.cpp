#include "skytrack/test/udp.hpp"

#include <stdexcept>
#include <string>

namespace skytrack::test {

std::unique_ptr<link::UdpTransport> loopback_udp(std::uint16_t port, std::optional<std::uint16_t> remote,
                                                 int receive_buffer_bytes) {
  link::UdpOptions o;
  o.bind = link::UdpAddress{kLoopbackIpv4, port};
  if (remote) o.remote = link::UdpAddress{kLoopbackIpv4, *remote};
  o.receive_buffer_bytes = receive_buffer_bytes;
  auto t = link::UdpTransport::open(o);
  if (!t) throw std::runtime_error("cannot open UDP on 127.0.0.1:" + std::to_string(port) + ": " + t.error().message());
  return std::move(*t);
}

UdpPair loopback_udp_pair(int rx_buffer_bytes) {
  auto rx = loopback_udp(0, std::nullopt, rx_buffer_bytes);
  auto tx = loopback_udp(0, rx->local_address().port);
  return UdpPair{std::move(rx), std::move(tx)};
}

}  // namespace skytrack::test
