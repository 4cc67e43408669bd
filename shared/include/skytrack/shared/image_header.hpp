#pragma once
// An image's width and height from its first bytes, without decoding it: PNG (IHDR), JPEG (the SOFn
// frame header after any APPn/COM/DQT/DHT segments), PGM and the other Netpbm formats (P1-P6), BMP (its
// core or info header). Every
// image size that comes from outside (a template file, a received or replayed JPEG frame, a frame file of
// an images: camera, a simulator's ground or target picture) is checked
// against a limit from this before cv::imread / cv::imdecode allocate for what the header claims: a
// 396-byte JPEG may claim 30000 x 30000 pixels.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "skytrack/shared/expected.hpp"

namespace skytrack {

enum class ImageFormat : std::uint8_t { png, jpeg, netpbm, bmp };
[[nodiscard]] std::string_view to_string(ImageFormat format);

struct ImageSize {
  ImageFormat format = ImageFormat::png;
  std::uint32_t width_px = 0;
  std::uint32_t height_px = 0;
};

// The bytes a header is looked for in: a JPEG's SOF comes after its APPn segments (EXIF thumbnails, ICC
// profiles), at most a few of 64 KiB each in the files a camera or an editor writes.
inline constexpr std::size_t kImageHeaderScanBytes = 512U * 1024U;

// The size the header claims. Refused, with the reason: not PNG/JPEG/Netpbm/BMP, truncated before the size,
// a corrupt segment, a zero dimension, a JPEG whose height comes later (DNL), a scan before any frame header.
[[nodiscard]] expected<ImageSize, std::string> read_image_size(std::span<const std::uint8_t> bytes);

struct ImageLimit {
  std::uint32_t max_width_px = 0;
  std::uint32_t max_height_px = 0;
  std::uint64_t max_pixels = 0;  // width x height
};

// The size when it is within `limit`; otherwise why not, naming the limit ("16000 x 16000 px (PNG header):
// more than the limit of 4096 x 4096 px").
[[nodiscard]] expected<ImageSize, std::string> check_image_size(std::span<const std::uint8_t> bytes,
                                                                const ImageLimit& limit);

// The same for a file, reading at most kImageHeaderScanBytes of it; errors start with the path.
[[nodiscard]] expected<ImageSize, std::string> check_image_file(const std::filesystem::path& path,
                                                                const ImageLimit& limit);

}  // namespace skytrack
