// The SocketCAN transport (built only with SKYTRACK_WITH_SOCKETCAN).
#include <skytrack/gimbal/can_bus.hpp>

#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace skytrack::gimbal {
namespace {

CanError sys_error(CanErrorCode code, const std::string& what) {
  const int e = errno;
  return CanError{code, e, what + ": " + std::strerror(e)};
}

class SocketCanBus final : public CanBus {
 public:
  SocketCanBus(int fd, std::string name) : fd_{fd}, name_{std::move(name)} {}
  ~SocketCanBus() override { ::close(fd_); }
  [[nodiscard]] expected<void, CanError> send(const can_frame& frame) override {
    const ssize_t n = ::write(fd_, &frame, sizeof frame);
    if (n == static_cast<ssize_t>(sizeof frame)) return {};
    if (n < 0) return unexpected(sys_error(CanErrorCode::io_error, "write " + name_));
    return unexpected(CanError{CanErrorCode::io_error, 0, "short write on " + name_});
  }
  [[nodiscard]] expected<std::optional<can_frame>, CanError> receive() override {
    can_frame f{};
    const ssize_t n = ::read(fd_, &f, sizeof f);
    if (n == static_cast<ssize_t>(sizeof f)) return std::optional<can_frame>{f};
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return std::optional<can_frame>{};
    if (n < 0) return unexpected(sys_error(CanErrorCode::io_error, "read " + name_));
    return unexpected(CanError{CanErrorCode::bad_frame, 0, "short read on " + name_});
  }
  [[nodiscard]] int fd() const override { return fd_; }

 private:
  int fd_;
  std::string name_;
};

}  // namespace

expected<std::unique_ptr<CanBus>, CanError> open_socketcan(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    return unexpected(CanError{CanErrorCode::open_failed, 0, "bad CAN interface name '" + interface + "'"});
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const bool no_af = errno == EAFNOSUPPORT;
    return unexpected(sys_error(no_af ? CanErrorCode::unsupported : CanErrorCode::open_failed,
                                "socket(PF_CAN) (the kernel has no SocketCAN?)"));
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, interface.c_str(), interface.size() + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    auto err = sys_error(CanErrorCode::open_failed, "CAN interface " + interface);
    ::close(fd);
    return unexpected(err);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) {
    auto err = sys_error(CanErrorCode::open_failed, "bind " + interface);
    ::close(fd);
    return unexpected(err);
  }
  return std::unique_ptr<CanBus>{std::make_unique<SocketCanBus>(fd, interface)};
}

}  // namespace skytrack::gimbal
