#include <gtest/gtest.h>

#include <cmath>

#include "skytrack/gcs/joystick/streamer.hpp"

namespace skytrack::gcs {
namespace {
using namespace std::chrono_literals;

StreamPolicy policy(std::chrono::milliseconds min_interval, std::chrono::milliseconds keepalive) {
  StreamPolicy p;
  p.min_interval = min_interval;
  p.keepalive = keepalive;
  return p;
}

TEST(SetpointStreamer, SilentWhileCentred) {
  FakeClock clock;
  SetpointStreamer s{policy(50ms, 300ms)};
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(s.update({}, clock.now()).has_value());
    clock.advance(10ms);
  }
}

// A stick held still costs only the keepalive (under the payload's watchdog), not a stream.
TEST(SetpointStreamer, AStickHeldStillIsResentOnlyAtTheKeepalive) {
  FakeClock clock;
  SetpointStreamer s{policy(50ms, 300ms)};
  int sent = 0;
  for (int i = 0; i < 300; ++i) {  // 3 s in 10 ms steps
    if (s.update({0.5, -0.2}, clock.now())) ++sent;
    clock.advance(10ms);
  }
  EXPECT_EQ(sent, 10);  // at 0, 300, ..., 2700 ms
}

// A stick that moves all the time is sent at most once per min_interval (the joystick's share).
TEST(SetpointStreamer, AMovingStickIsCappedAtTheMinimumInterval) {
  FakeClock clock;
  SetpointStreamer s{policy(200ms, 600ms)};
  int sent = 0;
  std::optional<MonoTime> last;
  for (int i = 0; i < 200; ++i) {  // 2 s, the stick sweeping
    if (s.update({std::sin(i * 0.05), 0.3}, clock.now())) {
      if (last) {
        EXPECT_GE(clock.now() - *last, 200ms);
      }
      last = clock.now();
      ++sent;
    }
    clock.advance(10ms);
  }
  EXPECT_EQ(sent, 10);
}

TEST(SetpointStreamer, AChangeGoesAtTheNextAllowedMomentWithTheNewestRates) {
  FakeClock clock;
  SetpointStreamer s{policy(100ms, 1000ms)};
  ASSERT_TRUE(s.update({0.1, 0.1}, clock.now()));
  clock.advance(50ms);
  EXPECT_FALSE(s.update({0.9, 0.9}, clock.now()));  // too soon
  clock.advance(50ms);
  auto r = s.update({0.7, -0.7}, clock.now());
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->pitch, 0.7);
  EXPECT_DOUBLE_EQ(r->yaw, -0.7);
  clock.advance(100ms);
  EXPECT_FALSE(s.update({0.705, -0.7}, clock.now())) << "below min_change: waits for the keepalive";
}

TEST(SetpointStreamer, FirstSetpointGoesImmediately) {
  FakeClock clock;
  SetpointStreamer s{policy(200ms, 600ms)};
  auto r = s.update({0.1, 0.0}, clock.now());
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->pitch, 0.1);
}

TEST(SetpointStreamer, ReleaseSendsOneZeroAtOnceThenStops) {
  FakeClock clock;
  SetpointStreamer s{policy(200ms, 600ms)};
  ASSERT_TRUE(s.update({0.5, 0.5}, clock.now()));
  clock.advance(5ms);
  auto zero = s.update({}, clock.now());  // does not wait for the cap
  ASSERT_TRUE(zero.has_value());
  EXPECT_TRUE(zero->centred());
  EXPECT_FALSE(s.streaming());
  for (int i = 0; i < 20; ++i) {
    clock.advance(50ms);
    EXPECT_FALSE(s.update({}, clock.now()).has_value());
  }
}

TEST(SetpointStreamer, AfterAZeroTheNextSetpointWaitsForTheCap) {
  FakeClock clock;
  SetpointStreamer s{policy(200ms, 600ms)};
  ASSERT_TRUE(s.update({0.5, 0.5}, clock.now()));
  clock.advance(250ms);
  ASSERT_TRUE(s.update({}, clock.now()));
  clock.advance(100ms);
  EXPECT_FALSE(s.update({0.5, 0.5}, clock.now()));
  clock.advance(100ms);
  EXPECT_TRUE(s.update({0.5, 0.5}, clock.now()));
}

}  // namespace
}  // namespace skytrack::gcs
