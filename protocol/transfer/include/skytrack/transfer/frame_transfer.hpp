#pragma once
// Sampled frames down the fast UDP link as chunked JPEG (SKYTRACK_FRAME_CHUNK). Every chunk repeats the
// frame header (id, capture time, size, chunk count), so reassembly starts from whichever chunk arrives
// first; there is no retransmission — a frame with a chunk missing is dropped after a timeout, and the
// next sampled frame replaces it. Memory is bounded by max_pending_frames x max_frame_bytes.
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include "skytrack/protocol/messages.hpp"
#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/image_header.hpp"

namespace skytrack::transfer {

namespace msg = skytrack::protocol::msg;

// Bytes of JPEG carried by each chunk but the last.
inline constexpr std::size_t kFrameChunkData = sizeof(msg::SkytrackFrameChunk{}.data);

struct FrameHeader {
  std::uint32_t frame_id = 0;
  std::uint64_t capture_time_usec = 0;
  std::uint16_t width = 0;
  std::uint16_t height = 0;
};

// Splits one encoded frame into chunks, in order. Empty, or more than 65535 chunks → no chunks.
[[nodiscard]] std::vector<msg::SkytrackFrameChunk> chunk_frame(const FrameHeader& header,
                                                              std::span<const std::uint8_t> jpeg);

// The largest sampled frame a ground station decodes: the payload scales its frames to
// telemetry.frame_max_width (at most 4096 px), from a camera of at most 4096 x 3072 px.
inline constexpr ImageLimit kFrameImageLimit{4096, 4096, 4096ULL * 3072ULL};

// A received (or replayed) frame's JPEG size from its SOF header, refused when it is not a JPEG or claims
// more than kFrameImageLimit: cv::imdecode allocates what the header claims (a 396-byte frame claiming
// 30000 x 30000 px took 2.65 GB and 15 s).
[[nodiscard]] expected<ImageSize, std::string> check_frame_jpeg(std::span<const std::uint8_t> jpeg);

struct CompletedFrame {
  FrameHeader header;
  std::vector<std::uint8_t> jpeg;
};

struct ReassemblerConfig {
  std::size_t max_frame_bytes = 2U * 1024U * 1024U;
  std::size_t max_pending_frames = 4;             // oldest incomplete frame is dropped beyond this
  std::chrono::milliseconds timeout{3000};        // an incomplete frame older than this is dropped
};

class FrameReassembler {
 public:
  explicit FrameReassembler(ReassemblerConfig config = {});

  // A completed frame when this chunk was its last missing piece.
  [[nodiscard]] std::optional<CompletedFrame> on_chunk(const msg::SkytrackFrameChunk& chunk, MonoTime now);
  // Drops incomplete frames older than the timeout.
  void expire(MonoTime now);

  struct Stats {
    std::uint64_t completed = 0;
    std::uint64_t dropped_incomplete = 0;  // timed out or evicted with chunks missing
    std::uint64_t invalid_chunks = 0;      // inconsistent header, index or length; too large
    std::uint64_t duplicate_chunks = 0;
    std::uint64_t late_chunks = 0;         // for a frame already completed or dropped
  };
  [[nodiscard]] const Stats& stats() const { return stats_; }
  [[nodiscard]] std::size_t pending_frames() const { return pending_.size(); }
  [[nodiscard]] std::size_t pending_bytes() const;

 private:
  struct Pending {
    FrameHeader header;
    std::uint32_t byte_count = 0;
    std::uint16_t chunk_count = 0;
    std::vector<std::uint8_t> bytes;
    std::vector<bool> have;
    std::uint16_t received = 0;
    MonoTime first_seen;
  };
  void remember_done(std::uint32_t frame_id);
  [[nodiscard]] bool recently_done(std::uint32_t frame_id) const;

  ReassemblerConfig config_;
  std::deque<Pending> pending_;
  std::deque<std::uint32_t> done_;  // recent completed or dropped ids, to recognise late chunks
  Stats stats_;
};

}  // namespace skytrack::transfer
