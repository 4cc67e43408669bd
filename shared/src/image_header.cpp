#include "skytrack/shared/image_header.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>

#include "skytrack/shared/file.hpp"

namespace skytrack {
namespace {

using Bytes = std::span<const std::uint8_t>;
using Result = expected<ImageSize, std::string>;

std::uint32_t be16(Bytes b, std::size_t at) { return (std::uint32_t{b[at]} << 8) | b[at + 1]; }
std::uint32_t be32(Bytes b, std::size_t at) { return (be16(b, at) << 16) | be16(b, at + 2); }

Result sized(ImageFormat format, std::uint32_t width_px, std::uint32_t height_px) {
  if (width_px == 0 || height_px == 0) {
    return unexpected(std::string{to_string(format)} + " header: zero width or height");
  }
  return ImageSize{format, width_px, height_px};
}

Result read_png(Bytes b) {
  // Signature (8), then the first chunk must be IHDR: length 13, type, width, height (big-endian).
  static constexpr std::array<std::uint8_t, 4> kIhdr{'I', 'H', 'D', 'R'};
  if (b.size() < 24) return unexpected(std::string{"PNG header: truncated before IHDR's width and height"});
  if (be32(b, 8) != 13 || !std::equal(kIhdr.begin(), kIhdr.end(), b.begin() + 12)) {
    return unexpected(std::string{"PNG header: the first chunk is not a 13-byte IHDR"});
  }
  const std::uint32_t w = be32(b, 16);
  const std::uint32_t h = be32(b, 20);
  if (w > 0x7fffffffU || h > 0x7fffffffU) return unexpected(std::string{"PNG header: width or height over 2^31 - 1"});
  return sized(ImageFormat::png, w, h);
}

// SOF0..SOF15 but DHT (C4), JPG (C8) and DAC (CC), which share the range.
bool is_sof(std::uint8_t m) { return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC; }

Result read_jpeg(Bytes b) {
  std::size_t at = 2;  // after SOI
  for (;;) {
    if (at >= b.size()) return unexpected(std::string{"JPEG header: truncated before the frame header (SOF)"});
    if (b[at] != 0xFF) return unexpected("JPEG header: no marker at byte " + std::to_string(at));
    while (at < b.size() && b[at] == 0xFF) ++at;  // fill bytes
    if (at >= b.size()) return unexpected(std::string{"JPEG header: truncated before the frame header (SOF)"});
    const std::uint8_t marker = b[at++];
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // TEM, RSTn: no length
    if (marker == 0xD8 || marker == 0xD9 || marker == 0xDA || marker == 0x00) {
      return unexpected(std::string{"JPEG header: no frame header (SOF) before "} +
                        (marker == 0xDA ? "the scan" : marker == 0xD9 ? "the end of image" : "a misplaced marker"));
    }
    if (at + 2 > b.size()) return unexpected(std::string{"JPEG header: truncated before the frame header (SOF)"});
    const std::uint32_t length = be16(b, at);
    if (length < 2) return unexpected("JPEG header: segment length " + std::to_string(length) + " at byte " + std::to_string(at));
    if (is_sof(marker)) {
      // length (2), precision (1), height (2), width (2).
      if (length < 8 || at + 7 > b.size()) return unexpected(std::string{"JPEG header: truncated frame header (SOF)"});
      const std::uint32_t h = be16(b, at + 3);
      const std::uint32_t w = be16(b, at + 5);
      if (h == 0) return unexpected(std::string{"JPEG header: height 0 (defined later by DNL) is not accepted"});
      return sized(ImageFormat::jpeg, w, h);
    }
    at += length;
  }
}

std::uint32_t le16(Bytes b, std::size_t at) { return std::uint32_t{b[at]} | (std::uint32_t{b[at + 1]} << 8); }
std::uint32_t le32(Bytes b, std::size_t at) { return le16(b, at) | (le16(b, at + 2) << 16); }

// BMP: "BM", the 14-byte file header, then the DIB header's size: 12 (OS/2 core: 16-bit width and height)
// or at least 40 (BITMAPINFOHEADER and later: signed 32-bit, a negative height is a top-down image).
Result read_bmp(Bytes b) {
  if (b.size() < 18) return unexpected(std::string{"BMP header: truncated before the DIB header's size"});
  const std::uint32_t dib = le32(b, 14);
  if (dib == 12) {
    if (b.size() < 22) return unexpected(std::string{"BMP header: truncated before the width and height"});
    return sized(ImageFormat::bmp, le16(b, 18), le16(b, 20));
  }
  if (dib < 40) return unexpected("BMP header: DIB header of " + std::to_string(dib) + " bytes (12 or at least 40)");
  if (b.size() < 26) return unexpected(std::string{"BMP header: truncated before the width and height"});
  const auto w = static_cast<std::int32_t>(le32(b, 18));
  const auto h = static_cast<std::int32_t>(le32(b, 22));
  if (w < 0 || h == INT32_MIN) return unexpected(std::string{"BMP header: negative width or a height of -2^31"});
  return sized(ImageFormat::bmp, static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h < 0 ? -h : h));
}

// Netpbm: "P1".."P6", then width and height as decimal, separated by whitespace and # comments.
Result read_netpbm(Bytes b) {
  std::size_t at = 2;
  std::array<std::uint32_t, 2> dims{};
  for (auto& d : dims) {
    for (;;) {
      while (at < b.size() && std::isspace(b[at])) ++at;
      if (at < b.size() && b[at] == '#') {
        while (at < b.size() && b[at] != '\n' && b[at] != '\r') ++at;
        continue;
      }
      break;
    }
    if (at >= b.size()) return unexpected(std::string{"Netpbm header: truncated before the width and height"});
    if (!std::isdigit(b[at])) return unexpected("Netpbm header: not a number at byte " + std::to_string(at));
    std::uint64_t v = 0;
    for (; at < b.size() && std::isdigit(b[at]); ++at) {
      v = v * 10 + (b[at] - '0');
      if (v > 0xffffffffU) return unexpected(std::string{"Netpbm header: width or height over 2^32 - 1"});
    }
    if (at >= b.size()) return unexpected(std::string{"Netpbm header: truncated before the width and height"});
    d = static_cast<std::uint32_t>(v);
  }
  return sized(ImageFormat::netpbm, dims[0], dims[1]);
}

}  // namespace

std::string_view to_string(ImageFormat format) {
  switch (format) {
    case ImageFormat::png: return "PNG";
    case ImageFormat::jpeg: return "JPEG";
    case ImageFormat::netpbm: return "Netpbm";
    case ImageFormat::bmp: return "BMP";
  }
  return "?";
}

expected<ImageSize, std::string> read_image_size(std::span<const std::uint8_t> bytes) {
  static constexpr std::array<std::uint8_t, 8> kPng{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() >= kPng.size() && std::equal(kPng.begin(), kPng.end(), bytes.begin())) return read_png(bytes);
  if (bytes.size() >= 2 && bytes[0] == 0xFF && bytes[1] == 0xD8) return read_jpeg(bytes);
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6') return read_netpbm(bytes);
  if (bytes.size() >= 2 && bytes[0] == 'B' && bytes[1] == 'M') return read_bmp(bytes);
  return unexpected(std::string{"not a PNG, JPEG, Netpbm (PGM/PPM) or BMP image"});
}

expected<ImageSize, std::string> check_image_size(std::span<const std::uint8_t> bytes, const ImageLimit& limit) {
  auto size = read_image_size(bytes);
  if (!size) return size;
  const std::uint64_t pixels = std::uint64_t{size->width_px} * size->height_px;
  if (size->width_px > limit.max_width_px || size->height_px > limit.max_height_px || pixels > limit.max_pixels) {
    return unexpected(std::to_string(size->width_px) + " x " + std::to_string(size->height_px) + " px (" +
                      std::string{to_string(size->format)} + " header): more than the limit of " +
                      std::to_string(limit.max_width_px) + " x " + std::to_string(limit.max_height_px) + " px, " +
                      std::to_string(limit.max_pixels) + " pixels");
  }
  return size;
}

expected<ImageSize, std::string> check_image_file(const std::filesystem::path& path, const ImageLimit& limit) {
  const auto head = read_file_head(path, kImageHeaderScanBytes);
  if (!head) return unexpected(head.error().message());
  const auto* data = reinterpret_cast<const std::uint8_t*>(head->data());
  auto size = check_image_size(std::span{data, head->size()}, limit);
  if (!size) return unexpected(path.string() + ": " + size.error());
  return size;
}

}  // namespace skytrack
