#include "skytrack/shared/endpoint.hpp"

#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <system_error>
#include <utility>

#include "skytrack/shared/serial.hpp"
#include "skytrack/shared/udp.hpp"

namespace skytrack::link {
namespace {

// Room for bursts while the reader is descheduled (the kernel caps it at net.core.rmem_max).
constexpr int kReceiveBufferBytes = 1 << 20;

constexpr const char* kSyntax =
    "expected udp:HOST:PORT[@LPORT], udpin:ADDR:PORT, serial:PATH[:BAUD] or pty:[LINK]";

template <typename T>
bool parse_number(std::string_view text, T& out) {
  if (text.empty()) return false;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc{} && ptr == end;
}

unexpected<EndpointError> fail(std::string_view text, const std::string& why) {
  return unexpected(EndpointError{"endpoint '" + std::string{text} + "': " + why});
}

bool parse_port(std::string_view text, bool allow_zero, std::uint16_t& port) {
  std::uint32_t value = 0;
  if (!parse_number(text, value) || value > 65535 || (value == 0 && !allow_zero)) return false;
  port = static_cast<std::uint16_t>(value);
  return true;
}

}  // namespace

// The names are string literals, so the view's data is NUL-terminated.
const char* to_string(EndpointKind kind) { return name_of(kEndpointKindNames, kind, "unknown").data(); }

std::string EndpointSpec::to_string() const {
  switch (kind) {
    case EndpointKind::udp:
      return "udp:" + host + ":" + std::to_string(port) + (local_port != 0 ? "@" + std::to_string(local_port) : "");
    case EndpointKind::udpin: return "udpin:" + host + ":" + std::to_string(port);
    case EndpointKind::serial: return "serial:" + path + ":" + std::to_string(baud);
    case EndpointKind::pty: return "pty:" + path;
  }
  return {};
}

expected<EndpointSpec, EndpointError> parse_endpoint(std::string_view text) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) return fail(text, std::string{"no kind before ':'; "} + kSyntax);
  const std::string_view kind = text.substr(0, colon);
  const std::string_view rest = text.substr(colon + 1);
  const auto named = value_of(kEndpointKindNames, kind);
  if (!named) return fail(text, "unknown kind '" + std::string{kind} + "'; " + kSyntax);
  EndpointSpec spec;
  spec.kind = *named;
  if (spec.kind == EndpointKind::udp || spec.kind == EndpointKind::udpin) {
    std::string_view hostport = rest;
    if (spec.kind == EndpointKind::udp) {
      if (const auto at = rest.find('@'); at != std::string_view::npos) {
        if (!parse_port(rest.substr(at + 1), false, spec.local_port)) {
          return fail(text, "local port '" + std::string{rest.substr(at + 1)} + "' is not in 1..65535");
        }
        hostport = rest.substr(0, at);
      }
    }
    const auto last = hostport.rfind(':');
    if (last == std::string_view::npos) {
      return fail(text, "expected " + std::string{kind} + ":HOST:PORT (missing ':PORT')");
    }
    spec.host = std::string{hostport.substr(0, last)};
    if (spec.host.empty()) return fail(text, "empty host");
    if (spec.host.find(':') != std::string::npos) return fail(text, "host '" + spec.host + "' has a ':' (IPv4 only)");
    const auto port_text = hostport.substr(last + 1);
    if (!parse_port(port_text, spec.kind == EndpointKind::udpin, spec.port)) {
      return fail(text, "port '" + std::string{port_text} + "' is not in " +
                            (spec.kind == EndpointKind::udpin ? "0..65535" : "1..65535"));
    }
    return spec;
  }
  if (spec.kind == EndpointKind::serial) {
    spec.path = std::string{rest};
    if (const auto last = rest.rfind(':'); last != std::string_view::npos) {
      const auto baud_text = rest.substr(last + 1);
      std::uint32_t baud = 0;
      if (!parse_number(baud_text, baud)) {
        return fail(text, "baud rate '" + std::string{baud_text} + "' is not a number");
      }
      if (!is_supported_baud(baud)) {
        return fail(text, "baud rate " + std::to_string(baud) + " is not one termios can set (e.g. 9600, 57600, 115200)");
      }
      spec.baud = baud;
      spec.path = std::string{rest.substr(0, last)};
    }
    if (spec.path.empty()) return fail(text, "empty device path (serial:/dev/ttyUSB0:57600)");
    return spec;
  }
  spec.path = std::string{rest};  // pty: the optional link to make to the pty's slave side
  return spec;
}

OpenEndpoint::OpenEndpoint(std::unique_ptr<Transport> transport, std::string pty_path,
                           std::unique_ptr<Transport> pty_slave_hold, std::string symlink)
    : transport_{std::move(transport)},
      pty_path_{std::move(pty_path)},
      pty_slave_hold_{std::move(pty_slave_hold)},
      symlink_{std::move(symlink)} {}

OpenEndpoint::OpenEndpoint(OpenEndpoint&& other) noexcept
    : transport_{std::move(other.transport_)},
      pty_path_{std::move(other.pty_path_)},
      pty_slave_hold_{std::move(other.pty_slave_hold_)},
      symlink_{std::exchange(other.symlink_, std::string{})} {}

OpenEndpoint& OpenEndpoint::operator=(OpenEndpoint&& other) noexcept {
  if (this != &other) {
    remove_symlink();
    transport_ = std::move(other.transport_);
    pty_path_ = std::move(other.pty_path_);
    pty_slave_hold_ = std::move(other.pty_slave_hold_);
    symlink_ = std::exchange(other.symlink_, std::string{});
  }
  return *this;
}

OpenEndpoint::~OpenEndpoint() { remove_symlink(); }

void OpenEndpoint::remove_symlink() {
  if (symlink_.empty()) return;
  std::error_code ignored;
  if (std::filesystem::is_symlink(symlink_, ignored)) std::filesystem::remove(symlink_, ignored);
  symlink_.clear();
}

expected<OpenEndpoint, LinkError> open_endpoint(const EndpointSpec& spec) {
  switch (spec.kind) {
    case EndpointKind::udp:
    case EndpointKind::udpin: {
      // udp: host:port is where we send (from local_port); udpin: where we listen.
      auto address = resolve_ipv4(spec.host, spec.port);
      if (!address) return unexpected(address.error());
      UdpOptions options;
      if (spec.kind == EndpointKind::udp) {
        options.bind = UdpAddress{0, spec.local_port};
        options.remote = *address;
      } else {
        options.bind = *address;
      }
      options.receive_buffer_bytes = kReceiveBufferBytes;
      auto udp = UdpTransport::open(options);
      if (!udp) return unexpected(udp.error());
      return OpenEndpoint{std::move(*udp), {}, nullptr, {}};
    }
    case EndpointKind::serial: {
      auto port = open_serial(spec.path, spec.baud);
      if (!port) return unexpected(port.error());
      return OpenEndpoint{std::move(*port), {}, nullptr, {}};
    }
    case EndpointKind::pty: {
      auto pair = PtyPair::open();
      if (!pair) return unexpected(pair.error());
      std::string path = pair->slave_path();
      if (!spec.path.empty()) {
        std::error_code ec;
        // Replace a stale link from an earlier run, never a real file.
        if (std::filesystem::is_symlink(spec.path, ec)) std::filesystem::remove(spec.path, ec);
        if (::symlink(path.c_str(), spec.path.c_str()) != 0) {
          return unexpected(errno_error(LinkErrc::configure_failed, "symlink " + spec.path + " -> " + path));
        }
      }
      return OpenEndpoint{pair->take_master(), path, pair->take_slave(), spec.path};
    }
  }
  return unexpected(LinkError{LinkErrc::invalid_argument, 0, "unknown endpoint kind"});
}

}  // namespace skytrack::link
