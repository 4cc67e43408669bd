// The ground station's live video (gcs::LiveVideo) against a real stream on 127.0.0.1 (the payload's own
// sender, video_feeder.hpp): pictures come with their frame ids on LiveVideo's thread, the loop only takes the
// newest; when the stream stops, or never starts, the console falls back to the sampled frames by itself and
// says so; pictures beyond the size bound are never handed out.
#include <gtest/gtest.h>

#include <mutex>

#include <skytrack/gcs/client/live_video.hpp>
#include <skytrack/test/ports.hpp>

#include "video_feeder.hpp"

namespace skytrack::gcs {
namespace {

using namespace std::chrono_literals;

struct Events {
  std::mutex mutex;
  std::vector<std::string> lines;
  LiveVideo::EventFn fn() {
    return [this](const std::string& t) {
      std::lock_guard lock{mutex};
      lines.push_back(t);
    };
  }
  bool has(const std::string& needle) {
    std::lock_guard lock{mutex};
    for (const auto& l : lines) {
      if (l.find(needle) != std::string::npos) return true;
    }
    return false;
  }
};

VideoSection udp_source(std::uint16_t port) {
  VideoSection c;
  c.source = *parse_video_source("udp:" + std::to_string(port));
  c.listen_address = "127.0.0.1";
  c.stale_ms = 500;
  return c;
}

// Runs the loop the way the console does — update, take — until `done` or `timeout`.
bool turn_until(LiveVideo& live, const std::function<bool(std::optional<LiveFrame>&)>& done,
                std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  const PayloadView view;
  while (std::chrono::steady_clock::now() < end) {
    live.update(view);
    auto f = live.take();
    if (done(f)) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

TEST(LiveVideo, PlaysTheStampedStreamThenFallsBackToTheSampledFramesWhenItStops) {
  SystemClock clock;
  Events ev;
  const auto port = skytrack::test::free_udp_port();
  LiveVideo live{udp_source(port), clock, ev.fn()};
  std::vector<std::uint32_t> ids;
  {
    skytrack::test::VideoFeeder feeder{port, {160, 120}, 5000};
    ASSERT_TRUE(turn_until(
        live,
        [&](std::optional<LiveFrame>& f) {
          if (f && f->frame_id) ids.push_back(*f->frame_id);
          return ids.size() >= 8;
        },
        15s))
        << live.status();
    EXPECT_TRUE(live.playing());
    EXPECT_NE(live.status().find("LIVE 160x120"), std::string::npos) << live.status();
    EXPECT_TRUE(ev.has("live video: playing udp://127.0.0.1:" + std::to_string(port) + " (160x120)"));
    EXPECT_GE(ids.front(), 5000U);
    EXPECT_LE(ids.back(), feeder.last_id());
    EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
  }  // the stream stops
  ASSERT_TRUE(turn_until(live, [&](std::optional<LiveFrame>&) { return !live.playing(); }, 5s));
  EXPECT_TRUE(ev.has("live video: no picture from udp://127.0.0.1:" + std::to_string(port) +
                     " for 0.5 s: showing the sampled frames"));
  EXPECT_NE(live.status().find("sampled frames"), std::string::npos) << live.status();
}

TEST(LiveVideo, NoStreamAtAllMeansSampledFramesAndSaysSo) {
  SystemClock clock;
  Events ev;
  const auto port = skytrack::test::free_udp_port();
  LiveVideo live{udp_source(port), clock, ev.fn()};
  const std::string said = "no picture from udp://127.0.0.1:" + std::to_string(port) + " after 0.5 s";
  ASSERT_TRUE(turn_until(live, [&](std::optional<LiveFrame>& f) { return f || ev.has(said); }, 5s));
  EXPECT_TRUE(ev.has(said));
  EXPECT_FALSE(live.playing());
}

TEST(LiveVideo, PicturesBeyondTheSizeBoundAreNeverHandedOut) {
  SystemClock clock;
  Events ev;
  const auto port = skytrack::test::free_udp_port();
  auto config = udp_source(port);
  config.max_width_px = 100;
  LiveVideo live{config, clock, ev.fn()};
  skytrack::test::VideoFeeder feeder{port, {160, 120}, 1};
  bool handed_out = false;
  (void)turn_until(
      live,
      [&](std::optional<LiveFrame>& f) {
        handed_out = handed_out || f.has_value() || live.playing();
        return handed_out || live.stats().oversize >= 5;
      },
      15s);
  EXPECT_FALSE(handed_out);
  EXPECT_GE(live.stats().oversize, 5U);
}

// RTP is not authenticated: with video.accept_from only the payload's address is played. The feeder sends from
// 127.0.0.1; accepting only 127.0.0.2 nothing is shown, accepting 127.0.0.1 the same stream plays.
TEST(LiveVideo, AStreamFromAnotherAddressThanAcceptFromIsNeverShown) {
  SystemClock clock;
  Events ev;
  const auto port = skytrack::test::free_udp_port();
  skytrack::test::VideoFeeder feeder{port, {160, 120}, 1};
  auto config = udp_source(port);
  config.accept_from = "127.0.0.2";
  {
    LiveVideo stranger{config, clock, ev.fn()};
    bool shown = false;
    (void)turn_until(
        stranger,
        [&](std::optional<LiveFrame>& f) {
          shown = shown || f.has_value() || stranger.playing();
          return shown;
        },
        2s);
    EXPECT_FALSE(shown) << "pictures from 127.0.0.1 were shown with accept_from 127.0.0.2";
  }
  config.accept_from = "127.0.0.1";
  LiveVideo payload{config, clock, ev.fn()};
  EXPECT_TRUE(turn_until(payload, [](std::optional<LiveFrame>& f) { return f.has_value(); }, 10s)) << payload.status();
}

}  // namespace
}  // namespace skytrack::gcs
