#include <gtest/gtest.h>

#include <skytrack/protocol/crc.hpp>
#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/protocol/parser.hpp>

#include <cstdint>
#include <iostream>
#include <random>
#include <utility>
#include <vector>

namespace skytrack::protocol {
namespace {

using Bytes = std::vector<std::uint8_t>;

void append(Bytes& out, const EncodedFrame& f) { out.insert(out.end(), f.span().begin(), f.span().end()); }

EncodedFrame status_frame(std::uint8_t seq, std::uint32_t frame_id, std::uint8_t sysid = 1,
                          std::uint8_t compid = 100) {
  msg::SkytrackTrackerStatus s;
  s.frame_id = frame_id;
  s.x = 100.5F;
  s.score = 0.95F;
  s.fps = 30.0F;
  return encode(s, FrameHeader{sysid, compid, seq});
}

std::vector<Frame> parse_all(StreamParser& p, const Bytes& bytes, std::size_t piece = 0) {
  std::vector<Frame> out;
  if (piece == 0) piece = bytes.size();
  for (std::size_t at = 0; at < bytes.size(); at += piece) {
    const auto n = std::min(piece, bytes.size() - at);
    p.feed(std::span{bytes}.subspan(at, n), [&](const Frame& f) { out.push_back(f); });
  }
  p.finish();
  while (auto f = p.next()) out.push_back(*f);
  return out;
}

TEST(StreamParser, YieldsEveryFrameWhateverThePieceSize) {
  Bytes stream;
  for (std::uint8_t i = 0; i < 20; ++i) append(stream, status_frame(i, 1000U + i));
  for (const std::size_t piece : {1U, 2U, 7U, 64U, 4096U}) {
    StreamParser p;
    const auto frames = parse_all(p, stream, piece);
    ASSERT_EQ(frames.size(), 20U) << "piece " << piece;
    EXPECT_EQ(frames[19].as<msg::SkytrackTrackerStatus>()->frame_id, 1019U);
    EXPECT_EQ(p.stats().garbage_bytes, 0U);
    EXPECT_EQ(p.stats().lost, 0U);
    EXPECT_EQ(p.buffered(), 0U);
  }
}

TEST(StreamParser, ResynchronisesAfterGarbage) {
  Bytes stream{0x00, 0x11, 0x22, 0x33};
  append(stream, status_frame(0, 1));
  const Bytes noise{0x42, 0x13, 0x99, 0xAB, 0xCD};
  stream.insert(stream.end(), noise.begin(), noise.end());
  append(stream, status_frame(1, 2));
  StreamParser p;
  const auto frames = parse_all(p, stream);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(p.stats().garbage_bytes, 9U);
  EXPECT_EQ(p.stats().good, 2U);
}

// A false start byte announcing a long frame must not swallow the real frames behind it.
TEST(StreamParser, FalseStartByteDoesNotSwallowFollowingFrames) {
  Bytes stream{magic_v2, 250, 0x00, 0x00, 0x07, 0x01, 0x64, 0x00, 0x00, 0x00};  // HEARTBEAT, len 250
  for (std::uint8_t i = 0; i < 5; ++i) append(stream, status_frame(i, i));
  StreamParser p;
  const auto frames = parse_all(p, stream, 3);
  ASSERT_EQ(frames.size(), 5U);
  EXPECT_EQ(p.stats().bad_crc, 1U);
  EXPECT_EQ(p.stats().garbage_bytes, 10U);
}

TEST(StreamParser, FalseStartWithUnknownIdIsSkippedAtOnce) {
  Bytes stream{magic_v2, 20, 0x00, 0x00, 0x07, 0x01, 0x64, 0x12, 0x34, 0x56};
  append(stream, status_frame(0, 0));
  StreamParser p;
  const auto frames = parse_all(p, stream);
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(p.stats().unknown_id, 1U);
}

TEST(StreamParser, FrameCutAtEndOfStreamIsGarbageAndLaterFramesSurvive) {
  Bytes stream;
  append(stream, status_frame(0, 0));
  const auto cut = status_frame(1, 1);
  stream.insert(stream.end(), cut.span().begin(), cut.span().begin() + 30);
  StreamParser p;
  const auto frames = parse_all(p, stream);
  EXPECT_EQ(frames.size(), 1U);
  EXPECT_EQ(p.stats().garbage_bytes, 30U);
}

TEST(StreamParser, CountsSequenceGapsPerSenderAcrossWrapAround) {
  Bytes stream;
  // sender A: 250..255, 0..9 with 3 and 4 missing; sender B: 0..9 all present.
  for (int s = 250; s < 266; ++s) {
    const auto seq = static_cast<std::uint8_t>(s);
    if (seq != 3 && seq != 4) append(stream, status_frame(seq, 0, 1, 100));
    if (s < 260) append(stream, status_frame(static_cast<std::uint8_t>(s - 250), 0, 1, 154));
  }
  StreamParser p;
  (void)parse_all(p, stream);
  const auto& a = p.senders().at(static_cast<std::uint16_t>((1 << 8) | 100));
  const auto& b = p.senders().at(static_cast<std::uint16_t>((1 << 8) | 154));
  EXPECT_EQ(a.good, 14U);
  EXPECT_EQ(a.lost, 2U);
  EXPECT_EQ(b.good, 10U);
  EXPECT_EQ(b.lost, 0U);
  EXPECT_EQ(p.stats().lost, 2U);
}

TEST(StreamParser, DuplicateIsOutOfOrderNotLoss) {
  Bytes stream;
  append(stream, status_frame(10, 0));
  append(stream, status_frame(11, 0));
  append(stream, status_frame(11, 0));
  append(stream, status_frame(12, 0));
  StreamParser p;
  EXPECT_EQ(parse_all(p, stream).size(), 4U);
  EXPECT_EQ(p.stats().lost, 0U);
  EXPECT_EQ(p.stats().out_of_order, 1U);
}

TEST(StreamParser, BadCrcCountedForAKnownSender) {
  Bytes stream;
  append(stream, status_frame(0, 0));
  auto bad = status_frame(1, 1);
  bad.bytes[20] ^= 0xFF;
  append(stream, bad);
  append(stream, status_frame(2, 2));
  StreamParser p;
  EXPECT_EQ(parse_all(p, stream).size(), 2U);
  EXPECT_EQ(p.stats().bad_crc, 1U);
  const auto& s = p.senders().at(static_cast<std::uint16_t>((1 << 8) | 100));
  EXPECT_EQ(s.bad_crc, 1U);
  EXPECT_EQ(s.lost, 1U);
}

TEST(StreamParser, GarbageDoesNotInventSenders) {
  std::mt19937 rng{1234};
  Bytes stream(20000);
  for (auto& b : stream) b = static_cast<std::uint8_t>(rng() % 4 == 0 ? magic_v2 : rng());
  StreamParser p;
  (void)parse_all(p, stream);
  EXPECT_TRUE(p.senders().empty());
  EXPECT_EQ(p.stats().garbage_bytes, stream.size());
}

TEST(StreamParser, ReadsMavlinkOneBesideTwo) {
  Bytes stream;
  msg::Heartbeat hb;
  hb.type = std::to_underlying(MavType::FIXED_WING);
  append(stream, *encode_frame_v1(FrameHeader{1, 1, 0}, msg::Heartbeat::ID, hb.serialize()));
  append(stream, status_frame(0, 7));
  StreamParser p;
  const auto frames = parse_all(p, stream);
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(frames[0].version, 1);
  EXPECT_EQ(p.stats().v1_frames, 1U);
}

TEST(StreamParser, DropsAndCountsUnknownIncompatFlags) {
  msg::Heartbeat hb;
  hb.type = std::to_underlying(MavType::GCS);
  Bytes frame{magic_v2, 9, 0x04, 0, 0, 255, 190, 0, 0, 0};
  const auto payload = hb.serialize();
  frame.insert(frame.end(), payload.begin(), payload.end());
  std::uint16_t crc = crc16_mcrf4xx(std::span{frame}.subspan(1));
  crc = crc16_accumulate(msg::Heartbeat::CRC_EXTRA, crc);
  frame.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  frame.push_back(static_cast<std::uint8_t>(crc >> 8));
  Bytes stream = frame;
  append(stream, status_frame(0, 0));
  StreamParser p;
  EXPECT_EQ(parse_all(p, stream).size(), 1U);
  EXPECT_EQ(p.stats().incompat_dropped, 1U);
  EXPECT_EQ(p.stats().garbage_bytes, 0U);
}

// Random corruption of a long stream: every frame the corruption did not touch still comes out.
TEST(StreamParser, SurvivesRandomCorruption) {
  const unsigned seed = std::random_device{}();
  std::cout << "seed=" << seed << "\n";
  std::mt19937 rng{seed};
  Bytes stream;
  std::vector<bool> intact;
  for (int i = 0; i < 2000; ++i) {
    auto f = status_frame(static_cast<std::uint8_t>(i), static_cast<std::uint32_t>(i));
    const bool corrupt = rng() % 10 == 0;
    if (corrupt) f.bytes[rng() % f.size] ^= static_cast<std::uint8_t>(1U + rng() % 255U);
    intact.push_back(!corrupt);
    append(stream, f);
    if (rng() % 20 == 0) {
      for (unsigned k = rng() % 30; k > 0; --k) stream.push_back(static_cast<std::uint8_t>(rng()));
    }
  }
  StreamParser p;
  const auto frames = parse_all(p, stream, 1 + rng() % 300);
  std::vector<bool> seen(intact.size(), false);
  for (const auto& f : frames) {
    const auto s = f.as<msg::SkytrackTrackerStatus>();
    if (s && s->frame_id < seen.size()) seen[s->frame_id] = true;
  }
  std::size_t missed = 0;
  for (std::size_t i = 0; i < intact.size(); ++i) missed += (intact[i] && !seen[i]) ? 1 : 0;
  EXPECT_EQ(missed, 0U) << "seed=" << seed;
}

}  // namespace
}  // namespace skytrack::protocol
