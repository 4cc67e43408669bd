#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "skytrack/transfer/frame_transfer.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::transfer;

namespace {
std::vector<std::uint8_t> fake_jpeg(std::size_t n, std::uint32_t seed) {
  std::vector<std::uint8_t> v(n);
  std::mt19937 rng{seed};
  for (auto& b : v) b = static_cast<std::uint8_t>(rng());
  return v;
}
}  // namespace

TEST(FrameTransfer, ReassemblesChunksInAnyOrder) {
  const auto jpeg = fake_jpeg(5000, 1);
  auto chunks = chunk_frame({42, 123456, 640, 480}, jpeg);
  ASSERT_EQ(chunks.size(), (5000 + kFrameChunkData - 1) / kFrameChunkData);
  std::mt19937 rng{7};
  std::shuffle(chunks.begin(), chunks.end(), rng);
  FrameReassembler r;
  std::optional<CompletedFrame> done;
  for (const auto& c : chunks) {
    ASSERT_FALSE(done);
    done = r.on_chunk(c, MonoTime{});
  }
  ASSERT_TRUE(done);
  EXPECT_EQ(done->jpeg, jpeg);
  EXPECT_EQ(done->header.frame_id, 42U);
  EXPECT_EQ(done->header.capture_time_usec, 123456U);
  EXPECT_EQ(done->header.width, 640);
  EXPECT_EQ(r.pending_frames(), 0U);
}

TEST(FrameTransfer, DropsIncompleteFramesAfterTheTimeoutAndCountsThem) {
  FrameReassembler r{ReassemblerConfig{1024 * 1024, 4, 1000ms}};
  auto chunks = chunk_frame({1, 1, 64, 64}, fake_jpeg(2000, 2));
  chunks.pop_back();
  for (const auto& c : chunks) EXPECT_FALSE(r.on_chunk(c, MonoTime{}));
  EXPECT_EQ(r.pending_frames(), 1U);
  r.expire(MonoTime{1500ms});
  EXPECT_EQ(r.pending_frames(), 0U);
  EXPECT_EQ(r.stats().dropped_incomplete, 1U);
}

TEST(FrameTransfer, MemoryStaysBoundedUnderLoss) {
  const std::uint32_t seed = 99;
  std::cout << "seed=" << seed << "\n";
  std::mt19937 rng{seed};
  ReassemblerConfig cfg{1024 * 1024, 4, 3000ms};
  FrameReassembler r{cfg};
  std::size_t max_pending = 0;
  int delivered = 0;
  for (std::uint32_t f = 0; f < 500; ++f) {
    const auto jpeg = fake_jpeg(20000, f);
    for (const auto& c : chunk_frame({f, f, 640, 480}, jpeg)) {
      if (rng() % 10 == 0) continue;  // 10 % loss
      if (auto done = r.on_chunk(c, MonoTime{std::chrono::milliseconds{f * 100}})) {
        EXPECT_EQ(done->jpeg, jpeg);
        ++delivered;
      }
    }
    max_pending = std::max(max_pending, r.pending_bytes());
  }
  EXPECT_LE(max_pending, cfg.max_pending_frames * 20000);
  EXPECT_GT(r.stats().dropped_incomplete, 0U);
  EXPECT_EQ(static_cast<std::uint64_t>(delivered), r.stats().completed);
}

TEST(FrameTransfer, RejectsInconsistentChunks) {
  FrameReassembler r;
  auto c = chunk_frame({3, 3, 8, 8}, fake_jpeg(500, 3)).front();
  auto bad_count = c;
  bad_count.chunk_count = 7;
  EXPECT_FALSE(r.on_chunk(bad_count, MonoTime{}));
  auto bad_len = c;
  bad_len.data_len = 10;
  EXPECT_FALSE(r.on_chunk(bad_len, MonoTime{}));
  auto huge = c;
  huge.byte_count = 0xFFFFFFFF;
  EXPECT_FALSE(r.on_chunk(huge, MonoTime{}));
  EXPECT_EQ(r.stats().invalid_chunks, 3U);
  EXPECT_EQ(r.pending_frames(), 0U);
  EXPECT_FALSE(r.on_chunk(c, MonoTime{}));
  EXPECT_FALSE(r.on_chunk(c, MonoTime{}));
  EXPECT_EQ(r.stats().duplicate_chunks, 1U);
}

TEST(FrameTransfer, RefusesEmptyFrames) { EXPECT_TRUE(chunk_frame({1, 1, 1, 1}, {}).empty()); }
