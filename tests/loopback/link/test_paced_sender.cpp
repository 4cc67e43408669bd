// Issue 11 item 3: frames queued in the priority rate limiter overtake each other; a strict verifier
// (MAVLink signing: a timestamp must rise per stream) refuses none of them when they are signed as they
// leave (protocol::PacedSender), where signing them as they were queued gets many refused as replays.
// Real UDP sockets on 127.0.0.1, a fake clock stepped 1 ms at a time, traffic like the ground station's
// (template chunks filling the bulk queue, 1 Hz heartbeats and timesync, 20 Hz setpoints, commands at
// random moments; seeded, seed printed).
#include <gtest/gtest.h>

#include <utility>
#include <cmath>
#include <iostream>
#include <random>

#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/paced_sender.hpp"
#include "skytrack/protocol/parser.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/link_sender.hpp"
#include "skytrack/shared/udp.hpp"
#include "skytrack/test/event_loop.hpp"
#include "skytrack/test/udp.hpp"

using namespace std::chrono_literals;
using skytrack::FakeClock;
using skytrack::link::Priority;
namespace protocol = skytrack::protocol;
namespace sl = skytrack::link;
namespace msg = skytrack::protocol::msg;

namespace {

constexpr std::uint8_t kSystem = 255;
constexpr std::uint8_t kComponent = std::to_underlying(protocol::MavComponent::MISSIONPLANNER);

struct Received {
  std::uint64_t frames = 0;
  std::uint64_t last_seq_gaps = 0;  // sequence numbers that did not follow the one before
  protocol::VerifierStats stats;
};

// Either way of sending: `queue(priority, message)` puts one message into a 57600 bit/s limiter.
struct Traffic {
  std::uint32_t seed;
  std::chrono::seconds duration{6};
};

// Runs the traffic through `queue` and returns what a strict verifier at the other end made of it.
template <class Queue, class CanAcceptBulk>
Received run(FakeClock& clock, sl::EventLoop& loop, sl::UdpTransport& rx, const protocol::SigningKey& key,
             const Traffic& t, Queue&& queue, CanAcceptBulk&& can_accept_bulk) {
  protocol::StreamParser parser;
  protocol::Verifier verifier{key, protocol::SigningPolicy::require_signed, clock};
  Received out;
  std::optional<std::uint8_t> last_seq;
  EXPECT_TRUE(loop.watch(rx.fd(), sl::IoEvents::readable, [&](sl::IoEvents) {
    std::array<std::uint8_t, 2048> buf{};
    for (;;) {
      auto n = rx.read(buf);
      if (!n || *n == 0) return;
      parser.feed(std::span{buf.data(), *n}, [&](const protocol::Frame& f) {
        ++out.frames;
        if (last_seq && static_cast<std::uint8_t>(*last_seq + 1) != f.seq) ++out.last_seq_gaps;
        last_seq = f.seq;
        (void)verifier.check(f);
      });
    }
  }));
  std::mt19937 rng{t.seed};
  std::uint16_t chunk_index = 0;
  const auto end = clock.now() + t.duration;
  for (int ms = 0; clock.now() < end; ++ms) {
    while (can_accept_bulk()) {  // the ground station keeps its bulk queue full during an upload
      msg::SkytrackTemplateChunk c{};
      c.chunk_index = chunk_index++;
      c.data_len = 200;
      for (auto& b : c.data) b = static_cast<std::uint8_t>(rng());
      queue(Priority::bulk, protocol::Message{c});
    }
    if (ms % 1000 == 0) {
      msg::Heartbeat hb{};
      hb.type = std::to_underlying(protocol::MavType::GCS);
      queue(Priority::command, protocol::Message{hb});
      queue(Priority::command, protocol::Message{msg::Timesync{}});
    }
    if (ms % 50 == 0) {
      msg::GimbalManagerSetManualControl sp{};
      sp.pitch_rate = static_cast<float>(ms % 7) / 10.0F;
      queue(Priority::setpoint, protocol::Message{sp});
    }
    if (rng() % 200 == 0) {
      msg::CommandLong cmd{};
      cmd.command = std::to_underlying(protocol::MavCmd::REQUEST_MESSAGE);
      cmd.param1 = static_cast<float>(ms);
      queue(Priority::command, protocol::Message{cmd});
    }
    clock.advance(1ms);
    loop.run_once(0ns);
  }
  for (int i = 0; i < 5000; ++i) {  // let the queues drain
    clock.advance(1ms);
    loop.run_once(0ns);
  }
  loop.unwatch(rx.fd());
  out.stats = verifier.stats();
  return out;
}

sl::RateLimiterConfig slow_link() {
  sl::RateLimiterConfig rl;
  rl.bits_per_second = 57600;
  rl.bits_per_byte = 10;
  rl.bucket_depth_bytes = protocol::max_frame_len;
  return rl;
}

// A fake clock, a loop on it, a UDP pair on 127.0.0.1 and a signer for the sending end.
class PacedSenderTest : public ::testing::Test {
 protected:
  FakeClock clock;
  std::unique_ptr<sl::EventLoop> loop = skytrack::test::make_event_loop(clock);
  skytrack::test::UdpPair pair = skytrack::test::loopback_udp_pair(1 << 20);
  protocol::SigningKey key = protocol::SigningKey::from_passphrase("paced sender");
  protocol::Signer signer = std::move(*protocol::Signer::create(key, 1, clock));
  Traffic traffic{20261101};
};

}  // namespace

TEST_F(PacedSenderTest, FramesThatOvertakeOthersInThePriorityQueuesAreNeverRefusedAsReplays) {
  std::cout << "seed=" << traffic.seed << "\n";
  protocol::PacedSender sender{*loop, *pair.tx, slow_link(), kSystem, &signer};
  std::uint64_t queued = 0;
  const auto r = run(
      clock, *loop, *pair.rx, key, traffic,
      [&](Priority p, const protocol::Message& m) { queued += sender.send(kComponent, m, p).has_value(); },
      [&] { return sender.can_accept(Priority::bulk); });
  std::cout << "stamped as they leave: " << queued << " queued, " << r.frames << " received, "
            << r.stats.accepted_signed << " accepted, " << r.stats.replay << " refused as replays, "
            << r.last_seq_gaps << " sequence gaps\n";
  ASSERT_GT(r.frames, 250U);  // the link was busy for ~6 s at 57600 bit/s (~25 chunks/s)
  EXPECT_EQ(r.frames, queued);
  EXPECT_EQ(r.stats.replay, 0U);
  EXPECT_EQ(r.stats.rejected(), 0U);
  EXPECT_EQ(r.stats.accepted_signed, r.frames);
  EXPECT_EQ(r.last_seq_gaps, 0U) << "sequence numbers must follow the order on the wire";
}

// The same traffic signed when it is queued (how both peers sent before): overtaken frames arrive with
// older timestamps than frames accepted before them. This is what the test above must not see.
TEST_F(PacedSenderTest, SigningWhenQueuedInsteadGetsOvertakenFramesRefusedAsReplays) {
  std::cout << "seed=" << traffic.seed << "\n";
  protocol::Encoder encoder{kSystem, kComponent, &signer};
  sl::RateLimitedSender sender{*loop, *pair.tx, slow_link()};
  const auto r = run(
      clock, *loop, *pair.rx, key, traffic,
      [&](Priority p, const protocol::Message& m) { (void)sender.send(p, encoder.encode(m).span()); },
      [&] { return sender.can_accept(Priority::bulk, protocol::max_frame_len); });
  std::cout << "signed when queued: " << r.frames << " received, " << r.stats.replay << " refused as replays\n";
  ASSERT_GT(r.frames, 250U);
  EXPECT_GT(r.stats.replay, 10U);
}

TEST_F(PacedSenderTest, CountsTheSignatureAgainstTheRate) {
  // 100 full template chunks, signed as they leave: the last leaves when the bucket (full at the start,
  // one largest frame) plus the rate has paid for all 100 frames as they are on the wire, signature
  // included; counting only the queued (unsigned) bytes would send them 0.2 s sooner.
  auto rl = slow_link();
  rl.bulk_queue_bytes = 1 << 20;
  protocol::PacedSender sender{*loop, *pair.tx, rl, kSystem, &signer};
  std::size_t wire_bytes = 0;
  std::optional<skytrack::MonoTime> last_sent;
  sender.set_on_sent([&](std::span<const std::uint8_t> f, Priority) {
    wire_bytes += f.size();
    last_sent = clock.now();
  });
  const auto start = clock.now();
  msg::SkytrackTemplateChunk c{};
  for (auto& b : c.data) b = 0xA5;
  c.data_len = 200;
  c.chunk_index = 0xFFFF;
  c.transfer_id = 0xFFFF;
  c.target_system = c.target_component = 0xFF;
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(sender.send(kComponent, c, Priority::bulk));
  for (int i = 0; i < 6000; ++i) {
    clock.advance(1ms);
    loop->run_once(0ns);
  }
  ASSERT_EQ(sender.frames_sent(), 100U);
  const double per_frame = static_cast<double>(wire_bytes) / 100.0;
  const double expected_s = (100.0 * per_frame - protocol::max_frame_len) * 10.0 / 57600.0;
  EXPECT_NEAR(skytrack::seconds_between(start, *last_sent), expected_s, 0.01) << per_frame << " bytes per frame";
}
