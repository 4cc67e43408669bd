#include "skytrack/shared/serial.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <utility>

namespace skytrack::link {
namespace {

struct BaudEntry {
  std::uint32_t rate;
  speed_t code;
};

constexpr std::array kBauds{
    BaudEntry{50, B50},           BaudEntry{75, B75},           BaudEntry{110, B110},
    BaudEntry{134, B134},         BaudEntry{150, B150},         BaudEntry{200, B200},
    BaudEntry{300, B300},         BaudEntry{600, B600},         BaudEntry{1200, B1200},
    BaudEntry{1800, B1800},       BaudEntry{2400, B2400},       BaudEntry{4800, B4800},
    BaudEntry{9600, B9600},       BaudEntry{19200, B19200},     BaudEntry{38400, B38400},
    BaudEntry{57600, B57600},     BaudEntry{115200, B115200},   BaudEntry{230400, B230400},
    BaudEntry{460800, B460800},   BaudEntry{500000, B500000},   BaudEntry{576000, B576000},
    BaudEntry{921600, B921600},   BaudEntry{1000000, B1000000}, BaudEntry{1152000, B1152000},
    BaudEntry{1500000, B1500000}, BaudEntry{2000000, B2000000}, BaudEntry{2500000, B2500000},
    BaudEntry{3000000, B3000000}, BaudEntry{3500000, B3500000}, BaudEntry{4000000, B4000000},
};

bool baud_code(std::uint32_t baud, speed_t& code) {
  for (const auto& e : kBauds) {
    if (e.rate == baud) {
      code = e.code;
      return true;
    }
  }
  return false;
}

expected<void, LinkError> set_nonblocking(int fd, const std::string& what) {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    return unexpected(errno_error(LinkErrc::configure_failed, what + ": O_NONBLOCK"));
  }
  if (::fcntl(fd, F_SETFD, FD_CLOEXEC) != 0) {
    return unexpected(errno_error(LinkErrc::configure_failed, what + ": FD_CLOEXEC"));
  }
  return {};
}

}  // namespace

bool is_supported_baud(std::uint32_t baud) {
  speed_t code{};
  return baud_code(baud, code);
}

expected<void, LinkError> make_raw(int fd, std::uint32_t baud) {
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) return unexpected(errno_error(LinkErrc::configure_failed, "tcgetattr"));
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (baud != 0) {
    speed_t code{};
    if (!baud_code(baud, code)) {
      return unexpected(LinkError{LinkErrc::invalid_argument, 0,
                                  "baud rate " + std::to_string(baud) + " is not one termios can set"});
    }
    ::cfsetispeed(&tio, code);
    ::cfsetospeed(&tio, code);
  }
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) return unexpected(errno_error(LinkErrc::configure_failed, "tcsetattr"));
  return {};
}

expected<std::unique_ptr<FdTransport>, LinkError> open_serial(const std::string& path, std::uint32_t baud) {
  if (!is_supported_baud(baud)) {
    return unexpected(LinkError{LinkErrc::invalid_argument, 0,
                                "serial " + path + ": baud rate " + std::to_string(baud) +
                                    " is not one termios can set (e.g. 9600, 57600, 115200)"});
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return unexpected(errno_error(LinkErrc::open_failed, "open serial " + path));
  auto port = std::make_unique<FdTransport>(fd, "serial " + path + " " + std::to_string(baud));
  if (auto raw = make_raw(fd, baud); !raw) {
    LinkError e = raw.error();
    e.detail = "serial " + path + ": " + e.detail;
    return unexpected(std::move(e));
  }
  // Bytes that arrived before we opened the port belong to nobody's frame.
  ::tcflush(fd, TCIOFLUSH);
  return port;
}

expected<PtyPair, LinkError> PtyPair::open() {
  int master = -1;
  int slave = -1;
  char name[256] = {};
  if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) {
    return unexpected(errno_error(LinkErrc::open_failed, "openpty"));
  }
  const std::string path{name};
  auto m = std::make_unique<FdTransport>(master, "pty master of " + path);
  auto s = std::make_unique<FdTransport>(slave, "pty " + path);
  for (int fd : {master, slave}) {
    if (auto nb = set_nonblocking(fd, "pty " + path); !nb) return unexpected(nb.error());
  }
  // The slave carries the line discipline; raw there makes the pair binary clean both ways.
  if (auto raw = make_raw(slave, 0); !raw) return unexpected(raw.error());
  if (auto raw = make_raw(master, 0); !raw) return unexpected(raw.error());
  return PtyPair{std::move(m), std::move(s), path};
}

}  // namespace skytrack::link
