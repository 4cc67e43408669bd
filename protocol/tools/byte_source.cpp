#include "byte_source.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <string_view>

namespace skytrack::protocol::tools {
namespace {

bool names_an_endpoint(const std::string& spec) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) return false;
  const std::string_view kind{spec.data(), colon};
  constexpr std::array<std::string_view, 4> kKinds{"udp", "udpin", "serial", "pty"};
  for (const auto k : kKinds)
    if (kind == k) return true;
  return false;
}

}  // namespace

expected<ByteSource, std::string> ByteSource::open(const std::string& spec, std::uint32_t baud) {
  if (spec == "-") {
    const int fd = ::dup(STDIN_FILENO);
    if (fd < 0) return unexpected("cannot read stdin: " + std::string{std::strerror(errno)});
    return ByteSource{std::make_unique<link::FdTransport>(fd, "stdin"), true};
  }
  if (names_an_endpoint(spec)) {
    auto parsed = link::parse_endpoint(spec);
    if (!parsed) return unexpected(parsed.error().message);
    auto endpoint = link::open_endpoint(*parsed);
    if (!endpoint) return unexpected(endpoint.error().message());
    return ByteSource{std::move(*endpoint)};
  }
  struct stat st {};
  if (::stat(spec.c_str(), &st) != 0) return unexpected("cannot open '" + spec + "': " + std::strerror(errno));
  if (S_ISCHR(st.st_mode)) {
    link::EndpointSpec serial;
    serial.kind = link::EndpointKind::serial;
    serial.path = spec;
    serial.baud = baud;
    auto endpoint = link::open_endpoint(serial);
    if (!endpoint) return unexpected(endpoint.error().message());
    return ByteSource{std::move(*endpoint)};
  }
  const int fd = ::open(spec.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return unexpected("cannot open '" + spec + "': " + std::strerror(errno));
  // A FIFO is read like stdin (polled, flushed per frame); both end at end of file.
  return ByteSource{std::make_unique<link::FdTransport>(fd, "file " + spec), !S_ISREG(st.st_mode)};
}

long ByteSource::read(std::span<std::uint8_t> into, const std::atomic<bool>& stop) {
  if (stop.load()) return -1;
  if (live_) {
    pollfd p{transport_->fd(), POLLIN, 0};
    const int r = ::poll(&p, 1, 200);
    if (r == 0 || (r < 0 && errno == EINTR)) return stop.load() ? -1 : 0;
    if (r < 0) {
      error_ = "poll " + transport_->describe() + ": " + std::strerror(errno);
      return -1;
    }
  }
  auto n = transport_->read(into);
  if (!n) {
    // End of file is how a file or stdin ends; a link that closes (a serial device unplugged) failed.
    if (n.error().code != link::LinkErrc::closed || endpoint_) error_ = n.error().message();
    return -1;
  }
  return static_cast<long>(*n);
}

}  // namespace skytrack::protocol::tools
