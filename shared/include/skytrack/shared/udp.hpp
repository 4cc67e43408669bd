#pragma once
// UDP transport (IPv4). Two roles, chosen by UdpOptions:
//  - `remote` set: every write() goes to that address (udp:HOST:PORT), whoever else sends to us;
//  - `remote` unset (udpin:ADDR:PORT): write() goes to the peer the link layer adopted — the sender of
//    a datagram that held an authenticated frame (adopt_source(), see Transport); before one has,
//    write() fails with LinkErrc::no_peer. read() records each datagram's sender (last_source()) and
//    changes nothing else: a stranger's datagram never redirects the answers.
// send_to() always sends to an explicit address.
#include <netinet/in.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "skytrack/shared/transport.hpp"

namespace skytrack::link {

struct UdpAddress {
  std::uint32_t ip_host_order = 0;  // 127.0.0.1 = 0x7F000001
  std::uint16_t port = 0;

  [[nodiscard]] std::string to_string() const;  // "127.0.0.1:14550"
  [[nodiscard]] sockaddr_in to_sockaddr() const;
  [[nodiscard]] static UdpAddress from_sockaddr(const sockaddr_in& sa);
  friend bool operator==(const UdpAddress&, const UdpAddress&) = default;
};

// Resolves "127.0.0.1", "0.0.0.0", "localhost" or a host name (IPv4 only).
[[nodiscard]] expected<UdpAddress, LinkError> resolve_ipv4(const std::string& host, std::uint16_t port);

struct UdpOptions {
  UdpAddress bind{};                  // 0.0.0.0:0 = any address, ephemeral port
  std::optional<UdpAddress> remote;   // fixed destination; unset = reply to the last sender
  int receive_buffer_bytes = 0;       // SO_RCVBUF when > 0
};

class UdpTransport final : public Transport {
 public:
  [[nodiscard]] static expected<std::unique_ptr<UdpTransport>, LinkError> open(const UdpOptions& options);
  ~UdpTransport() override;

  [[nodiscard]] expected<std::size_t, LinkError> read(std::span<std::uint8_t> buffer) override;
  [[nodiscard]] expected<std::size_t, LinkError> write(std::span<const std::uint8_t> bytes) override;
  [[nodiscard]] expected<std::size_t, LinkError> send_to(std::span<const std::uint8_t> bytes,
                                                         const UdpAddress& to);
  [[nodiscard]] int fd() const override { return fd_; }
  void close() override;
  [[nodiscard]] bool is_datagram() const override { return true; }
  [[nodiscard]] std::string describe() const override;

  [[nodiscard]] bool source_is_peer() const override;
  bool adopt_source() override;

  [[nodiscard]] UdpAddress local_address() const { return local_; }
  // The sender of the datagram read() returned last.
  [[nodiscard]] std::optional<UdpAddress> last_source() const { return last_source_; }
  // Where write() sends now: the fixed remote, else the adopted peer, else nothing.
  [[nodiscard]] std::optional<UdpAddress> destination() const { return remote_ ? remote_ : peer_; }
  // How often adopt_source() moved the destination to a new address.
  [[nodiscard]] std::uint64_t peer_changes() const { return peer_changes_; }

 private:
  UdpTransport(int fd, UdpAddress local, std::optional<UdpAddress> remote)
      : fd_{fd}, local_{local}, remote_{remote} {}
  int fd_;
  UdpAddress local_;
  std::optional<UdpAddress> remote_;
  std::optional<UdpAddress> peer_;         // udpin: adopted by the link layer
  std::optional<UdpAddress> last_source_;
  std::uint64_t peer_changes_ = 0;
};

}  // namespace skytrack::link
