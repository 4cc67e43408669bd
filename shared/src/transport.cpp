#include "skytrack/shared/transport.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace skytrack::link {

const char* to_string(LinkErrc code) {
  switch (code) {
    case LinkErrc::invalid_argument: return "invalid_argument";
    case LinkErrc::resolve_failed: return "resolve_failed";
    case LinkErrc::open_failed: return "open_failed";
    case LinkErrc::configure_failed: return "configure_failed";
    case LinkErrc::io_error: return "io_error";
    case LinkErrc::closed: return "closed";
    case LinkErrc::no_peer: return "no_peer";
    case LinkErrc::too_large: return "too_large";
  }
  return "unknown";
}

std::string LinkError::message() const {
  std::string text = detail.empty() ? std::string{} : detail + ": ";
  text += to_string(code);
  if (sys_errno != 0) {
    text += ": ";
    text += std::strerror(sys_errno);
  }
  return text;
}

LinkError errno_error(LinkErrc code, std::string detail) {
  return LinkError{code, errno, std::move(detail)};
}

namespace {
bool hung_up(int fd) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 0) > 0 && (p.revents & POLLHUP) != 0;
}
}  // namespace

FdTransport::FdTransport(int fd, std::string description)
    : fd_{fd}, description_{std::move(description)}, is_tty_{fd >= 0 && ::isatty(fd) == 1} {}

FdTransport::~FdTransport() { close(); }

void FdTransport::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

expected<std::size_t, LinkError> FdTransport::read(std::span<std::uint8_t> buffer) {
  if (fd_ < 0) return unexpected(LinkError{LinkErrc::closed, 0, "read " + description_});
  if (buffer.empty()) return std::size_t{0};
  for (;;) {
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0) {
      // A raw tty (VMIN = VTIME = 0) reads 0 when nothing waits, and also once hung up (the other
      // end of a pty closed, the device unplugged); only poll's POLLHUP tells the two apart.
      if (is_tty_ && !hung_up(fd_)) return std::size_t{0};
      return unexpected(LinkError{LinkErrc::closed, 0, "read " + description_ + ": end of file"});
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return std::size_t{0};
    // A pty master reads EIO once no process holds the slave open.
    if (errno == EIO) return unexpected(errno_error(LinkErrc::closed, "read " + description_));
    return unexpected(errno_error(LinkErrc::io_error, "read " + description_));
  }
}

expected<std::size_t, LinkError> FdTransport::write(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) return unexpected(LinkError{LinkErrc::closed, 0, "write " + description_});
  if (bytes.empty()) return std::size_t{0};
  for (;;) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return std::size_t{0};
    if (errno == EIO) return unexpected(errno_error(LinkErrc::closed, "write " + description_));
    return unexpected(errno_error(LinkErrc::io_error, "write " + description_));
  }
}

}  // namespace skytrack::link
