#pragma once
// Byte transports (STYLE.md 1–2): one narrow interface over a UDP socket, a serial port and a
// pseudo-terminal, so protocol code and the event loop never care which one they move bytes over.
//
// Contract shared by every Transport:
//  - non-blocking: read() and write() never wait;
//  - read() returns the number of bytes copied into `buffer`; 0 means "nothing to read right now"
//    (EAGAIN). A datagram transport returns one whole datagram per call (truncated to the buffer);
//  - write() returns the number of bytes accepted; 0 means "would block, try again when writable".
//    A stream (serial, pty) may accept fewer bytes than given; a datagram transport sends all or none;
//  - a peer that went away (pty slave closed, serial device unplugged) is LinkErrc::closed;
//  - fd() is the descriptor to register with EventLoop::watch(); -1 after close().
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/interface.hpp"

namespace skytrack::link {

enum class LinkErrc {
  invalid_argument,  // a bad address, port, baud rate or option (detail names it)
  resolve_failed,    // host name did not resolve
  open_failed,       // socket/open/openpty failed (sys_errno says why)
  configure_failed,  // bind/termios/fcntl failed
  io_error,          // read/write failed for a reason other than EAGAIN
  closed,            // the peer end is gone, or the transport was closed
  no_peer,           // a UDP socket with no remote yet (nobody has sent to it)
  too_large,         // a datagram larger than the socket accepts
};

[[nodiscard]] const char* to_string(LinkErrc code);

struct LinkError {
  LinkErrc code = LinkErrc::io_error;
  int sys_errno = 0;   // errno at the failure, 0 when not a system call failure
  std::string detail;  // what was being done, e.g. "bind 127.0.0.1:14550"

  // "bind 127.0.0.1:14550: open_failed: Address already in use"
  [[nodiscard]] std::string message() const;
};

// Builds a LinkError from the current errno.
[[nodiscard]] LinkError errno_error(LinkErrc code, std::string detail);

class Transport : public Interface {
 public:

  [[nodiscard]] virtual expected<std::size_t, LinkError> read(std::span<std::uint8_t> buffer) = 0;
  [[nodiscard]] virtual expected<std::size_t, LinkError> write(std::span<const std::uint8_t> bytes) = 0;
  [[nodiscard]] virtual int fd() const = 0;
  virtual void close() = 0;
  // True when each read()/write() is one datagram (UDP), false for byte streams.
  [[nodiscard]] virtual bool is_datagram() const = 0;
  // For logs: "udp 127.0.0.1:40000 -> 127.0.0.1:14550", "serial /dev/ttyUSB0 57600", "pty /dev/pts/3".
  [[nodiscard]] virtual std::string describe() const = 0;

  // Where answers go, for transports that hear from anyone (UDP). read() never changes it: the link
  // layer calls adopt_source() for a datagram once a frame in it has authenticated (verified, or on an
  // unsigned link parsed with a good checksum), so one datagram from a stranger cannot take the return
  // path (issue 11). source_is_peer(): the datagram read() returned last came from where write() goes.
  // adopt_source(): make its sender that destination; false when the destination is fixed (udp:HOST:PORT)
  // or there is only ever one peer (streams, for which source_is_peer() is always true).
  [[nodiscard]] virtual bool source_is_peer() const { return true; }
  virtual bool adopt_source() { return false; }
};

// A Transport over one already-open, non-blocking file descriptor that it owns (serial port, pty
// end, pipe, file). End of file, a hung-up tty and EIO (a pty master whose slave closed) are
// reported as LinkErrc::closed; a tty with nothing waiting reads 0 like any other empty stream.
class FdTransport : public Transport {
 public:
  FdTransport(int fd, std::string description);
  ~FdTransport() override;

  [[nodiscard]] expected<std::size_t, LinkError> read(std::span<std::uint8_t> buffer) override;
  [[nodiscard]] expected<std::size_t, LinkError> write(std::span<const std::uint8_t> bytes) override;
  [[nodiscard]] int fd() const override { return fd_; }
  void close() override;
  [[nodiscard]] bool is_datagram() const override { return false; }
  [[nodiscard]] std::string describe() const override { return description_; }

 private:
  int fd_;
  std::string description_;
  bool is_tty_;
};

}  // namespace skytrack::link
