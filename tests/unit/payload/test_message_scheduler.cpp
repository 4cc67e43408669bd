#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <skytrack/payload/message_scheduler.hpp>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;

// Counts how often each stream is sent over `duration`, ticking every `step`.
std::map<std::uint32_t, int> run(MessageScheduler& s, MonoTime& now, std::chrono::milliseconds duration,
                                 std::chrono::milliseconds step = 1ms) {
  std::map<std::uint32_t, int> sent;
  const MonoTime end = now + duration;
  for (; now < end; now += step) {
    for (auto id : s.due(now)) ++sent[id];
  }
  return sent;
}

TEST(MessageScheduler, DefaultRatesOfTheIssue) {
  MessageScheduler s{{{0, 1.0}, {285, 10.0}, {275, 10.0}, {60003, 1.0}}};
  MonoTime now{std::chrono::seconds{10}};
  auto sent = run(s, now, 10s);
  EXPECT_EQ(sent[0], 10);
  EXPECT_EQ(sent[285], 100);
  EXPECT_EQ(sent[275], 100);
  EXPECT_EQ(sent[60003], 10);
}

TEST(MessageScheduler, SetIntervalChangesRestoresAndStops) {
  MessageScheduler s{{{285, 10.0}, {275, 0.0}}};
  MonoTime now{std::chrono::seconds{10}};
  EXPECT_EQ(s.set_interval(285, 50'000, now), IntervalResult::accepted);
  EXPECT_EQ(*s.interval_us(285), 50'000);
  EXPECT_EQ(run(s, now, 1s)[285], 20);
  EXPECT_EQ(s.set_interval(285, -1, now), IntervalResult::accepted);
  EXPECT_EQ(run(s, now, 1s)[285], 0);
  EXPECT_EQ(s.set_interval(285, 0, now), IntervalResult::accepted);
  EXPECT_EQ(*s.interval_us(285), 100'000);
  EXPECT_EQ(run(s, now, 1s)[285], 10);
  // Off by default, switched on by request.
  EXPECT_EQ(*s.interval_us(275), -1);
  EXPECT_EQ(s.set_interval(275, 200'000, now), IntervalResult::accepted);
  EXPECT_EQ(run(s, now, 1s)[275], 5);
}

TEST(MessageScheduler, RefusesUnknownStreamsAndBadIntervals) {
  MessageScheduler s{{{285, 10.0}}};
  const MonoTime now{};
  EXPECT_EQ(s.set_interval(33, 100'000, now), IntervalResult::unsupported);
  EXPECT_EQ(s.set_interval(285, -7, now), IntervalResult::denied);
  EXPECT_EQ(s.set_interval(285, std::nan(""), now), IntervalResult::denied);
  EXPECT_FALSE(s.interval_us(33));
  EXPECT_EQ(*s.interval_us(285), 100'000);
}

TEST(MessageScheduler, ClampsTooFastAndNeverBursts) {
  MessageScheduler s{{{285, 10.0}}};
  MonoTime now{std::chrono::seconds{10}};
  EXPECT_EQ(s.set_interval(285, 1, now), IntervalResult::accepted);
  EXPECT_EQ(*s.interval_us(285), MessageScheduler::min_interval_us);
  // A stall of 5 s: one message, not 500.
  (void)s.due(now);
  now += 5s;
  EXPECT_EQ(s.due(now).size(), 1U);
  EXPECT_TRUE(s.due(now + 1ms).empty());
  ASSERT_TRUE(s.next_due());
  EXPECT_EQ(*s.next_due(), now + 10ms);
}

}  // namespace
}  // namespace skytrack::payload
