#include "skytrack/linkemu/frame_scanner.hpp"

namespace skytrack::link::emu {

std::optional<std::size_t> frame_length(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return std::nullopt;
  if (bytes[0] == kMagicV1) {
    if (bytes.size() < 2) return std::nullopt;
    return std::size_t{bytes[1]} + 8;
  }
  if (bytes[0] == kMagicV2) {
    if (bytes.size() < 3) return std::nullopt;
    const std::uint8_t incompat = bytes[2];
    if ((incompat & ~kIflagSigned) != 0) return std::size_t{0};
    return std::size_t{bytes[1]} + 12 + ((incompat & kIflagSigned) != 0 ? 13 : 0);
  }
  return std::size_t{0};
}

void FrameScanner::feed(std::span<const std::uint8_t> bytes, std::vector<Chunk>& out) {
  std::vector<std::uint8_t> data;
  std::span<const std::uint8_t> in = bytes;
  if (!held_.empty()) {
    data = std::move(held_);
    held_.clear();
    data.insert(data.end(), bytes.begin(), bytes.end());
    in = data;
  }
  std::size_t raw_start = 0;
  std::size_t pos = 0;
  auto emit_raw = [&](std::size_t end) {
    if (end > raw_start) out.push_back(Chunk{{in.begin() + static_cast<std::ptrdiff_t>(raw_start),
                                              in.begin() + static_cast<std::ptrdiff_t>(end)}, false});
  };
  while (pos < in.size()) {
    const auto length = frame_length(in.subspan(pos));
    if (length && *length == 0) {
      ++pos;
      continue;
    }
    if (!length || pos + *length > in.size()) {
      emit_raw(pos);
      held_.assign(in.begin() + static_cast<std::ptrdiff_t>(pos), in.end());
      return;
    }
    emit_raw(pos);
    out.push_back(Chunk{{in.begin() + static_cast<std::ptrdiff_t>(pos),
                         in.begin() + static_cast<std::ptrdiff_t>(pos + *length)}, true});
    pos += *length;
    raw_start = pos;
  }
  emit_raw(in.size());
}

void FrameScanner::flush(std::vector<Chunk>& out) {
  if (held_.empty()) return;
  out.push_back(Chunk{std::move(held_), false});
  held_.clear();
}

}  // namespace skytrack::link::emu
