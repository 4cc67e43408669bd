// RateLimitedSender and BatchingTransport driving real UDP sockets from the event loop.
#include <gtest/gtest.h>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/link_sender.hpp"
#include "skytrack/shared/udp.hpp"
#include "skytrack/test/event_loop.hpp"
#include "skytrack/test/transport_wait.hpp"
#include "skytrack/test/udp.hpp"

using namespace std::chrono_literals;
using skytrack::test::read_some;

namespace skytrack::link {

namespace {
// What every test here drives: the real clock, an event loop on it, and a socket aimed at another.
struct OverUdp : ::testing::Test {
  SystemClock clock;
  std::unique_ptr<EventLoop> loop = test::make_event_loop(clock);
  test::UdpPair p = test::loopback_udp_pair();
};

RateLimiterConfig limits(double bits_per_second, std::size_t bucket_depth_bytes, std::size_t bulk_queue_bytes) {
  RateLimiterConfig config;
  config.bits_per_second = bits_per_second;
  config.bucket_depth_bytes = bucket_depth_bytes;
  config.bulk_queue_bytes = bulk_queue_bytes;
  return config;
}
}  // namespace

TEST_F(OverUdp, RateLimitedSenderDeliversInPriorityOrderAndNoFasterThanTheRate) {
  RateLimitedSender sender{*loop, *p.tx, limits(20000, 50, 100000)};  // 2000 byte/s
  const auto start = clock.now();
  // 20 bulk frames of 50 bytes, then a command: the command must overtake all queued bulk.
  for (std::uint8_t i = 0; i < 20; ++i) ASSERT_TRUE(sender.send(Priority::bulk, std::vector<std::uint8_t>(50, i)));
  ASSERT_TRUE(sender.send(Priority::command, std::vector<std::uint8_t>(10, 0xCC)));
  loop->call_after(30s, [&] { loop->stop(); });
  std::vector<std::vector<std::uint8_t>> got;
  ASSERT_TRUE(loop->watch(p.rx->fd(), IoEvents::readable, [&](IoEvents) {
    std::vector<std::uint8_t> buf(2000);
    while (true) {
      auto n = p.rx->read(buf);
      if (!n || *n == 0) break;
      got.emplace_back(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n));
    }
    if (got.size() == 21) loop->stop();
  }));
  loop->run();
  const double elapsed_s = skytrack::seconds_between(start, clock.now());
  ASSERT_EQ(got.size(), 21U);
  EXPECT_EQ(got[0][0], 0);     // the first bulk frame left at once on the full bucket
  EXPECT_EQ(got[1][0], 0xCC);  // then the command, ahead of 19 waiting bulk frames
  for (std::size_t k = 2; k < got.size(); ++k) EXPECT_EQ(got[k][0], k - 1);
  // 1010 bytes * 10 bits at 20000 bit/s, less the 50-byte bucket: at least 0.48 s.
  EXPECT_GE(elapsed_s, 0.48);
  EXPECT_EQ(sender.limiter().stats().sent_frames[0], 1U);
  loop->unwatch(p.rx->fd());
}

TEST_F(OverUdp, BatchingTransportPacksFramesIntoFewerDatagramsAndFlushesTheRest) {
  BatchingTransport batched{*loop, *p.tx, BatchConfig{300, 20ms}};
  for (std::uint8_t i = 0; i < 10; ++i) ASSERT_TRUE(batched.write(std::vector<std::uint8_t>(100, i)));
  EXPECT_EQ(batched.datagrams_sent(), 3U);  // 3 x 300 bytes; the 10th frame waits for its deadline
  loop->run_for(100ms);
  EXPECT_EQ(batched.datagrams_sent(), 4U);
  std::vector<std::size_t> sizes;
  std::vector<std::uint8_t> all;
  for (int i = 0; i < 4; ++i) {
    const auto d = read_some(*p.rx, 5000ms);
    sizes.push_back(d.size());
    all.insert(all.end(), d.begin(), d.end());
  }
  EXPECT_EQ(sizes, (std::vector<std::size_t>{300, 300, 300, 100}));
  for (std::size_t k = 0; k < all.size(); ++k) ASSERT_EQ(all[k], k / 100);
}

TEST_F(OverUdp, RateLimitedSenderBulkSpaceCallbackMaySendMoreFromInsideThePump) {
  RateLimitedSender sender{*loop, *p.tx, limits(400000, 1000, 200)};
  std::uint8_t next = 0;
  auto refill = [&] {
    while (next < 50 && sender.can_accept(Priority::bulk, 100)) {
      const std::uint8_t seq = next++;
      ASSERT_TRUE(sender.send(Priority::bulk, std::vector<std::uint8_t>(100, seq)));
    }
  };
  sender.set_on_bulk_space(refill);  // the back-pressure loop a chunked transfer runs
  refill();
  std::vector<std::uint8_t> firsts;
  const auto give_up = clock.now() + 30s;
  while (firsts.size() < 50 && clock.now() < give_up) {
    loop->run_for(10ms);
    while (true) {
      std::vector<std::uint8_t> buf(200);
      auto n = p.rx->read(buf);
      if (!n || *n == 0) break;
      firsts.push_back(buf[0]);
    }
  }
  ASSERT_EQ(firsts.size(), 50U);
  for (std::size_t k = 0; k < firsts.size(); ++k) EXPECT_EQ(firsts[k], k);
}

}  // namespace skytrack::link
