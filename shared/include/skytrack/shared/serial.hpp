#pragma once
// Serial ports and pseudo-terminals: raw termios (8N1, no flow control, no echo, no line editing),
// non-blocking. A pty ignores the baud rate (bytes cross at memory speed); a test that needs the real
// link rate paces bytes itself (skytrack-link does).
#include <cstdint>
#include <memory>
#include <string>

#include "skytrack/shared/transport.hpp"

namespace skytrack::link {

// Puts a terminal fd into raw 8N1 mode without flow control; baud 0 leaves the speed alone.
[[nodiscard]] expected<void, LinkError> make_raw(int fd, std::uint32_t baud);

// True for the rates termios can set (50 … 4000000: 9600, 19200, 38400, 57600, 115200, …).
[[nodiscard]] bool is_supported_baud(std::uint32_t baud);

// Opens a serial device (e.g. /dev/ttyUSB0) raw at `baud`; fails with invalid_argument for a rate
// termios cannot set, open_failed/configure_failed with errno otherwise.
[[nodiscard]] expected<std::unique_ptr<FdTransport>, LinkError> open_serial(const std::string& path,
                                                                            std::uint32_t baud);

// A pseudo-terminal pair, both ends raw and non-blocking. The master is what a program owns; the
// slave path (/dev/pts/N) is what another program opens as if it were a serial device.
class PtyPair {
 public:
  [[nodiscard]] static expected<PtyPair, LinkError> open();

  [[nodiscard]] FdTransport& master() { return *master_; }
  [[nodiscard]] FdTransport& slave() { return *slave_; }
  [[nodiscard]] const std::string& slave_path() const { return slave_path_; }
  // Hand an end over (e.g. to a code under test); the pair no longer owns it.
  [[nodiscard]] std::unique_ptr<FdTransport> take_master() { return std::move(master_); }
  [[nodiscard]] std::unique_ptr<FdTransport> take_slave() { return std::move(slave_); }

 private:
  PtyPair(std::unique_ptr<FdTransport> m, std::unique_ptr<FdTransport> s, std::string path)
      : master_{std::move(m)}, slave_{std::move(s)}, slave_path_{std::move(path)} {}
  std::unique_ptr<FdTransport> master_;
  std::unique_ptr<FdTransport> slave_;
  std::string slave_path_;
};

}  // namespace skytrack::link
