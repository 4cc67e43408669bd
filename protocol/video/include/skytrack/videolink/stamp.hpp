#pragma once
// The frame stamp that rides inside the payload's H.264 stream, so a receiver knows which camera frame a
// decoded picture is (a selection on live video names the payload's own frame id) and when it was taken
// (capture → decode latency). It is an SEI NAL unit of type user_data_unregistered (H.264 7.3.2.3 / D.1.6),
// which every decoder skips when it does not know the UUID (QGroundControl, VLC, ffmpeg play on):
//
//   NAL header 0x06 | payload_type 5 | payload_size 33 | payload | rbsp trailing 0x80   (then emulation
//   prevention: 00 00 0x (x ≤ 3) → 00 00 03 0x over everything after the NAL header)
//   payload:  0..15 UUID  skytrack-stamp  | 16 version (1) | 17..24 frame id u64 LE | 25..32 capture µs u64 LE
//                                                                                     (Unix time, wall clock)
// Parsers take bytes: an Annex B access unit (start codes 00 00 01 / 00 00 00 01) in, a stamp or nothing out.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace skytrack::videolink {

struct FrameStamp {
  std::uint64_t frame_id = 0;
  std::uint64_t capture_unix_us = 0;
  friend bool operator==(const FrameStamp&, const FrameStamp&) = default;
};

// H.264 nal_unit_type values used here (Table 7-1).
enum class NalType : std::uint8_t { slice = 1, idr_slice = 5, sei = 6, sps = 7, pps = 8, aud = 9 };

// The SEI NAL unit (header byte first, emulation prevention applied, no start code).
[[nodiscard]] std::vector<std::uint8_t> encode_stamp_nal(const FrameStamp& stamp);

// The first skytrack stamp in an Annex B access unit; nullopt when there is none (or it is malformed).
[[nodiscard]] std::optional<FrameStamp> find_stamp(std::span<const std::uint8_t> access_unit);

// The access unit with `nal` (given a 4-byte start code) inserted before its first slice (SEI must precede
// the picture's VCL units); appended when the unit holds no slice.
[[nodiscard]] std::vector<std::uint8_t> insert_before_first_slice(std::span<const std::uint8_t> access_unit,
                                                                  std::span<const std::uint8_t> nal);

// One NAL unit of an Annex B stream: its offset (of the header byte) and size (up to the next start code).
struct NalUnit {
  std::size_t offset = 0;
  std::size_t size = 0;
  [[nodiscard]] NalType type(std::span<const std::uint8_t> au) const {
    return static_cast<NalType>(au[offset] & 0x1F);
  }
};
[[nodiscard]] std::vector<NalUnit> split_annex_b(std::span<const std::uint8_t> stream);

}  // namespace skytrack::videolink
