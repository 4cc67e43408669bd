// The live stream's announcement (video_messages.hpp): VIDEO_STREAM_INFORMATION / STATUS as QGroundControl reads
// them, and CAMERA_INFORMATION's video flag.
#include <gtest/gtest.h>

#include <skytrack/payload/telemetry.hpp>
#include <skytrack/payload/video_messages.hpp>
#include <skytrack/protocol/wire.hpp>

namespace skytrack::payload {
namespace {

TEST(VideoMessages, UdpStreamIsAnnouncedByItsPort) {
  video::VideoConfig c;
  c.enabled = true;
  c.udp_port = 5601;
  c.fps = 20;
  c.bitrate_kbps = 2000;
  const auto a = announce(c, 641, 480, 60.4, "");
  const auto m = make_video_stream_information(a);
  EXPECT_EQ(m.stream_id, 1);
  EXPECT_EQ(m.count, 1);
  EXPECT_EQ(m.type, static_cast<std::uint8_t>(protocol::VideoStreamType::RTPUDP));
  EXPECT_EQ(m.flags, static_cast<std::uint16_t>(protocol::VideoStreamStatusFlags::RUNNING));
  EXPECT_EQ(protocol::wire::text(m.uri), "5601") << "the spec's form: the port the ground station listens on";
  EXPECT_EQ(m.resolution_h, 640) << "the camera's width, made even as the encoder needs";
  EXPECT_EQ(m.resolution_v, 480);
  EXPECT_FLOAT_EQ(m.framerate, 20.0F);
  EXPECT_EQ(m.bitrate, 2000000U);
  EXPECT_EQ(m.hfov, 60);
  EXPECT_EQ(m.encoding, static_cast<std::uint8_t>(protocol::VideoStreamEncoding::H264));
  EXPECT_EQ(make_video_stream_status(a).flags, m.flags);
}

TEST(VideoMessages, RtspStreamIsAnnouncedByItsUrl) {
  video::VideoConfig c;
  c.enabled = true;
  c.transport = video::Transport::rtsp;
  c.width_px = 320;
  c.height_px = 240;
  const auto m = make_video_stream_information(announce(c, 640, 480, 60, "10.1.2.3"));
  EXPECT_EQ(m.type, static_cast<std::uint8_t>(protocol::VideoStreamType::RTSP));
  EXPECT_EQ(protocol::wire::text(m.uri), "rtsp://10.1.2.3:8554/skytrack") << "the wildcard address replaced";
  EXPECT_EQ(m.resolution_h, 320);
}

TEST(VideoMessages, CameraInformationSaysWhenThereIsVideo) {
  const LoopSnapshot s;
  const auto bit = static_cast<std::uint32_t>(protocol::CameraCapFlags::HAS_VIDEO_STREAM);
  EXPECT_EQ(make_camera_information(s, 0, 154, false).flags & bit, 0U);
  EXPECT_NE(make_camera_information(s, 0, 154, true).flags & bit, 0U);
  EXPECT_NE(make_camera_information(s, 0, 154, true).flags &
                static_cast<std::uint32_t>(protocol::CameraCapFlags::HAS_TRACKING_RECTANGLE),
            0U);
}

TEST(VideoMessages, StreamIdsInRequests) {
  EXPECT_TRUE(names_our_stream(0));
  EXPECT_TRUE(names_our_stream(1));
  EXPECT_FALSE(names_our_stream(2));
}

}  // namespace
}  // namespace skytrack::payload
