#include <skytrack/protocol/tlog.hpp>

#include <algorithm>

namespace skytrack::protocol {

std::string_view to_string(TlogError e) {
  switch (e) {
    case TlogError::cannot_open: return "cannot open the tlog file";
    case TlogError::write_failed: return "cannot write the tlog file";
    case TlogError::not_a_frame: return "bytes are not one whole frame of the dialect";
  }
  return "unknown tlog error";
}

expected<TlogWriter, TlogError> TlogWriter::open(const std::filesystem::path& path, bool append) {
  std::ofstream out{path, std::ios::binary | (append ? std::ios::app : std::ios::trunc)};
  if (!out) return unexpected(TlogError::cannot_open);
  return TlogWriter{std::move(out)};
}

expected<void, TlogError> TlogWriter::write(std::uint64_t unix_us, const Frame& frame) {
  std::array<char, 8> stamp{};
  for (int i = 0; i < 8; ++i) stamp[static_cast<std::size_t>(i)] = static_cast<char>((unix_us >> (56 - 8 * i)) & 0xFF);
  const EncodedFrame bytes = strip_signature(frame);
  out_.write(stamp.data(), stamp.size());
  out_.write(reinterpret_cast<const char*>(bytes.bytes.data()), static_cast<std::streamsize>(bytes.size));
  if (!out_) return unexpected(TlogError::write_failed);
  return {};
}

expected<void, TlogError> TlogWriter::write(std::uint64_t unix_us, std::span<const std::uint8_t> frame_bytes) {
  std::size_t consumed = 0;
  const auto frame = decode_frame(frame_bytes, &consumed);
  if (!frame || consumed != frame_bytes.size()) return unexpected(TlogError::not_a_frame);
  return write(unix_us, *frame);
}

expected<void, TlogError> TlogWriter::flush() {
  out_.flush();
  if (!out_) return unexpected(TlogError::write_failed);
  return {};
}

expected<TlogReader, TlogError> TlogReader::open(const std::filesystem::path& path) {
  std::ifstream in{path, std::ios::binary};
  if (!in) return unexpected(TlogError::cannot_open);
  return TlogReader{std::move(in)};
}

bool TlogReader::fill(std::size_t want) {
  while (buffer_.size() - pos_ < want && !eof_) {
    if (pos_ > 0) {
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(pos_));
      pos_ = 0;
    }
    const std::size_t old = buffer_.size();
    buffer_.resize(old + 65536);
    in_.read(reinterpret_cast<char*>(buffer_.data() + old), 65536);
    buffer_.resize(old + static_cast<std::size_t>(in_.gcount()));
    if (in_.gcount() == 0) eof_ = true;
  }
  return buffer_.size() - pos_ >= want;
}

std::optional<TlogRecord> TlogReader::next() {
  constexpr std::size_t stamp_len = 8;
  while (fill(stamp_len + 1)) {
    (void)fill(stamp_len + max_frame_len);  // a whole record of any size, unless the file ends first
    std::size_t consumed = 0;
    const auto frame = decode_frame(std::span{buffer_}.subspan(pos_ + stamp_len), &consumed);
    if (frame) {
      TlogRecord r;
      for (std::size_t i = 0; i < stamp_len; ++i) r.unix_us = (r.unix_us << 8) | buffer_[pos_ + i];
      r.frame = *frame;
      pos_ += stamp_len + consumed;
      ++stats_.records;
      in_sync_ = true;
      return r;
    }
    if (frame.error() == FrameError::unknown_id && in_sync_) {
      // Right after a good record: a record of another dialect; skip it whole by its length byte. (While
      // resynchronising, a start byte inside a damaged record would make this skip good records.)
      const std::size_t at = pos_ + stamp_len;
      const bool v2 = buffer_[at] == magic_v2;
      const bool signed_frame = v2 && (buffer_[at + 2] & iflag_signed) != 0;
      const std::size_t len = (v2 ? header_len_v2 : header_len_v1) + buffer_[at + 1] + checksum_len +
                              (signed_frame ? signature_len : 0);
      if (buffer_.size() - pos_ >= stamp_len + len) {
        ++stats_.unknown_id;
        pos_ += stamp_len + len;
        continue;
      }
    }
    // Damaged, or cut short by the end of the file: resynchronise one byte further.
    in_sync_ = false;
    ++stats_.skipped_bytes;
    ++pos_;
  }
  if (pos_ < buffer_.size()) {
    stats_.truncated_tail = true;
    stats_.skipped_bytes += buffer_.size() - pos_;
    pos_ = buffer_.size();
  }
  return std::nullopt;
}

}  // namespace skytrack::protocol
