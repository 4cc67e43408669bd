// CameraBackoff: one report per outage, retries at doubling intervals up to the cap, and a fresh
// start after the camera came back; time is a plain MonoTime stepped by hand.
#include <gtest/gtest.h>

#include <skytrack/payload/camera_backoff.hpp>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;

TEST(CameraBackoff, ReportsTheFirstFailureOnceAndDoublesTheWaitUpToTheCap) {
  CameraBackoff b{CameraBackoffSettings{100ms, 800ms}};
  MonoTime t{1h};
  EXPECT_TRUE(b.may_read(t));
  const auto first = b.failed("no device /dev/video0", t);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->kind, EventKind::camera_failed);
  EXPECT_EQ(first->text, "camera failed: no device /dev/video0");
  EXPECT_TRUE(b.down());
  std::vector<std::chrono::milliseconds> waits{b.wait()};
  for (int retry = 0; retry < 5; ++retry) {
    EXPECT_FALSE(b.may_read(t + b.wait() - 1ms)) << "asked again before the wait was over";
    t += b.wait();
    ASSERT_TRUE(b.may_read(t));
    EXPECT_FALSE(b.failed("no device /dev/video0", t)) << "a retry that fails again is not news";
    waits.push_back(b.wait());
  }
  EXPECT_EQ(waits, (std::vector<std::chrono::milliseconds>{100ms, 200ms, 400ms, 800ms, 800ms, 800ms}));
  EXPECT_EQ(b.failures(), 6U);
  EXPECT_EQ(b.reason(), "no device /dev/video0");
}

TEST(CameraBackoff, AFrameEndsTheOutageOnceAndTheNextOneStartsAgainAtTheShortestWait) {
  CameraBackoff b{CameraBackoffSettings{100ms, 800ms}};
  MonoTime t{1h};
  EXPECT_FALSE(b.succeeded()) << "nothing to report while the camera was never down";
  (void)b.failed("timeout", t);
  t += b.wait();
  (void)b.failed("timeout", t);
  EXPECT_EQ(b.wait(), 200ms);
  const auto back = b.succeeded();
  ASSERT_TRUE(back);
  EXPECT_EQ(back->kind, EventKind::camera_back);
  EXPECT_FALSE(b.succeeded());
  EXPECT_FALSE(b.down());
  EXPECT_TRUE(b.may_read(t));
  EXPECT_TRUE(b.failed("end of stream", t)) << "a new outage is reported";
  EXPECT_EQ(b.wait(), 100ms);
}

}  // namespace
}  // namespace skytrack::payload
