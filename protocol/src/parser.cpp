#include <skytrack/protocol/parser.hpp>

#include <algorithm>
#include <utility>

namespace skytrack::protocol {

void StreamParser::push(std::span<const std::uint8_t> bytes) {
  if (pos_ > 0 && (pos_ >= buffer_.size() || pos_ > 4096)) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  stats_.bytes += bytes.size();
  finished_ = false;
}

void StreamParser::finish() { finished_ = true; }

void StreamParser::feed(std::span<const std::uint8_t> bytes, const std::function<void(const Frame&)>& on_frame) {
  push(bytes);
  while (auto frame = next()) on_frame(*frame);
}

SenderStats* StreamParser::known_sender(std::size_t at) {
  // sysid/compid of the (possibly false) frame starting at `at`, whose header is complete.
  const bool v2 = buffer_[at] == magic_v2;
  const std::uint16_t key = v2 ? static_cast<std::uint16_t>((buffer_[at + 5] << 8) | buffer_[at + 6])
                               : static_cast<std::uint16_t>((buffer_[at + 3] << 8) | buffer_[at + 4]);
  const auto it = senders_.find(key);
  return it == senders_.end() ? nullptr : &it->second;
}

void StreamParser::count_sequence(SenderStats& s, std::uint8_t seq, bool first) {
  if (!first) {
    const auto gap = static_cast<std::uint8_t>(seq - s.last_seq - 1);
    if (gap >= 128) {  // seq went back (or repeated): a duplicate or a late frame, not 200-odd lost ones
      ++s.out_of_order;
      ++stats_.out_of_order;
      return;
    }
    s.lost += gap;
    stats_.lost += gap;
  }
  s.last_seq = seq;
}

std::optional<Frame> StreamParser::next() {
  while (pos_ < buffer_.size()) {
    const auto start = std::find_if(buffer_.begin() + static_cast<std::ptrdiff_t>(pos_), buffer_.end(),
                                    [](std::uint8_t b) { return b == magic_v2 || b == magic_v1; });
    const auto at = static_cast<std::size_t>(start - buffer_.begin());
    stats_.garbage_bytes += at - pos_;
    pos_ = at;
    if (pos_ >= buffer_.size()) break;

    std::size_t consumed = 0;
    auto frame = decode_frame(std::span{buffer_}.subspan(pos_), &consumed);
    if (frame) {
      pos_ += consumed;
      ++stats_.good;
      if (frame->version == 1) ++stats_.v1_frames;
      if (frame->is_signed()) ++stats_.signed_frames;
      const auto key = static_cast<std::uint16_t>((frame->sysid << 8) | frame->compid);
      auto it = senders_.find(key);
      const bool first = it == senders_.end();
      if (first) {
        if (senders_.size() >= max_senders) return std::move(*frame);  // table full: counted globally only
        it = senders_.emplace(key, SenderStats{}).first;
      }
      ++it->second.good;
      count_sequence(it->second, frame->seq, first);
      return std::move(*frame);
    }
    // A refused frame whose header could be read: counted in the totals and, when the header names a
    // sender already seen, against that sender.
    const auto refused = [&](std::uint64_t ParserStats::*total, std::uint64_t SenderStats::*of_sender) {
      ++(stats_.*total);
      if (auto* s = known_sender(pos_)) ++(s->*of_sender);
    };
    switch (frame.error()) {
      case FrameError::incomplete:
        if (!finished_) return std::nullopt;  // wait for the rest
        ++stats_.garbage_bytes;
        ++pos_;
        break;
      case FrameError::unknown_incompat_flags:
        refused(&ParserStats::incompat_dropped, &SenderStats::incompat_dropped);
        pos_ += consumed;
        break;
      case FrameError::unknown_id:  // both may be a false start: only its start byte is skipped
      case FrameError::bad_crc:
        if (frame.error() == FrameError::bad_crc) {
          refused(&ParserStats::bad_crc, &SenderStats::bad_crc);
        } else {
          refused(&ParserStats::unknown_id, &SenderStats::unknown_id);
        }
        ++stats_.garbage_bytes;
        ++pos_;
        break;
      case FrameError::bad_magic:  // cannot happen: we stand on a start byte
        ++stats_.garbage_bytes;
        ++pos_;
        break;
    }
  }
  return std::nullopt;
}

}  // namespace skytrack::protocol
