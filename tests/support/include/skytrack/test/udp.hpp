#pragma once
// UDP sockets on 127.0.0.1 for tests, opened through the project's own link::UdpTransport.
#include <cstdint>
#include <memory>
#include <optional>

#include "skytrack/shared/udp.hpp"

namespace skytrack::test {

inline constexpr std::uint32_t kLoopbackIpv4 = 0x7F000001;  // 127.0.0.1

// Bound to `port` (0: any free one), sending to `remote` when given (else it replies to the last sender),
// SO_RCVBUF when receive_buffer_bytes > 0. Throws, naming the port and why, when it cannot open: a test
// that needs the socket cannot go on without it.
[[nodiscard]] std::unique_ptr<link::UdpTransport> loopback_udp(std::uint16_t port = 0,
                                                               std::optional<std::uint16_t> remote = std::nullopt,
                                                               int receive_buffer_bytes = 0);

// A receiving socket on a free port and a sending one aimed at it.
struct UdpPair {
  std::unique_ptr<link::UdpTransport> rx;
  std::unique_ptr<link::UdpTransport> tx;
};
[[nodiscard]] UdpPair loopback_udp_pair(int rx_buffer_bytes = 0);

}  // namespace skytrack::test
