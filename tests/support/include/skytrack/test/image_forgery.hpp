#pragma once
// Real encoded images (from cv::imencode) whose header is rewritten to claim other dimensions: what an
// attacker or a careless user hands in (a 396-byte JPEG claiming 30000 x 30000 px, a PNG claiming
// 16000 x 16000). The PNG's IHDR CRC is recomputed, so a decoder believes the header.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

namespace skytrack::test {

inline std::uint32_t png_crc32(const std::uint8_t* data, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFU;
}

inline void put_be(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * (bytes - 1 - i)));
}

// `png` as cv::imencode(".png") writes it: the signature, then IHDR at byte 8.
inline std::vector<std::uint8_t> png_claiming(std::vector<std::uint8_t> png, std::uint32_t w, std::uint32_t h) {
  EXPECT_GE(png.size(), 33U);
  put_be(png, 16, w, 4);
  put_be(png, 20, h, 4);
  put_be(png, 29, png_crc32(png.data() + 12, 17), 4);  // over the type and the data
  return png;
}

// `jpeg` as cv::imencode(".jpg") writes it; the first SOF0/1/2 gets the new height and width.
inline std::vector<std::uint8_t> jpeg_claiming(std::vector<std::uint8_t> jpeg, std::uint16_t w, std::uint16_t h) {
  for (std::size_t i = 2; i + 9 < jpeg.size();) {
    if (jpeg[i] != 0xFF) break;
    const std::uint8_t m = jpeg[i + 1];
    if (m == 0xC0 || m == 0xC1 || m == 0xC2) {
      put_be(jpeg, i + 5, h, 2);
      put_be(jpeg, i + 7, w, 2);
      return jpeg;
    }
    i += 2 + ((std::size_t{jpeg[i + 2]} << 8) | jpeg[i + 3]);
  }
  ADD_FAILURE() << "no SOF0/1/2 in the JPEG";
  return jpeg;
}

}  // namespace skytrack::test
