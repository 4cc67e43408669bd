#include <gtest/gtest.h>

#include "skytrack/gcs/joystick/streamer.hpp"

namespace skytrack::gcs {
namespace {
using namespace std::chrono_literals;

TEST(SetpointStreamer, SilentWhileCentred) {
  FakeClock clock;
  SetpointStreamer s{20.0};
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(s.update({}, clock.now()).has_value());
    clock.advance(10ms);
  }
}

TEST(SetpointStreamer, SendsAtFixedRateWhileOffCentre) {
  FakeClock clock;
  SetpointStreamer s{20.0};  // 50 ms
  int sent = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s in 10 ms steps
    if (s.update({0.5, -0.2}, clock.now())) ++sent;
    clock.advance(10ms);
  }
  EXPECT_EQ(sent, 20);
}

TEST(SetpointStreamer, FirstSetpointGoesImmediately) {
  FakeClock clock;
  SetpointStreamer s{5.0};
  auto r = s.update({0.1, 0.0}, clock.now());
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->pitch, 0.1);
}

TEST(SetpointStreamer, ReleaseSendsOneZeroThenStops) {
  FakeClock clock;
  SetpointStreamer s{20.0};
  ASSERT_TRUE(s.update({0.5, 0.5}, clock.now()));
  clock.advance(5ms);
  auto zero = s.update({}, clock.now());
  ASSERT_TRUE(zero.has_value());
  EXPECT_TRUE(zero->centred());
  EXPECT_FALSE(s.streaming());
  for (int i = 0; i < 20; ++i) {
    clock.advance(50ms);
    EXPECT_FALSE(s.update({}, clock.now()).has_value());
  }
}

TEST(SetpointStreamer, CarriesTheLatestRates) {
  FakeClock clock;
  SetpointStreamer s{10.0};
  ASSERT_TRUE(s.update({0.1, 0.1}, clock.now()));
  clock.advance(50ms);
  EXPECT_FALSE(s.update({0.9, 0.9}, clock.now()));
  clock.advance(50ms);
  auto r = s.update({0.7, -0.7}, clock.now());
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->pitch, 0.7);
  EXPECT_DOUBLE_EQ(r->yaw, -0.7);
}

}  // namespace
}  // namespace skytrack::gcs
