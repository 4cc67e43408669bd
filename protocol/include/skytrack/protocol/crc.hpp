#pragma once
// The two checksums of the protocol.
//  * CRC-16/MCRF4XX (MAVLink's "X.25" routine: reflected poly 0x1021, init 0xFFFF, no final XOR;
//    check value over "123456789" = 0x6F91) over a frame's bytes 1..9+len, then CRC_EXTRA.
//  * CRC-32/ISO-HDLC (zlib's crc32: reflected poly 0x04C11DB7, init and final XOR 0xFFFFFFFF;
//    check value 0xCBF43926) over a whole uploaded template.
#include <cstdint>
#include <span>

namespace skytrack::protocol {

inline constexpr std::uint16_t crc16_init = 0xFFFF;

[[nodiscard]] constexpr std::uint16_t crc16_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (static_cast<std::uint16_t>(tmp) << 8) ^
                                    (static_cast<std::uint16_t>(tmp) << 3) ^ (tmp >> 4));
}

[[nodiscard]] constexpr std::uint16_t crc16_mcrf4xx(std::span<const std::uint8_t> bytes,
                                                    std::uint16_t crc = crc16_init) {
  for (const auto b : bytes) crc = crc16_accumulate(b, crc);
  return crc;
}

// CRC-32/ISO-HDLC. Pass the previous result as `crc` to continue over more bytes (as zlib's crc32()).
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

}  // namespace skytrack::protocol
