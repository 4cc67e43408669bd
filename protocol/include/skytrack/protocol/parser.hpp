#pragma once
// StreamParser: MAVLink 1/2 frames out of a byte stream (serial, pty, UDP datagrams, files), fed with spans.
// It never touches a file descriptor. It resynchronises by itself: bytes before a start byte are garbage; a
// start byte whose frame fails (bad checksum, id not in the dialect) was a false start and the search
// restarts one byte after it, so a stray 0xFD never swallows the frames that follow.
//
// Counters: global, and per sender (sysid, compid) for senders that have sent at least one good frame (a
// corrupted header would otherwise invent senders; the table is bounded).
#include <skytrack/protocol/frame.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <vector>

namespace skytrack::protocol {

struct SenderStats {
  std::uint64_t good = 0;             // frames accepted
  std::uint64_t bad_crc = 0;          // checksum failures with this sender's header
  std::uint64_t unknown_id = 0;       // well-framed ids outside the dialect (not checkable)
  std::uint64_t incompat_dropped = 0;  // frames with incompat flags we do not know
  std::uint64_t lost = 0;             // frames missing from sequence gaps (wrap-around handled)
  std::uint64_t out_of_order = 0;     // duplicates or late frames (seq jumped back)
  std::uint8_t last_seq = 0;
};

struct ParserStats {
  std::uint64_t bytes = 0;            // bytes fed
  std::uint64_t garbage_bytes = 0;    // bytes that belonged to no good frame
  std::uint64_t good = 0;
  std::uint64_t bad_crc = 0;
  std::uint64_t unknown_id = 0;
  std::uint64_t incompat_dropped = 0;
  std::uint64_t lost = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t v1_frames = 0;
  std::uint64_t signed_frames = 0;
};

class StreamParser {
 public:
  static constexpr std::size_t max_senders = 256;

  // Appends bytes; then call next() until it returns nullopt.
  void push(std::span<const std::uint8_t> bytes);
  // The next whole frame, or nullopt when more bytes are needed.
  [[nodiscard]] std::optional<Frame> next();
  // No more bytes will come (end of file): an incomplete frame at the tail is garbage, and frames after
  // its start byte are still found. Call next() until nullopt afterwards.
  void finish();
  // push() + next() until empty, calling on_frame for each.
  void feed(std::span<const std::uint8_t> bytes, const std::function<void(const Frame&)>& on_frame);

  [[nodiscard]] const ParserStats& stats() const { return stats_; }
  // Key: sysid << 8 | compid.
  [[nodiscard]] const std::map<std::uint16_t, SenderStats>& senders() const { return senders_; }
  [[nodiscard]] std::size_t buffered() const { return buffer_.size() - pos_; }

 private:
  void count_sequence(SenderStats& s, std::uint8_t seq, bool first);
  SenderStats* known_sender(std::size_t at);

  std::vector<std::uint8_t> buffer_;
  std::size_t pos_ = 0;
  bool finished_ = false;
  ParserStats stats_;
  std::map<std::uint16_t, SenderStats> senders_;
};

}  // namespace skytrack::protocol
