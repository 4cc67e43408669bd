#include <gtest/gtest.h>

#include <vector>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/rate_limiter.hpp"

using namespace std::chrono_literals;

namespace skytrack::link {

namespace {
std::vector<std::uint8_t> frame(std::size_t n, std::uint8_t fill) { return std::vector<std::uint8_t>(n, fill); }

RateLimiterConfig config_8000bps() {
  RateLimiterConfig c;
  c.bits_per_second = 8000;  // 800 byte/s at 10 bits per byte
  c.bits_per_byte = 10;
  c.bucket_depth_bytes = 100;
  return c;
}

// A limiter on `c` (a 100-byte bucket) that a first 100-byte frame has just emptied: whatever comes next
// waits for tokens, so the queues fill.
RateLimiter with_empty_bucket(const RateLimiterConfig& c, MonoTime now) {
  RateLimiter rl{c, now};
  EXPECT_TRUE(rl.enqueue(Priority::transfer, frame(100, 0)));
  EXPECT_TRUE(rl.pop(now));
  return rl;
}

// Keeps bulk backlogged with 50-byte frames for `duration` of fake time in 1 ms steps; the bytes that left.
std::size_t saturate_bulk(RateLimiter& rl, FakeClock& clock, std::chrono::milliseconds duration) {
  std::size_t sent_bytes = 0;
  for (auto t = 0ms; t < duration; t += 1ms) {
    if (rl.can_accept(Priority::bulk, 50)) (void)rl.enqueue(Priority::bulk, frame(50, 0));
    while (auto f = rl.pop(clock.now())) sent_bytes += f->bytes.size();
    clock.advance(1ms);
  }
  return sent_bytes;
}
}  // namespace

TEST(RateLimiter, CommandsLeaveBeforeTransfersBeforeSetpointsBeforeBulk) {
  FakeClock clock;
  RateLimiter rl{config_8000bps(), clock.now()};
  ASSERT_TRUE(rl.enqueue(Priority::bulk, frame(10, 3)));
  ASSERT_TRUE(rl.enqueue(Priority::setpoint, frame(10, 2)));
  ASSERT_TRUE(rl.enqueue(Priority::transfer, frame(10, 4)));
  ASSERT_TRUE(rl.enqueue(Priority::command, frame(10, 1)));
  std::vector<Priority> order;
  while (auto f = rl.pop(clock.now())) order.push_back(f->priority);
  EXPECT_EQ(order, (std::vector<Priority>{Priority::command, Priority::transfer, Priority::setpoint, Priority::bulk}));
}

// The ground station's case at 2400 bit/s: a template upload (transfer) wants the whole link for half a
// minute; heartbeats (bulk, the lowest) must still get their share, and the upload everything else.
TEST(RateLimiter, AClassWithAShareGetsItWhileAHigherOneWantsEverything) {
  FakeClock clock;
  auto c = config_8000bps();  // 800 byte/s
  c.min_share[index(Priority::transfer)] = 0.6;
  c.min_share[index(Priority::bulk)] = 0.2;
  RateLimiter rl{c, clock.now()};
  std::size_t sent[kPriorityCount] = {};
  for (int ms = 0; ms < 20000; ++ms) {  // 20 s, both always backlogged
    if (rl.can_accept(Priority::transfer, 50)) (void)rl.enqueue(Priority::transfer, frame(50, 1));
    if (rl.can_accept(Priority::bulk, 20)) (void)rl.enqueue(Priority::bulk, frame(20, 2));
    while (auto f = rl.pop(clock.now())) sent[index(f->priority)] += f->bytes.size();
    clock.advance(1ms);
  }
  const double total = static_cast<double>(sent[index(Priority::transfer)] + sent[index(Priority::bulk)]);
  EXPECT_NEAR(total, 16000.0, 200.0);  // the link stays full
  // The lower class gets its 20 % (not more: the higher one takes what is left, as its priority says).
  EXPECT_NEAR(static_cast<double>(sent[index(Priority::bulk)]) / total, 0.2, 0.02);
}

TEST(RateLimiter, WithoutContentionAClassUsesTheWholeRateWhateverItsShare) {
  FakeClock clock;
  auto c = config_8000bps();
  c.min_share[index(Priority::bulk)] = 0.1;
  RateLimiter rl{c, clock.now()};
  EXPECT_NEAR(static_cast<double>(saturate_bulk(rl, clock, 10s)), 8100.0, 60.0);
}

TEST(RateLimiter, HoldsTheConfiguredRateOverTime) {
  FakeClock clock;
  RateLimiter rl{config_8000bps(), clock.now()};
  // Far more than the rate offered for 10 s: 800 byte/s, plus the initial full bucket (100 bytes), within one frame.
  EXPECT_NEAR(static_cast<double>(saturate_bulk(rl, clock, 10s)), 8000.0 + 100.0, 50.0);
}

TEST(RateLimiter, ACommandWaitsForTokensAndBulkCannotOvertakeIt) {
  FakeClock clock;
  auto rl = with_empty_bucket(config_8000bps(), clock.now());
  ASSERT_TRUE(rl.enqueue(Priority::bulk, frame(10, 0)));
  ASSERT_TRUE(rl.enqueue(Priority::command, frame(40, 1)));
  EXPECT_FALSE(rl.pop(clock.now()));
  const auto ready = rl.next_ready(clock.now());
  ASSERT_TRUE(ready);
  // 40 bytes * 10 bits at 8000 bit/s = 50 ms.
  EXPECT_NEAR(skytrack::seconds_between(clock.now(), *ready), 0.050, 0.001);
  clock.advance(49ms);
  EXPECT_FALSE(rl.pop(clock.now()));
  clock.advance(2ms);
  const auto f = rl.pop(clock.now());
  ASSERT_TRUE(f);
  EXPECT_EQ(f->priority, Priority::command);
}

TEST(RateLimiter, OnlyTheNewestSetpointsAreKept) {
  FakeClock clock;
  auto c = config_8000bps();
  c.setpoint_queue_frames = 2;
  auto rl = with_empty_bucket(c, clock.now());  // setpoints pile up
  for (std::uint8_t i = 1; i <= 5; ++i) {
    const auto r = rl.enqueue(Priority::setpoint, frame(10, i));
    ASSERT_TRUE(r);
    EXPECT_EQ(*r, i <= 2 ? EnqueueResult::queued : EnqueueResult::queued_dropped_oldest);
  }
  EXPECT_EQ(rl.stats().dropped_oldest[index(Priority::setpoint)], 3U);
  clock.advance(1s);
  const auto first = rl.pop(clock.now());
  const auto second = rl.pop(clock.now());
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->bytes[0], 4);
  EXPECT_EQ(second->bytes[0], 5);
}

TEST(RateLimiter, BulkIsRefusedWhenFullSoTheSenderBacksOff) {
  FakeClock clock;
  auto c = config_8000bps();
  c.bulk_queue_bytes = 100;
  auto rl = with_empty_bucket(c, clock.now());
  ASSERT_TRUE(rl.enqueue(Priority::bulk, frame(60, 0)));
  EXPECT_FALSE(rl.can_accept(Priority::bulk, 60));
  const auto refused = rl.enqueue(Priority::bulk, frame(60, 0));
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error(), EnqueueError::queue_full);
  EXPECT_EQ(rl.stats().refused[index(Priority::bulk)], 1U);
  EXPECT_EQ(rl.queued_bytes(Priority::bulk), 60U);
}

TEST(RateLimiter, CommandQueueIsBounded) {
  FakeClock clock;
  auto c = config_8000bps();
  c.command_queue_frames = 3;
  auto rl = with_empty_bucket(c, clock.now());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(rl.enqueue(Priority::command, frame(5, 0)));
  EXPECT_FALSE(rl.enqueue(Priority::command, frame(5, 0)));
}

TEST(RateLimiter, AFrameLargerThanTheBucketStillLeaves) {
  FakeClock clock;
  RateLimiter rl{config_8000bps(), clock.now()};
  ASSERT_TRUE(rl.enqueue(Priority::bulk, frame(250, 0)));
  EXPECT_TRUE(rl.pop(clock.now()));
  // It borrowed 150 bytes' worth: the next 10-byte frame waits (150 + 10) bytes = 200 ms.
  ASSERT_TRUE(rl.enqueue(Priority::command, frame(10, 0)));
  const auto ready = rl.next_ready(clock.now());
  ASSERT_TRUE(ready);
  EXPECT_NEAR(skytrack::seconds_between(clock.now(), *ready), 0.200, 0.001);
}

TEST(RateLimiter, EmptyFramesAreRefused) {
  FakeClock clock;
  RateLimiter rl{config_8000bps(), clock.now()};
  const auto r = rl.enqueue(Priority::command, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), EnqueueError::empty_frame);
}

TEST(RateLimiter, ValidateNamesEveryBadField) {
  RateLimiterConfig c;
  c.bits_per_second = 0;
  c.bits_per_byte = 3;
  c.bucket_depth_bytes = 0;
  c.command_queue_frames = 0;
  c.transfer_queue_bytes = 0;
  c.setpoint_queue_frames = 0;
  c.bulk_queue_bytes = 0;
  c.min_share[index(Priority::bulk)] = -0.1;
  std::vector<std::string> fields;
  for (const auto& e : c.validate()) fields.push_back(e.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"bits_per_second", "bits_per_byte", "bucket_depth_bytes",
                                              "command_queue_frames", "transfer_queue_bytes",
                                              "setpoint_queue_frames", "bulk_queue_bytes", "min_share.bulk"}));
  RateLimiterConfig over;
  over.min_share = {0.5, 0.3, 0.2, 0.1};
  ASSERT_EQ(over.validate().size(), 1U);
  EXPECT_EQ(over.validate()[0].field, "min_share");
  EXPECT_TRUE(RateLimiterConfig{}.validate().empty());
}

}  // namespace skytrack::link
