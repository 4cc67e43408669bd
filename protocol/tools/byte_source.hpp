#pragma once
// Where `skytrack-mav dump` reads bytes from: a file or stdin (until end of file), or a link named the
// way every skytrack program names one (udpin:ADDR:PORT, serial:PATH[:BAUD], pty:[LINK], udp:HOST:PORT;
// shared/endpoint.hpp), or a bare character device, taken as a serial port at `baud` (until stopped).
// The bytes come through link::Transport like everywhere else; the parser gets spans.
#include <skytrack/shared/endpoint.hpp>
#include <skytrack/shared/expected.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

namespace skytrack::protocol::tools {

class ByteSource {
 public:
  // "-" = stdin; an endpoint string; a character device = serial at `baud`; anything else a file.
  [[nodiscard]] static expected<ByteSource, std::string> open(const std::string& spec, std::uint32_t baud);

  // Reads what is available (waiting up to ~200 ms on a live source): bytes read, 0 when nothing came
  // in time, -1 at the end (end of file, `stop` set, or a failure, which error() then names).
  [[nodiscard]] long read(std::span<std::uint8_t> into, const std::atomic<bool>& stop);
  // Live sources (stdin, links) are polled and their output flushed per frame.
  [[nodiscard]] bool live() const { return live_; }
  // What is being read, e.g. "serial /dev/ttyUSB0 57600", "pty /dev/pts/3", "file capture.bin".
  [[nodiscard]] std::string describe() const { return transport_->describe(); }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  ByteSource(std::unique_ptr<link::Transport> owned, bool live) : owned_{std::move(owned)}, live_{live} {
    transport_ = owned_.get();
  }
  explicit ByteSource(link::OpenEndpoint endpoint) : endpoint_{std::move(endpoint)}, live_{true} {
    transport_ = &endpoint_->transport();
  }
  std::optional<link::OpenEndpoint> endpoint_;  // a link (keeps a pty's symlink and slave hold)
  std::unique_ptr<link::Transport> owned_;      // a file or stdin
  link::Transport* transport_ = nullptr;        // whichever of the two; both live on the heap
  bool live_ = false;
  std::string error_;
};

}  // namespace skytrack::protocol::tools
