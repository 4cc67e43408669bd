#include <skytrack/gimbal/byte_transport.hpp>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <utility>

namespace skytrack::gimbal {
namespace {

TransportError sys_error(TransportErrorCode code, const std::string& what) {
  const int e = errno;
  return TransportError{code, e, what + ": " + std::strerror(e)};
}

struct BaudEntry {
  int baud;
  speed_t speed;
};
constexpr std::array kBauds{BaudEntry{1200, B1200},     BaudEntry{2400, B2400},     BaudEntry{4800, B4800},
                            BaudEntry{9600, B9600},     BaudEntry{19200, B19200},   BaudEntry{38400, B38400},
                            BaudEntry{57600, B57600},   BaudEntry{115200, B115200}, BaudEntry{230400, B230400},
                            BaudEntry{460800, B460800}, BaudEntry{921600, B921600}};

expected<void, TransportError> make_raw(int fd, speed_t speed, const std::string& name) {
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) return unexpected(sys_error(TransportErrorCode::config_failed, "tcgetattr " + name));
  cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_cflag |= CLOCAL | CREAD | CS8;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0)
    return unexpected(sys_error(TransportErrorCode::config_failed, "cfsetspeed " + name));
  if (tcsetattr(fd, TCSANOW, &tio) != 0)
    return unexpected(sys_error(TransportErrorCode::config_failed, "tcsetattr " + name));
  return {};
}

}  // namespace

FdTransport::FdTransport(int fd, std::string name) : fd_{fd}, name_{std::move(name)}, is_tty_{::isatty(fd) == 1} {}

FdTransport::~FdTransport() {
  if (fd_ >= 0) ::close(fd_);
}

expected<std::size_t, TransportError> FdTransport::read(std::span<std::uint8_t> into) {
  if (into.empty()) return std::size_t{0};
  const ssize_t n = ::read(fd_, into.data(), into.size());
  if (n > 0) return static_cast<std::size_t>(n);
  // A raw tty with VMIN = VTIME = 0 reads 0 when nothing waits; its hang-up shows as EIO instead.
  if (n == 0) {
    if (is_tty_) return std::size_t{0};
    return unexpected(TransportError{TransportErrorCode::closed, 0, name_ + ": end of file"});
  }
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::size_t{0};
  // A pty master reads EIO while no slave is open: the other end is gone.
  if (errno == EIO) return unexpected(sys_error(TransportErrorCode::closed, "read " + name_));
  return unexpected(sys_error(TransportErrorCode::io_error, "read " + name_));
}

expected<std::size_t, TransportError> FdTransport::write(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return std::size_t{0};
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  if (n >= 0) return static_cast<std::size_t>(n);
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::size_t{0};
  if (errno == EIO) return unexpected(sys_error(TransportErrorCode::closed, "write " + name_));
  return unexpected(sys_error(TransportErrorCode::io_error, "write " + name_));
}

bool is_standard_baud(int baud) {
  for (const auto& b : kBauds)
    if (b.baud == baud) return true;
  return false;
}

expected<std::unique_ptr<FdTransport>, TransportError> open_serial(const std::string& path, int baud) {
  speed_t speed = B0;
  for (const auto& b : kBauds)
    if (b.baud == baud) speed = b.speed;
  if (speed == B0)
    return unexpected(TransportError{TransportErrorCode::config_failed, 0,
                                     "baud rate " + std::to_string(baud) + " is not a standard rate"});
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return unexpected(sys_error(TransportErrorCode::open_failed, "open " + path));
  auto transport = std::make_unique<FdTransport>(fd, path);
  if (auto raw = make_raw(fd, speed, path); !raw) return unexpected(raw.error());
  tcflush(fd, TCIOFLUSH);
  return transport;
}

PtyPair::PtyPair(PtyPair&& o) noexcept
    : device{std::move(o.device)}, slave_path{std::move(o.slave_path)},
      slave_keepalive_fd{std::exchange(o.slave_keepalive_fd, -1)} {}

PtyPair& PtyPair::operator=(PtyPair&& o) noexcept {
  if (this != &o) {
    if (slave_keepalive_fd >= 0) ::close(slave_keepalive_fd);
    device = std::move(o.device);
    slave_path = std::move(o.slave_path);
    slave_keepalive_fd = std::exchange(o.slave_keepalive_fd, -1);
  }
  return *this;
}

PtyPair::~PtyPair() {
  if (slave_keepalive_fd >= 0) ::close(slave_keepalive_fd);
}

expected<PtyPair, TransportError> open_pty_pair() {
  int master = -1;
  int slave = -1;
  std::array<char, 128> name{};
  if (openpty(&master, &slave, name.data(), nullptr, nullptr) != 0)
    return unexpected(sys_error(TransportErrorCode::open_failed, "openpty"));
  PtyPair pair;
  pair.device = std::make_unique<FdTransport>(master, "pty master");
  pair.slave_path = name.data();
  pair.slave_keepalive_fd = slave;
  if (auto raw = make_raw(master, B115200, "pty master"); !raw) return unexpected(raw.error());
  if (auto raw = make_raw(slave, B115200, pair.slave_path); !raw) return unexpected(raw.error());
  const int flags = fcntl(master, F_GETFL);
  if (flags < 0 || fcntl(master, F_SETFL, flags | O_NONBLOCK) != 0)
    return unexpected(sys_error(TransportErrorCode::config_failed, "fcntl pty master"));
  fcntl(master, F_SETFD, FD_CLOEXEC);
  fcntl(slave, F_SETFD, FD_CLOEXEC);
  return pair;
}

}  // namespace skytrack::gimbal
