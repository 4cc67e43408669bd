#pragma once
// .tlog: the telemetry-log layout pymavlink, MAVProxy, Mission Planner and QGroundControl read.
//   repeated { uint64 big-endian microseconds since the Unix epoch | one MAVLink frame as on the wire }
// no file header. Signed frames are written without their signature, the signed flag cleared and the
// checksum recomputed (mavlink-devguide message_signing.md, "Logging").
#include <skytrack/protocol/frame.hpp>
#include <skytrack/shared/expected.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace skytrack::protocol {

enum class TlogError : std::uint8_t { cannot_open, write_failed, not_a_frame };
[[nodiscard]] std::string_view to_string(TlogError e);

class TlogWriter {
 public:
  // Creates (or, with append, extends) the file.
  [[nodiscard]] static expected<TlogWriter, TlogError> open(const std::filesystem::path& path, bool append = false);
  [[nodiscard]] expected<void, TlogError> write(std::uint64_t unix_us, const Frame& frame);
  // Raw bytes of one frame (e.g. just encoded): decoded first so a signature can be stripped.
  [[nodiscard]] expected<void, TlogError> write(std::uint64_t unix_us, std::span<const std::uint8_t> frame_bytes);
  [[nodiscard]] expected<void, TlogError> flush();

 private:
  explicit TlogWriter(std::ofstream out) : out_{std::move(out)} {}
  std::ofstream out_;
};

struct TlogRecord {
  std::uint64_t unix_us = 0;
  Frame frame;
};

struct TlogStats {
  std::uint64_t records = 0;
  std::uint64_t skipped_bytes = 0;   // bytes skipped to find the next record after a damaged one
  std::uint64_t unknown_id = 0;      // records of messages outside the dialect, skipped whole
  bool truncated_tail = false;       // the file ends inside a record
};

// Reads record by record through a bounded buffer; a damaged record is skipped by scanning for the next
// position where a start byte follows 8 bytes of time and the frame's checksum holds.
class TlogReader {
 public:
  [[nodiscard]] static expected<TlogReader, TlogError> open(const std::filesystem::path& path);
  // The next record, or nullopt at the end of the file.
  [[nodiscard]] std::optional<TlogRecord> next();
  [[nodiscard]] const TlogStats& stats() const { return stats_; }

 private:
  explicit TlogReader(std::ifstream in) : in_{std::move(in)} {}
  // Makes at least `want` bytes available after pos_ if the file has them; false at end of file.
  bool fill(std::size_t want);
  std::ifstream in_;
  std::vector<std::uint8_t> buffer_;
  std::size_t pos_ = 0;
  bool eof_ = false;
  bool in_sync_ = true;  // the last record read was good (or none yet)
  TlogStats stats_;
};

}  // namespace skytrack::protocol
