#pragma once
// Splits a byte stream at MAVLink frame boundaries so that the emulator's loss, duplication and
// reordering act on whole frames, as a radio or autopilot pass-through loses whole packets. It reads
// only the framing fields (no CRC check, no protocol/ dependency):
//
//   v2: FD len incompat compat seq sys comp msgid[3] payload[len] crc[2] (signature[13] if incompat&1)
//       total = len + 12 (+ 13)
//   v1: FE len seq sys comp msgid payload[len] crc[2]        total = len + 8
//
// A v2 start byte with an unknown incompat bit is not a frame start. Bytes between frames come out as
// raw chunks. A frame cut off at the end of the input is held until more bytes come (streams) or
// flush() (end of a datagram, or a quiet line: a stray 0xFD in noise must not hold bytes forever).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace skytrack::link::emu {

inline constexpr std::uint8_t kMagicV1 = 0xFE;
inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::uint8_t kIflagSigned = 0x01;

struct Chunk {
  std::vector<std::uint8_t> bytes;
  bool is_frame = false;
};

// Length of the frame starting at bytes[0] (a magic byte): the total length, 0 if bytes[0] does not
// start a frame, nullopt if more bytes are needed to tell.
[[nodiscard]] std::optional<std::size_t> frame_length(std::span<const std::uint8_t> bytes);

class FrameScanner {
 public:
  // Appends the complete frames and raw runs in `bytes` to `out`; holds a trailing partial frame.
  void feed(std::span<const std::uint8_t> bytes, std::vector<Chunk>& out);
  // Emits held bytes as one raw chunk.
  void flush(std::vector<Chunk>& out);
  [[nodiscard]] std::size_t held_bytes() const { return held_.size(); }

 private:
  std::vector<std::uint8_t> held_;
};

}  // namespace skytrack::link::emu
