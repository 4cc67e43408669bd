// Which stream the console plays: the configured source against the payload's VIDEO_STREAM_INFORMATION.
#include <gtest/gtest.h>

#include "skytrack/gcs/client/live_video.hpp"

namespace skytrack::gcs {
namespace {

AnnouncedStream udp_stream(std::string uri) {
  AnnouncedStream a;
  a.type = std::to_underlying(protocol::VideoStreamType::RTPUDP);
  a.encoding = std::to_underlying(protocol::VideoStreamEncoding::H264);
  a.running = true;
  a.uri = std::move(uri);
  return a;
}

TEST(LiveVideoUri, AutoPlaysTheAnnouncedStreamOnlyOnceItRuns) {
  VideoSection c;
  auto r = live_video_uri(c, std::nullopt);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->has_value()) << "nothing announced yet";
  auto a = udp_stream("5600");
  a.running = false;
  EXPECT_FALSE(live_video_uri(c, a)->has_value());
  a.running = true;
  EXPECT_EQ(live_video_uri(c, a)->value(), "udp://0.0.0.0:5600");
  c.listen_address = "10.0.0.5";
  EXPECT_EQ(live_video_uri(c, udp_stream("udp://10.0.0.5:5601"))->value(), "udp://10.0.0.5:5601");
  AnnouncedStream rtsp;
  rtsp.type = 0;  // VIDEO_STREAM_TYPE_RTSP
  rtsp.running = true;
  rtsp.uri = "rtsp://10.0.0.2:8554/skytrack";
  EXPECT_EQ(live_video_uri(c, rtsp)->value(), "rtsp://10.0.0.2:8554/skytrack");
}

TEST(LiveVideoUri, WhatCannotBePlayedIsSaidAndNothingIsOpened) {
  VideoSection c;
  auto a = udp_stream("5600");
  a.encoding = 2;  // H.265
  auto r = live_video_uri(c, a);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().find("not H.264"), std::string::npos) << r.error();
  r = live_video_uri(c, udp_stream("video"));
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().find("no port"), std::string::npos) << r.error();
  EXPECT_FALSE(live_video_uri(c, udp_stream("70000")).has_value());
  AnnouncedStream rtsp;
  rtsp.type = 0;
  rtsp.running = true;
  rtsp.uri = "rtsp://host/x ! filesink location=/tmp/owned";  // would be pipeline syntax
  r = live_video_uri(c, rtsp);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().find("not usable"), std::string::npos) << r.error();
  AnnouncedStream mpeg_ts = rtsp;
  mpeg_ts.type = std::to_underlying(protocol::VideoStreamType::MPEG_TS);
  EXPECT_FALSE(live_video_uri(c, mpeg_ts).has_value());
}

TEST(LiveVideoUri, TheOperatorsSourceWinsOverTheAnnouncement) {
  VideoSection c;
  c.source = *parse_video_source("off");
  EXPECT_FALSE(live_video_uri(c, udp_stream("5600"))->has_value());
  c.source = *parse_video_source("udp:47000");
  EXPECT_EQ(live_video_uri(c, udp_stream("5600"))->value(), "udp://0.0.0.0:47000");
  EXPECT_EQ(live_video_uri(c, std::nullopt)->value(), "udp://0.0.0.0:47000");
  c.source = *parse_video_source("rtsp://cam:8554/live");
  EXPECT_EQ(live_video_uri(c, std::nullopt)->value(), "rtsp://cam:8554/live");
}

}  // namespace
}  // namespace skytrack::gcs
