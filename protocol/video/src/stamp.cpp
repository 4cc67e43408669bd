#include <skytrack/videolink/stamp.hpp>

#include <algorithm>
#include <array>

namespace skytrack::videolink {
namespace {

// A fixed, random UUID naming this stamp's layout (version 1).
constexpr std::array<std::uint8_t, 16> kUuid{0x6b, 0x1f, 0x3c, 0x52, 0x9e, 0x04, 0x4a, 0x7d,
                                             0xb2, 0x61, 0x0e, 0x8f, 0xd3, 0x55, 0xa9, 0x17};
constexpr std::uint8_t kVersion = 1;
constexpr std::uint8_t kPayloadTypeUserDataUnregistered = 5;
constexpr std::size_t kPayloadSize = 16 + 1 + 8 + 8;

void put_u64_le(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint64_t get_u64_le(std::span<const std::uint8_t> b) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | b[static_cast<std::size_t>(i)];
  return v;
}

// RBSP → NAL payload: a 0x03 after every two zero bytes that precede a byte ≤ 3 (7.4.1).
std::vector<std::uint8_t> add_emulation_prevention(std::span<const std::uint8_t> rbsp) {
  std::vector<std::uint8_t> out;
  out.reserve(rbsp.size() + rbsp.size() / 2);
  int zeros = 0;
  for (const auto b : rbsp) {
    if (zeros >= 2 && b <= 3) {
      out.push_back(0x03);
      zeros = 0;
    }
    out.push_back(b);
    zeros = b == 0 ? zeros + 1 : 0;
  }
  return out;
}

std::vector<std::uint8_t> remove_emulation_prevention(std::span<const std::uint8_t> nal_payload) {
  std::vector<std::uint8_t> out;
  out.reserve(nal_payload.size());
  int zeros = 0;
  for (const auto b : nal_payload) {
    if (zeros >= 2 && b == 0x03) {
      zeros = 0;
      continue;
    }
    out.push_back(b);
    zeros = b == 0 ? zeros + 1 : 0;
  }
  return out;
}

// One SEI RBSP (after the header byte): the stamp if one of its messages is ours.
std::optional<FrameStamp> parse_sei(std::span<const std::uint8_t> rbsp) {
  std::size_t i = 0;
  // sei_message()s until the trailing bits (a byte 0x80 at the end).
  while (i < rbsp.size() && !(rbsp[i] == 0x80 && i + 1 == rbsp.size())) {
    std::size_t type = 0;
    while (i < rbsp.size() && rbsp[i] == 0xFF) type += 255, ++i;
    if (i >= rbsp.size()) return std::nullopt;
    type += rbsp[i++];
    std::size_t size = 0;
    while (i < rbsp.size() && rbsp[i] == 0xFF) size += 255, ++i;
    if (i >= rbsp.size()) return std::nullopt;
    size += rbsp[i++];
    if (size > rbsp.size() - i) return std::nullopt;  // bounded by what is there
    const auto body = rbsp.subspan(i, size);
    if (type == kPayloadTypeUserDataUnregistered && size == kPayloadSize &&
        std::equal(kUuid.begin(), kUuid.end(), body.begin()) && body[16] == kVersion) {
      return FrameStamp{get_u64_le(body.subspan(17, 8)), get_u64_le(body.subspan(25, 8))};
    }
    i += size;
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::uint8_t> encode_stamp_nal(const FrameStamp& stamp) {
  std::vector<std::uint8_t> rbsp;
  rbsp.reserve(kPayloadSize + 3);
  rbsp.push_back(kPayloadTypeUserDataUnregistered);
  rbsp.push_back(static_cast<std::uint8_t>(kPayloadSize));
  rbsp.insert(rbsp.end(), kUuid.begin(), kUuid.end());
  rbsp.push_back(kVersion);
  put_u64_le(rbsp, stamp.frame_id);
  put_u64_le(rbsp, stamp.capture_unix_us);
  rbsp.push_back(0x80);  // rbsp_trailing_bits
  std::vector<std::uint8_t> nal{static_cast<std::uint8_t>(NalType::sei)};
  const auto body = add_emulation_prevention(rbsp);
  nal.insert(nal.end(), body.begin(), body.end());
  return nal;
}

std::vector<NalUnit> split_annex_b(std::span<const std::uint8_t> s) {
  std::vector<NalUnit> units;
  std::size_t i = 0;
  std::optional<std::size_t> start;
  const auto close = [&](std::size_t end) {
    if (!start) return;
    std::size_t e = end;
    while (e > *start && s[e - 1] == 0) --e;  // trailing zero bytes belong to the next start code
    if (e > *start) units.push_back({*start, e - *start});
  };
  while (i + 3 <= s.size()) {
    if (s[i] == 0 && s[i + 1] == 0 && s[i + 2] == 1) {
      close(i);
      start = i + 3;
      i += 3;
    } else {
      ++i;
    }
  }
  close(s.size());
  return units;
}

std::optional<FrameStamp> find_stamp(std::span<const std::uint8_t> au) {
  for (const auto& u : split_annex_b(au)) {
    if (u.size < 2 || u.type(au) != NalType::sei) continue;
    const auto rbsp = remove_emulation_prevention(au.subspan(u.offset + 1, u.size - 1));
    if (auto st = parse_sei(rbsp)) return st;
  }
  return std::nullopt;
}

std::vector<std::uint8_t> insert_before_first_slice(std::span<const std::uint8_t> au,
                                                    std::span<const std::uint8_t> nal) {
  static constexpr std::array<std::uint8_t, 4> start_code{0, 0, 0, 1};
  std::size_t at = au.size();
  for (const auto& u : split_annex_b(au)) {
    const auto t = u.type(au);
    if (t == NalType::slice || t == NalType::idr_slice) {
      // Back to the start code in front of it (3 or 4 bytes).
      at = u.offset - 3;
      if (at > 0 && au[at - 1] == 0) --at;
      break;
    }
  }
  std::vector<std::uint8_t> out;
  out.reserve(au.size() + nal.size() + start_code.size());
  out.insert(out.end(), au.begin(), au.begin() + static_cast<std::ptrdiff_t>(at));
  out.insert(out.end(), start_code.begin(), start_code.end());
  out.insert(out.end(), nal.begin(), nal.end());
  out.insert(out.end(), au.begin() + static_cast<std::ptrdiff_t>(at), au.end());
  return out;
}

}  // namespace skytrack::videolink
