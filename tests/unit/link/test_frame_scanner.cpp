#include <gtest/gtest.h>

#include "frames.hpp"
#include "skytrack/linkemu/frame_scanner.hpp"

using skytrack::link::emu::Chunk;
using skytrack::link::emu::frame_length;
using skytrack::link::emu::FrameScanner;
using skytrack::link::test::v1_frame;
using skytrack::link::test::v2_frame;

TEST(FrameScanner, LengthFromTheHeader) {
  EXPECT_EQ(frame_length(v2_frame(9, 0)), 21U);
  EXPECT_EQ(frame_length(v2_frame(9, 0, true)), 34U);
  EXPECT_EQ(frame_length(v1_frame(9, 0)), 17U);
  EXPECT_EQ(frame_length(v2_frame(0, 0)), 12U);
  const std::vector<std::uint8_t> unknown_flag{0xFD, 5, 0x02};
  EXPECT_EQ(frame_length(unknown_flag), 0U);
  const std::vector<std::uint8_t> short_header{0xFD, 5};
  EXPECT_FALSE(frame_length(short_header));
}

TEST(FrameScanner, SplitsAStreamIntoFramesAndRawRuns) {
  std::vector<std::uint8_t> stream{0x00, 0x11};
  const auto a = v2_frame(9, 1);
  const auto b = v1_frame(3, 2);
  const auto c = v2_frame(20, 3, true);
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), b.begin(), b.end());
  stream.push_back(0x42);
  stream.insert(stream.end(), c.begin(), c.end());
  FrameScanner s;
  std::vector<Chunk> out;
  s.feed(stream, out);
  ASSERT_EQ(out.size(), 5U);
  EXPECT_FALSE(out[0].is_frame);
  EXPECT_EQ(out[0].bytes, (std::vector<std::uint8_t>{0x00, 0x11}));
  EXPECT_TRUE(out[1].is_frame);
  EXPECT_EQ(out[1].bytes, a);
  EXPECT_EQ(out[2].bytes, b);
  EXPECT_FALSE(out[3].is_frame);
  EXPECT_EQ(out[4].bytes, c);
  EXPECT_EQ(s.held_bytes(), 0U);
}

TEST(FrameScanner, AFrameSplitOverManyReadsComesOutWhole) {
  const auto f = v2_frame(30, 7, true);
  FrameScanner s;
  std::vector<Chunk> out;
  for (const auto byte : f) s.feed(std::span<const std::uint8_t>{&byte, 1}, out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_TRUE(out[0].is_frame);
  EXPECT_EQ(out[0].bytes, f);
}

TEST(FrameScanner, AStrayStartByteIsHeldUntilFlushedAsRaw) {
  const std::vector<std::uint8_t> noise{0x01, 0xFD, 0x40, 0x00, 0x07};
  FrameScanner s;
  std::vector<Chunk> out;
  s.feed(noise, out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].bytes, (std::vector<std::uint8_t>{0x01}));
  EXPECT_EQ(s.held_bytes(), 4U);
  s.flush(out);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_FALSE(out[1].is_frame);
  EXPECT_EQ(out[1].bytes.size(), 4U);
}

TEST(FrameScanner, NoByteIsLostOrInvented) {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 2000; ++i) stream.push_back(static_cast<std::uint8_t>((i * 37) ^ (i >> 3)));
  for (int k = 0; k < 5; ++k) {
    const auto f = v2_frame(static_cast<std::uint8_t>(10 + k), static_cast<std::uint8_t>(k));
    stream.insert(stream.begin() + 300 * k, f.begin(), f.end());
  }
  FrameScanner s;
  std::vector<Chunk> out;
  for (std::size_t off = 0; off < stream.size(); off += 97) {
    s.feed(std::span<const std::uint8_t>{stream}.subspan(off, std::min<std::size_t>(97, stream.size() - off)), out);
  }
  s.flush(out);
  std::vector<std::uint8_t> joined;
  for (const auto& c : out) joined.insert(joined.end(), c.bytes.begin(), c.bytes.end());
  EXPECT_EQ(joined, stream);
}
