// read_image_size() / check_image_size() / check_image_file(): an image's dimensions from its header, so
// a template file or a received frame claiming more than a limit is refused before anything decodes it.
// Headers are built byte by byte here; the callers' tests check real encoder output.
#include <gtest/gtest.h>

#include <fstream>
#include <vector>

#include "skytrack/shared/image_header.hpp"
#include "skytrack/test/paths.hpp"

namespace skytrack {
namespace {

using Bytes = std::vector<std::uint8_t>;

void put_be(Bytes& b, std::uint32_t v, int n) {
  for (int i = n - 1; i >= 0; --i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

Bytes png(std::uint32_t w, std::uint32_t h) {
  Bytes b{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  put_be(b, 13, 4);
  for (char c : {'I', 'H', 'D', 'R'}) b.push_back(static_cast<std::uint8_t>(c));
  put_be(b, w, 4);
  put_be(b, h, 4);
  for (std::uint8_t v : {8, 0, 0, 0, 0}) b.push_back(v);  // depth, colour type, compression, filter, interlace
  put_be(b, 0, 4);                                        // CRC (not checked: only the size is read)
  return b;
}

// SOI, an APP0 segment and a COM segment (skipped), then SOFn.
Bytes jpeg(std::uint32_t w, std::uint32_t h, std::uint8_t sof = 0xC0) {
  Bytes b{0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x10, 'J', 'F', 'I', 'F', 0, 1, 1, 0, 0, 1, 0, 1, 0, 0};
  for (std::uint8_t v : {0xFF, 0xFF, 0xFE, 0x00, 0x05, 0x68, 0x69, 0x21}) b.push_back(v);  // fill byte + COM
  for (std::uint8_t v : {std::uint8_t{0xFF}, sof, std::uint8_t{0x00}, std::uint8_t{0x0B}, std::uint8_t{8}}) b.push_back(v);
  put_be(b, h, 2);
  put_be(b, w, 2);
  for (std::uint8_t v : {1, 1, 0x11, 0}) b.push_back(v);  // one component
  return b;
}

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

void put_le(Bytes& b, std::uint32_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// "BM", file size, reserved, pixel offset; then a DIB header of `dib` bytes: width, height (16-bit in the
// 12-byte core header, signed 32-bit in the info header), planes, bits per pixel.
Bytes bmp(std::int32_t w, std::int32_t h, std::uint32_t dib = 40) {
  Bytes b{'B', 'M'};
  put_le(b, 0, 4);
  put_le(b, 0, 4);
  put_le(b, 14 + dib, 4);
  put_le(b, dib, 4);
  const int side = dib == 12 ? 2 : 4;
  put_le(b, static_cast<std::uint32_t>(w), side);
  put_le(b, static_cast<std::uint32_t>(h), side);
  put_le(b, 1, 2);
  put_le(b, 24, 2);
  return b;
}

// The refusal, or "accepted" (so a check that stopped refusing fails the comparison instead of crashing).
std::string refusal(const expected<ImageSize, std::string>& r) { return r ? std::string{"accepted"} : r.error(); }

TEST(ImageHeader, PngSizeFromIhdr) {
  const auto s = read_image_size(png(16000, 12000));
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(s->format, ImageFormat::png);
  EXPECT_EQ(s->width_px, 16000U);
  EXPECT_EQ(s->height_px, 12000U);
}

TEST(ImageHeader, JpegSizeFromSofAfterOtherSegments) {
  for (std::uint8_t sof : {0xC0, 0xC1, 0xC2}) {
    const auto s = read_image_size(jpeg(30000, 20000, sof));
    ASSERT_TRUE(s) << s.error();
    EXPECT_EQ(s->format, ImageFormat::jpeg);
    EXPECT_EQ(s->width_px, 30000U);
    EXPECT_EQ(s->height_px, 20000U);
  }
}

TEST(ImageHeader, NetpbmSizeWithComments) {
  const auto s = read_image_size(text("P5\n# made by hand\n  640 # width\n480\n255\n"));
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(s->format, ImageFormat::netpbm);
  EXPECT_EQ(s->width_px, 640U);
  EXPECT_EQ(s->height_px, 480U);
}

TEST(ImageHeader, BmpSizeFromTheCoreOrInfoHeaderAndATopDownHeightCountsAsItsSize) {
  for (const Bytes& b : {bmp(640, 480), bmp(640, -480), bmp(640, 480, 12), bmp(640, 480, 124)}) {
    const auto s = read_image_size(b);
    ASSERT_TRUE(s) << s.error();
    EXPECT_EQ(s->format, ImageFormat::bmp);
    EXPECT_EQ(s->width_px, 640U);
    EXPECT_EQ(s->height_px, 480U);
  }
  EXPECT_EQ(refusal(read_image_size(bmp(-640, 480))), "BMP header: negative width or a height of -2^31");
  EXPECT_EQ(refusal(read_image_size(bmp(640, INT32_MIN))), "BMP header: negative width or a height of -2^31");
  EXPECT_EQ(refusal(read_image_size(bmp(640, 480, 20))), "BMP header: DIB header of 20 bytes (12 or at least 40)");
  EXPECT_EQ(refusal(read_image_size(bmp(0, 480))), "BMP header: zero width or height");
  const ImageLimit limit{4096, 4096, 4096U * 3072U};
  EXPECT_EQ(refusal(check_image_size(bmp(30000, -30000), limit)),
            "30000 x 30000 px (BMP header): more than the limit of 4096 x 4096 px, 12582912 pixels");
}

TEST(ImageHeader, TruncatedHeadersAreRefusedAtEveryLength) {
  // Each header with the bytes it needs: through IHDR's height; through SOF's width; up to the byte after
  // the height (which might have gone on "480").
  const std::vector<std::pair<Bytes, std::size_t>> cases{{png(64, 48), 24}, {jpeg(64, 48), 37},
                                                         {text("P5 64 48 255\n"), 9}, {bmp(64, 48), 26}};
  for (const auto& [whole, needed] : cases) {
    for (std::size_t n = 0; n < needed; ++n) {
      const auto s = read_image_size(std::span{whole.data(), n});
      EXPECT_FALSE(s) << n << " of " << needed << " bytes read as " << (s ? s->width_px : 0) << " px wide";
    }
    const auto s = read_image_size(std::span{whole.data(), needed});
    ASSERT_TRUE(s) << s.error();
    EXPECT_EQ(s->width_px, 64U);
    EXPECT_EQ(s->height_px, 48U);
  }
}

TEST(ImageHeader, GarbageIsRefusedWithTheReason) {
  auto s = read_image_size(text("GIF89a......"));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), "not a PNG, JPEG, Netpbm (PGM/PPM) or BMP image");
  Bytes bad_chunk = png(10, 10);
  bad_chunk[12] = 'X';  // first chunk not IHDR
  EXPECT_EQ(refusal(read_image_size(bad_chunk)), "PNG header: the first chunk is not a 13-byte IHDR");
  EXPECT_EQ(refusal(read_image_size(png(0, 10))), "PNG header: zero width or height");
  EXPECT_EQ(refusal(read_image_size(png(0x80000000U, 1))), "PNG header: width or height over 2^31 - 1");
  EXPECT_EQ(refusal(read_image_size(jpeg(10, 0))), "JPEG header: height 0 (defined later by DNL) is not accepted");
  EXPECT_EQ(refusal(read_image_size(Bytes{0xFF, 0xD8, 0xFF, 0xDA, 0, 2})), "JPEG header: no frame header (SOF) before the scan");
  EXPECT_EQ(refusal(read_image_size(Bytes{0xFF, 0xD8, 0x12, 0x34})), "JPEG header: no marker at byte 2");
  EXPECT_EQ(refusal(read_image_size(Bytes{0xFF, 0xD8, 0xFF, 0xE0, 0, 1})), "JPEG header: segment length 1 at byte 4");
  Bytes dht_only{0xFF, 0xD8, 0xFF, 0xC4, 0, 2, 0xFF, 0xD9};  // C4 is DHT, not a frame header
  EXPECT_EQ(refusal(read_image_size(dht_only)), "JPEG header: no frame header (SOF) before the end of image");
  EXPECT_EQ(refusal(read_image_size(text("P5 -3 4 255\n"))), "Netpbm header: not a number at byte 3");
  EXPECT_EQ(refusal(read_image_size(text("P5 99999999999 4 255\n"))), "Netpbm header: width or height over 2^32 - 1");
}

TEST(ImageHeader, OverTheLimitIsRefusedNamingTheLimit) {
  const ImageLimit limit{4096, 4096, 4096U * 3072U};
  EXPECT_TRUE(check_image_size(png(4096, 3072), limit));
  EXPECT_EQ(refusal(check_image_size(png(16000, 16000), limit)),
            "16000 x 16000 px (PNG header): more than the limit of 4096 x 4096 px, 12582912 pixels");
  EXPECT_FALSE(check_image_size(jpeg(4097, 10), limit));
  EXPECT_FALSE(check_image_size(jpeg(10, 4097), limit));
  EXPECT_FALSE(check_image_size(jpeg(4096, 4096), limit));  // each side within, the pixel count not
}

TEST(ImageHeader, FileIsCheckedFromItsFirstBytesAndNamed) {
  test::TempDir dir;
  Bytes big = png(16000, 16000);
  big.resize(big.size() + 2 * kImageHeaderScanBytes, 0);  // data past the header is never read
  std::ofstream{dir / "big.png", std::ios::binary}.write(reinterpret_cast<const char*>(big.data()),
                                                         static_cast<std::streamsize>(big.size()));
  const auto s = check_image_file(dir / "big.png", {1024, 1024, 1U << 20});
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error(), (dir / "big.png").string() +
                           ": 16000 x 16000 px (PNG header): more than the limit of 1024 x 1024 px, 1048576 pixels");
  EXPECT_EQ(refusal(check_image_file(dir / "none.png", {1, 1, 1})), (dir / "none.png").string() + ": no such file");
  EXPECT_EQ(refusal(check_image_file(dir.path(), {1, 1, 1})), dir.path().string() + ": is a directory, not a file");
}

}  // namespace
}  // namespace skytrack
