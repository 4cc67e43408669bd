#pragma once
// A minimal byte transport for the serial gimbal backend (STYLE.md 1: passed in, not inherited).
// Written here so the gimbal does not wait for shared/'s links; it is deliberately the same shape
// (non-blocking read/write on spans + the fd for an event loop), so an adapter over shared/'s
// serial port can replace FdTransport later without touching the backend.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <skytrack/shared/expected.hpp>

namespace skytrack::gimbal {

enum class TransportErrorCode : std::uint8_t { open_failed, config_failed, io_error, closed };
[[nodiscard]] constexpr std::string_view to_string(TransportErrorCode c) {
  switch (c) {
    case TransportErrorCode::open_failed: return "open failed";
    case TransportErrorCode::config_failed: return "configuration failed";
    case TransportErrorCode::io_error: return "i/o error";
    case TransportErrorCode::closed: return "closed by the other end";
  }
  return "?";
}

struct TransportError {
  TransportErrorCode code = TransportErrorCode::io_error;
  int sys_errno = 0;
  std::string what;  // e.g. "open /dev/ttyS1: No such file or directory"
};

class ByteTransport {
 public:
  virtual ~ByteTransport() = default;
  ByteTransport() = default;
  ByteTransport(const ByteTransport&) = delete;
  ByteTransport& operator=(const ByteTransport&) = delete;
  // Non-blocking: returns how many bytes were read (0 when none are waiting).
  [[nodiscard]] virtual expected<std::size_t, TransportError> read(std::span<std::uint8_t> into) = 0;
  // Non-blocking: returns how many bytes were accepted (may be fewer than given, even 0).
  [[nodiscard]] virtual expected<std::size_t, TransportError> write(std::span<const std::uint8_t> bytes) = 0;
  // The descriptor to wait on in an event loop, or -1.
  [[nodiscard]] virtual int fd() const = 0;
};

// Owns a non-blocking file descriptor (a tty, a pty side, a pipe).
class FdTransport final : public ByteTransport {
 public:
  FdTransport(int fd, std::string name);
  ~FdTransport() override;
  [[nodiscard]] expected<std::size_t, TransportError> read(std::span<std::uint8_t> into) override;
  [[nodiscard]] expected<std::size_t, TransportError> write(std::span<const std::uint8_t> bytes) override;
  [[nodiscard]] int fd() const override { return fd_; }
  [[nodiscard]] const std::string& name() const { return name_; }

 private:
  int fd_;
  std::string name_;
  bool is_tty_;
};

// Opens a serial device raw (8N1, no flow control, no echo), non-blocking, at `baud`
// (one of the standard rates 1200…921600; a pty accepts and ignores it).
[[nodiscard]] expected<std::unique_ptr<FdTransport>, TransportError> open_serial(const std::string& path,
                                                                                 int baud);
[[nodiscard]] bool is_standard_baud(int baud);

// A pseudo-terminal pair for tests: `device` is a raw pty master the simulated controller owns;
// `slave_path` is the /dev/pts/N a driver opens with open_serial() as if it were a real port.
struct PtyPair {
  std::unique_ptr<FdTransport> device;
  std::string slave_path;
  int slave_keepalive_fd = -1;  // held open so the master never sees a hang-up between opens
  PtyPair() = default;
  PtyPair(PtyPair&&) noexcept;
  PtyPair& operator=(PtyPair&&) noexcept;
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;
  ~PtyPair();
};
[[nodiscard]] expected<PtyPair, TransportError> open_pty_pair();

}  // namespace skytrack::gimbal
