#pragma once
// Endpoint strings: how every skytrack program (payload, ground station, skytrack-link) names a link.
//
//   udp:HOST:PORT           send to HOST:PORT from an ephemeral local port; replies are read
//                           (e.g. udp:127.0.0.1:14550, udp:localhost:14550)
//   udp:HOST:PORT@LPORT     the same, bound to local port LPORT
//   udpin:ADDR:PORT         listen on ADDR:PORT, reply to the sender whose frames authenticated
//                           (the link layer decides: see Transport::adopt_source) (udpin:0.0.0.0:14550)
//   serial:PATH[:BAUD]      a serial device, raw 8N1, no flow control; BAUD defaults to 57600
//                           (serial:/dev/ttyUSB0:115200)
//   pty:                    create a pseudo-terminal; other programs open its slave path, which
//   pty:LINK                OpenEndpoint::pty_path() returns (and skytrack-link prints); with LINK,
//                           a symlink LINK -> /dev/pts/N is made too and removed on close
//
// Hosts are IPv4 addresses or names resolving to IPv4. Ports are 1..65535 (udpin also takes 0:
// any free port, read back with UdpTransport::local_address()).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "skytrack/shared/enum_names.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/transport.hpp"

namespace skytrack::link {

enum class EndpointKind { udp, udpin, serial, pty };
inline constexpr EnumNames<EndpointKind, 4> kEndpointKindNames{{{"udp", EndpointKind::udp},
                                                                {"udpin", EndpointKind::udpin},
                                                                {"serial", EndpointKind::serial},
                                                                {"pty", EndpointKind::pty}}};
[[nodiscard]] const char* to_string(EndpointKind kind);

struct EndpointSpec {
  EndpointKind kind = EndpointKind::udp;
  std::string host;              // udp/udpin: host or address
  std::uint16_t port = 0;        // udp: remote port, udpin: local port
  std::uint16_t local_port = 0;  // udp: optional @LPORT (0 = ephemeral)
  std::string path;              // serial: device; pty: optional symlink
  std::uint32_t baud = 57600;    // serial only

  [[nodiscard]] std::string to_string() const;  // back to the string syntax
  friend bool operator==(const EndpointSpec&, const EndpointSpec&) = default;
};

// Parse error: `message` names what is wrong, e.g.
// "endpoint 'udp:host': expected udp:HOST:PORT (missing ':PORT')".
struct EndpointError {
  std::string message;
};

[[nodiscard]] expected<EndpointSpec, EndpointError> parse_endpoint(std::string_view text);

// An opened endpoint: the transport, plus what the user must be told (a pty's slave path).
class OpenEndpoint {
 public:
  OpenEndpoint(std::unique_ptr<Transport> transport, std::string pty_path,
               std::unique_ptr<Transport> pty_slave_hold, std::string symlink);
  ~OpenEndpoint();
  OpenEndpoint(OpenEndpoint&& other) noexcept;
  OpenEndpoint& operator=(OpenEndpoint&& other) noexcept;
  OpenEndpoint(const OpenEndpoint&) = delete;
  OpenEndpoint& operator=(const OpenEndpoint&) = delete;

  [[nodiscard]] Transport& transport() { return *transport_; }
  [[nodiscard]] const Transport& transport() const { return *transport_; }
  // The pty slave path (/dev/pts/N) for pty endpoints, empty otherwise.
  [[nodiscard]] const std::string& pty_path() const { return pty_path_; }

 private:
  void remove_symlink();
  std::unique_ptr<Transport> transport_;
  std::string pty_path_;
  // A pty endpoint keeps its own slave fd open (never read), so the master does not fail with EIO
  // while no client has it open and clients may come and go.
  std::unique_ptr<Transport> pty_slave_hold_;
  std::string symlink_;
};

[[nodiscard]] expected<OpenEndpoint, LinkError> open_endpoint(const EndpointSpec& spec);

}  // namespace skytrack::link
