#include <gtest/gtest.h>

#include <skytrack/payload/watchdogs.hpp>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;

TEST(LinkWatchdog, ConnectedLostAfterTimeoutAndBack) {
  FakeClock clock;
  LinkWatchdog w{3000ms};
  EXPECT_EQ(w.poll(clock.now()), LinkEvent::none);  // never seen: nothing to lose
  EXPECT_FALSE(w.up());
  EXPECT_EQ(w.heartbeat(clock.now()), LinkEvent::connected);
  clock.advance(1s);
  EXPECT_EQ(w.heartbeat(clock.now()), LinkEvent::none);
  clock.advance(2999ms);
  EXPECT_EQ(w.poll(clock.now()), LinkEvent::none);
  clock.advance(1ms);
  EXPECT_EQ(w.poll(clock.now()), LinkEvent::lost);
  EXPECT_EQ(w.poll(clock.now() + 1s), LinkEvent::none);  // once
  EXPECT_FALSE(w.up());
  EXPECT_EQ(w.lost_count(), 1);
  clock.advance(20s);
  EXPECT_EQ(w.heartbeat(clock.now()), LinkEvent::back);
  EXPECT_TRUE(w.up());
}

TEST(ManualControl, RatesHoldWhileFreshAndZeroAfterTheTimeout) {
  FakeClock clock;
  ManualControl m{500ms};
  EXPECT_FALSE(m.output(clock.now()).active);
  m.setpoint({.pitch_rate_rads = 0.2, .yaw_rate_rads = -0.1}, clock.now());
  auto out = m.output(clock.now());
  EXPECT_TRUE(out.active);
  EXPECT_DOUBLE_EQ(out.pitch_rate_rads, 0.2);
  EXPECT_DOUBLE_EQ(out.yaw_rate_rads, -0.1);
  clock.advance(500ms);
  EXPECT_DOUBLE_EQ(m.output(clock.now()).pitch_rate_rads, 0.2);
  clock.advance(1ms);
  out = m.output(clock.now());
  EXPECT_FALSE(out.active);
  EXPECT_DOUBLE_EQ(out.pitch_rate_rads, 0.0);
  EXPECT_DOUBLE_EQ(out.yaw_rate_rads, 0.0);
  m.poll(clock.now());
  EXPECT_EQ(m.timeouts(), 1);
}

TEST(ManualControl, AStreamKeepsItAliveAndAZeroSetpointReleases) {
  FakeClock clock;
  ManualControl m{500ms};
  for (int i = 0; i < 30; ++i) {
    m.setpoint({.yaw_rate_rads = 0.3}, clock.now());
    clock.advance(100ms);
    m.poll(clock.now());
    ASSERT_TRUE(m.output(clock.now()).active) << i;
  }
  m.setpoint({.pitch_rate_rads = 0.0, .yaw_rate_rads = 0.0}, clock.now());
  EXPECT_FALSE(m.output(clock.now()).active);
  EXPECT_EQ(m.timeouts(), 0);
}

TEST(ManualControl, LinkLossZeroesRatesAtOnce) {
  FakeClock clock;
  ManualControl m{500ms};
  m.setpoint({.pitch_rate_rads = 0.5}, clock.now());
  m.link_lost();
  EXPECT_DOUBLE_EQ(m.output(clock.now()).pitch_rate_rads, 0.0);
  EXPECT_FALSE(m.output(clock.now()).active);
}

TEST(ManualControl, AnglesAreHeldUntilReleased) {
  FakeClock clock;
  ManualControl m{500ms};
  m.setpoint({.pitch_rad = -0.5, .yaw_rad = 0.25}, clock.now());
  clock.advance(10s);
  auto out = m.output(clock.now());
  EXPECT_TRUE(out.active);
  ASSERT_TRUE(out.pitch_rad && out.yaw_rad);
  EXPECT_DOUBLE_EQ(*out.pitch_rad, -0.5);
  EXPECT_DOUBLE_EQ(out.pitch_rate_rads, 0.0);
  m.release();
  EXPECT_FALSE(m.output(clock.now()).active);
}

}  // namespace
}  // namespace skytrack::payload
