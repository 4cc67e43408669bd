#pragma once
// UDP transport (IPv4). Two roles, chosen by UdpOptions:
//  - `remote` set: every write() goes to that address (udp:HOST:PORT); replies from anyone are read;
//  - `remote` unset: write() goes to whoever sent the last datagram (udpin:ADDR:PORT, "reply to the
//    last sender"); before anyone has sent, write() fails with LinkErrc::no_peer.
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

  [[nodiscard]] UdpAddress local_address() const { return local_; }
  [[nodiscard]] std::optional<UdpAddress> last_sender() const { return last_sender_; }
  // Where write() sends now: the fixed remote, else the last sender, else nothing.
  [[nodiscard]] std::optional<UdpAddress> destination() const { return remote_ ? remote_ : last_sender_; }

 private:
  UdpTransport(int fd, UdpAddress local, std::optional<UdpAddress> remote)
      : fd_{fd}, local_{local}, remote_{remote} {}
  int fd_;
  UdpAddress local_;
  std::optional<UdpAddress> remote_;
  std::optional<UdpAddress> last_sender_;
};

}  // namespace skytrack::link
