#include "byte_source.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace skytrack::protocol::tools {
namespace {

speed_t baud_constant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B0;
  }
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

expected<ByteSource, std::string> ByteSource::open(const std::string& spec, int baud) {
  if (spec == "-") return ByteSource{::dup(STDIN_FILENO), Kind::stdin_stream};
  if (spec.starts_with("udp:")) {
    std::string host = "0.0.0.0";
    std::string port_text = spec.substr(4);
    if (const auto colon = port_text.rfind(':'); colon != std::string::npos) {
      host = port_text.substr(0, colon);
      port_text = port_text.substr(colon + 1);
    }
    int port = 0;
    try {
      std::size_t used = 0;
      port = std::stoi(port_text, &used);
      if (used != port_text.size() || port <= 0 || port > 65535) throw std::out_of_range{"port"};
    } catch (const std::exception&) {
      return unexpected("bad UDP port in '" + spec + "' (expected udp:PORT or udp:HOST:PORT)");
    }
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    if (::inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1) return unexpected("bad IPv4 address '" + host + "'");
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return unexpected("socket: " + errno_text());
    const int one = 1;
    (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      const std::string why = errno_text();
      ::close(fd);
      return unexpected("cannot bind UDP " + host + ":" + std::to_string(port) + ": " + why);
    }
    return ByteSource{fd, Kind::udp};
  }
  struct stat st {};
  if (::stat(spec.c_str(), &st) != 0) return unexpected("cannot open '" + spec + "': " + errno_text());
  if (S_ISCHR(st.st_mode)) {
    const speed_t speed = baud_constant(baud);
    if (speed == B0) return unexpected("unsupported baud rate " + std::to_string(baud));
    const int fd = ::open(spec.c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) return unexpected("cannot open '" + spec + "': " + errno_text());
    termios tio{};
    if (::tcgetattr(fd, &tio) == 0) {
      ::cfmakeraw(&tio);
      ::cfsetispeed(&tio, speed);
      ::cfsetospeed(&tio, speed);
      tio.c_cflag |= CLOCAL | CREAD;
      tio.c_cc[VMIN] = 0;
      tio.c_cc[VTIME] = 0;
      (void)::tcsetattr(fd, TCSANOW, &tio);
    }
    return ByteSource{fd, Kind::serial};
  }
  const int fd = ::open(spec.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return unexpected("cannot open '" + spec + "': " + errno_text());
  return ByteSource{fd, S_ISREG(st.st_mode) ? Kind::file : Kind::stdin_stream};
}

ByteSource::ByteSource(ByteSource&& other) noexcept
    : fd_{std::exchange(other.fd_, -1)}, kind_{other.kind_}, error_{std::move(other.error_)} {}

ByteSource::~ByteSource() {
  if (fd_ >= 0) ::close(fd_);
}

long ByteSource::read(std::span<std::uint8_t> into, const std::atomic<bool>& stop) {
  if (stop.load()) return -1;
  if (kind_ != Kind::file) {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, 200);
    if (r == 0 || (r < 0 && errno == EINTR)) return stop.load() ? -1 : 0;
    if (r < 0) {
      error_ = "poll: " + errno_text();
      return -1;
    }
  }
  const ssize_t n = kind_ == Kind::udp ? ::recv(fd_, into.data(), into.size(), 0) : ::read(fd_, into.data(), into.size());
  if (n < 0) {
    if (errno == EINTR || errno == EAGAIN) return stop.load() ? -1 : 0;
    error_ = "read: " + errno_text();
    return -1;
  }
  if (n == 0 && kind_ != Kind::udp) return kind_ == Kind::serial ? 0 : -1;  // EOF (a serial port just idles)
  return static_cast<long>(n);
}

}  // namespace skytrack::protocol::tools
