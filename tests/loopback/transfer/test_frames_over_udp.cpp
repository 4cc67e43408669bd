// Issue 2's loopback acceptance: a sampled-frame stream over UDP with 10 % datagram loss delivers the
// complete frames byte-identical, drops the others, accounts for every frame, and keeps memory bounded.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/parser.hpp"
#include "skytrack/shared/link_sender.hpp"
#include "skytrack/test/event_loop.hpp"
#include "skytrack/test/paths.hpp"
#include "skytrack/test/ports.hpp"
#include "skytrack/test/process.hpp"
#include "skytrack/test/udp.hpp"
#include "skytrack/transfer/frame_transfer.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using skytrack::test::loopback_udp;

TEST(FramesOverUdp, TenPercentLossDropsIncompleteFramesAndKeepsMemoryBounded) {
  test::TempDir dir;
  const std::uint32_t seed = 424242;
  std::cout << "seed=" << seed << "\n";
  const auto link_in = test::free_udp_port();
  const auto link_out = test::free_udp_port();
  const auto ground_port = test::free_udp_port();
  test::Process link_process{
      "skytrack-link",
      {test::program("skytrack-link").string(), "--a", "udpin:127.0.0.1:" + std::to_string(link_in), "--b",
       "udp:127.0.0.1:" + std::to_string(ground_port) + "@" + std::to_string(link_out), "--seed",
       std::to_string(seed), "--framing", "raw", "--loss-pct", "10"},
      dir.path()};
  ASSERT_TRUE(link_process.wait_for_output("skytrack-link ready", 10s)) << link_process.stderr_text();

  SystemClock clock;
  auto loop = test::make_event_loop(clock);
  auto payload = loopback_udp(0, link_in);
  link::BatchingTransport batched{*loop, *payload, link::BatchConfig{}};
  auto ground = loopback_udp(ground_port, std::nullopt, 4 << 20);

  protocol::Encoder enc{1, 100};
  protocol::StreamParser parser;
  transfer::ReassemblerConfig cfg;
  cfg.timeout = 500ms;
  transfer::FrameReassembler reassembler{cfg};
  std::mt19937 rng{seed};
  constexpr std::uint32_t kFrames = 150;
  constexpr std::size_t kJpegBytes = 5000;  // a 320x240 sampled frame at modest quality
  std::vector<std::vector<std::uint8_t>> sent(kFrames);
  int identical = 0;
  int corrupted = 0;
  std::size_t max_pending_bytes = 0;

  (void)loop->watch(ground->fd(), link::IoEvents::readable, [&](link::IoEvents) {
    std::array<std::uint8_t, 2048> buf{};
    for (;;) {
      auto n = ground->read(buf);
      if (!n || *n == 0) break;
      parser.feed(std::span{buf.data(), *n}, [&](const protocol::Frame& f) {
        if (auto c = f.as<protocol::msg::SkytrackFrameChunk>()) {
          if (auto done = reassembler.on_chunk(*c, clock.now())) {
            (done->jpeg == sent.at(done->header.frame_id) ? identical : corrupted)++;
          }
          max_pending_bytes = std::max(max_pending_bytes, reassembler.pending_bytes());
        }
      });
    }
  });
  std::uint32_t next = 0;
  loop->call_every(20ms, [&] {
    if (next >= kFrames) return;
    sent[next].resize(kJpegBytes);
    for (auto& b : sent[next]) b = static_cast<std::uint8_t>(rng());
    for (const auto& chunk : transfer::chunk_frame({next, next * 20000ULL, 320, 240}, sent[next])) {
      const auto frame = enc.encode(chunk);
      (void)batched.write(frame.span());
    }
    ++next;
  });
  loop->run_for(kFrames * 20ms + 1500ms);
  reassembler.expire(clock.now() + 1h);

  const auto& s = reassembler.stats();
  std::cout << "frames sent " << kFrames << ", complete " << s.completed << ", dropped incomplete "
            << s.dropped_incomplete << ", max pending bytes " << max_pending_bytes << "\n";
  EXPECT_EQ(corrupted, 0);
  EXPECT_EQ(static_cast<std::uint64_t>(identical), s.completed);
  EXPECT_GT(s.completed, kFrames / 5);             // ~0.9^5 of frames need no lost datagram
  EXPECT_GT(s.dropped_incomplete, 0U);             // and the loss really happened
  // Every frame is accounted for: delivered, dropped with a piece missing, or lost whole.
  EXPECT_LE(s.completed + s.dropped_incomplete, kFrames);
  EXPECT_GE(s.completed + s.dropped_incomplete, kFrames * 9 / 10);
  EXPECT_LE(max_pending_bytes, cfg.max_pending_frames * kJpegBytes);
  link_process.stop();
}
