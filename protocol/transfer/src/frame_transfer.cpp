#include "skytrack/transfer/frame_transfer.hpp"

#include <algorithm>
#include <cstring>

namespace skytrack::transfer {
namespace {
constexpr std::size_t kRememberDone = 64;
}  // namespace

expected<ImageSize, std::string> check_frame_jpeg(std::span<const std::uint8_t> jpeg) {
  auto size = check_image_size(jpeg, kFrameImageLimit);
  if (size && size->format != ImageFormat::jpeg) {
    return unexpected(std::string{to_string(size->format)} + " image, not a JPEG");
  }
  return size;
}

std::vector<msg::SkytrackFrameChunk> chunk_frame(const FrameHeader& header, std::span<const std::uint8_t> jpeg) {
  std::vector<msg::SkytrackFrameChunk> out;
  const std::size_t count = (jpeg.size() + kFrameChunkData - 1) / kFrameChunkData;
  if (jpeg.empty() || count > 0xFFFF) return out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    msg::SkytrackFrameChunk c{};
    c.frame_id = header.frame_id;
    c.capture_time_usec = header.capture_time_usec;
    c.byte_count = static_cast<std::uint32_t>(jpeg.size());
    c.chunk_index = static_cast<std::uint16_t>(i);
    c.chunk_count = static_cast<std::uint16_t>(count);
    c.width = header.width;
    c.height = header.height;
    const std::size_t offset = i * kFrameChunkData;
    const std::size_t len = std::min(kFrameChunkData, jpeg.size() - offset);
    c.data_len = static_cast<std::uint8_t>(len);
    std::memcpy(c.data.data(), jpeg.data() + offset, len);
    out.push_back(c);
  }
  return out;
}

FrameReassembler::FrameReassembler(ReassemblerConfig config) : config_{config} {}

std::size_t FrameReassembler::pending_bytes() const {
  std::size_t n = 0;
  for (const auto& p : pending_) n += p.bytes.size();
  return n;
}

void FrameReassembler::remember_done(std::uint32_t frame_id) {
  done_.push_back(frame_id);
  if (done_.size() > kRememberDone) done_.pop_front();
}

bool FrameReassembler::recently_done(std::uint32_t frame_id) const {
  return std::find(done_.begin(), done_.end(), frame_id) != done_.end();
}

std::optional<CompletedFrame> FrameReassembler::on_chunk(const msg::SkytrackFrameChunk& c, MonoTime now) {
  expire(now);
  // The header must describe a possible frame, and this chunk must be a consistent piece of it.
  const std::size_t expected_count = (std::size_t{c.byte_count} + kFrameChunkData - 1) / kFrameChunkData;
  if (c.byte_count == 0 || c.byte_count > config_.max_frame_bytes || c.chunk_count != expected_count ||
      c.chunk_index >= c.chunk_count) {
    ++stats_.invalid_chunks;
    return std::nullopt;
  }
  const std::size_t offset = std::size_t{c.chunk_index} * kFrameChunkData;
  if (c.data_len != std::min(kFrameChunkData, std::size_t{c.byte_count} - offset)) {
    ++stats_.invalid_chunks;
    return std::nullopt;
  }
  if (recently_done(c.frame_id)) {
    ++stats_.late_chunks;
    return std::nullopt;
  }
  auto it = std::find_if(pending_.begin(), pending_.end(),
                         [&](const Pending& p) { return p.header.frame_id == c.frame_id; });
  if (it != pending_.end() && (it->byte_count != c.byte_count || it->header.capture_time_usec != c.capture_time_usec)) {
    // Same id, different frame (e.g. the payload restarted and reuses ids): the newer one wins.
    ++stats_.dropped_incomplete;
    pending_.erase(it);
    it = pending_.end();
  }
  if (it == pending_.end()) {
    while (pending_.size() >= config_.max_pending_frames) {
      ++stats_.dropped_incomplete;
      remember_done(pending_.front().header.frame_id);
      pending_.pop_front();
    }
    Pending p;
    p.header = FrameHeader{c.frame_id, c.capture_time_usec, c.width, c.height};
    p.byte_count = c.byte_count;
    p.chunk_count = c.chunk_count;
    p.bytes.assign(c.byte_count, 0);
    p.have.assign(c.chunk_count, false);
    p.first_seen = now;
    pending_.push_back(std::move(p));
    it = std::prev(pending_.end());
  }
  Pending& p = *it;
  if (p.have[c.chunk_index]) {
    ++stats_.duplicate_chunks;
    return std::nullopt;
  }
  std::memcpy(p.bytes.data() + offset, c.data.data(), c.data_len);
  p.have[c.chunk_index] = true;
  if (++p.received < p.chunk_count) return std::nullopt;

  CompletedFrame done{p.header, std::move(p.bytes)};
  remember_done(p.header.frame_id);
  pending_.erase(it);
  ++stats_.completed;
  return done;
}

void FrameReassembler::expire(MonoTime now) {
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now - it->first_seen >= config_.timeout) {
      ++stats_.dropped_incomplete;
      remember_done(it->header.frame_id);
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace skytrack::transfer
