#include <gtest/gtest.h>

#include <skytrack/payload/loop_stats.hpp>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;

TEST(LoopStats, MedianP99AndFrameRate) {
  LoopStats s;
  MonoTime t{std::chrono::seconds{5}};
  // 100 frames at 25 fps; latency 1..100 ms.
  for (int i = 1; i <= 100; ++i) {
    s.command_sent(t, t + std::chrono::milliseconds{i});
    s.frame_done(t);
    t += 40ms;
  }
  const auto w = s.window(t - 40ms);
  EXPECT_EQ(w.frames, 100U);
  EXPECT_EQ(w.commands, 100U);
  EXPECT_NEAR(w.fps, 25.0, 1e-6);
  EXPECT_NEAR(w.latency_median_ms, 50.0, 1.01);
  EXPECT_NEAR(w.latency_p99_ms, 99.0, 1.01);
  EXPECT_NEAR(w.latency_max_ms, 100.0, 1e-6);
  // The window restarts; the total keeps everything.
  for (int i = 0; i < 10; ++i) {
    t += 100ms;
    s.frame_done(t);
  }
  const auto w2 = s.window(t);
  EXPECT_EQ(w2.frames, 10U);
  EXPECT_NEAR(w2.fps, 10.0 / 1.04, 1e-6);
  EXPECT_EQ(w2.commands, 0U);
  EXPECT_EQ(s.total(t).frames, 110U);
  EXPECT_EQ(s.total(t).commands, 100U);
}

TEST(LoopStats, BoundedMemoryStillReportsSpread) {
  LoopStats s{64};
  const MonoTime t{};
  for (int i = 0; i < 10000; ++i) s.command_sent(t, t + std::chrono::microseconds{(i % 10) * 1000});
  const auto tot = s.total(t);
  EXPECT_EQ(tot.commands, 10000U);
  EXPECT_LE(tot.latency_median_ms, 9.0);
  EXPECT_GE(tot.latency_p99_ms, 8.0);
}

}  // namespace
}  // namespace skytrack::payload
