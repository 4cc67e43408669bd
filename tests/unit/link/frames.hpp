#pragma once
// Frame-shaped byte strings for the scanner and fault-model tests: correct MAVLink framing fields
// (magic, length, flags) around a payload; the CRC is not computed (the scanner does not check it).
#include <cstdint>
#include <vector>

namespace skytrack::link::test {

inline std::vector<std::uint8_t> v2_frame(std::uint8_t payload_len, std::uint8_t seq, bool is_signed = false) {
  std::vector<std::uint8_t> f{0xFD, payload_len, static_cast<std::uint8_t>(is_signed ? 1 : 0), 0, seq, 1, 100, 0, 0, 0};
  for (int i = 0; i < payload_len; ++i) f.push_back(static_cast<std::uint8_t>(seq + i));
  f.push_back(0xAB);
  f.push_back(0xCD);
  if (is_signed) f.insert(f.end(), 13, 0x5A);
  return f;
}

inline std::vector<std::uint8_t> v1_frame(std::uint8_t payload_len, std::uint8_t seq) {
  std::vector<std::uint8_t> f{0xFE, payload_len, seq, 1, 1, 0};
  for (int i = 0; i < payload_len; ++i) f.push_back(static_cast<std::uint8_t>(i));
  f.push_back(0x12);
  f.push_back(0x34);
  return f;
}

}  // namespace skytrack::link::test
