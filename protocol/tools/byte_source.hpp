#pragma once
// Where `skytrack-mav dump` reads bytes from: a file or stdin (until end of file), a UDP port or a serial
// device (until stopped). Only this tool touches descriptors; the parser gets spans.
#include <skytrack/shared/expected.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace skytrack::protocol::tools {

class ByteSource {
 public:
  enum class Kind { file, stdin_stream, udp, serial };
  // "-" = stdin, "udp:PORT" or "udp:HOST:PORT", a character device = serial (raw, at `baud`), else a file.
  [[nodiscard]] static expected<ByteSource, std::string> open(const std::string& spec, int baud);
  ByteSource(ByteSource&& other) noexcept;
  ByteSource& operator=(ByteSource&&) = delete;
  ByteSource(const ByteSource&) = delete;
  ByteSource& operator=(const ByteSource&) = delete;
  ~ByteSource();

  // Reads what is available (waiting up to ~200 ms): bytes read, 0 when nothing came in time, -1 at the end
  // (end of file, read error, or `stop` set).
  [[nodiscard]] long read(std::span<std::uint8_t> into, const std::atomic<bool>& stop);
  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] bool live() const { return kind_ != Kind::file; }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  ByteSource(int fd, Kind kind) : fd_{fd}, kind_{kind} {}
  int fd_;
  Kind kind_;
  std::string error_;
};

}  // namespace skytrack::protocol::tools
