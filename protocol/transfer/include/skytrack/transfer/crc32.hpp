#pragma once
// CRC-32/ISO-HDLC (the zlib/PNG/Ethernet CRC: reflected poly 0xEDB88320, init and final XOR 0xFFFFFFFF;
// check value over "123456789" = 0xCBF43926). Covers a whole template in SKYTRACK_TEMPLATE_BEGIN.crc32.
#include <cstdint>
#include <span>

namespace skytrack::transfer {

// Continues a running CRC: crc32(b, crc32(a)) == crc32(a ++ b). Start with 0.
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

}  // namespace skytrack::transfer
